#!/usr/bin/env bash
# Installs what dmc needs on Debian 12 (run as root). Idempotent: quick when everything is present.
set -euo pipefail
packages=(
  cmake ninja-build g++ make pkg-config git
  libeigen3-dev libsimbody-dev liburdfdom-dev libyaml-cpp-dev libnlopt-dev
  libopenmpi-dev openmpi-bin                                   # dmc-plan: evaluations over MPI ranks
  libgtest-dev libgmock-dev libbenchmark-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm   # firmware target build and bit-exact runs
  clang libclang-rt-14-dev                                     # libFuzzer for the frame decoder
  python3-matplotlib python3-yaml                              # the experiments' figures and target checks (/usr/bin/python3)
  universal-ctags                                              # the function-length check (tools/check_function_length.py)
  valgrind                                                     # the co-simulation's instructions per step (main job)
  libjs-three chromium                                         # the replay page (three.js inlined) and its browser test, snapshots
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}; run this script as root (or install them)" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
