#!/usr/bin/env python3
"""Collects the experiments' figures of merit into RESULTS/summary.json and RESULTS/summary.md, each next to
the paper's value. Keys are fixed so that results compare over time; an experiment not run yet gives null.

Usage: summarize.py RESULTS_DIR
Reads RESULTS/sitting_push/{summary.json,push.json}, RESULTS/push_sweep/sweep.json and
RESULTS/impact/impact.json, RESULTS/sideways/sideways.json, RESULTS/plan/sideways/best.json and
RESULTS/sideways_planned/sideways.json (C on the planner's plan) when present.
"""
import json
import os
import sys

# (key, paper value, unit, what)
ROWS = [
    ("push.settling_time_s", 4.0, "s", "A: settling time of the measured ZMP after the first push (paper: about 4 s)"),
    ("push.max_impulse_Ns", None, "N s", "A: largest push impulse survived (0.2 s push on the chest; not in the paper)"),
    ("estimation.thigh_fz_rms_N", None, "N", "A: estimated vs true normal force at the thighs, RMS from the first push on"),
    ("zmp.tracking_rms_m", None, "m", "A: measured vs modified ZMP, RMS from the first push on"),
    ("impact.peak_compliance_N", 350.0, "N", "B: peak hand force, stiff joints + compliance control (nominal height)"),
    ("impact.peak_torque_N", 300.0, "N", "B: peak hand force, current-based torque control (nominal height)"),
    ("impact.reduction_pct", 14.0, "%", "B: reduction of the peak by torque control, mean over the release heights"),
    ("impact.reduction_with_friction_comp_pct", None, "%",
     "B: the same with the firmware's gear-friction compensation (the paper's next step)"),
    ("sideways.planned_m", 0.10, "m", "C: planned sideways distance (paper: 10 cm in simulation)"),
    ("sideways.achieved_m", 0.025, "m", "C: achieved distance at the planning friction (paper: 2.5 cm on the real robot)"),
    ("planner.search_wall_s", None, "s", "planner: wall time of the search (issue 7: within 30 min on 2 cores)"),
    ("planner.planned_m", 0.10, "m", "C on the planner's plan: planned sideways distance (issue 7: >= 10 cm)"),
    ("planner.achieved_m", None, "m", "C on the planner's plan, dmc-cosim at the planning friction"),
    ("planner.achieved_pct", None, "%", "C on the planner's plan: achieved / planned (issue 7: >= 90 %)"),
]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None


def take(values, data, pairs):
    """values[key] = data[field] for each (key, field), when the file was there."""
    if data:
        for key, field in pairs:
            values[key] = data[field]


def main(argv):
    if len(argv) != 1:
        sys.exit("usage: summarize.py RESULTS_DIR")
    res = argv[0]
    values = {k: None for k, *_ in ROWS}
    push = load(os.path.join(res, "sitting_push", "push.json"))
    if push and push["pushes"]:
        values["push.settling_time_s"] = push["pushes"][0]["settling_time_s"]
    run = load(os.path.join(res, "sitting_push", "summary.json"))
    if run:
        values["estimation.thigh_fz_rms_N"] = run.get("estimation", {}).get("thigh_fz_rms_N")
        values["zmp.tracking_rms_m"] = run.get("zmp", {}).get("tracking_rms_m")
    sweep = load(os.path.join(res, "push_sweep", "sweep.json"))
    if sweep:
        values["push.max_impulse_Ns"] = sweep["max_impulse_Ns"]
    impact = load(os.path.join(res, "impact", "impact.json"))
    take(values, impact, [("impact.peak_compliance_N", "peak_compliance_N"), ("impact.peak_torque_N", "peak_torque_N"),
                          ("impact.reduction_pct", "mean_reduction_pct"),
                          ("impact.reduction_with_friction_comp_pct", "mean_reduction_with_friction_comp_pct")])
    side = load(os.path.join(res, "sideways", "sideways.json"))
    take(values, side, [("sideways.planned_m", "planned_m"), ("sideways.achieved_m", "achieved_m")])
    take(values, load(os.path.join(res, "plan", "sideways", "best.json")), [("planner.search_wall_s", "search_wall_s")])
    planned = load(os.path.join(res, "sideways_planned", "sideways.json"))
    take(values, planned, [("planner.planned_m", "planned_m"), ("planner.achieved_m", "achieved_m")])
    if planned:
        values["planner.achieved_pct"] = 100.0 * planned["achieved_m"] / planned["planned_m"]
    out = {k: {"dmc": values[k], "paper": p, "unit": u} for k, p, u, _ in ROWS}
    with open(os.path.join(res, "summary.json"), "w") as f:
        json.dump(out, f, indent=2)
    fmt = lambda v: "—" if v is None else ("%.3g" % v)
    lines = ["# dmc results against the paper", "", "| key | what | paper | dmc | unit |", "|---|---|---|---|---|"]
    for k, p, u, what in ROWS:
        lines.append("| `%s` | %s | %s | %s | %s |" % (k, what, fmt(p), fmt(values[k]) if values[k] is not None
                                                     else "not run yet", u))
    for title, table in (("C: moved distance per case (Table I), hand-made motion", side),
                         ("C: moved distance per case, the planner's plan", planned)):
        if not table:
            continue
        lines += ["", "## " + title, "",
                  "| case | planned [m] | achieved [m] | achieved [%] | x drift [m] | fell |", "|---|---|---|---|---|---|"]
        for r in table["cases"]:
            lines.append("| %s | %.3f | %.3f | %.0f | %+.3f | %s |" % (r["what"], r["planned_m"], r["achieved_m"],
                                                                   r["achieved_pct"], r["drift_x_m"],
                                                                   "yes" if r["fell"] else "no"))
    if impact:
        lines += ["", "## B: peak hand force per release height", "",
                  "| drop [cm] | compliance [N] | torque [N] | reduction [%] | torque + friction comp. [N] | reduction [%] |",
                  "|---|---|---|---|---|---|"]
        for r in impact["heights"]:
            lines.append("| %.1f | %.0f | %.0f | %.1f | %.0f | %.1f |" % (100 * r["drop_height_m"], r["compliance_peak_N"],
                                                                      r["torque_peak_N"], r["reduction_pct"],
                                                                      r["torque_fc_peak_N"], r["reduction_with_friction_comp_pct"]))
    with open(os.path.join(res, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1:])
