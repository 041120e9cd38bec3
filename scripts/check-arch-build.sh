#!/usr/bin/env bash
# The optional instruction-set build of the DEM engine must give the same
# bits as the portable one: configures a second build with
# GRANUDRAG_ARCH=x86-64-v3 (AVX2) under BUILD/arch-x86-64-v3, builds the
# paper-scene tests there and runs their golden-hash tests, whose constants
# were recorded with the portable build. Exit 77 (a skipped test) on a CPU
# without AVX2.
#
#   scripts/check-arch-build.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2/arch-x86-64-v3
if ! grep -qw avx2 /proc/cpuinfo; then
  echo "check-arch-build: this CPU has no AVX2; the x86-64-v3 build cannot run here"
  exit 77
fi
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANUDRAG_ARCH=x86-64-v3 >/dev/null
cmake --build "$build" --target granudrag_dem_scene_tests
cd "$src"
"$build/tests/dem/granudrag_dem_scene_tests" --gtest_filter='PaperScene.GoldenHash*'
