#!/usr/bin/env python3
"""Experiment A's largest survived push: bisection on the impulse of one push (fixed duration) on the
sitting robot under the online system.

A push is survived when the robot did not fall (dmc-cosim's summary) and, over the last 0.5 s, every
planned contact carries load again (true normal force > 20 N): it sits as planned, not on its buttocks.
Each trial is a dmc-cosim run of a copy of the base scenario with its disturbances replaced by the one push.

Usage: push_sweep.py DMC_COSIM BASE_SCENARIO OUT_DIR [--lo 5] [--hi 80] [--steps 6] [--duration 0.2]
Writes OUT_DIR/sweep.json: every trial and the largest survived impulse (N s).
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

from runlog import online_must_be_zero


def online_of(run_dir):
    """The trial's online must-be-zero sum (summary.json; runlog.online_must_be_zero)."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        return online_must_be_zero(json.load(f))


def survived(run_dir, contacts):
    with open(os.path.join(run_dir, "summary.json")) as f:
        if json.load(f)["fell"]:
            return False
    with open(os.path.join(run_dir, "log.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    t_end = float(rows[-1]["t_s"])
    tail = [r for r in rows if float(r["t_s"]) >= t_end - 0.5]
    return all(min(float(r[c + "_fz_true_N"]) for r in tail) > 20.0 for c in contacts)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cosim")
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--lo", type=float, default=5.0)
    ap.add_argument("--hi", type=float, default=80.0)
    ap.add_argument("--steps", type=int, default=6)
    ap.add_argument("--duration", type=float, default=0.2)
    ap.add_argument("--start", type=float, default=1.5)
    ap.add_argument("--length", type=float, default=4.0, help="simulated seconds per trial")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    base = open(a.scenario).read()
    scen_dir = os.path.dirname(os.path.abspath(a.scenario))
    # The planned contacts, from the controller line(s).
    m = re.search(r"contacts:\s*\[([^\]]*)\]", base)
    contacts = [c.strip() for c in m.group(1).split(",")] if m else []
    # Drop the base's disturbances block (a key and its "  - {...}" items) and its metrics.
    lines, skip = [], False
    for line in base.splitlines():
        if line.startswith("disturbances:"):
            skip = True
            continue
        if skip and line.startswith("  - "):
            continue
        skip = False
        lines.append(line)
    body = "\n".join(lines)
    body = re.sub(r"^robot:\s*(\S+)", lambda mm: "robot: " + os.path.normpath(os.path.join(scen_dir, mm.group(1))),
                  body, flags=re.M)
    trials = []

    def trial(impulse):
        force = -impulse / a.duration
        d = os.path.join(a.out, "impulse_%05.1f" % impulse)
        path = os.path.join(a.out, "impulse_%05.1f.yaml" % impulse)
        with open(path, "w") as f:
            f.write(body + "\ndisturbances:\n  - {link: CHEST_LINK2, point: [0.15, 0, 0.25], force: [%g, 0, 0], "
                    "start: %g, duration: %g}\n" % (force, a.start, a.duration))
        subprocess.run([a.cosim, path, "--out", d, "--duration", str(a.length), "--no-replay"], check=True,
                       stdout=subprocess.DEVNULL)
        ok = survived(d, contacts)
        trials.append({"impulse_Ns": impulse, "survived": ok, "online_must_be_zero": online_of(d)})
        print("push %.1f N s: %s" % (impulse, "survived" if ok else "failed"), flush=True)
        return ok

    lo, hi = a.lo, a.hi
    if not trial(lo):
        best = None
    elif trial(hi):
        best = hi
    else:
        for _ in range(a.steps):
            mid = 0.5 * (lo + hi)
            if trial(mid):
                lo = mid
            else:
                hi = mid
        best = lo
    result = {"push_duration_s": a.duration, "max_impulse_Ns": best, "trials": trials}
    with open(os.path.join(a.out, "sweep.json"), "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps({"max_impulse_Ns": best}))


if __name__ == "__main__":
    main(sys.argv[1:])
