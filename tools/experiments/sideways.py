#!/usr/bin/env python3
"""Experiment C (paper Fig. 8-9, Table I): sideways locomotion in a sitting posture.

Runs the scenario (a time-varying plan under the online system) in five conditions -- the planning
friction, the table and robot friction at -40 % and +40 %, and every contact change 50 ms early and late
for the robot (controller.contact_timing_offset_s) -- and writes OUT/sideways.json (Table I: moved distance
planned vs achieved per case, falls) and, from the nominal run, OUT/sideways.png: the ZMP (planned,
modified, measured, true), the vertical forces at a thigh and a hand (planned, distributed, estimated or
measured, true) and the joint-angle errors (actual - planned) over time; and OUT/sideways_snapshots.png
(paper Fig. 9): the nominal run before the first lift, lifted, shifted and landed in the first cycle, and
after each cycle -- instants from the plan's thigh contact phases (dmc-replay --snapshots).

Usage: sideways.py DMC_COSIM SCENARIO OUT_DIR [--duration S] [--cases nominal,friction-40,...] [--set KEY=VALUE ...]
                   [--replay DMC_REPLAY]
(--set "plan={file: /abs/results/plan/sideways/plan.csv}" runs the planner's plan instead of the scenario's; a relative
plan path is relative to the scenario file.)
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import json
import os
import re
import subprocess
import sys

from runlog import contact_phases, online_must_be_zero, read_log, replay_tool, sideways_distance, snapshot_strip

CASES = {
    "nominal": ("planning friction", 1.0, 0.0),
    "friction-40": ("friction -40 %", 0.6, 0.0),
    "friction+40": ("friction +40 %", 1.4, 0.0),
    "contacts-50ms-early": ("contacts 50 ms early", 1.0, 0.05),
    "contacts-50ms-late": ("contacts 50 ms late", 1.0, -0.05),
}


def materials(path):
    """The scenario's (static, dynamic) friction of the robot and environment materials."""
    text = open(path).read()
    out = {}
    for which in ("robot_material", "environment_material"):
        m = re.search(which + r":\s*\{[^}]*static_friction:\s*([0-9.eE+-]+),\s*dynamic_friction:\s*([0-9.eE+-]+)", text)
        if not m:
            sys.exit("sideways.py: %s: no scene.%s with static_friction and dynamic_friction" % (path, which))
        out[which] = (float(m.group(1)), float(m.group(2)))
    return out


def run_case(a, name, friction_scale, offset, mats):
    d = os.path.join(a.out, name)
    cmd = [a.cosim, a.scenario, "--out", d, "--set", "controller.contact_timing_offset_s=%r" % offset]
    for edit in a.set:
        cmd += ["--set", edit]
    for which, (st, dy) in mats.items():  # both surfaces: Simbody combines them (harmonic-like: scales alike)
        cmd += ["--set", "scene.%s.static_friction=%r" % (which, st * friction_scale),
                "--set", "scene.%s.dynamic_friction=%r" % (which, dy * friction_scale)]
    if a.duration:
        cmd += ["--duration", str(a.duration)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)




def plot(a, log, thigh, hand):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = log["t_s"]
    fig, ax = plt.subplots(4, 1, figsize=(12, 12), sharex=True)
    for axis, k in (("y", 0), ("x", 1)):
        a0 = ax[k]
        a0.plot(t, log["zmp_ref_%s_m" % axis], "k--", lw=1, label="planned")
        a0.plot(t, log["zmp_mod_%s_m" % axis], color="tab:orange", lw=1, label="modified (stabilizer)")
        a0.plot(t, log["zmp_meas_%s_m" % axis], color="tab:blue", lw=0.8, label="measured (sensed + estimated)")
        a0.plot(t, log["zmp_%s_true_m" % axis], color="tab:gray", lw=0.6, alpha=0.7, label="true")
        a0.plot(t, log["root_%s_plan_m" % axis], "g:", lw=1, label="root, planned")
        a0.plot(t, log["root_%s_m" % axis], "g-", lw=1, label="root, true")
        a0.set_ylabel("%s [m]" % axis)
        a0.grid(alpha=0.3)
    ax[0].set_title("ZMP and root, world %s (the motion goes to -y)" % "y / x")
    ax[0].legend(fontsize=7, ncol=3, loc="lower left")
    f = ax[2]
    f.plot(t, log[thigh + "_fz_plan_N"], "k--", lw=1, label="%s planned" % thigh)
    f.plot(t, log[thigh + "_fz_com_N"], color="tab:orange", lw=0.8, label="%s distributed" % thigh)
    f.plot(t, log[thigh + "_fz_est_N"], color="tab:blue", lw=0.8, label="%s estimated" % thigh)
    f.plot(t, log[thigh + "_fz_true_N"], color="tab:gray", lw=0.6, alpha=0.8, label="%s true" % thigh)
    f.plot(t, log[hand + "_fz_plan_N"], "r--", lw=1, label="%s planned" % hand)
    f.plot(t, log[hand + "_fz_est_N"], color="tab:red", lw=0.8, label="%s measured (F/T)" % hand)
    f.set_ylabel("vertical force [N]")
    f.grid(alpha=0.3)
    f.legend(fontsize=7, ncol=3, loc="upper left")
    e = ax[3]
    joints = sorted({k[:-len("_q_plan_rad")] for k in log if k.endswith("_q_plan_rad")})
    err = {j: [q - p for q, p in zip(log[j + "_q_true_rad"], log[j + "_q_plan_rad"])] for j in joints}
    worst = sorted(joints, key=lambda j: -max(abs(x) for x in err[j]))[:6]
    for j in worst:
        e.plot(t, err[j], lw=0.8, label=j)
    e.set_ylabel("joint angle error [rad]\n(actual - planned)")
    e.set_xlabel("time [s]")
    e.grid(alpha=0.3)
    e.legend(fontsize=7, ncol=3, loc="upper left", title="the six largest", title_fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "sideways.png"), dpi=85)


def snapshot_instants(log, thigh):
    """Before the first lift, lifted (a third into the thigh's planned air phase), shifted (two thirds),
    landed (0.3 s after the planned make), and after each cycle (just before the next lift, or the end)."""
    t = log["t_s"]
    end = t[-1]
    breaks, makes = contact_phases(t, log[thigh + "_in_contact_plan"])
    if not breaks:  # a run shorter than the first lift
        return [(0.0, "start"), (end, "end")]
    b0 = breaks[0]
    m0 = next((m for m in makes if m > b0), end)
    out = [(max(0.0, b0 - 0.3), "before"), (b0 + (m0 - b0) / 3, "lifted"), (b0 + 2 * (m0 - b0) / 3, "shifted"),
           (min(end, m0 + 0.3), "landed")]
    for k in range(len(breaks)):
        out.append((breaks[k + 1] - 0.1 if k + 1 < len(breaks) else end, "after cycle %d" % (k + 1)))
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cosim")
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scenario edit for every case (dmc-cosim --set), e.g. \"plan={file: PLAN.csv}\"")
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--thigh", default="lleg_thigh_back")
    ap.add_argument("--hand", default="larm_palm")
    ap.add_argument("--replay", default=None, help="dmc-replay (default: beside DMC_COSIM in its build tree)")
    a = ap.parse_args(argv)
    names = [c for c in a.cases.split(",") if c]
    unknown = [c for c in names if c not in CASES]
    if unknown or "nominal" not in names:
        sys.exit("sideways.py: cases must include nominal and come from: " + ", ".join(CASES))
    os.makedirs(a.out, exist_ok=True)
    mats = materials(a.scenario)
    rows = []
    for name in names:
        label, scale, offset = CASES[name]
        s = run_case(a, name, scale, offset, mats)
        row = {"case": name, "what": label, "friction_scale": scale, "contact_timing_offset_s": offset,
               **sideways_distance(s["plan"]), "fell": s["fell"],
               "thigh_fz_rms_N": s["estimation"]["thigh_fz_rms_N"],
               # the estimation error while the thighs land (0.5 s after each planned make; dmc-cosim)
               "landing_thigh_fz_rms_N": s["estimation"]["landing_thigh_fz_rms_N"],
               "online_must_be_zero": online_must_be_zero(s)}
        rows.append(row)
        print("%-22s planned %.3f m, achieved %.3f m (%.0f %%), x drift %+.3f m, %s" %
              (label, row["planned_m"], row["achieved_m"], row["achieved_pct"], row["drift_x_m"],
               "FELL" if row["fell"] else "no fall"), flush=True)
    nominal = rows[names.index("nominal")]
    result = {"cases": rows, "planned_m": nominal["planned_m"], "achieved_m": nominal["achieved_m"],
              "achieved_pct": nominal["achieved_pct"], "any_fall": any(r["fell"] for r in rows)}
    with open(os.path.join(a.out, "sideways.json"), "w") as f:
        json.dump(result, f, indent=2)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write("| case | planned [m] | achieved [m] | achieved [%] | x drift [m] | fell |\n|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| %s | %.3f | %.3f | %.0f | %+.3f | %s |\n" % (r["what"], r["planned_m"], r["achieved_m"],
                                                                  r["achieved_pct"], r["drift_x_m"], "yes" if r["fell"] else "no"))
    log = read_log(os.path.join(a.out, "nominal", "log.csv"))
    plot(a, log, a.thigh, a.hand)
    snapshot_strip(replay_tool(a.cosim, a.replay), os.path.join(a.out, "nominal"), snapshot_instants(log, a.thigh),
                   os.path.join(a.out, "sideways_snapshots.png"))


if __name__ == "__main__":
    main(sys.argv[1:])
