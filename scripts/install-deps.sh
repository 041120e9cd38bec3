#!/usr/bin/env bash
# Installs the Debian packages granudrag needs, by name, and does nothing when
# every one of them is already present. Called by the Makefile before it
# configures; safe to run by hand (as root, or with sudo available).
set -euo pipefail

packages=(
  cmake ninja-build pkg-config g++ make
  libeigen3-dev libhdf5-dev libosmesa6-dev libpng-dev libgsl-dev
  libyaml-cpp-dev libgtest-dev libcli11-dev libssl-dev nlohmann-json3-dev
  libfreetype-dev fonts-dejavu-core libbenchmark-dev hdf5-tools
  libcairo2-dev librsvg2-bin poppler-utils
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev ffmpeg
  python3-ase python3-meshio python3-h5py python3-pandas python3-xarray python3-h5netcdf
)
# `make fuzz` (scripts/install-deps.sh --fuzz): clang with libFuzzer.
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "install-deps: missing packages (${missing[*]}) and not root; install them with apt-get" >&2
    exit 1
  fi
fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
