#!/usr/bin/env bash
# figures.sh COSIM SOURCE_DIR WORK: the experiments' data path on a short run. Experiment A's scenario for
# 3.5 s (one push), its figure and figures of merit, the sweep on two short trials; experiment B at one
# height; experiment C's first 3 s in two cases; the results summary. Checks that every file exists and that the fixed keys are there.
set -euo pipefail
cosim=$1; src=$2; work=$3
py=/usr/bin/python3
rm -rf "$work"; mkdir -p "$work"
"$cosim" "$src/scenarios/sitting_push.yaml" --duration 3.5 --out "$work/sitting_push" >/dev/null
"$py" "$src/tools/experiments/push.py" "$work/sitting_push"
test -s "$work/sitting_push/push.png"
"$py" "$src/tools/experiments/push_sweep.py" "$cosim" "$src/scenarios/sitting_push.yaml" "$work/push_sweep" \
  --lo 2 --hi 400 --steps 0 --length 2.5
"$py" "$src/tools/experiments/impact.py" "$cosim" "$src/scenarios/impact.yaml" "$work/impact" --angles 0.6 \
  --duration 2.3 >/dev/null
test -s "$work/impact/impact.png"
"$py" "$src/tools/experiments/sideways.py" "$cosim" "$src/scenarios/sitting_sideways.yaml" "$work/sideways" \
  --duration 3.0 --cases nominal,contacts-50ms-early >/dev/null
test -s "$work/sideways/sideways.png"
"$py" "$src/tools/experiments/summarize.py" "$work" >/dev/null
"$py" - "$work" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
keys = ["push.settling_time_s", "push.max_impulse_Ns", "impact.peak_compliance_N", "impact.peak_torque_N",
        "impact.reduction_pct", "impact.reduction_with_friction_comp_pct", "sideways.planned_m",
        "sideways.achieved_m", "estimation.thigh_fz_rms_N"]
missing = [k for k in keys if k not in s]
assert not missing, missing
p = json.load(open(sys.argv[1] + "/sitting_push/push.json"))["pushes"][0]
assert p["impulse_Ns"] == 12.0, p
assert p["settling_time_s"] is not None and 0 <= p["settling_time_s"] < 0.75, p
assert s["push.max_impulse_Ns"]["dmc"] == 2.0, s["push.max_impulse_Ns"]  # 2 N s survived, 400 N s not
assert s["estimation.thigh_fz_rms_N"]["dmc"] > 0
i = json.load(open(sys.argv[1] + "/impact/impact.json"))
assert len(i["heights"]) == 1 and i["heights"][0]["release_angle_rad"] == 0.6, i
assert s["impact.peak_compliance_N"]["dmc"] > s["impact.peak_torque_N"]["dmc"] > 100, s
assert s["impact.reduction_pct"]["dmc"] == i["mean_reduction_pct"] > 0, s
assert s["impact.reduction_with_friction_comp_pct"]["dmc"] > s["impact.reduction_pct"]["dmc"], s
c = json.load(open(sys.argv[1] + "/sideways/sideways.json"))
assert [r["case"] for r in c["cases"]] == ["nominal", "contacts-50ms-early"], c
assert abs(s["sideways.planned_m"]["dmc"] - 0.12) < 1e-9, s  # the whole plan's distance
assert abs(s["sideways.achieved_m"]["dmc"]) < 0.02, s        # 3 s: the setup only, no shift yet
assert "Table I" in open(sys.argv[1] + "/summary.md").read()
print("figures data path OK")
PY
