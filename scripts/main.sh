#!/usr/bin/env bash
# Sets up, builds and runs the main job: inspect and validate the default robot (and the shared JAXON
# when it is present) - its model summary and its dynamics checked against Simbody.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
tool=build/release/tools/dmc-model
robots=(robots/dmc_jaxon/robot.yaml)
[ -f ../shared/models/jaxon/jaxon_jvrc.urdf ] && robots+=(robots/jaxon_jvrc/robot.yaml)
for r in "${robots[@]}"; do
  echo "== $r"
  "$tool" info "$r"
  "$tool" check-dynamics "$r" --samples 1000
done
