#!/usr/bin/env python3
"""Experiment B (paper Fig. 6-7): impact absorption at the left hand, compliance control vs current-based
torque control, over several release heights of the 15 kg weight.

For every release angle, the same scenario runs from the same initial state in three controller settings:
  compliance  stiff POSITION joints (20 Hz, damping ratio 0.7 on each joint's own inertia: near the
              firmware's P limit on the arm) with the damping (compliance) control of the hands at 500 Hz,
              the struck hand held at zero force;
  torque      every joint CURRENT_TORQUE under dmc::OnlineSystem with the scenario's low P/D;
  torque_fc   the same with the firmware's gear-friction compensation on.
The peak is dmc-cosim's summary value (the true force normal to the sensor plane, sampled at every 0.5 ms
mechanical step). Writes OUT/impact.json (peaks, reductions, their means over the heights) and
OUT/impact.png: the normal force over time at the scenario's own release angle (Fig. 7), and the peaks
against the drop height. At that angle also (dmc-replay) OUT/impact_snapshots.png (paper Fig. 6): the
torque-controlled run 0.15 s before the peak force, at the peak (the largest true normal force in the log),
0.1 s and 0.3 s after it; and OUT/compare.html: the compliance and torque-control runs side by side in one
replay, one camera, one clock.

Usage: impact.py DMC_COSIM SCENARIO OUT_DIR [--angles 0.3,0.4,0.5,0.6,0.7] [--sensor lhsensor] [--duration S]
                 [--set KEY=VALUE ...] [--replay DMC_REPLAY]
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

from runlog import online_must_be_zero, read_log, replay_tool, snapshot_strip, sum_or_none

MODES = {
    "compliance": ["--set", "controller.mode=compliance", "--set", "controller.bandwidth_hz=20",
                   "--set", "controller.damping_ratio=0.7"],
    "torque": [],
    "torque_fc": ["--set", "controller.friction_compensation=true"],
}
LABELS = {"compliance": "stiff joints + compliance control", "torque": "current-based torque control",
          "torque_fc": "torque control + friction compensation"}


def scenario_value(path, key):
    """A number from the scenario's weight line, e.g. release_angle or length (the first pendulum)."""
    text = open(path).read()
    m = re.search(r"\b%s:\s*([-+0-9.eE]+)" % key, text)
    return float(m.group(1)) if m else None




def run(cosim, scenario, out_dir, angle, mode, duration, edits):
    cmd = [cosim, scenario, "--out", out_dir, "--set", "bodies.0.release_angle=%r" % angle] + MODES[mode]
    for e in edits:
        cmd += ["--set", e]
    if duration:
        cmd += ["--duration", str(duration)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f)


ONLINE_MODES = ("torque", "torque_fc")  # the modes under the online system (compliance control has none)


def online_total(heights):
    """The online modes' must-be-zero counts summed over every height; None (not measured) when one lacks it."""
    return sum_or_none([r[m + "_online_must_be_zero"] for r in heights for m in ONLINE_MODES])


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cosim")
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--angles", default="0.3,0.4,0.5,0.6,0.7", help="release angles, rad")
    ap.add_argument("--sensor", default="lhsensor")
    ap.add_argument("--duration", type=float, default=None, help="simulated seconds per run (default: the scenario's)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scenario edit for every run (dmc-cosim --set), e.g. another arm posture")
    ap.add_argument("--replay", default=None, help="dmc-replay (default: beside DMC_COSIM in its build tree)")
    a = ap.parse_args(argv)
    angles = [float(x) for x in a.angles.split(",") if x]
    if not angles:
        sys.exit("impact.py: no release angles")
    os.makedirs(a.out, exist_ok=True)
    length = scenario_value(a.scenario, "length") or 1.0
    nominal = scenario_value(a.scenario, "release_angle")
    if nominal is not None and all(abs(nominal - x) > 1e-9 for x in angles):
        angles.append(nominal)
    angles.sort()

    heights = []
    for angle in angles:
        h = length * (1 - math.cos(angle))
        row = {"release_angle_rad": angle, "drop_height_m": h, "strike_speed_mps": math.sqrt(2 * 9.80665 * h)}
        for mode in MODES:
            s = run(a.cosim, a.scenario, os.path.join(a.out, "angle_%.3f" % angle, mode), angle, mode, a.duration, a.set)
            row[mode + "_peak_N"] = s["force_sensors"][a.sensor]["peak_fz_N"]
            row[mode + "_fell"] = s["fell"]
            row[mode + "_online_must_be_zero"] = online_must_be_zero(s)  # None: compliance control has no online system
        c = row["compliance_peak_N"]
        row["reduction_pct"] = 100 * (c - row["torque_peak_N"]) / c
        row["reduction_with_friction_comp_pct"] = 100 * (c - row["torque_fc_peak_N"]) / c
        heights.append(row)
        print("release %.2f rad (drop %.1f cm): compliance %.0f N, torque %.0f N (-%.1f %%), + friction comp %.0f N "
              "(-%.1f %%)" % (angle, 100 * h, c, row["torque_peak_N"], row["reduction_pct"], row["torque_fc_peak_N"],
                             row["reduction_with_friction_comp_pct"]), flush=True)

    mean = lambda k: sum(r[k] for r in heights) / len(heights)
    nominal_row = min(heights, key=lambda r: abs(r["release_angle_rad"] - (nominal if nominal is not None else angles[0])))
    result = {
        "sensor": a.sensor,
        "edits": a.set,
        "heights": heights,
        "nominal_release_angle_rad": nominal_row["release_angle_rad"],
        "peak_compliance_N": nominal_row["compliance_peak_N"],
        "peak_torque_N": nominal_row["torque_peak_N"],
        "peak_torque_fc_N": nominal_row["torque_fc_peak_N"],
        "mean_reduction_pct": mean("reduction_pct"),
        "mean_reduction_with_friction_comp_pct": mean("reduction_with_friction_comp_pct"),
        "torque_lower_at_every_height": all(r["torque_peak_N"] < r["compliance_peak_N"] for r in heights),
        "friction_comp_lower_at_every_height": all(r["torque_fc_peak_N"] < r["torque_peak_N"] for r in heights),
        "any_fall": any(r[m + "_fell"] for r in heights for m in MODES),
        # the torque-controlled runs' online refusals and fallbacks, summed (None: no run had the online system)
        "online_must_be_zero_total": online_total(heights),
    }
    with open(os.path.join(a.out, "impact.json"), "w") as f:
        json.dump(result, f, indent=2)
    print("mean reduction %.1f %% (with friction compensation %.1f %%)" %
          (result["mean_reduction_pct"], result["mean_reduction_with_friction_comp_pct"]))
    plot(a, nominal_row, heights)
    replays(a, os.path.join(a.out, "angle_%.3f" % nominal_row["release_angle_rad"]))


def replays(a, nominal_dir):
    """The snapshot strip around the peak force of the torque-controlled run, and the two settings' replay."""
    replay = replay_tool(a.cosim, a.replay)
    torque = os.path.join(nominal_dir, "torque")
    log = read_log(os.path.join(torque, "log.csv"), ["t_s", a.sensor + "_fz_true_N"])
    t, f = log["t_s"], log[a.sensor + "_fz_true_N"]
    peak = t[max(range(len(f)), key=lambda i: f[i])]
    clamp = lambda x: min(t[-1], max(0.0, x))
    snapshot_strip(replay, torque, [(clamp(peak - 0.15), "before"), (peak, "peak force"), (clamp(peak + 0.1), "+0.1 s"),
                                    (clamp(peak + 0.3), "+0.3 s")], os.path.join(a.out, "impact_snapshots.png"))
    subprocess.run([replay, os.path.join(nominal_dir, "compliance"), torque, "--labels", "%s,%s" % (
        LABELS["compliance"], LABELS["torque"]), "--out", os.path.join(a.out, "compare.html")], check=True,
        stdout=subprocess.DEVNULL)


def plot(a, nominal_row, heights):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = a.sensor + "_fz_true_N"
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.8))
    colors = {"compliance": "tab:red", "torque": "tab:blue", "torque_fc": "tab:green"}
    for mode in MODES:
        d = os.path.join(a.out, "angle_%.3f" % nominal_row["release_angle_rad"], mode)
        log = read_log(os.path.join(d, "log.csv"), ["t_s", col, a.sensor + "_fz_meas_N"])
        t, f = log["t_s"], log[col]
        onset = next((ti for ti, fi in zip(t, f) if fi > 5.0), None)
        if onset is None:
            continue
        sel = [i for i, ti in enumerate(t) if onset - 0.02 <= ti <= onset + 0.2]
        ax1.plot([1000 * (t[i] - onset) for i in sel], [f[i] for i in sel], color=colors[mode],
                 label="%s (peak %.0f N)" % (LABELS[mode], nominal_row[mode + "_peak_N"]))
        ax1.plot([1000 * (t[i] - onset) for i in sel], [log[a.sensor + "_fz_meas_N"][i] for i in sel],
                 color=colors[mode], ls=":", lw=0.8)
    ax1.set_xlabel("time from contact [ms]")
    ax1.set_ylabel("force normal to the sensor plane [N]")
    ax1.set_title("15 kg weight on the left hand, released from %.2f rad\n(solid: true, dotted: F/T reading, 500 Hz)"
                  % nominal_row["release_angle_rad"])
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=8)
    h = [100 * r["drop_height_m"] for r in heights]
    for mode in MODES:
        ax2.plot(h, [r[mode + "_peak_N"] for r in heights], "o-", color=colors[mode], label=LABELS[mode])
    for r, hh in zip(heights, h):
        ax2.annotate("-%.0f %%" % r["reduction_pct"], (hh, r["torque_peak_N"]), textcoords="offset points",
                     xytext=(4, -12), fontsize=8, color=colors["torque"])
    ax2.set_xlabel("drop height of the weight [cm]")
    ax2.set_ylabel("peak normal force [N]")
    ax2.set_title("peak force against release height")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "impact.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1:])
