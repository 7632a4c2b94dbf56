#!/usr/bin/env python3
"""The robustness suite (issue 16): experiments A and C under a realistic error budget.

The budget is a scenario fragment (scenarios/fragments/error_budget.yaml: plant_errors bounds and drifts, the
bus, the sensors' bias deviations). Each condition runs experiment C's hand-made sideways motion and
experiment A's pushes:
  * nominal: the scenario as it is (the ideal world: the plant is the controller's model);
  * each budget entry alone (a group for the drifts, the bus and the biases), drawn from seed 1;
  * DRAWS seeded draws of the whole budget at once (plant-error seed and scenario seed k).
C runs twice: as the scenario is (with its cycle feedback) and as the baseline, today's open-loop motion of
the paper (--baseline-set, default controller.cycle_feedback_gain=0). Writes OUT/robustness.json (per
condition: C's distance planned and achieved, x drift, fall, faults, thigh estimation error (RMS over the
run; median and 90th percentile while the thighs are loaded, from the run's log.csv), its largest root pitch
and whether it rocked past TIP_RAD (forward onto its hands or back onto its buttocks), for both; A's fall, faults, thigh estimation error (from the first push, and static before it), ZMP
tracking and each push's settling time by push.py's rule) and OUT/robustness.png.

Usage: robustness.py DMC_COSIM OUT_DIR [--draws N] [--jobs J] [--budget FILE] [--sideways SCENARIO] [--push SCENARIO]
Uses Debian's python3-matplotlib and python3-yaml (run with /usr/bin/python3).
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import statistics
import subprocess
import sys

import yaml

import push
from runlog import online_must_be_zero, read_log, sideways_distance

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BODY_WEIGHT_KEY = ("robot", "mass_kg")


def flatten(prefix, node):
    """A fragment as dmc-cosim --set edits (lists as YAML flow sequences)."""
    if isinstance(node, dict):
        out = []
        for k, v in node.items():
            out += flatten(prefix + "." + k if prefix else k, v)
        return out
    if isinstance(node, list):
        return ["%s=[%s]" % (prefix, ", ".join(repr(x) for x in node))]
    return ["%s=%r" % (prefix, node)]


# What each single condition is, in the README's words.
LABELS = {"mass_scale": "link masses", "com_offset_m": "link CoMs", "inertia_scale": "link inertias",
          "joint_offset_rad": "encoder zeros", "friction_scale": "gear friction", "ft_gain": "F/T gains",
          "imu_tilt_rad": "IMU mounting tilt", "table_offset_m": "table position", "ft_drift": "F/T bias drift",
          "imu_drift": "IMU bias drift", "bus": "bus losses and jitter", "imu_bias": "IMU turn-on bias",
          "ft_bias": "F/T residual offset", "joint_elasticity": "joint elasticity (harmonic drives)"}


def single_conditions(budget):
    """Each budget entry alone: the plant_errors bounds one by one, the drifts, the bus and the sensor biases
    as groups (their parts act together on one sensor or one bus)."""
    pe = budget.get("plant_errors", {})
    out = []
    for k, v in pe.get("budget", {}).items():
        out.append((k, flatten("plant_errors.budget." + k, v) + ["plant_errors.seed=1"]))
    drift = pe.get("drift", {})
    ft = {k: v for k, v in drift.items() if k.startswith("ft_")}
    imu = {k: v for k, v in drift.items() if not k.startswith("ft_")}
    if ft:
        out.append(("ft_drift", flatten("plant_errors.drift", ft) + ["plant_errors.seed=1"]))
    if imu:
        out.append(("imu_drift", flatten("plant_errors.drift", imu) + ["plant_errors.seed=1"]))
    if pe.get("bus"):
        out.append(("bus", flatten("plant_errors.bus", pe["bus"]) + ["plant_errors.seed=1"]))
    if pe.get("joints"):
        out.append(("joint_elasticity", flatten("plant_errors.joints", pe["joints"])))
    sensors = budget.get("sensors", {})
    imu_bias = {k: v for k, v in sensors.items() if k.startswith(("accel", "gyro"))}
    ft_bias = {k: v for k, v in sensors.items() if k not in imu_bias}
    if imu_bias:
        out.append(("imu_bias", flatten("sensors", imu_bias)))
    if ft_bias:
        out.append(("ft_bias", flatten("sensors", ft_bias)))
    return out


def run(cosim, scenario, out, edits):
    """The run's summary.json; None when dmc-cosim failed (its error is printed; the run counts as a fall)."""
    cmd = [cosim, scenario, "--out", out]
    for e in edits:
        cmd += ["--set", e]
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        print("robustness.py: %s failed (%d): %s" % (out, p.returncode, p.stderr.strip()), file=sys.stderr, flush=True)
        return None
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


FAILED_RUN = {"achieved_pct": 0.0, "drift_x_m": 0.0, "fell": True, "faults": 1, "thigh_fz_rms_pct_bw": float("nan"),
              "zmp_tracking_rms_m": float("nan"), "thigh_loaded_err_median_pct_bw": float("nan"),
              "thigh_loaded_err_p90_pct_bw": float("nan"), "max_pitch_rad": float("nan"), "tipped": False, "failed": True,
              "online_must_be_zero": None}


# Loaded thighs: their true summed f_z above this share of the body weight (the estimation phases,
# decided from the truth, so a thigh loaded while the plan has it open counts with its estimate of 0).
LOADED_SHARE = 0.02
# Tipped: the root pitched more than this either way (rad): forward, the robot hangs over its hands' front
# edge; back, it rests on its buttocks and slides (session 11's stalls, sim: "other").
TIP_RAD = 0.06
LOG_COLUMNS = ("t_s", "root_qx", "root_qy", "root_qz", "root_qw", "rleg_thigh_back_fz_true_N", "lleg_thigh_back_fz_true_N",
               "rleg_thigh_back_fz_est_N", "lleg_thigh_back_fz_est_N")


def percentile(xs, q):
    """The q-quantile (0..1) of xs by linear interpolation; NaN for no samples."""
    if not xs:
        return float("nan")
    xs = sorted(xs)
    i = q * (len(xs) - 1)
    lo = int(i)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (i - lo) * (xs[hi] - xs[lo])


def c_log_figures(log_path, weight_N, start_s=1.0):
    """From C's log.csv (after start_s): the thighs' summed f_z estimation error while they are loaded (median
    and 90th percentile, % of body weight) and the largest root pitch (rad, + forward)."""
    errs, max_pitch = [], 0.0
    with open(log_path) as f:
        r = csv.reader(f)
        head = next(r)
        idx = [head.index(c) for c in LOG_COLUMNS]
        for row in r:
            t, qx, qy, qz, qw, rt, lt, re, le = (float(row[i]) for i in idx)
            if t < start_s:
                continue
            sin_pitch = max(-1.0, min(1.0, 2 * (qw * qy - qz * qx)))
            max_pitch = max(max_pitch, abs(math.asin(sin_pitch)))
            if rt + lt > LOADED_SHARE * weight_N:
                errs.append(100 * abs(re + le - rt - lt) / weight_N)
    return {"thigh_loaded_err_median_pct_bw": percentile(errs, 0.5), "thigh_loaded_err_p90_pct_bw": percentile(errs, 0.9),
            "max_pitch_rad": max_pitch, "tipped": max_pitch > TIP_RAD}


def c_row(s, run_dir):
    weight = s["robot"]["mass_kg"] * 9.80665
    row = dict(sideways_distance(s["plan"]), fell=s["fell"], faults=s["firmware_faults"],
               thigh_fz_rms_pct_bw=100 * s["estimation"]["thigh_fz_rms_N"] / weight,
               online_must_be_zero=online_must_be_zero(s))
    row.update(c_log_figures(os.path.join(run_dir, "log.csv"), weight))
    return row


THIGHS = ("rleg_thigh_back", "lleg_thigh_back")
STATIC_FROM_S = 1.0  # A's static window: from the landing transient's end to the first push


def a_log_figures(run_dir, weight_N):
    """From A's log.csv: each push's settling time (push.py's rule; None: not settled) and the thighs' f_z
    estimate error before the first push (RMS over both thighs, % of body weight: the static figure)."""
    log = read_log(os.path.join(run_dir, "log.csv"), ["t_s", "zmp_meas_x_m", "zmp_mod_x_m", "zmp_meas_y_m", "zmp_mod_y_m"] +
                   ["%s_fz_%s_N" % (c, k) for c in THIGHS for k in ("est", "true")])
    pushes = [p for p in push.read_pushes(run_dir) if p["start"] < log["t_s"][-1]]
    settle = push.settling_times(log, pushes)
    first = pushes[0]["start"] if pushes else log["t_s"][-1]
    sq = [(log[c + "_fz_est_N"][i] - log[c + "_fz_true_N"][i]) ** 2 for i, t in enumerate(log["t_s"])
          if STATIC_FROM_S <= t < first for c in THIGHS]
    return {"settling_s": settle, "settled_within_1s": bool(settle) and all(x is not None and x <= 1.0 for x in settle),
            "static_thigh_fz_rms_pct_bw": 100 * math.sqrt(sum(sq) / len(sq)) / weight_N if sq else float("nan")}


def a_row(s, run_dir):
    weight = s["robot"]["mass_kg"] * 9.80665
    row = {"fell": s["fell"], "faults": s["firmware_faults"], "zmp_tracking_rms_m": s["zmp"]["tracking_rms_m"],
           "thigh_fz_rms_pct_bw": 100 * s["estimation"]["thigh_fz_rms_N"] / weight,
           "online_must_be_zero": online_must_be_zero(s)}
    row.update(a_log_figures(run_dir, weight))
    return row


def plot(out, result):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conds = result["conditions"]
    names = [c["name"] for c in conds]
    fig, ax = plt.subplots(3, 1, figsize=(13, 10), sharex=True)
    x = range(len(conds))
    colors = ["tab:gray" if c["kind"] == "nominal" else "tab:blue" if c["kind"] == "single" else "tab:orange"
              for c in conds]
    ax[0].bar([i - 0.2 for i in x], [c["C_baseline"]["achieved_pct"] for c in conds], width=0.4, color="lightgray",
              label="baseline (open loop)")
    ax[0].bar([i + 0.2 for i in x], [c["C"]["achieved_pct"] for c in conds], width=0.4, color=colors,
              label="with the cycle feedback")
    ax[0].legend(fontsize=8, loc="lower right")
    for i, c in enumerate(conds):
        if c["C"]["fell"] or c["C_baseline"]["fell"] or c["A"]["fell"]:
            ax[0].text(i, 5, "fell", rotation=90, ha="center", color="red")
        elif c["C"]["tipped"]:
            ax[0].text(i + 0.2, 5, "tipped", rotation=90, ha="center", color="red", fontsize=7)
    ax[0].axhline(95, color="k", ls="--", lw=0.8)
    ax[0].axhline(85, color="k", ls=":", lw=0.8)
    ax[0].set_ylabel("C: achieved [% of planned]")
    ax[0].set_title("Robustness of C (blue: one budget entry alone; orange: whole-budget draws; dark gray: nominal;"
                    " light gray: the open-loop baseline)")
    ax[1].bar([i - 0.2 for i in x], [100 * c["C_baseline"]["drift_x_m"] for c in conds], width=0.4, color="lightgray")
    ax[1].bar([i + 0.2 for i in x], [100 * c["C"]["drift_x_m"] for c in conds], width=0.4, color=colors)
    ax[1].axhline(3, color="k", ls="--", lw=0.8)
    ax[1].axhline(-3, color="k", ls="--", lw=0.8)
    ax[1].set_ylabel("C: x drift [cm]")
    ax[2].bar([i - 0.2 for i in x], [c["C"]["thigh_loaded_err_median_pct_bw"] for c in conds], width=0.4, color=colors,
              label="C, thighs loaded: median |error| (bar), 90th percentile (dash)")
    ax[2].plot([i - 0.2 for i in x], [c["C"]["thigh_loaded_err_p90_pct_bw"] for c in conds], "k_", ms=10)
    ax[2].bar([i + 0.2 for i in x], [c["A"]["thigh_fz_rms_pct_bw"] for c in conds], width=0.4, color="tab:green",
              label="A, thighs: RMS error, whole run")
    ax[2].axhline(3, color="k", ls="--", lw=0.8)
    ax[2].axhline(8, color="k", ls=":", lw=0.8)
    ax[2].set_ylabel("thighs' summed f_z error [% BW]")
    ax[2].legend(fontsize=8)
    ax[2].set_xticks(list(x))
    ax[2].set_xticklabels(names, rotation=70, fontsize=7)
    for a in ax:
        a.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "robustness.png"), dpi=85)


def finite_median(xs):
    """The median of the finite values of xs; NaN when there are none."""
    xs = [x for x in xs if math.isfinite(x)]
    return statistics.median(xs) if xs else float("nan")


def summarize(conds, c_key):
    """The draws' and single entries' figures of C (c_key: "C" or "C_baseline") and of A."""
    draws = [c for c in conds if c["kind"] == "draw"]
    singles = [c for c in conds if c["kind"] == "single"]
    pct = [c[c_key]["achieved_pct"] for c in draws]
    return {
        "draws": len(draws),
        "C_median_pct": statistics.median(pct), "C_worst_pct": min(pct),
        "C_drift_abs_median_m": statistics.median(abs(c[c_key]["drift_x_m"]) for c in draws),
        "C_falls": sum(c[c_key]["fell"] for c in draws), "C_faults": sum(c[c_key]["faults"] != 0 for c in draws),
        "C_single_min_pct": min(c[c_key]["achieved_pct"] for c in singles),
        "C_single_worst": min(singles, key=lambda c: c[c_key]["achieved_pct"])["name"],
        "C_single_falls": sum(c[c_key]["fell"] for c in singles),
        "C_tipped": sum(c[c_key]["tipped"] for c in draws),
        # Over the draws that ran (a failed run has no log and counts as a fall instead).
        "C_thigh_loaded_err_median_pct_bw": finite_median(c[c_key]["thigh_loaded_err_median_pct_bw"] for c in draws),
        "C_thigh_loaded_err_p90_pct_bw": finite_median(c[c_key]["thigh_loaded_err_p90_pct_bw"] for c in draws),
        "A_falls": sum(c["A"]["fell"] for c in draws + singles),
        "A_thigh_fz_rms_median_pct_bw": statistics.median(c["A"]["thigh_fz_rms_pct_bw"] for c in draws),
        "A_static_thigh_fz_rms_median_pct_bw": finite_median(c["A"].get("static_thigh_fz_rms_pct_bw", float("nan")) for c in draws),
        # Draws (and single entries) where a push was not followed by the ZMP's return within 1 s (a failed run too).
        "A_unsettled": sum(not c["A"].get("settled_within_1s", False) for c in draws + singles),
        "A_settling_max_s": max((x for c in draws + singles for x in c["A"].get("settling_s") or [] if x is not None), default=None),
        # Runs of C (this arm) and A, draws and single entries, whose online layer refused a sample, held one,
        # fell back or replaced a command (must_be_zero_total > 0), or that left no summary (a failed run).
        "online_unhealthy_runs": sum(c[k].get("online_must_be_zero") != 0 for c in draws + singles for k in (c_key, "A")),
    }


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cosim")
    ap.add_argument("out")
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--budget", default=os.path.join(ROOT, "scenarios", "fragments", "error_budget.yaml"))
    ap.add_argument("--sideways", default=os.path.join(ROOT, "scenarios", "sitting_sideways.yaml"))
    ap.add_argument("--push", default=os.path.join(ROOT, "scenarios", "sitting_push.yaml"))
    ap.add_argument("--baseline-set", action="append", default=None, metavar="KEY=VALUE",
                    help="C's baseline edits (default: controller.cycle_feedback_gain=0)")
    a = ap.parse_args(argv)
    if a.draws < 1:
        ap.error("--draws must be at least 1")
    with open(a.budget) as f:
        budget = yaml.safe_load(f)
    whole = flatten("", budget)
    conds = [("nominal", "nominal", [])]
    conds += [(name, "single", edits) for name, edits in single_conditions(budget)]
    conds += [("draw%02d" % k, "draw", whole + ["plant_errors.seed=%d" % (1000 + k), "seed=%d" % k])
              for k in range(1, a.draws + 1)]
    os.makedirs(a.out, exist_ok=True)
    baseline = a.baseline_set if a.baseline_set is not None else ["controller.cycle_feedback_gain=0"]
    jobs = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for name, kind, edits in conds:
            for exp, scen, extra in (("C", a.sideways, []), ("C_baseline", a.sideways, baseline), ("A", a.push, [])):
                d = os.path.join(a.out, exp, name)
                jobs.append((name, kind, exp, pool.submit(run, a.cosim, scen, d, edits + extra)))
        rows = {}
        for name, kind, exp, fut in jobs:
            s = fut.result()
            row = rows.setdefault(name, {"name": name, "what": LABELS.get(name, name), "kind": kind})
            d = os.path.join(a.out, exp, name)
            row[exp] = dict(FAILED_RUN) if s is None else a_row(s, d) if exp == "A" else c_row(s, d)
    out = [rows[n] for n, _, _ in conds]
    for r in out:
        print("%-18s C %5.1f %% (x drift %+5.1f cm)%s  baseline %5.1f %% (%+5.1f cm)%s  A%s thighs %.1f %% BW" % (
            r["name"], r["C"]["achieved_pct"], 100 * r["C"]["drift_x_m"], " FELL" if r["C"]["fell"] else "",
            r["C_baseline"]["achieved_pct"], 100 * r["C_baseline"]["drift_x_m"], " FELL" if r["C_baseline"]["fell"] else "",
            " FELL" if r["A"]["fell"] else "", r["A"]["thigh_fz_rms_pct_bw"]), flush=True)
    result = {"budget": os.path.relpath(a.budget, ROOT), "baseline_edits": baseline, "conditions": out,
              "summary": summarize(out, "C"), "baseline": summarize(out, "C_baseline")}
    with open(os.path.join(a.out, "robustness.json"), "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result["summary"], indent=2))
    plot(a.out, result)


if __name__ == "__main__":
    main(sys.argv[1:])
