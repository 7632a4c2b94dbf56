#!/usr/bin/env bash
# Sets up, builds and runs every test: the release preset, then the ASan+UBSan preset.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
for preset in release sanitize; do
  echo "== $preset: configure and build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  echo "== $preset: tests"
  ctest --preset "$preset" -j "$jobs"
done
echo "== firmware cost on Cortex-M4 (qemu instruction count)"
cmake --build --preset release --target fw_insn_count | grep -E 'bit-exact|steady|insn_per_joint_tick'
