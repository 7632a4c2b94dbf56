"""Shared by the experiment scripts: reading a dmc-cosim run folder's log.csv, its sideways distance, and its
snapshot strips."""
import csv
import os
import subprocess


def read_log(path, columns=None):
    """The log as {column: [float, ...]}; only `columns` when given (a missing one is a KeyError)."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        want = header if columns is None else list(columns)
        index = [header.index(c) if c in header else None for c in want]
        missing = [c for c, i in zip(want, index) if i is None]
        if missing:
            raise KeyError("%s: no column %s" % (path, ", ".join(missing)))
        cols = {c: [] for c in want}
        for row in r:
            for c, i in zip(want, index):
                cols[c].append(float(row[i]))
    return cols


def sideways_distance(plan):
    """Experiment C's distance from a run's summary.json "plan" (a time-varying plan's): the planned and the
    achieved rightward (-y) root motion (m, rightward positive), the root's x drift (m) and the achieved
    share of the plan (%; None for a zero plan)."""
    planned, achieved = -plan["planned_root_dy_m"], -plan["achieved_root_dy_m"]
    return {"planned_m": planned, "achieved_m": achieved, "drift_x_m": plan["achieved_root_dx_m"],
            "achieved_pct": 100 * achieved / planned if planned else None}


def online_must_be_zero(summary):
    """The online layer's refusals, held and non-finite samples, fallbacks and replaced commands of a run's
    summary.json, summed (dmc-cosim's must_be_zero_total: 0 in a healthy run); None without the online system."""
    return (summary.get("online") or {}).get("must_be_zero_total")


def sum_or_none(values):
    """The sum, or None (not measured) when there is no value or one is missing (a figure over several runs)."""
    return sum(values) if values and None not in values else None


def replay_tool(cosim=None, given=None):
    """dmc-replay: `given`, else beside dmc-cosim in the same build tree (build/<preset>/tools/)."""
    if given:
        return given
    if cosim:
        return os.path.join(os.path.dirname(os.path.abspath(cosim)), os.pardir, "tools", "dmc-replay")
    return None


def snapshot_strip(replay, run_dir, instants, out_png, tile="300x420"):
    """Renders the instants [(t_s, label), ...] of a run folder side by side into out_png (dmc-replay
    --snapshots: its page in headless Chromium). The instants come from the run's data, never by hand."""
    spec = ",".join("%.3f:%s" % (t, label.replace(",", " ")) for t, label in instants)
    subprocess.run([replay, run_dir, "--snapshots", spec, "--tile", tile, "--out", out_png], check=True,
                   stdout=subprocess.DEVNULL)
    print("snapshots: %s (%s)" % (out_png, ", ".join("%.2f s %s" % il for il in instants)), flush=True)


def contact_phases(t, in_contact):
    """(breaks, makes): the instants a planned contact flag goes 1 -> 0 and 0 -> 1."""
    breaks, makes = [], []
    for i in range(1, len(t)):
        if in_contact[i - 1] > 0.5 >= in_contact[i]:
            breaks.append(t[i])
        elif in_contact[i - 1] <= 0.5 < in_contact[i]:
            makes.append(t[i])
    return breaks, makes
