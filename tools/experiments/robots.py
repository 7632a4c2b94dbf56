#!/usr/bin/env python3
"""The sitting experiments on every robot (issue 15): dmc_jaxon, the shared JAXON and TALOS, side by side.

For each robot of ROBOTS_FILE (tools/experiments/robots.yaml) whose description is present, runs with its side
file as `robot:`
  * sitting.yaml        the default POSITION-mode sitting;
  * sitting_torque.yaml every joint in CURRENT_TORQUE under the online system, thighs estimated (the
                        planned contacts are the scenario's, or the robot's `contacts` when it gives them);
  * sitting_push.yaml   experiment A: the same, pushed on the chest, the pushes scaled to the robot's weight
                        (force x its mass / the reference robot's mass) on the link and point the file names;
  * impact.yaml         experiment B at its nominal strike, compliance control and torque control (the
                        modes of impact.py), with the robot's own arm posture and struck sensor (`impact`:
                        sensor and set), for every robot but the reference (the main job's experiment B);
  * sitting_sideways.yaml experiment C, with the robot's own motion file (`sideways.motion`) as the plan's
                        keyframes, when the file gives one, and its scene edits (`sideways.set`, --set
                        KEY=VALUE: e.g. its own table and posture);
and from each run's summary.json (statistics from the scenario's metrics.start_s on) and push.py:
  * fell, firmware faults, rejected frames, and under the online system its must-be-zero counters' sum
    (summary.json online.must_be_zero_total: refusals, held samples, fallbacks);
  * the summed mean true f_z of the planned contacts against the weight (%; nothing else should carry it);
  * the thighs' estimated f_z against the truth, RMS as % of the weight (issue 5's bounds: 5 % static,
    10 % pushed), the ZMP tracking RMS, the torque-limited fraction and the hand slip;
  * A: each push's settling time (push.py: the measured ZMP back within 5 mm of the modified one);
  * B: per mode, fell and faults and the struck sensor's peak force (magnitude); torque control's reduction;
  * C: the planned and the achieved sideways distance (the root's y, truth) and the root's x drift.
Experiments a robot does not run are listed with the file's reason (`not_run`). Writes OUT/robots.json and
each run under OUT/<robot>/<run>/.

Usage: robots.py DMC_COSIM DMC_MODEL OUT_DIR [--robots ROBOTS_FILE] [--jobs J]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

import yaml

import push
from impact import MODES as IMPACT_MODES
from runlog import online_must_be_zero, sideways_distance

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
G = 9.80665
RUNS = [("sitting", "sitting.yaml"), ("torque", "sitting_torque.yaml"), ("push", "sitting_push.yaml")]
SIDEWAYS = ("sideways", "sitting_sideways.yaml")
IMPACT = "impact.yaml"
IMPACT_RUNS = ("compliance", "torque")  # impact.py's modes that B compares here
MODE_EDITS = {m: [x for x in IMPACT_MODES[m] if x != "--set"] for m in IMPACT_MODES}  # KEY=VALUE each
MODE_KEYS = {e.split("=", 1)[0] for m in MODE_EDITS.values() for e in m}
ROBOT_KEYS = {"name", "side_file", "requires", "push", "contacts", "sideways", "impact", "not_run"}


class BadInput(Exception):
    pass


def load_robots(path):
    """The robots file, checked: every key known, the paths resolved against the file's folder."""
    with open(path) as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict) or doc.get("format") != 1 or not isinstance(doc.get("robots"), list):
        raise BadInput("%s: needs format: 1 and a robots: list" % path)
    base, robots = os.path.dirname(os.path.abspath(path)), []
    for i, r in enumerate(doc["robots"]):
        where = "%s: robots[%d]" % (path, i)
        unknown = set(r) - ROBOT_KEYS if isinstance(r, dict) else {"(not a map)"}
        if unknown:
            raise BadInput("%s: unknown key(s) %s" % (where, ", ".join(sorted(unknown))))
        for k in ("name", "side_file", "push"):
            if k not in r:
                raise BadInput("%s: missing key '%s'" % (where, k))
        push = r["push"]
        if set(push) != {"link", "point"} or len(push["point"]) != 3:
            raise BadInput("%s.push: needs link and point [x, y, z]" % where)
        robots.append({"name": r["name"], "side_file": os.path.normpath(os.path.join(base, r["side_file"])),
                       "requires": os.path.normpath(os.path.join(base, r["requires"])) if "requires" in r else None,
                       "push": push, "contacts": planned_contacts(r, where), "motion": sideways_motion(r, base, where),
                       "sideways_set": sideways_edits(r, where), "impact": impact_spec(r, where),
                       "not_run": r.get("not_run", {})})
        if robots[-1]["motion"] and "C" in robots[-1]["not_run"]:
            raise BadInput("%s: gives a sideways motion and a reason not to run C" % where)
        if robots[-1]["impact"] and "B" in robots[-1]["not_run"]:
            raise BadInput("%s: gives an impact setup and a reason not to run B" % where)
    names = [r["name"] for r in robots]
    if len(set(names)) != len(names):
        raise BadInput("%s: a robot name appears twice" % path)
    if doc.get("reference_robot") not in names:
        raise BadInput("%s: reference_robot must name one of the robots (%s)" % (path, ", ".join(names)))
    for r in robots:
        if r["name"] == doc["reference_robot"] and r["impact"]:
            raise BadInput("%s: the reference robot's B is the main job's experiment B: no impact entry" % path)
    return doc["reference_robot"], robots


def planned_contacts(r, where):
    """The contacts the torque-controlled sitting runs plan instead of the scenarios' (names), or None."""
    c = r.get("contacts")
    if c is not None and (not isinstance(c, list) or not c or not all(isinstance(n, str) for n in c)):
        raise BadInput("%s.contacts: needs a list of contact names" % where)
    return c


def sideways_motion(r, base, where):
    """The robot's motion file for C (resolved), None when it has none; it must exist."""
    if "sideways" not in r:
        return None
    sw = r["sideways"]
    if not isinstance(sw, dict) or "motion" not in sw or not set(sw) <= {"motion", "set"}:
        raise BadInput("%s.sideways: needs motion: FILE (and optionally set: [KEY=VALUE, ...])" % where)
    path = os.path.normpath(os.path.join(base, sw["motion"]))
    if not os.path.isfile(path):
        raise BadInput("%s.sideways.motion: %s does not exist" % (where, path))
    return path


def edit_list(edits, where):
    """A robot's scene edits (dmc-cosim --set KEY=VALUE), checked: never robots.py's own keys."""
    if not isinstance(edits, list) or not all(isinstance(e, str) and "=" in e and e.index("=") > 0 for e in edits):
        raise BadInput("%s: needs a list of KEY=VALUE edits" % where)
    for e in edits:
        if e.split("=", 1)[0].split(".")[0] in ("robot", "plan"):  # plan.keyframes=... too
            raise BadInput("%s: %s is robots.py's own edit (side_file, sideways.motion)" % (where, e))
    return edits


def sideways_edits(r, where):
    """C's scene edits for the robot (e.g. its own table), [] when it has none."""
    return edit_list((r.get("sideways") or {}).get("set", []), where + ".sideways.set")


def impact_spec(r, where):
    """B's setup for the robot: {"sensor": the struck F/T sensor, "set": its edits of impact.yaml}, or None."""
    if "impact" not in r:
        return None
    im = r["impact"]
    if not isinstance(im, dict) or not isinstance(im.get("sensor"), str) or not set(im) <= {"sensor", "set"}:
        raise BadInput("%s.impact: needs sensor: NAME (and optionally set: [KEY=VALUE, ...])" % where)
    edits = edit_list(im.get("set", []), where + ".impact.set")
    for e in edits:  # the modes B compares are impact.py's: a robot's edit must not make them one
        key = e.split("=", 1)[0]
        if key == "controller" or key in MODE_KEYS:
            raise BadInput("%s.impact.set: %s would change what B compares (impact.py's modes set %s)" % (
                where, e, ", ".join(sorted(MODE_KEYS))))
    return {"sensor": im["sensor"], "set": edits}


def mass_kg(model_tool, side_file):
    """The robot's total mass from `dmc-model info` (the loader's own sum)."""
    out = subprocess.run([model_tool, "info", side_file], capture_output=True, text=True, check=True).stdout
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("total mass"))
    return float(line.split()[2])


def flow(v):
    """A value as YAML flow text for dmc-cosim --set."""
    return yaml.safe_dump(v, default_flow_style=True, width=10000).strip()


def scaled_pushes(push, scale):
    """sitting_push.yaml's disturbances on the robot's link and point, the forces times scale."""
    with open(os.path.join(ROOT, "scenarios", "sitting_push.yaml")) as f:
        pushes = yaml.safe_load(f)["disturbances"]
    return [dict(d, link=push["link"], point=list(push["point"]), force=[scale * x for x in d["force"]]) for d in pushes]


def run(cosim, scenario, out, edits):
    """One dmc-cosim run; its summary.json, or {"failed": the error's last line} when it does not finish."""
    cmd = [cosim, os.path.join(ROOT, "scenarios", scenario), "--out", out, "--no-replay"]
    for e in edits:
        cmd += ["--set", e]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return {"failed": (p.stderr.strip().splitlines() or ["exit %d" % p.returncode])[-1]}
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def figures(summary, weight):
    """A run's figures (see the module's text); percentages of the weight."""
    if "failed" in summary:
        return {"failed": summary["failed"], "fell": True, "faults": None}
    fz = {k: v["mean_fz_N"] for k, v in summary["contacts"].items()}
    est = summary.get("estimation") or {}
    pct = lambda x: None if x is None else 100.0 * x / weight  # noqa: E731
    return {"fell": summary["fell"], "faults": summary["firmware_faults"], "faulted_joints": summary["faulted_joints"],
            "frames_rejected": summary["frames_rejected"], "contact_fz_N": fz,
            "fz_sum_error_pct": pct(sum(fz.values()) - weight), "fz_sum_abs_error_pct": pct(abs(sum(fz.values()) - weight)),
            "thigh_fz_rms_pct_bw": pct(est.get("thigh_fz_rms_N")), "zmp_tracking_rms_m": (summary.get("zmp") or {}).get("tracking_rms_m"),
            "torque_limited_fraction": summary["motion"]["torque_limited_fraction"],
            "hand_slip_m": summary["motion"]["hand_slip_m"], "online_must_be_zero": online_must_be_zero(summary),
            **sideways_figures(summary.get("plan"))}


def impact_figures(summary, sensor):
    """One B run's figures: fell, faults, the struck sensor's peak force (N; its magnitude: a robot's own
    sensor plane may face along another of the sensor's axes than z)."""
    if "failed" in summary:
        return {"failed": summary["failed"], "fell": True, "faults": None, "peak_N": None}
    if sensor not in (summary.get("force_sensors") or {}):  # a misnamed sensor, or the plane not on it
        return {"failed": "no peak for force sensor '%s' (the scenario's sensor_planes and aim must name it)" % sensor,
                "fell": summary["fell"], "faults": summary["firmware_faults"], "peak_N": None}
    return {"fell": summary["fell"], "faults": summary["firmware_faults"],
            "peak_N": summary["force_sensors"][sensor]["peak_force_N"], "online_must_be_zero": online_must_be_zero(summary)}


def impact_row(figs):
    """B's figures of both modes, and torque control's reduction of the compliance peak (%)."""
    c, t = figs["compliance"].get("peak_N"), figs["torque"].get("peak_N")
    return dict(figs, reduction_pct=100.0 * (c - t) / c if c and t is not None else None)


def sideways_figures(plan):
    """C's distance figures from a time-varying plan's summary (rightward positive), {} for a static plan."""
    return sideways_distance(plan) if plan and "planned_root_dy_m" in plan else {}


def settling(run_dir):
    """push.py's (settling times, band exits) of A's pushes (s; a settling of None: did not settle), or None
    when the run left no log."""
    if not os.path.exists(os.path.join(run_dir, "log.csv")):
        return None
    try:
        return push.run_settling(run_dir)
    except (KeyError, ValueError, OSError) as e:  # the push run's figures stay; its settling is not measured
        print("robots.py: no settling for %s: %s" % (run_dir, e), file=sys.stderr)
        return None


def robot_runs(a, pool, r, scale):
    """The robot's runs submitted to pool (C only with a motion): {run name: future of (figures, settling or None)}."""
    edits = ["robot=" + r["side_file"]]
    push = ["disturbances=" + flow(scaled_pushes(r["push"], scale))]
    planned = ["controller.contacts=" + flow(r["contacts"])] if r["contacts"] else []
    weight = r["mass_kg"] * G
    # Each run's edits besides the robot: the torque runs' planned contacts, A's pushes, C's motion (whose
    # keyframes give its contacts).
    more = {"sitting": [], "torque": planned, "push": push + planned}
    runs = RUNS + ([SIDEWAYS] if r["motion"] else [])
    if r["motion"]:
        more[SIDEWAYS[0]] = ["plan=" + flow({"keyframes": r["motion"]})] + r["sideways_set"]
    if r["impact"]:  # B: the robot's arm posture and sensor, then the mode's own edits (impact.py's)
        for mode in IMPACT_RUNS:
            runs.append(("impact_" + mode, IMPACT))
            more["impact_" + mode] = r["impact"]["set"] + MODE_EDITS[mode]

    def one(name, scenario):
        out = os.path.join(a.out, r["name"], name)
        s = run(a.cosim, scenario, out, edits + more[name])
        if name.startswith("impact_"):
            return impact_figures(s, r["impact"]["sensor"]), None
        return figures(s, weight), (settling(out) if name == "push" and "failed" not in s else None)
    return {name: pool.submit(one, name, scenario) for name, scenario in runs}


def row(r, scale, futures):
    out = {"name": r["name"], "side_file": os.path.relpath(r["side_file"], ROOT), "mass_kg": r["mass_kg"],
           "push_scale": scale, "not_run": r["not_run"],
           "sideways_motion": os.path.relpath(r["motion"], ROOT) if r["motion"] else None,
           "sideways_set": r["sideways_set"]}
    impact = {}
    for name, f in futures.items():
        fig, settling = f.result()
        if name.startswith("impact_"):
            impact[name[len("impact_"):]] = fig
            continue
        out[name] = fig
        if name == "push":
            settle, exits = settling or (None, None)
            fig["settling_s"] = settle
            fig["band_exits"] = exits  # each push's last exit from the band, settled or not
            fig["settled_within_1s"] = bool(settle) and all(s is not None and s <= 1.0 for s in settle)  # no push seen: not settled
    if impact:
        out["impact"] = dict(impact_row(impact), sensor=r["impact"]["sensor"], set=r["impact"]["set"])
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cosim")
    ap.add_argument("model_tool")
    ap.add_argument("out")
    ap.add_argument("--robots", default=os.path.join(HERE, "robots.yaml"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args(argv)
    try:
        reference, robots = load_robots(a.robots)
    except (BadInput, OSError, yaml.YAMLError) as e:
        sys.exit("robots.py: %s" % e)
    present = [r for r in robots if r["requires"] is None or os.path.exists(r["requires"])]
    skipped = [r["name"] for r in robots if r not in present]
    for r in present:
        r["mass_kg"] = mass_kg(a.model_tool, r["side_file"])
    ref_mass = next((r["mass_kg"] for r in present if r["name"] == reference), None)
    if ref_mass is None:
        sys.exit("robots.py: the reference robot %s is not present" % reference)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        jobs = [(r, r["mass_kg"] / ref_mass) for r in present]
        futures = [robot_runs(a, pool, r, scale) for r, scale in jobs]
        rows = [row(r, scale, f) for (r, scale), f in zip(jobs, futures)]
    for x in rows:
        t, p = x["torque"], x["push"]
        print("%-11s %6.1f kg  torque: %s, thighs %s %% BW, sum %s %%;  A (x%.2f): %s, thighs %s %% BW, settling %s"
              % (x["name"], x["mass_kg"], state(t), num(t.get("thigh_fz_rms_pct_bw")), num(t.get("fz_sum_error_pct")),
                 x["push_scale"], state(p), num(p.get("thigh_fz_rms_pct_bw")), p.get("settling_s")), flush=True)
        if "impact" in x:
            b = x["impact"]
            print("%-11s B (%s): compliance %s, %s N; torque %s, %s N (%s %% lower)" % (
                x["name"], b["sensor"], state(b["compliance"]), num(b["compliance"].get("peak_N")), state(b["torque"]),
                num(b["torque"].get("peak_N")), num(b.get("reduction_pct"))), flush=True)
        if "sideways" in x:
            c = x["sideways"]
            print("%-11s C (%s): %s, %s %% of %s m, x drift %s m" % (x["name"], x["sideways_motion"], state(c),
                  num(c.get("achieved_pct")), c.get("planned_m"), c.get("drift_x_m")), flush=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "robots.json"), "w") as f:
        json.dump({"reference_robot": reference, "robots": rows, "skipped": skipped}, f, indent=2)


def state(fig):
    if "failed" in fig:
        return "FAILED (%s)" % fig["failed"]
    return "fell" if fig["fell"] else ("faults 0x%x" % fig["faults"] if fig["faults"] else "held")


def num(x):
    return "-" if x is None else "%.1f" % x


if __name__ == "__main__":
    main(sys.argv[1:])
