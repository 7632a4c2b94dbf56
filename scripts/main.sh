#!/usr/bin/env bash
# Sets up, builds and runs the main job: validate the default robot (and the shared JAXON when present)
# against Simbody, then run the default co-simulation (sitting on a table for 10 s, firmware in the loop)
# into results/sitting/ (log.csv, scenario.yaml, summary.json), and the torque-controlled sitting and push
# scenarios under the online system into results/sitting_torque/ and results/sitting_push/; experiment A's
# figure (results/sitting_push/push.png), push sweep (results/push_sweep/), experiment B's impact runs and
# figure (results/impact/), experiment C's sideways shuffle in five conditions (results/sideways/), the
# planner's search for that shuffle (results/plan/sideways/) and C on its plan (results/sideways_planned/),
# and results/summary.{md,json}.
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
echo "== default co-simulation"
build/release/sim/dmc-cosim scenarios/sitting.yaml --out results/sitting
cat results/sitting/summary.json
for s in sitting_torque sitting_push; do
  echo "== $s: CURRENT_TORQUE joints under the online system"
  build/release/sim/dmc-cosim "scenarios/$s.yaml" --out "results/$s"
  cat "results/$s/summary.json"
done
echo "== experiment A (paper Fig. 5): figure, settling times, largest survived push"
/usr/bin/python3 tools/experiments/push.py results/sitting_push
/usr/bin/python3 tools/experiments/push_sweep.py build/release/sim/dmc-cosim scenarios/sitting_push.yaml results/push_sweep
echo "== experiment B (paper Fig. 7): impact absorption, compliance vs torque control, five release heights"
/usr/bin/python3 tools/experiments/impact.py build/release/sim/dmc-cosim scenarios/impact.yaml results/impact
echo "== experiment C (paper Fig. 9, Table I): sideways locomotion while sitting, five conditions"
/usr/bin/python3 tools/experiments/sideways.py build/release/sim/dmc-cosim scenarios/sitting_sideways.yaml results/sideways
echo "== planner (issue 7): evolutionary search for C's shuffle, every candidate in the co-simulation (~27 min on 2 cores)"
if [ -f results/plan/sideways/journal.txt ]; then  # an earlier (or interrupted) search: continue it
  build/release/tools/dmc-plan --resume results/plan/sideways
else
  build/release/tools/dmc-plan planning/sideways.yaml --out results/plan/sideways
fi
/usr/bin/python3 tools/planner/methods.py convergence results/plan/sideways results/plan/sideways/convergence.png
echo "== experiment C on the planner's plan, five conditions"
/usr/bin/python3 tools/experiments/sideways.py build/release/sim/dmc-cosim scenarios/sitting_sideways.yaml results/sideways_planned \
  --set "plan={file: $PWD/results/plan/sideways/plan.csv}"
echo "== results/summary.md"
/usr/bin/python3 tools/experiments/summarize.py results
