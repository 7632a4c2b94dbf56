#!/usr/bin/env python3
"""Contact detection in experiment C (issue 16): how soon a contact that takes load is detected, whatever the plan says.

Runs C's hand-made motion with the online system's contact detection on (controller.contact_detection.enabled)
in three cases -- the planning timing, and every contact change 50 ms early and late for the controller, where
the plan's contact states are wrong by design -- and from each run's log.csv (after START_S):
  * touchdowns: a contact's true f_z rises above ON_N after staying below OFF_N for at least QUIET_S. The
    latency is the time from that crossing until the online system has the contact detected (0 when it already
    had it, by its load or a phantom's); the plan's lag is the time until the plan has it in contact (negative:
    since when the plan had it closed); None when it never comes (JSON has no infinity);
  * phantom time: stretches of at least PHANTOM_MIN_S in which a contact is detected while its true f_z stays
    below OFF_N (load the estimator puts on a free contact; the release hysteresis alone is shorter), and the
    largest such estimate;
  * the distance achieved and the x drift with the detection on.
Writes OUT/detection.json. The detection is off in every other experiment (see the README's C section).

Usage: detection.py DMC_COSIM SCENARIO OUT_DIR [--jobs J]
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import subprocess
import sys

from runlog import online_must_be_zero, read_log, sideways_distance

ON_N, OFF_N, QUIET_S, START_S, PHANTOM_MIN_S = 40.0, 15.0, 0.05, 0.5, 0.02
CASES = [("nominal", "planning timing", 0.0), ("contacts-50ms-early", "contacts 50 ms early", 0.05),
         ("contacts-50ms-late", "contacts 50 ms late", -0.05)]


def contacts_of(log):
    return [c[:-len("_detected")] for c in log if c.endswith("_detected")]


def ahead(t, flags, i):
    """Time from t[i] until flags is first set (s); None if never."""
    return next((t[j] - t[i] for j in range(i, len(t)) if flags[j] > 0.5), None)


def behind(t, flags, i):
    """flags is set at i: minus the time since it has been set without a break (s); None if since the start."""
    j = i
    while j > 0 and flags[j - 1] > 0.5:
        j -= 1
    return None if j == 0 else t[j] - t[i]


def touchdowns(t, fz, det, plan):
    """(time, latency s, plan lag s) of each touchdown of one contact (see the module's text)."""
    out, quiet_since, armed = [], None, False
    for i in range(len(t)):
        if fz[i] < OFF_N:
            quiet_since = t[i] if quiet_since is None else quiet_since
            armed = armed or t[i] - quiet_since >= QUIET_S
            continue
        quiet_since = None
        if armed and fz[i] > ON_N:
            armed = False
            if t[i] < START_S:
                continue
            out.append((t[i], 0.0 if det[i] > 0.5 else ahead(t, det, i), ahead(t, plan, i) if plan[i] < 0.5 else behind(t, plan, i)))
    return out


def phantom(t, fz, det, est):
    """(total time, largest estimate) of the stretches >= PHANTOM_MIN_S detected while the true f_z stays below OFF_N."""
    total, top, start, peak = 0.0, 0.0, None, 0.0
    for i in range(len(t) + 1):
        ph = i < len(t) and t[i] >= START_S and det[i] > 0.5 and fz[i] < OFF_N
        if ph:
            start = t[i] if start is None else start
            peak = max(peak, est[i])
        elif start is not None:
            if t[i - 1] - start >= PHANTOM_MIN_S:
                total, top = total + t[i - 1] - start, max(top, peak)
            start, peak = None, 0.0
    return total, top


def analyse(log):
    t = log["t_s"]
    per = {}
    for c in contacts_of(log):
        fz, det, plan = log[c + "_fz_true_N"], log[c + "_detected"], log[c + "_in_contact_plan"]
        ph_s, ph_n = phantom(t, fz, det, log[c + "_fz_est_N"])
        ms = lambda x: None if x is None else 1e3 * x  # noqa: E731
        per[c] = {"touchdowns": [{"t_s": a, "latency_ms": ms(b), "plan_lag_ms": ms(p)} for a, b, p in touchdowns(t, fz, det, plan)],
                  "phantom_s": ph_s, "phantom_fz_max_N": ph_n}
    events = [e for c in per.values() for e in c["touchdowns"]]
    lat = [e["latency_ms"] for e in events if e["latency_ms"] is not None]
    return {"contacts": per, "touchdowns": len(events), "never_detected": len(events) - len(lat),
            "latency_median_ms": statistics.median(lat) if lat else None,
            # a touchdown never detected has no latency: the longest is then unbounded, reported as None
            "latency_max_ms": max(lat) if lat and len(lat) == len(events) else None,
            "touchdowns_before_plan": sum(e["plan_lag_ms"] is None or e["plan_lag_ms"] > 0 for e in events),
            "phantom_s": sum(c["phantom_s"] for c in per.values()),
            "phantom_fz_max_N": max(c["phantom_fz_max_N"] for c in per.values())}


def run_case(a, name, offset):
    d = os.path.join(a.out, name)
    cmd = [a.cosim, a.scenario, "--out", d, "--set", "controller.contact_detection.enabled=true",
           "--set", "controller.contact_timing_offset_s=%r" % offset]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    dist = sideways_distance(s["plan"])
    row = {"achieved_pct": dist["achieved_pct"], "drift_x_m": dist["drift_x_m"], "fell": s["fell"],
           "online_must_be_zero": online_must_be_zero(s)}
    row.update(analyse(read_log(os.path.join(d, "log.csv"))))
    return row


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cosim")
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futs = [(name, what, offset, pool.submit(run_case, a, name, offset)) for name, what, offset in CASES]
        cases = []
        for name, what, offset, f in futs:
            row = {"case": name, "what": what, "contact_timing_offset_s": offset}
            row.update(f.result())
            cases.append(row)
            ms = lambda x: "-" if x is None else "%.0f ms" % x  # noqa: E731
            print("%-22s %2d touchdowns (%d before the plan, %d never detected), latency median %s, max %s; phantom %.2f s; "
                  "%.0f %%, x drift %+.3f m%s" % (what, row["touchdowns"], row["touchdowns_before_plan"], row["never_detected"],
                                                 ms(row["latency_median_ms"]), ms(row["latency_max_ms"]), row["phantom_s"],
                                                 row["achieved_pct"], row["drift_x_m"], " FELL" if row["fell"] else ""), flush=True)
    lat = [c["latency_max_ms"] for c in cases]
    result = {"cases": cases, "on_N": ON_N, "off_N": OFF_N,
              "latency_max_ms": None if None in lat else max(lat),  # a case never detecting one: unbounded
              "phantom_s_max": max(c["phantom_s"] for c in cases),
              "phantom_fz_max_N": max(c["phantom_fz_max_N"] for c in cases), "achieved_min_pct": min(c["achieved_pct"] for c in cases),
              "any_fall": any(c["fell"] for c in cases)}
    with open(os.path.join(a.out, "detection.json"), "w") as f:
        json.dump(result, f, indent=2)


if __name__ == "__main__":
    main(sys.argv[1:])
