#!/usr/bin/env python3
"""Experiment A (paper Fig. 4-5): posture stabilization while sitting, pushed from front to back.

Reads a dmc-cosim run folder (log.csv, scenario.yaml), draws the paper's Fig. 5 panels as PNG and writes
the figures of merit to push.json in the same folder:
  * ZMP x over time: planned (target), modified by the stabilizer, measured (sensed + estimated wrenches),
    and the simulator's true ZMP;
  * vertical force at the back of the left thigh: planned, modified (distributed), estimated, true;
  * vertical force at the left hand: planned, modified (distributed), measured (F/T sensor), true;
  * settling time after each push: from the end of the push until the measured ZMP (smoothed over 50 ms)
    is within 5 mm (horizontal distance) of the modified ZMP and stays there until the next push or the end
    (and it must be there for the last 0.5 s of that interval, or the push did not settle: null);
  * push_snapshots.png (paper Fig. 4), with --replay DMC_REPLAY: per push the robot before it (0.2 s),
    at the largest excursion of the true ZMP in the second after its start, and once settled (the
    settling time above; 1 s after the push if it did not settle).

Usage: push.py RUN_DIR [--thigh lleg_thigh_back] [--hand larm_palm] [--replay DMC_REPLAY]
Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import json
import math
import os
import sys

from runlog import read_log, snapshot_strip




def read_pushes(run_dir):
    """The disturbances of the resolved scenario (start, duration, force)."""
    pushes = []
    with open(os.path.join(run_dir, "scenario.yaml")) as f:
        for line in f:
            line = line.strip()
            if line.startswith("- {link:"):
                fields = {}
                body = line[3:-1]
                # "link: X, point: [..], force: [..], start: s, duration: d"
                for key in ("start", "duration"):
                    i = body.index(key + ":")
                    fields[key] = float(body[i + len(key) + 1:].split(",")[0].strip().rstrip("}"))
                i = body.index("force: [")
                fields["force"] = [float(x) for x in body[i + 8:body.index("]", i)].split(",")]
                pushes.append(fields)
    return pushes


def smooth(x, n):
    """Centred moving mean over n samples (the measured ZMP carries the F/T and estimation noise)."""
    out, h = [], n // 2
    for i in range(len(x)):
        w = [v for v in x[max(0, i - h):i + h + 1] if not math.isnan(v)]
        out.append(sum(w) / len(w) if w else float("nan"))
    return out


SETTLING_BAND_M = 0.005  # the measured ZMP within 5 mm of the modified one (smoothed over 50 ms)


def band_exit(t, err, t_from, t_to):
    """(when the ZMP tracking error err (measured - modified, horizontal distance, m), smoothed over 50 ms,
    was last outside SETTLING_BAND_M, s after t_from: None if never; how long after t_from it is observed)
    over [t_from, t_to - 50 ms); None with fewer than 10 samples there."""
    e = smooth(err, 25)  # 50 ms at 500 Hz
    t_to -= 0.05  # the smoothing window must not reach into the next push
    idx = [i for i, ti in enumerate(t) if t_from <= ti < t_to and not math.isnan(e[i])]
    if len(idx) < 10:
        return None
    out = [t[i] for i in idx if e[i] > SETTLING_BAND_M]
    return (out[-1] - t_from if out else None), t_to - t_from


def settling_time(t, err, t_from, t_to):
    """Time after t_from until the smoothed ZMP tracking error (band_exit) is within SETTLING_BAND_M and stays
    there until t_to; None if it is still out in the last 0.5 s before t_to (not settled before the next push
    or the end)."""
    return settling_of(band_exit(t, err, t_from, t_to))


def settling_of(b):
    """The settling time that a band_exit result means (None: not settled, or too short to see)."""
    if b is None:
        return None
    last_out, observed = b
    if last_out is None:
        return 0.0
    return last_out if last_out < observed - 0.5 else None


def exit_figures(b):
    """A band_exit result as band_exits reports it."""
    return None if b is None else {"last_exit_s": b[0] or 0.0, "observed_s": b[1]}


def push_windows(log, pushes):
    """(t, tracking error, [(end of push, start of the next or the log's end)]) of a run's log (zmp_meas_*,
    zmp_mod_*); the pushes as read_pushes gives them, inside the log."""
    t = log["t_s"]
    ends = [p["start"] + p["duration"] for p in pushes]
    nexts = [p["start"] for p in pushes[1:]] + [t[-1]]
    err = [math.hypot(mx - dx, my - dy) for mx, dx, my, dy in
           zip(log["zmp_meas_x_m"], log["zmp_mod_x_m"], log["zmp_meas_y_m"], log["zmp_mod_y_m"])]
    return t, err, list(zip(ends, nexts))


def settling_times(log, pushes):
    """Each push's settling time (settling_time: from the push's end until the next push's start or the end of
    the log)."""
    t, err, windows = push_windows(log, pushes)
    return [settling_time(t, err, e, n) for e, n in windows]


def band_exits(log, pushes):
    """Each push's band_exit, settled or not: [{"last_exit_s" (0: never out), "observed_s"}] (None: too short
    to see)."""
    t, err, windows = push_windows(log, pushes)
    return [exit_figures(band_exit(t, err, e, n)) for e, n in windows]


def run_settling(run_dir):
    """(settling_times, band_exits) of a run folder (its log.csv and its resolved scenario's pushes inside the
    log)."""
    log = read_log(os.path.join(run_dir, "log.csv"), ["t_s", "zmp_meas_x_m", "zmp_mod_x_m", "zmp_meas_y_m", "zmp_mod_y_m"])
    t, err, windows = push_windows(log, [p for p in read_pushes(run_dir) if p["start"] < log["t_s"][-1]])
    exits = [band_exit(t, err, e, n) for e, n in windows]  # once per push: both figures read it
    return [settling_of(b) for b in exits], [exit_figures(b) for b in exits]


def snapshot_instants(t, zmp_x, pushes, settle):
    """Per push: before, the true ZMP's largest excursion within 1 s of the start, settled (see the top)."""
    out = []
    for k, (p, s) in enumerate(zip(pushes, settle)):
        i0 = min(range(len(t)), key=lambda i: abs(t[i] - p["start"]))
        window = [i for i in range(i0, len(t)) if t[i] <= p["start"] + 1.0 and not math.isnan(zmp_x[i])]
        peak = max(window, key=lambda i: abs(zmp_x[i] - zmp_x[i0])) if window else i0
        end = p["start"] + p["duration"]
        n = " %d" % (k + 1) if len(pushes) > 1 else ""
        out += [(max(0.0, p["start"] - 0.2), "before push" + n), (t[peak], "pushed" + n),
                (min(t[-1], end + (s if s is not None else 1.0)), "settled" + n)]
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--thigh", default="lleg_thigh_back")
    ap.add_argument("--hand", default="larm_palm")
    ap.add_argument("--replay", default=None, help="dmc-replay, for the snapshot strip (none: no strip)")
    a = ap.parse_args(argv)
    log = read_log(os.path.join(a.run_dir, "log.csv"))
    need = ["zmp_ref_x_m", "zmp_mod_x_m", "zmp_meas_x_m", "zmp_mod_y_m", "zmp_meas_y_m", "zmp_x_true_m",
            a.thigh + "_fz_plan_N", a.thigh + "_fz_com_N", a.thigh + "_fz_est_N", a.thigh + "_fz_true_N",
            a.hand + "_fz_plan_N", a.hand + "_fz_com_N", a.hand + "_fz_est_N", a.hand + "_fz_true_N"]
    missing = [c for c in need if c not in log]
    if missing:
        sys.exit("push.py: %s/log.csv lacks %s (not a torque-mode run?)" % (a.run_dir, ", ".join(missing)))
    t = log["t_s"]
    pushes = [p for p in read_pushes(a.run_dir) if p["start"] < t[-1]]  # a shortened run may end before some
    settle = settling_times(log, pushes)
    impulses = [math.hypot(*p["force"]) * p["duration"] for p in pushes]
    result = {"settling_band_m": SETTLING_BAND_M,
              "pushes": [{"start_s": p["start"], "impulse_Ns": i, "settling_time_s": s, "settling_band_m": SETTLING_BAND_M}
                         for p, i, s in zip(pushes, impulses, settle)]}
    with open(os.path.join(a.run_dir, "push.json"), "w") as f:
        json.dump(result, f, indent=2)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    ax[0].plot(t, log["zmp_ref_x_m"], label="target ZMP")
    ax[0].plot(t, log["zmp_mod_x_m"], label="modified ZMP (stabilizer)")
    ax[0].plot(t, log["zmp_meas_x_m"], label="measured ZMP (sensed + estimated)")
    ax[0].plot(t, log["zmp_x_true_m"], ":", label="true ZMP (simulator)")
    ax[0].set_ylabel("ZMP x [m]")
    ax[1].plot(t, log[a.thigh + "_fz_plan_N"], label="target")
    ax[1].plot(t, log[a.thigh + "_fz_com_N"], label="modified target (distributed)")
    ax[1].plot(t, log[a.thigh + "_fz_est_N"], label="estimated")
    ax[1].plot(t, log[a.thigh + "_fz_true_N"], ":", label="true (simulator)")
    ax[1].set_ylabel("back of left thigh f_z [N]")
    ax[2].plot(t, log[a.hand + "_fz_plan_N"], label="target")
    ax[2].plot(t, log[a.hand + "_fz_com_N"], label="modified target (distributed)")
    ax[2].plot(t, log[a.hand + "_fz_est_N"], label="measured (F/T sensor)")
    ax[2].plot(t, log[a.hand + "_fz_true_N"], ":", label="true (simulator)")
    ax[2].set_ylabel("left hand f_z [N]")
    ax[2].set_xlabel("time [s]")
    for p, s in zip(pushes, settle):
        for x in ax:
            x.axvspan(p["start"], p["start"] + p["duration"], color="0.85", zorder=0)
        label = "push %.0f N s" % (math.hypot(*p["force"]) * p["duration"])
        if s is not None:
            label += ", settles in %.2f s" % s
        ax[0].annotate(label, (p["start"], 1.0), xycoords=("data", "axes fraction"), va="top", fontsize=9)
    for x in ax:
        x.grid(True, alpha=0.3)
        x.legend(loc="lower right", fontsize=8)
    fig.suptitle("Posture stabilization while sitting, pushed from front to back (paper Fig. 5)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.run_dir, "push.png"), dpi=110)
    if a.replay and pushes:
        snapshot_strip(a.replay, a.run_dir, snapshot_instants(t, log["zmp_x_true_m"], pushes, settle),
                       os.path.join(a.run_dir, "push_snapshots.png"))
    print(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1:])
