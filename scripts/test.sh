#!/usr/bin/env bash
# Sets up, builds and runs every test: the release preset, then the ASan+UBSan preset. Each stage prints its
# wall time, so a slow CI says which stage grew.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
stage_start=$start
stage() {  # closes the previous stage with its wall time and names the next
  local now
  now=$(date +%s)
  echo "== ($((now - stage_start)) s; $((now - start)) s in all) $*"
  stage_start=$now
}
bash scripts/setup.sh
jobs=$(nproc)
for preset in release sanitize; do
  stage "$preset: configure and build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  stage "$preset: tests"
  ctest --preset "$preset" -j "$jobs"
done
stage "firmware cost on Cortex-M4 (qemu instruction count)"
cmake --build --preset release --target fw_insn_count | grep -E 'bit-exact|steady|insn_per_joint_tick'
stage "done"
