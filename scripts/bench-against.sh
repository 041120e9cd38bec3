#!/usr/bin/env bash
# Times this working tree's engine against another revision's, interleaved.
#
#   scripts/bench-against.sh <revision> [rounds] [build]
#     defaults: 4 rounds, this tree's build folder `build`
#
# Builds <revision>'s benchmarks in a git worktree (build/against-<hash>,
# with the same GRANUDRAG_ARCH as [build]), then runs each case with the
# old and the new binary in turn (old, new, old, new, ...), each on one
# core pinned to CPU 0 where taskset is there, so that the VM's changes of
# speed fall on both alike. Prints, per case, the best and the median
# particle-steps per second of each binary and their ratio.
#
# The cases cover every bottom-friction law the kick loops are compiled for,
# since one form of a loop can lose its vectorisation while the others keep
# theirs (docs/performance.md, "The second kick"):
#   the paper bed   bench_dem 5000 2 0.3 2.5e-2 1 1   (implicit law, rotation)
#   a bed at rest   bench_dem 5000 2 0.3 0 1 1        (implicit law, nearly all stuck)
#   LAMMPS, off     bench_lammps --ours-only 3000 1 off   (no bottom friction)
#   LAMMPS, on      bench_lammps --ours-only 3000 1 on    (the sign law)
set -euo pipefail
rev=${1:?usage: scripts/bench-against.sh <revision> [rounds] [build]}
rounds=${2:-4}
build=${3:-build}
root=$(git rev-parse --show-toplevel)
cd "$root"
hash=$(git rev-parse --short "$rev")
arch=$(sed -n 's/^GRANUDRAG_ARCH:STRING=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
tree="$root/$build/against-$hash/src"
out="$root/$build/against-$hash/build"
if [ ! -d "$tree" ]; then
  git worktree add --detach "$tree" "$rev" >/dev/null
fi
cmake -S "$tree" -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANUDRAG_ARCH="$arch" >/dev/null
ninja -C "$out" bench/bench_dem bench/bench_lammps >/dev/null
ninja -C "$build" bench/bench_dem bench/bench_lammps >/dev/null

pin=()
command -v taskset >/dev/null 2>&1 && pin=(taskset -c 0)

# rate <binary folder> <case>: particle-steps per second of one run.
rate() {
  case "$2" in
    paper) "${pin[@]}" "$1/bench_dem" 5000 2 0.3 2.5e-2 1 1 | awk '/^threads 1:/ {print $3}' ;;
    rest) "${pin[@]}" "$1/bench_dem" 5000 2 0.3 0 1 1 | awk '/^threads 1:/ {print $3}' ;;
    off | on)
      "${pin[@]}" "$1/bench_lammps" --ours-only 3000 1 "$2" |
        grep -o 'best of 1: [0-9.e+]*' | awk '{print $4}'
      ;;
  esac
}

# stats <values...>: "best median".
stats() {
  printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1}
    END {m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; print v[NR], m}'
}

echo "against $rev ($hash), $rounds rounds, GRANUDRAG_ARCH='$arch'"
for c in paper rest off on; do
  old=()
  new=()
  for _ in $(seq "$rounds"); do
    old+=("$(rate "$out/bench" "$c")")
    new+=("$(rate "$build/bench" "$c")")
  done
  read -r best_old med_old <<<"$(stats "${old[@]}")"
  read -r best_new med_new <<<"$(stats "${new[@]}")"
  awk -v c="$c" -v h="$hash" -v bo="$best_old" -v mo="$med_old" -v bn="$best_new" -v mn="$med_new" \
    'BEGIN {printf "%-6s %s: best %.4g median %.4g | this: best %.4g median %.4g | median ratio %.3f\n",
            c, h, bo, mo, bn, mn, mn / mo}'
done
echo "(remove the worktree with: git worktree remove --force $tree)"
