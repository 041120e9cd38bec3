#!/usr/bin/env bash
# Runs every benchmark binary the build produced (make bench). bench_lammps
# needs Debian's lammps (and mpirun for its 2-rank runs): installed here, by
# name, when missing.
set -euo pipefail
build=${1:-build}
found=0
if ! command -v lmp >/dev/null 2>&1; then
  echo "bench: installing lammps (Debian) for bench_lammps"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null 2>&1 && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get install -y --no-install-recommends lammps ||
    echo "bench: lammps could not be installed; bench_lammps will say so"
fi
for b in "$build"/bench/bench_*; do
  [ -x "$b" ] || continue
  found=1
  echo "== $(basename "$b")"
  if [ "$(basename "$b")" = bench_scaling ]; then
    # The scaling table with the 2-thread rate, speed-up and two-core
    # capacity at every N.
    "$b" 256000 1000 2
  else
    "$b"
  fi
  if [ "$(basename "$b")" = bench_dem ]; then
    echo "== bench_dem with disk rotation (the paper configuration)"
    "$b" 20000 3 0.3 0.025 2 1
    echo "== bench_dem, a fast-flowing bed (F_drag = 0.2: a list rebuild every ~15 steps)"
    "$b" 2000 3 0.3 0.2 2 1
    echo "== bench_dem --list-build (one neighbour-list build of the paper scene)"
    "$b" --list-build
  fi
  if [ "$(basename "$b")" = bench_lammps ]; then
    echo "== bench_lammps --scaling (both codes against N = 1k to 256k, one core and two)"
    "$b" --scaling || true
  fi
done
[ $found -eq 1 ] || echo "no benchmarks built"
