#!/usr/bin/env bash
# Sets up, builds and runs the main job, then checks every figure against its target:
#  1. measurements: the robots' dynamics against Simbody (results/dynamics/), the firmware's cost on
#     Cortex-M4 (results/firmware/: instructions per joint tick and their profile, sizes, bit-exactness)
#     and a bounded fuzz run, the benchmarks (results/bench/: dynamics, the 500 Hz online step, the
#     co-simulation's real-time factor and per-stage table; its instructions per step under callgrind), the
#     co-simulation's multi-rate convergence
#     (results/cosim/), its analytic contact against Simbody's mesh contact (results/contact/) and its
#     integrators against a quarter step on C and B (results/integrators/);
#  2. runs: the default co-simulation (10 s sitting, firmware in the loop) into results/sitting/, the
#     torque-controlled sitting and push scenarios (results/sitting_torque/, results/sitting_push/);
#  3. the paper's experiments: A (figure, settling, the largest survived push: results/push_sweep/), B
#     (impact at five heights in both arm postures: results/impact/, results/impact_front/), C (the
#     sideways shuffle in five conditions: results/sideways/), the planner's search for it
#     (results/plan/sideways/), the same search robust to the error budget (results/plan/sideways_robust/)
#     and C on its plan (results/sideways_planned/); A and C under the error
#     budget (results/robustness/);
#  4. results/summary.{md,json}, the committed snapshot docs/measured/summary.json and the README's
#     measured tables regenerated from it (git diff shows what changed), and the target check
#     (tools/experiments/targets.yaml): the table is printed and the job exits 1 if any target is missed.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
py=/usr/bin/python3
res=results
mkdir -p "$res/dynamics" "$res/firmware" "$res/bench" "$res/cosim"

tool=build/release/tools/dmc-model
robots=(robots/dmc_jaxon/robot.yaml)
[ -f ../shared/models/jaxon/jaxon_jvrc.urdf ] && robots+=(robots/jaxon_jvrc/robot.yaml)
[ -f ../shared/models/talos/robots/talos_reduced.urdf ] && robots+=(robots/talos/robot.yaml)
for r in "${robots[@]}"; do
  echo "== $r"
  "$tool" info "$r"
  "$tool" check-dynamics "$r" --samples 1000 --json "$res/dynamics/$(basename "$(dirname "$r")").json"
done

echo "== firmware: Cortex-M4 cost (qemu instruction count), sizes, bit-exactness; a 20 s fuzz run"
cmake --build --preset release --target fw_insn_count | grep -E 'bit-exact|steady|insn_per_joint_tick|profile|sizes|flash'
cp build/release/firmware/target_insn_count/fw_cost.json "$res/firmware/fw_cost.json"
bash firmware/tests/run_fuzz.sh clang firmware "$res/firmware/fuzz" 20 | tail -n 1
cp "$res/firmware/fuzz/fuzz.json" "$res/firmware/fuzz.json"

echo "== benchmarks (medians of 5 repetitions)"
"$py" tools/experiments/machine.py "$res/bench/machine.json"  # the timings' machine
bench_json() { # bench_json BINARY OUT [args...]
  local bin=$1 out=$2
  shift 2
  "$bin" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_out="$out" \
    --benchmark_out_format=json "$@"
}
bench_json build/release/bench/dmc_bench_dynamics "$res/bench/dynamics.json"
bench_json build/release/bench/dmc_bench_online "$res/bench/online.json"
# The speed-ups are ratios of two paths measured in one run; their five repetitions interleaved at random,
# so that this shared VM's drift over the minutes of the run (often 20-40 %) falls on both paths alike.
bench_json build/release/bench/dmc_bench_cosim "$res/bench/cosim.json" --benchmark_enable_random_interleaving=true
echo "== co-simulation: instructions per timed step under callgrind, both paths (a count the VM does not move)"
"$py" tools/experiments/step_instructions.py build/release/bench/dmc_bench_cosim "$res/bench/instructions.json"

echo "== co-simulation: multi-rate mechanics against the all-40 kHz reference"
build/release/tests/dmc_simbody_tests --gtest_filter='Cosim.MultiRateMechanicsConvergesToTheAll40kHzReference' \
  --gtest_output="json:$res/cosim/convergence_gtest.json"
"$py" tools/experiments/convergence.py "$res/cosim/convergence_gtest.json" "$res/cosim/convergence.json"
echo "== the plant's analytic contact against Simbody's mesh contact on the same scenes"
"$py" tools/experiments/contact_check.py build/release/sim/dmc-cosim "$res/contact"
echo "== the plant's integrators against a quarter step on C and B (~2 min)"
"$py" tools/experiments/integrator_check.py build/release/sim/dmc-cosim "$res/integrators"

echo "== default co-simulation"
build/release/sim/dmc-cosim scenarios/sitting.yaml --out "$res/sitting"
cat "$res/sitting/summary.json"
for s in sitting_torque sitting_push; do
  echo "== $s: CURRENT_TORQUE joints under the online system"
  build/release/sim/dmc-cosim "scenarios/$s.yaml" --out "$res/$s"
  cat "$res/$s/summary.json"
done
echo "== experiment A (paper Fig. 5): figure, settling times, largest survived push"
"$py" tools/experiments/push.py "$res/sitting_push" --replay build/release/tools/dmc-replay
"$py" tools/experiments/push_sweep.py build/release/sim/dmc-cosim scenarios/sitting_push.yaml "$res/push_sweep"
echo "== experiment B (paper Fig. 7): impact absorption, compliance vs torque control, five release heights"
"$py" tools/experiments/impact.py build/release/sim/dmc-cosim scenarios/impact.yaml "$res/impact"
# The other arm posture: the struck forearm level in front like the other one (21.7 kg apparent mass at
# the hand instead of 6.2): both regimes are reported, not one chosen (README, experiment B).
"$py" tools/experiments/impact.py build/release/sim/dmc-cosim scenarios/impact.yaml "$res/impact_front" \
  --set "initial_joints={LARM_JOINT1: -0.6, LARM_JOINT4: -0.9708, LARM_JOINT7: 0.0, RARM_JOINT1: -0.6, RARM_JOINT4: -0.9708, RARM_JOINT7: 0.0}"
echo "== experiment C (paper Fig. 9, Table I): sideways locomotion while sitting, five conditions"
"$py" tools/experiments/sideways.py build/release/sim/dmc-cosim scenarios/sitting_sideways.yaml "$res/sideways"
echo "== planner (issue 7): evolutionary search for C's shuffle, every candidate in the co-simulation (~5 min on 2 cores)"
# An earlier (or interrupted) search is continued only from the same sources: its journal's fitness values
# came from the co-simulation that was built then.
source_state() { { git rev-parse HEAD; git diff HEAD -- . ':(exclude)docs' ':(exclude)README.md'; } 2>/dev/null | sha1sum | cut -c1-16; }
plan_search() { # plan_search DIR [dmc-plan args...]: planning/sideways.yaml into DIR, resumed if it can be
  local dir=$1
  shift
  if [ -f "$dir/journal.txt" ] && [ "$(cat "$dir/source_state.txt" 2>/dev/null)" = "$(source_state)" ]; then
    build/release/tools/dmc-plan --resume "$dir"
  else
    rm -rf "$dir"
    mkdir -p "$dir"
    source_state >"$dir/source_state.txt"
    build/release/tools/dmc-plan planning/sideways.yaml --out "$dir" "$@"
  fi
}
plan_search "$res/plan/sideways"
"$py" tools/planner/methods.py convergence "$res/plan/sideways" "$res/plan/sideways/convergence.png"
echo "== experiment C on the planner's plan, five conditions"
"$py" tools/experiments/sideways.py build/release/sim/dmc-cosim scenarios/sitting_sideways.yaml "$res/sideways_planned" \
  --set "plan={file: $PWD/$res/plan/sideways/plan.csv}"

echo "== planner, robust (issue 17): the same search, each candidate under 4 perturbed plants, fitness the worst (~25 min)"
plan_search "$res/plan/sideways_robust" --set "robust={conditions: 4, budget: ../scenarios/fragments/error_budget.yaml, fitness: worst}"

echo "== robustness (issue 16): A and C under the error budget, each entry alone and 20 whole-budget draws (~5 min)"
"$py" tools/experiments/robustness.py build/release/sim/dmc-cosim "$res/robustness"

echo "== contact detection (issue 16): C with the detection on, three timing cases (~1 min)"
"$py" tools/experiments/detection.py build/release/sim/dmc-cosim scenarios/sitting_sideways.yaml "$res/detection"

echo "== every robot (issue 15): the sitting runs, A and C on dmc_jaxon, the shared JAXON and TALOS, B on the last two (~2 min)"
"$py" tools/experiments/robots.py build/release/sim/dmc-cosim build/release/tools/dmc-model "$res/robots"

echo "== results/summary.md, the committed snapshot, the README's measured tables and its figures"
cp "$res/sitting_push/push.png" docs/figures/push.png
cp "$res/impact/impact.png" docs/figures/impact.png
cp "$res/impact_front/impact.png" docs/figures/impact_front.png
cp "$res/sideways/sideways.png" docs/figures/sideways.png
cp "$res/sideways_planned/sideways.png" docs/figures/sideways_planned.png
cp "$res/plan/sideways/convergence.png" docs/figures/planner_convergence.png
cp "$res/sitting_push/push_snapshots.png" docs/figures/push_snapshots.png
cp "$res/impact/impact_snapshots.png" docs/figures/impact_snapshots.png
cp "$res/sideways/sideways_snapshots.png" docs/figures/sideways_snapshots.png
cp "$res/robustness/robustness.png" docs/figures/robustness.png
echo "{\"main_wall_s\": $(($(date +%s) - start))}" >"$res/main_wall_s.json"
"$py" tools/experiments/summarize.py "$res"
mkdir -p docs/measured
cp "$res/summary.json" docs/measured/summary.json
"$py" tools/experiments/readme.py docs/measured/summary.json README.md
echo "== targets (tools/experiments/targets.yaml)"
"$py" tools/experiments/check_targets.py "$res"
