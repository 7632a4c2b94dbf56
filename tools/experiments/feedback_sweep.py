#!/usr/bin/env python3
"""The cycle feedback's regime against the robustness suite's draws (issue 16).

Experiment C's hand-made motion under seeded draws of the whole error budget (the draws robustness.py makes:
plant-error seed 1000 + k, scenario seed k) with each variant of the cycle feedback: open loop (the paper),
the pelvis measured by the online system's plan-anchored estimate or by contact odometry, at gain 1 and 0.5.
The scenario's own choice (odometry, 0.5) was made on draws 1-20; --first 21 measures it on draws it was not
chosen on. Writes OUT/feedback_sweep.json and OUT/feedback_sweep.md (a row per variant: median and worst
distance achieved, median |x drift|, draws whose root pitched past robustness.TIP_RAD, falls, faults).
Not run by the main job (5 variants x 20 draws: about 15 minutes on 2 cores); it checks no target, the
robustness suite does (on the scenario's choice).

Usage: feedback_sweep.py DMC_COSIM OUT_DIR [--first K] [--draws N] [--jobs J] [--budget FILE] [--sideways SCENARIO]
Uses Debian's python3-yaml (run with /usr/bin/python3).
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import sys

import yaml

import robustness as rb

VARIANTS = [
    ("open loop (the paper)", "open", ["controller.cycle_feedback_gain=0"]),
    ("plan-anchored estimate, gain 1", "plan_g1", ["controller.cycle_feedback_odometry=false", "controller.cycle_feedback_gain=1"]),
    ("plan-anchored estimate, gain 0.5", "plan_g05", ["controller.cycle_feedback_odometry=false", "controller.cycle_feedback_gain=0.5"]),
    ("contact odometry, gain 1", "odo_g1", ["controller.cycle_feedback_odometry=true", "controller.cycle_feedback_gain=1"]),
    ("contact odometry, gain 0.5", "odo_g05", ["controller.cycle_feedback_odometry=true", "controller.cycle_feedback_gain=0.5"]),
]


def variant_row(label, rows):
    ok = [r for r in rows if not r.get("failed")]
    return {"variant": label, "draws": len(rows),
            "median_pct": statistics.median(r["achieved_pct"] for r in rows),
            "worst_pct": min(r["achieved_pct"] for r in rows),
            "drift_abs_median_m": statistics.median(abs(r["drift_x_m"]) for r in ok) if ok else None,  # a failed run has none
            "rocked": sum(r["tipped"] for r in ok), "falls": sum(r["fell"] for r in rows),
            "faults": sum(r["faults"] for r in rows)}


def markdown(result):
    out = ["Draws %d-%d of %s:" % (result["first"], result["first"] + result["draws"] - 1, result["budget"]), "",
           "| cycle feedback | achieved: median | worst | median abs. x drift | rocked past %.2f rad | falls |" % rb.TIP_RAD,
           "|---|---|---|---|---|---|"]
    for v in result["variants"]:
        drift = "—" if v["drift_abs_median_m"] is None else "%.1f cm" % (100 * v["drift_abs_median_m"])
        out.append("| %s | %.0f %% | %.0f %% | %s | %d | %d |" % (
            v["variant"], v["median_pct"], v["worst_pct"], drift, v["rocked"], v["falls"]))
    return "\n".join(out) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cosim")
    ap.add_argument("out")
    ap.add_argument("--first", type=int, default=1)
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--budget", default=os.path.join(rb.ROOT, "scenarios", "fragments", "error_budget.yaml"))
    ap.add_argument("--sideways", default=os.path.join(rb.ROOT, "scenarios", "sitting_sideways.yaml"))
    a = ap.parse_args(argv)
    if a.draws < 1 or a.first < 1:
        ap.error("--first and --draws must be at least 1")
    with open(a.budget) as f:
        whole = rb.flatten("", yaml.safe_load(f))
    draws = range(a.first, a.first + a.draws)
    os.makedirs(a.out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        jobs = []
        for label, tag, edits in VARIANTS:
            for k in draws:
                d = os.path.join(a.out, tag, "draw%02d" % k)
                seeds = ["plant_errors.seed=%d" % (1000 + k), "seed=%d" % k]
                jobs.append((label, d, pool.submit(rb.run, a.cosim, a.sideways, d, whole + seeds + edits)))
        rows = {}
        for label, d, fut in jobs:
            s = fut.result()
            rows.setdefault(label, []).append(dict(rb.FAILED_RUN) if s is None else rb.c_row(s, d))
    result = {"budget": os.path.relpath(a.budget, rb.ROOT), "first": a.first, "draws": a.draws,
              "variants": [variant_row(label, rows[label]) for label, _, _ in VARIANTS]}
    with open(os.path.join(a.out, "feedback_sweep.json"), "w") as f:
        json.dump(result, f, indent=2)
    with open(os.path.join(a.out, "feedback_sweep.md"), "w") as f:
        f.write(markdown(result))
    print(markdown(result), end="")


if __name__ == "__main__":
    main(sys.argv[1:])
