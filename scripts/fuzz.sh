#!/usr/bin/env bash
# Runs the two fuzz targets of fuzz/ side by side for SECONDS each, from seed
# corpora (the repository's configs and the regression inputs of
# tests/io/fuzz_regressions/; seed artifacts of every kind and the small
# artifacts of the ci-profile cache when there is one), and writes
# DIR/fuzz-summary.txt with executions, coverage and crashes per target.
# Exit 1 if either target found a crash (its input lies in DIR/crashes/:
# add it to tests/io/fuzz_regressions/ and fix the reader).
set -euo pipefail
dir=${1:?usage: fuzz.sh BUILD_DIR SECONDS}
seconds=${2:?usage: fuzz.sh BUILD_DIR SECONDS}
root=$(cd "$(dirname "$0")/.." && pwd)

mkdir -p "$dir/corpus/config" "$dir/corpus/artifact" "$dir/crashes"
cp "$root"/configs/*.yaml "$dir/corpus/config/"
cp "$root"/tests/io/fuzz_regressions/config/* "$dir/corpus/config/" 2>/dev/null || true
cp "$root"/tests/io/fuzz_regressions/artifact/* "$dir/corpus/artifact/" 2>/dev/null || true
"$dir/fuzz_seed_artifacts" "$dir/corpus/artifact"
if [ -d "$root/build/ci-profile/cache" ]; then
  find "$root/build/ci-profile/cache" -name '*.h5' -size -256k | head -n 20 |
    while read -r f; do cp "$f" "$dir/corpus/artifact/"; done
fi

# An allocation above 1 GiB fails (returns null, or throws bad_alloc) as it
# would on a machine without that memory, instead of aborting in the
# sanitizer; libFuzzer's own per-malloc limit is set above that, so that it
# does not report the child process (which parses an older artifact, where a
# damaged size field may ask libhdf5 for gigabytes) as a finding: a child's
# failure only refuses the file. The parent's allocations stay under 1 GiB or
# fail loudly.
export ASAN_OPTIONS=allocator_may_return_null=1:max_allocation_size_mb=1024:detect_leaks=1

run() {
  local name=$1 max_len=$2
  # Run from an empty folder: a fuzzed `extends:` names paths relative to it.
  mkdir -p "$dir/run-$name"
  (cd "$dir/run-$name" && "../fuzz_$name" -max_total_time="$seconds" -max_len="$max_len" \
      -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=16384 -print_final_stats=1 \
      -artifact_prefix="../crashes/$name-" "../corpus/$name") > "$dir/fuzz-$name.log" 2>&1 || true
}
run config 8192 &
run artifact 1048576 &
wait

{
  echo "fuzzing, $seconds s per target, finished $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  for name in config artifact; do
    log="$dir/fuzz-$name.log"
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | awk '{print $2}')
    last=$(grep -E '^#[0-9]+' "$log" | tail -1)
    cov=$(echo "$last" | grep -o 'cov: [0-9]*' | awk '{print $2}')
    ft=$(echo "$last" | grep -o 'ft: [0-9]*' | awk '{print $2}')
    corp=$(echo "$last" | grep -o 'corp: [0-9]*' | awk '{print $2}')
    crashes=$(find "$dir/crashes" -name "$name-*" | wc -l)
    echo "$name: ${execs:-?} executions, coverage ${cov:-?} edges (${ft:-?} features), corpus ${corp:-?} inputs, $crashes crash(es)"
  done
} | tee "$dir/fuzz-summary.txt"
[ -z "$(ls -A "$dir/crashes")" ]
