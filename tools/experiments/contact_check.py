#!/usr/bin/env python3
"""The plant's analytic contact against Simbody's mesh contact on the same scenes (issue 17).

Runs each scene twice with dmc-cosim, `--set plant.contact=analytic` and `--set plant.contact=mesh` (the
mesh path also factors the armature at every stage, as before; both run Kutta's explicit third-order
integrator, since the mesh contact gives no damping for the default contact-implicit one to be implicit in,
so the contact model is what differs; everything else equal, the same seed):
  sitting         scenarios/sitting.yaml (POSITION posture hold), SITTING_S simulated; also against a mesh of
                  mesh_edge_length 0.005 (mesh_fine: 9.9 mm faces; the scenarios' 0.01 gives 19.7 mm faces, as
                  Simbody's createBrickMesh counts the resolution along the whole longest edge, and the stiff
                  posture hold's load sharing between the four contacts follows their discretization), and
                  against the scenarios' mesh moved sideways by half a face (mesh_shifted: its grid's phase) and
                  split into mirror-symmetric triangles (mesh_centroid: what Simbody's one-diagonal split decides);
  sitting_torque  scenarios/sitting_torque.yaml (the online system), SITTING_S simulated;
  impact          scenarios/impact.yaml (experiment B's torque-controlled run at its nominal height);
  sideways        experiment C's hand-made motion, nominal case (sideways.py), also on the fine mesh.
Compares the named contacts' mean f_z (summary.json, from metrics.start_s on) in % of the body weight, and
the struck sensor's peak force in % of the mesh path's, C's distance and drift; also the runs' real-time
factors. Writes
OUT/contact.json.

Usage: contact_check.py DMC_COSIM OUT_DIR [--sitting-s 4]
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
G = 9.80665


FINE_MESH_M = 0.005  # the finer mesh's mesh_edge_length (the scenarios' is 0.01)


def table(scenario):
    """The scenario's scene.table mapping."""
    import yaml
    with open(os.path.join(ROOT, "scenarios", scenario)) as f:
        return yaml.safe_load(f)["scene"]["table"]


def face_edge(t):
    """The table mesh's face edge (m) along its longest side: sim/table_mesh.cpp's resolution (extra vertices)
    from mesh_edge_length and the half extent, then Simbody's createBrickMesh divides the whole side by
    resolution + 1."""
    longest = max(float(v) for v in t["size"])
    return longest / (int(longest / 2 / float(t["mesh_edge_length"]) + 0.5) + 1)


def plant_edits(contact, scenario=None):
    """--set arguments of one contact path: analytic, mesh (the previous path), mesh_fine, mesh_centroid (the
    scenarios' mesh with its quads split around their centres, not along Simbody's one diagonal:
    table_mesh.hpp), or mesh_shifted (the scenarios' mesh with the table moved sideways by half a face: the
    same flat top for the analytic contact, its faces' grid at the other phase under the contacts; needs the
    scenario)."""
    mesh = contact != "analytic"
    edits = ["plant.contact=" + ("mesh" if mesh else "analytic"), "plant.armature_solve=" + ("stage" if mesh else "step"),
             "plant.integrator=rk3"]
    if contact == "mesh_fine":
        edits.append("scene.table.mesh_edge_length=%g" % FINE_MESH_M)
    if contact == "mesh_centroid":
        edits.append("scene.table.mesh_triangulation=centroid")
    if contact == "mesh_shifted":
        t = table(scenario)
        x, y, z = (float(v) for v in t["top_center"])
        edits.append("scene.table.top_center=[%r, %r, %r]" % (x, y + face_edge(t) / 2, z))
    return [a for e in edits for a in ("--set", e)]


def run(cosim, scenario, out, contact, duration=None):
    cmd = [cosim, os.path.join(ROOT, "scenarios", scenario), "--out", out, "--no-replay"] + plant_edits(contact, scenario)
    if duration:
        cmd += ["--duration", str(duration)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def sitting(cosim, out, scenario, duration, paths):
    runs = {c: run(cosim, scenario + ".yaml", os.path.join(out, scenario, c), c, duration) for c in paths}
    weight = runs["mesh"]["robot"]["mass_kg"] * G
    res = {"weight_N": weight, "fell": any(r["fell"] for r in runs.values()),
           "real_time_factor": {c: r["real_time_factor"] for c, r in runs.items()}, "contacts": {}}
    for name in runs["mesh"]["contacts"]:
        res["contacts"][name] = {c + "_fz_N": r["contacts"][name]["mean_fz_N"] for c, r in runs.items()}
    for c in paths[1:]:  # each mesh against the analytic contact
        res[c + "_max_diff_pct_bw"] = max(100.0 * abs(v["analytic_fz_N"] - v[c + "_fz_N"]) / weight
                                          for v in res["contacts"].values())
    if "mesh_fine" in paths:  # the 20 mm mesh against the 10 mm one: the reference's own discretization error
        res["mesh_vs_fine_max_diff_pct_bw"] = max(100.0 * abs(v["mesh_fz_N"] - v["mesh_fine_fz_N"]) / weight
                                                  for v in res["contacts"].values())
    if "mesh_shifted" in paths:  # the mesh at the other grid phase: does where its faces fall decide it?
        res["mesh_shift_max_diff_pct_bw"] = max(100.0 * abs(v["mesh_fz_N"] - v["mesh_shifted_fz_N"]) / weight
                                                for v in res["contacts"].values())
    res["left_right_pct_bw"] = {c: left_right(res["contacts"], c, weight) for c in paths}
    res["face_edge_m"] = {"mesh": face_edge(table(scenario + ".yaml")),
                          "mesh_fine": face_edge(dict(table(scenario + ".yaml"), mesh_edge_length=FINE_MESH_M))}
    return res


def left_right(contacts, path, weight):
    """The largest difference between a right contact's mean f_z and its left twin's (rarm_palm and larm_palm,
    ...), % of the body weight: the sitting scenes are left-right symmetric, so what differs is the contact
    model's own (a mesh's faces do not sit alike under both sides)."""
    pairs = [(n, "l" + n[1:]) for n in contacts if n.startswith("r") and "l" + n[1:] in contacts]
    return max((100.0 * abs(contacts[r][path + "_fz_N"] - contacts[l][path + "_fz_N"]) / weight for r, l in pairs),
               default=None)


def sideways(cosim, out):
    """Experiment C's hand-made motion (nominal case) on each contact path: the run that depends most on how the
    table holds the sliding hands and thighs."""
    res = {}
    for c in ("analytic", "mesh", "mesh_fine"):
        d = os.path.join(out, "sideways", c)
        cmd = [sys.executable, os.path.join(HERE, "sideways.py"), cosim, os.path.join(ROOT, "scenarios", "sitting_sideways.yaml"),
               d, "--cases", "nominal"] + plant_edits(c)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(d, "sideways.json")) as f:
            case = json.load(f)["cases"][0]
        res[c] = {k: case[k] for k in ("achieved_pct", "drift_x_m", "fell", "thigh_fz_rms_N")}
    return res


def impact(cosim, out):
    runs = {c: run(cosim, "impact.yaml", os.path.join(out, "impact", c), c) for c in ("analytic", "mesh")}
    peaks = {c: max(p["peak_force_N"] for p in r["force_sensors"].values()) for c, r in runs.items()}
    return {"peak_force_N": peaks, "peak_diff_pct": 100.0 * abs(peaks["analytic"] - peaks["mesh"]) / peaks["mesh"],
            "real_time_factor": {c: r["real_time_factor"] for c, r in runs.items()}}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cosim")
    ap.add_argument("out")
    ap.add_argument("--sitting-s", type=float, default=4.0)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    res = {"sitting": sitting(a.cosim, a.out, "sitting", a.sitting_s, ["analytic", "mesh", "mesh_fine", "mesh_centroid", "mesh_shifted"]),
           "sitting_torque": sitting(a.cosim, a.out, "sitting_torque", a.sitting_s, ["analytic", "mesh"]),
           "impact": impact(a.cosim, a.out),
           "sideways": sideways(a.cosim, a.out)}
    with open(os.path.join(a.out, "contact.json"), "w") as f:
        json.dump(res, f, indent=1)
    for k in ("sitting", "sitting_torque"):
        for c in ("mesh", "mesh_fine"):
            if c + "_max_diff_pct_bw" in res[k]:
                print("%s: contacts' mean f_z, analytic vs %s, differ by at most %.2f %% of the body weight" % (
                    k, c, res[k][c + "_max_diff_pct_bw"]))
    print("impact: peak %.1f N (analytic) vs %.1f N (mesh), %.2f %%" % (
        res["impact"]["peak_force_N"]["analytic"], res["impact"]["peak_force_N"]["mesh"], res["impact"]["peak_diff_pct"]))
    for c, v in res["sideways"].items():
        print("sideways (C, hand-made, nominal), %s: %.1f %% of the plan, x drift %.1f cm%s" % (
            c, v["achieved_pct"], 100 * v["drift_x_m"], ", FELL" if v["fell"] else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
