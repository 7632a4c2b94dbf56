#!/usr/bin/env python3
"""The plant's integrators against a quarter-step reference on the experiments' own figures (issue 17).

Runs experiment C's hand-made motion (scenarios/sitting_sideways.yaml, nominal) and B's torque-controlled
impact (scenarios/impact.yaml, nominal height) with dmc-cosim under each integrator at the 0.5 ms
mechanical step --
  implicit_euler  the default: semi-implicit Euler with the contact damping implicit (one evaluation);
  ros2            Verwer's second-order Rosenbrock method, implicit in the same terms (two);
  rk3             Kutta's explicit third-order method (three; the default until session 15)
-- and the reference: rk3 at a quarter of the step (0.125 ms, ticks_per_mechanical_step 5), where the
stiff stick friction behind light links no longer leaves its stability region. Everything else is equal
(the same seed). Per run: C's thighs' estimation error at landings (RMS), ZMP tracking (RMS), the largest
true contact force, the distance and x drift; B's largest true contact force. Per integrator: each figure's
difference from the reference in % of the reference. Writes OUT/integrators.json.

Usage: integrator_check.py DMC_COSIM OUT_DIR
"""
import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

VARIANTS = {  # name: dmc-cosim --set edits
    "implicit_euler": ["plant.integrator=implicit_euler"],
    "ros2": ["plant.integrator=ros2"],
    "rk3": ["plant.integrator=rk3"],
    "reference": ["plant.integrator=rk3", "timing.ticks_per_mechanical_step=5"],
}
SCENES = {"C": "sitting_sideways.yaml", "B": "impact.yaml"}


def run(cosim, out, scene, variant):
    d = os.path.join(out, scene, variant)
    cmd = [cosim, os.path.join(ROOT, "scenarios", SCENES[scene]), "--out", d, "--no-replay"]
    for e in VARIANTS[variant]:
        cmd += ["--set", e]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def figures(scene, r):
    if scene == "B":
        return {"peak_contact_force_N": r["motion"]["peak_contact_force_N"]}
    return {"landing_thigh_fz_rms_N": r["estimation"]["landing_thigh_fz_rms_N"],
            "zmp_tracking_rms_m": r["zmp"]["tracking_rms_m"],
            "peak_contact_force_N": r["motion"]["peak_contact_force_N"],
            "achieved_dy_m": r["plan"]["achieved_root_dy_m"],
            "drift_x_m": r["plan"]["achieved_root_dx_m"],
            "real_time_factor": r["real_time_factor"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cosim")
    ap.add_argument("out")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    jobs = [(scene, v) for scene in SCENES for v in VARIANTS]
    with ThreadPoolExecutor(max_workers=2) as pool:  # two cores: two runs at a time
        results = list(pool.map(lambda j: run(a.cosim, a.out, *j), jobs))
    res = {scene: {} for scene in SCENES}
    for (scene, v), r in zip(jobs, results):
        res[scene][v] = figures(scene, r)
    diffs = {}
    for v in VARIANTS:
        if v == "reference":
            continue
        d = {}
        for scene, keys in (("C", ("landing_thigh_fz_rms_N", "zmp_tracking_rms_m", "peak_contact_force_N", "achieved_dy_m")),
                            ("B", ("peak_contact_force_N",))):
            for k in keys:
                ref = res[scene]["reference"][k]
                d["%s.%s" % (scene, k)] = 100.0 * abs(res[scene][v][k] - ref) / abs(ref)
        diffs[v] = d
    res["diff_pct_of_reference"] = diffs
    with open(os.path.join(a.out, "integrators.json"), "w") as f:
        json.dump(res, f, indent=1)
    for v, d in diffs.items():
        print("%-15s " % v + "  ".join("%s %.2f %%" % (k, x) for k, x in d.items()))


if __name__ == "__main__":
    sys.exit(main())
