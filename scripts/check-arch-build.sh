#!/usr/bin/env bash
# The two instruction-set builds of the DEM engine must give the same bits.
# Configures the build the main one is not (GRANUDRAG_ARCH=x86-64-v3 when the
# main build is portable, portable when it is x86-64-v3) under
# BUILD/arch-<name>, builds the paper-scene tests there and runs their
# golden-hash tests, whose constants the main build's tests also assert.
# Exit 77 (a skipped test) when the other build is x86-64-v3 and this CPU
# has no AVX2.
#
#   scripts/check-arch-build.sh SOURCE_DIR BUILD_DIR MAIN_ARCH
set -euo pipefail
src=$1
main_arch=${3:-}
if [ -n "$main_arch" ]; then
  other=""
  build=$2/arch-portable
else
  other=x86-64-v3
  build=$2/arch-x86-64-v3
  if ! grep -qw avx2 /proc/cpuinfo; then
    echo "check-arch-build: this CPU has no AVX2; the x86-64-v3 build cannot run here"
    exit 77
  fi
fi
echo "check-arch-build: main build '${main_arch:-portable}', checking '${other:-portable}' in $build"
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANUDRAG_ARCH="$other" >/dev/null
cmake --build "$build" --target granudrag_dem_scene_tests
cd "$src"
"$build/tests/dem/granudrag_dem_scene_tests" --gtest_filter='PaperScene.GoldenHash*'
