#!/usr/bin/env python3
"""Tests of the measured-figures path: summarize.py on a fake results folder, check_targets.py and readme.py,
each with negative controls (a broken target, a missing figure, a bad targets file, a README with one
figure changed must all fail).

Usage: test_targets.py --work DIR [unittest arguments, e.g. TargetsTest]
DIR is a scratch folder (emptied first). Run with /usr/bin/python3 (Debian's, with PyYAML). CTest runs the
classes as targets.negative_control (TargetsTest), readme.figures_match_snapshot (ReadmeTest: README.md
against docs/measured/summary.json, readme.py --check) and figures.summarize_fake_results (the others); main()
refuses to run when a TestCase class here is selected by no ctest entry of tests/CMakeLists.txt.
"""
import copy
import json
import os
import re
import shutil
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PY = sys.executable
SNAPSHOT = os.path.join(ROOT, "docs", "measured", "summary.json")
README = os.path.join(ROOT, "README.md")
TARGETS = os.path.join(HERE, "targets.yaml")
WORK = None  # set by main()

sys.dont_write_bytecode = True  # a test writes only into its scratch folder, never __pycache__ in the source tree
os.environ["PYTHONDONTWRITEBYTECODE"] = "1"  # nor do the scripts it runs
sys.path.insert(0, HERE)
import check_targets  # noqa: E402


def run(script, *args):
    """(exit status, stdout + stderr) of one of the experiment scripts."""
    p = subprocess.run([PY, os.path.join(HERE, script)] + [str(a) for a in args], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def scratch(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def edit_json(path, change):
    """Loads the JSON file, applies change(document) in place, writes it back; returns the document."""
    with open(path) as f:
        d = json.load(f)
    change(d)
    write_json(path, d)
    return d


def write_json(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(data, f, indent=1)


# --- a complete fake results folder: every source, every figure inside its target --------------------------

TERMS = ["fitness", "goal", "tracking", "fall", "slip", "torque", "velocity", "force", "effort", "invalid", "dx_m", "dy_m",
         "planned_dy_m"]
VARIABLES = {"shift": -0.03, "forward": 0.0053, "lift": 0.0242, "shift_end_s": 1.395, "hand_lift": 0.03,
             "shoulder_push_Nm": 0.0, "hip_press_Nm": 27.1}
TEMPLATE = [-0.03, 0.0, 0.02, 1.6, 0.03, 0.0, 0.0]
MASS = 119.9


def bench_entries(name, unit, median, counters, mean_offset=1000.0):
    """google-benchmark's aggregates of one benchmark; mean and stddev differ so that taking them is caught."""
    out = []
    for agg, shift in (("mean", mean_offset), ("median", 0.0), ("stddev", -median + 0.1)):
        e = {"name": name + "_" + agg, "run_name": name, "run_type": "aggregate", "aggregate_name": agg, "repetitions": 5,
             "real_time": median + shift, "cpu_time": median + shift, "time_unit": unit}
        e.update({k: v + (shift if agg != "median" else 0.0) for k, v in counters.items()})
        out.append(e)
    return out


def cosim_run(extra=None):
    run_ = {"real_time_factor": 1.1, "duration_s": 10.0, "fell": False, "seed": 1, "frames_rejected": 0,
            "firmware_faults": 0, "faulted_joints": {}, "contacts": {}, "robot": {"name": "dmc_jaxon", "mass_kg": MASS}}
    run_.update(extra or {})
    return run_


# dmc-cosim's summary.json "online" of a healthy run (sim/recorder.cpp)
ONLINE = {"periods": 5000, "plan_refusals": 0, "zmp_ref_held": 0, "held_joint_samples": 0, "imu_skipped": 0,
          "non_finite_force_sensors": 0, "distribution_not_optimal": 3, "distribution_fallback": 0,
          "estimation_not_optimal": 0, "command_conversion_failures": 0, "must_be_zero_total": 0}


def case(name, what, achieved_pct, drift, landing=30.0):
    return {"case": name, "what": what, "friction_scale": 1.0, "contact_timing_offset_s": 0.0, "planned_m": 0.12,
            "achieved_m": 0.12 * achieved_pct / 100, "achieved_pct": achieved_pct, "drift_x_m": drift, "fell": False,
            "thigh_fz_rms_N": 25.0, "landing_thigh_fz_rms_N": landing, "online_must_be_zero": 0}


CASES = [("nominal", "planning friction", 104.0, -0.024), ("friction-40", "friction -40 %", 101.0, -0.029),
         ("friction+40", "friction +40 %", 94.0, -0.083), ("contacts-50ms-early", "contacts 50 ms early", 69.0, -0.145),
         ("contacts-50ms-late", "contacts 50 ms late", 119.0, -0.042)]


def impact_result(reductions):
    heights = []
    for i, (r, r_fc) in enumerate(reductions):
        c = 300.0 + 20 * i
        heights.append({"release_angle_rad": 0.3 + 0.1 * i, "drop_height_m": 0.05 * (i + 1), "strike_speed_mps": 1.0,
                        "compliance_peak_N": c, "torque_peak_N": c * (1 - r / 100), "torque_fc_peak_N": c * (1 - r_fc / 100),
                        "reduction_pct": r, "reduction_with_friction_comp_pct": r_fc,
                        "compliance_fell": False, "torque_fell": False, "torque_fc_fell": False})
    mean = lambda k: sum(h[k] for h in heights) / len(heights)
    nominal = heights[3]
    return {"sensor": "lhsensor", "heights": heights, "nominal_release_angle_rad": nominal["release_angle_rad"],
            "peak_compliance_N": nominal["compliance_peak_N"], "peak_torque_N": nominal["torque_peak_N"],
            "peak_torque_fc_N": nominal["torque_fc_peak_N"], "mean_reduction_pct": mean("reduction_pct"), "online_must_be_zero_total": 0,
            "mean_reduction_with_friction_comp_pct": mean("reduction_with_friction_comp_pct"),
            "torque_lower_at_every_height": True, "friction_comp_lower_at_every_height": True, "any_fall": False}


def journal(records):
    lines = ["dmc-plan journal 1 n=%d m=%d" % (len(VARIABLES), len(TERMS))]
    for x, v in records:
        lines.append(" ".join(float(a).hex() for a in x) + " ; " + " ".join(float(a).hex() for a in v))
    return "\n".join(lines) + "\n"


def terms(fitness, fall=0.0, dx=-0.006, dy=-0.113):
    v = dict.fromkeys(TERMS, 0.0)
    v.update(fitness=fitness, fall=fall, dx_m=dx, dy_m=dy, planned_dy_m=-0.12)
    return v


def write_fake_contact(res):
    """contact_check.py's output: the analytic contact within its bounds of the mesh."""
    write_json(res + "/contact/contact.json", {
        "sitting": {"mesh_max_diff_pct_bw": 1.5, "mesh_fine_max_diff_pct_bw": 0.3, "mesh_vs_fine_max_diff_pct_bw": 1.4,
                    "mesh_shift_max_diff_pct_bw": 0.05, "mesh_centroid_max_diff_pct_bw": 0.4,
                    "face_edge_m": {"mesh": 0.0197, "mesh_fine": 0.0099},
                    "left_right_pct_bw": {"analytic": 0.1, "mesh": 1.2, "mesh_fine": 0.2, "mesh_centroid": 0.15}},
        "sitting_torque": {"mesh_max_diff_pct_bw": 0.9},
        "impact": {"peak_force_N": {"analytic": 296.0, "mesh": 298.0}, "peak_diff_pct": 0.67},
        "sideways": {c: {"achieved_pct": 95.0, "drift_x_m": -0.01, "fell": False, "thigh_fz_rms_N": 150.0}
                     for c in ("analytic", "mesh", "mesh_fine")}})


def write_fake_integrators(res):
    """integrator_check.py's output: the default within 2 % of the quarter-step reference on every figure."""
    c = {"landing_thigh_fz_rms_N": 24.1, "zmp_tracking_rms_m": 0.0104, "peak_contact_force_N": 1100.0,
         "achieved_dy_m": -0.123, "drift_x_m": -0.001, "real_time_factor": 3.0}
    write_json(res + "/integrators/integrators.json", {
        "C": {v: c for v in ("implicit_euler", "ros2", "rk3", "reference")},
        "B": {v: {"peak_contact_force_N": 1930.0} for v in ("implicit_euler", "ros2", "rk3", "reference")},
        "diff_pct_of_reference": {v: {"C.landing_thigh_fz_rms_N": 0.5, "C.zmp_tracking_rms_m": 0.2, "C.achieved_dy_m": 0.1,
                                      "C.peak_contact_force_N": 0.8, "B.peak_contact_force_N": 0.5}
                                  for v in ("implicit_euler", "ros2", "rk3")}})


def write_fake_robustness(res):
    """robustness.py's output: every C target met with the feedback, the open-loop baseline below."""
    arm = {"achieved_pct": 93.0, "drift_x_m": -0.01}
    single = lambda n: {"name": n, "what": n, "kind": "single", "C": arm, "C_baseline": arm}  # noqa: E731
    write_json(res + "/robustness/robustness.json", {
        "conditions": [single("mass_scale"), single("bus")],
        "summary": {"draws": 20, "C_median_pct": 97.0, "C_worst_pct": 88.0, "C_drift_abs_median_m": 0.02, "C_falls": 0,
                    "C_faults": 0, "C_single_min_pct": 93.0, "C_single_worst": "bus", "C_single_falls": 0, "A_falls": 0,
                    "A_thigh_fz_rms_median_pct_bw": 2.0, "A_static_thigh_fz_rms_median_pct_bw": 1.5, "A_unsettled": 0, "A_settling_max_s": 0.4, "C_tipped": 0, "C_thigh_loaded_err_median_pct_bw": 2.5,
                    "C_thigh_loaded_err_p90_pct_bw": 7.0, "online_unhealthy_runs": 0},
        "baseline": {"draws": 20, "C_median_pct": 76.0, "C_worst_pct": 3.0, "C_drift_abs_median_m": 0.13, "C_falls": 0,
                     "C_faults": 0, "C_single_min_pct": 60.0, "C_single_worst": "bus", "C_single_falls": 0, "A_falls": 0,
                     "A_thigh_fz_rms_median_pct_bw": 2.0, "A_static_thigh_fz_rms_median_pct_bw": 1.5, "A_unsettled": 0, "A_settling_max_s": 0.4, "C_tipped": 6, "C_thigh_loaded_err_median_pct_bw": 6.0,
                     "C_thigh_loaded_err_p90_pct_bw": 19.0, "online_unhealthy_runs": 0}})


def write_fake_detection(res):
    """detection.py's output: every touchdown detected within the target."""
    case_ = lambda n, lat: {"case": n, "what": n, "touchdowns": 19, "touchdowns_before_plan": 16, "latency_median_ms": 4.0,  # noqa: E731
                            "latency_max_ms": lat, "phantom_s": 1.0, "achieved_pct": 104.0, "drift_x_m": 0.017,
                            "online_must_be_zero": 0}
    write_json(res + "/detection/detection.json", {"cases": [case_("nominal", 14.0), case_("contacts-50ms-late", 18.0)],
                                                  "latency_max_ms": 18.0, "phantom_s_max": 1.0, "phantom_fz_max_N": 330.0,
                                                  "achieved_min_pct": 104.0, "any_fall": False})


def write_fake_robots(res):
    """robots.py's output: three robots holding every run (B and C included) within the targets."""
    run = lambda thigh: {"fell": False, "faults": 0, "faulted_joints": {}, "frames_rejected": 0, "contact_fz_N": {},  # noqa: E731
                         "fz_sum_error_pct": -0.5, "fz_sum_abs_error_pct": 0.5, "thigh_fz_rms_pct_bw": thigh,
                         "zmp_tracking_rms_m": 0.004, "torque_limited_fraction": 0.0, "hand_slip_m": 0.005,
                         "online_must_be_zero": None if thigh is None else 0}  # the POSITION run has no online system
    rows = []
    for name, mass in (("dmc_jaxon", 119.9), ("jaxon_jvrc", 131.7), ("talos", 90.3)):
        push = dict(run(2.0), settling_s=[0.2, 0.3], settled_within_1s=True,
                    band_exits=[{"last_exit_s": 0.2, "observed_s": 5.75}, {"last_exit_s": 0.3, "observed_s": 1.25}])
        sideways = dict(run(2.5), planned_m=0.12, achieved_m=0.118, achieved_pct=98.3, drift_x_m=0.01)
        rows.append({"name": name, "side_file": "robots/%s/robot.yaml" % name, "mass_kg": mass, "push_scale": mass / 119.9,
                     "not_run": {}, "sideways_motion": "motions/sideways.yaml", "sitting": run(None), "torque": run(1.5),
                     "push": push, "sideways": sideways})
        if name != "dmc_jaxon":  # the reference robot's B is the main job's experiment B
            mode = lambda peak: {"fell": False, "faults": 0, "peak_N": peak, "online_must_be_zero": 0}  # noqa: E731
            rows[-1]["impact"] = {"compliance": mode(400.0), "torque": mode(300.0), "reduction_pct": 25.0, "sensor": "lhsensor", "set": []}
    write_json(res + "/robots/robots.json", {"reference_robot": "dmc_jaxon", "robots": rows, "skipped": []})


def write_fake_robust_plan(res):
    """The robust planner's best.json (the main job's second search)."""
    write_json(res + "/plan/sideways_robust/best.json", {
        "planning": "planning/sideways.yaml", "seed": 1, "evaluations": 224, "search_wall_s": 1700.0, "workers": 2,
        "robust": {"conditions": 4, "budget": "../scenarios/fragments/error_budget.yaml", "fitness": "worst"},
        "variables": VARIABLES, "search_evaluation": terms(2.4), "verification": terms(2.2, dy=-0.11)})


# bench_dynamics' families and a plausible ns per call for the fake results.
FAKE_DYNAMICS_NS = (("RNEA", 2250), ("CRBA", 2780), ("Gravity", 1430), ("ForwardKinematicsQ", 700),
                    ("ForwardKinematicsQVA", 1650), ("JointJacobians", 1000), ("ContactFrameJacobians", 1690),
                    ("EveryFrameJacobian", 5000), ("FrameJdotV", 400), ("CoMAndJacobian", 1770), ("TreeFactor", 1950),
                    ("TreeSolve", 730))


def write_fake_cosim_bench(res):
    """bench/dmc_bench_cosim's JSON (both paths of both scenarios, the per-stage counters, its context) and
    machine.py's output."""
    stages = ["other", "firmware", "bus+sensors", "whole-body", "kinematics", "contact", "forces", "fwd dynamics",
              "armature", "integrator", "truth+metrics", "log"]
    cosim = []
    for scenario, path, us in (("sitting", "analytic", 90.0), ("sitting", "mesh", 480.0), ("sitting_torque", "analytic", 95.0),
                               ("sitting_torque", "mesh", 500.0)):
        counters = {"sim_s_per_step": 0.0005, "real_time_factor": 500.0 / us,
                    "allocations_per_step": 0.0 if path == "analytic" else 1000.0}
        counters.update({"us_" + st: us / len(stages) for st in stages})
        cosim += bench_entries("CosimStep/%s/%s/min_time:2.000" % (scenario, path), "us", us, counters)
    context = {"mhz_per_cpu": 2596, "load_avg": [0.6, 1.2, 1.7], "caches": [
        {"type": "Data", "level": 1, "size": 49152}, {"type": "Unified", "level": 2, "size": 1048576},
        {"type": "Unified", "level": 3, "size": 33554432}]}
    write_json(res + "/bench/cosim.json", {"context": context, "benchmarks": cosim})
    write_json(res + "/bench/machine.json", {"format": 1, "cpu": "AMD EPYC (family 26, model 2)", "logical_cpus": 2})


def write_fake_results(res):
    """Every source summarize.py reads, in its writer's format, with figures that meet every target."""
    write_json(res + "/sitting/summary.json", cosim_run())
    write_json(res + "/sitting_torque/summary.json", cosim_run({"estimation": {"thigh_fz_rms_N": 15.0},
                                                                "zmp": {"tracking_rms_m": 0.003}, "online": ONLINE}))
    write_json(res + "/sitting_push/summary.json", cosim_run({"estimation": {"thigh_fz_rms_N": 22.0},
                                                              "zmp": {"tracking_rms_m": 0.006}, "online": ONLINE}))
    write_json(res + "/sitting_push/push.json", {"pushes": [
        {"start_s": 2.5, "impulse_Ns": 12.0, "settling_time_s": 0.16, "settling_band_m": 0.005},
        {"start_s": 8.5, "impulse_Ns": 16.0, "settling_time_s": 0.25, "settling_band_m": 0.0062}]})
    write_json(res + "/push_sweep/sweep.json", {"push_duration_s": 0.2, "max_impulse_Ns": 51.9, "trials": [
        {"impulse_Ns": 5.0, "survived": True, "online_must_be_zero": 0}, {"impulse_Ns": 80.0, "survived": False, "online_must_be_zero": 7},
        {"impulse_Ns": 53.1, "survived": False, "online_must_be_zero": 2}, {"impulse_Ns": 51.9, "survived": True, "online_must_be_zero": 0}]})
    write_json(res + "/impact/impact.json", impact_result([(11.8, 14.7), (14.0, 16.0), (16.0, 18.1), (15.4, 17.4), (23.3, 25.8)]))
    write_json(res + "/impact_front/impact.json", impact_result([(4.0, 5.0), (5.5, 6.0), (6.2, 7.0), (6.8, 7.9), (7.1, 8.0)]))
    for d in ("sideways", "sideways_planned"):
        cases = [case(*c) for c in CASES]
        write_json(res + "/%s/sideways.json" % d, {"cases": cases, "planned_m": 0.12, "achieved_m": cases[0]["achieved_m"],
                                                   "achieved_pct": cases[0]["achieved_pct"], "any_fall": False})
        write_json(res + "/%s/nominal/summary.json" % d, cosim_run())
        write_json(res + "/%s/nominal/replay.json" % d, {"page_bytes": 2400000, "write_s": 0.9, "frames": 1101})
    plan = res + "/plan/sideways"
    write_json(plan + "/best.json", {
        "planning": "planning/sideways.yaml", "seed": 1,
        "stages": [{"algorithm": "esch", "evaluations": 176, "nlopt_result": 5}, {"algorithm": "sbplx", "evaluations": 48,
                                                                                   "nlopt_result": 5}],
        "evaluations": 224, "resumed_after": 0, "discarded_speculative": 7, "batches": 40, "search_wall_s": 1525.0,
        "workers": 2, "processes": 1, "variables": VARIABLES, "search_evaluation": terms(1.83),
        "verification": terms(2.1, dy=-0.113)})
    write_fake_robust_plan(res)
    records = [(TEMPLATE, list(terms(3.39).values()))] + \
              [([v * 1.01 for v in VARIABLES.values()], list(terms(5.0 + i, fall=1.0 if i < 4 else 0.0).values()))
               for i in range(223)]
    with open(plan + "/journal.txt", "w") as f:
        f.write(journal(records))
    with open(plan + "/planning.yaml", "w") as f:
        f.write("search:\n  seed: 1\n  stages:\n    - {algorithm: esch, evaluations: 176, population: 16}\n"
                "    - {algorithm: sbplx, evaluations: 48}\n")
    write_json(res + "/firmware/fw_cost.json", {
        "insn_per_joint_tick": {"current_torque_fc": 296.0, "current_torque": 294.0, "position": 294.0, "damp": 255.0,
                                "off": 180.0},
        "insn_worst_steady": 296.0, "insn_worst_steady_mode": "current_torque_fc", "insn_budget": 300, "insn_scenario_avg": 214.0,
        "flash_bytes": 4392, "flash_budget": 8192, "static_ram_bytes": 0, "state_bytes": 144, "config_bytes": 184,
        "ram_budget_per_joint": 256, "tick_stack_bytes": 64, "bit_exact": True, "bit_exact_lines": 32848,
        "profile": {"dmc_fw_tick": 120.5, "current_loop": 80.25, "dmc_fw_receive": 60.0, "crc16": 35.25}})
    for robot in ("dmc_jaxon", "jaxon_jvrc", "talos"):
        write_json(res + "/dynamics/%s.json" % robot, {"robot": "robots/%s/robot.yaml" % robot, "samples": 1000,
                                                       "max_rel_error": 3e-15, "max_rel_error_M": 1e-15, "max_rel_error_g": 2e-15,
                                                       "max_rel_error_id": 3e-15, "tolerance": 1e-9})
    dyn = []
    for model, nv, scale in (("dmc_jaxon", 39, 1.0), ("jaxon", 44, 1.2)):
        for family, ns in FAKE_DYNAMICS_NS:
            counters = {"nv": float(nv)} if family in ("RNEA", "CRBA") else {"frames": 10.0} if family == "ContactFrameJacobians" else {}
            dyn += bench_entries("%s/%s_nv%d" % (family, model, nv), "ns", ns * scale, counters)
    write_json(res + "/bench/dynamics.json", {"context": {}, "benchmarks": dyn})
    write_json(res + "/bench/online.json", {"context": {}, "benchmarks":
        bench_entries("BM_OnlineStep/min_time:2.000", "us", 21.5, {"p50_us": 21.0, "p99_us": 41.0, "state_us": 2.8, "estimation_us": 8.5,
                                                    "zmp_stabilizer_us": 5.1, "distribution_us": 4.0, "torque_us": 2.4,
                                                    "allocations_per_step": 0.0}) +
        bench_entries("BM_DistributionQp", "us", 3.6, {"variables": 12.0, "iterations": 3.0}) +
        bench_entries("BM_Estimation", "us", 6.8, {})})
    write_fake_cosim_bench(res)
    write_fake_contact(res)
    write_fake_integrators(res)
    write_fake_robustness(res)
    write_fake_detection(res)
    write_fake_robots(res)
    write_json(res + "/cosim/convergence.json", {"trajectory_max_pct": 2.9, "impulse_max_pct": 4.5, "sample_max_pct": 6.3})
    write_json(res + "/ci_wall_s.json", {"ci_wall_s": 1900.0})
    write_json(res + "/main_wall_s.json", {"main_wall_s": 2700.0})


def summarize(res):
    rc, out = run("summarize.py", res)
    assert rc == 0, out
    with open(os.path.join(res, "summary.json")) as f:
        return json.load(f)


def value(summary, key):
    return summary[key]["dmc"]


# --- the tests -------------------------------------------------------------------------------------------------

class SummarizeTest(unittest.TestCase):
    """summarize.py reads every source into flat keys; absent sources leave their keys null."""

    @classmethod
    def setUpClass(cls):
        cls.res = scratch("fake_results")
        write_fake_results(cls.res)
        cls.s = summarize(cls.res)

    def test_flat_entries_of_the_fixed_format(self):
        for k, e in self.s.items():
            self.assertEqual(set(e), {"dmc", "paper", "unit", "what"}, k)
            self.assertNotIsInstance(e["dmc"], (dict, list), k)
            self.assertTrue(e["what"], k)

    def test_every_target_met_on_the_fake_results(self):
        rc, out = run("check_targets.py", self.res)
        self.assertEqual(rc, 0, out)
        self.assertIn("all", out)

    def test_benchmarks_take_the_median_in_microseconds(self):
        self.assertAlmostEqual(value(self.s, "perf.dmc_jaxon.rnea_us"), 2.25)
        self.assertAlmostEqual(value(self.s, "perf.jaxon_jvrc.rnea_us"), 2.7)
        self.assertEqual(value(self.s, "perf.jaxon_jvrc.nv"), 44)
        self.assertEqual(value(self.s, "perf.dmc_jaxon.contact_frames"), 10)
        self.assertAlmostEqual(value(self.s, "online.step_p99_us"), 41.0)
        self.assertAlmostEqual(value(self.s, "online.qp_us"), 3.6)
        self.assertAlmostEqual(value(self.s, "cosim.real_time_factor"), 500.0 / 90.0)
        self.assertAlmostEqual(value(self.s, "cosim.speedup"), 480.0 / 90.0)
        self.assertAlmostEqual(value(self.s, "cosim.stage.sitting_torque.mesh.log"), 500.0 / 12)
        self.assertEqual(value(self.s, "online.allocations_per_step"), 0)

    def test_derived_figures(self):
        w = MASS * 9.81
        self.assertAlmostEqual(value(self.s, "estimation.static_thigh_fz_rms_pct_bw"), 100 * 15 / w)
        self.assertAlmostEqual(value(self.s, "estimation.sideways_landing_thigh_fz_rms_pct_bw"), 100 * 30 / w)
        self.assertAlmostEqual(value(self.s, "impact.side.reduction_min_pct"), 11.8)
        self.assertAlmostEqual(value(self.s, "impact.side.friction_comp_gain_min_pct"), 2.0)  # 15.4 -> 17.4 and 14 -> 16
        self.assertAlmostEqual(value(self.s, "impact.side.height.3.torque_peak_N"), 360 * (1 - 0.154))
        self.assertEqual(value(self.s, "impact.reduction_pct"), value(self.s, "impact.side.mean_reduction_pct"))
        self.assertEqual(value(self.s, "robots.talos.impact.torque.peak_N"), 300.0)  # robots.py's B, per robot
        self.assertEqual(value(self.s, "robots.talos.impact.reduction_pct"), 25.0)
        self.assertIsNone(value(self.s, "robots.dmc_jaxon.impact.sensor"))  # the reference: the main job's B
        self.assertEqual(value(self.s, "bench.machine.cpu"), "AMD EPYC (family 26, model 2)")
        self.assertEqual((value(self.s, "bench.machine.l2_kib"), value(self.s, "bench.machine.l3_mib")), (1024, 32))
        self.assertEqual(value(self.s, "bench.machine.load_avg_1min"), 0.6)  # as the co-simulation benchmark started
        self.assertEqual(value(self.s, "robots.talos.push.first_settling_s"), 0.2)  # A's first push
        self.assertEqual(value(self.s, "robots.talos.push.last_exit_s"), 0.3)  # the last push's, settled or not
        self.assertEqual(value(self.s, "robots.talos.push.last_observed_s"), 1.25)
        self.assertAlmostEqual(value(self.s, "contact.sitting_mesh_vs_fine_pct_bw"), 1.4)
        self.assertAlmostEqual(value(self.s, "contact.sitting_mesh_shift_pct_bw"), 0.05)
        self.assertAlmostEqual(value(self.s, "contact.sitting_centroid_mesh_diff_pct_bw"), 0.4)
        self.assertAlmostEqual(value(self.s, "contact.face_edge_mm.mesh"), 19.7)
        self.assertAlmostEqual(value(self.s, "contact.sitting_left_right_pct_bw.mesh_centroid"), 0.15)
        self.assertAlmostEqual(value(self.s, "contact.sitting_left_right_pct_bw.mesh"), 1.2)
        self.assertAlmostEqual(value(self.s, "push.max_impulse_resolution_Ns"), 53.1 - 51.9)
        self.assertEqual(value(self.s, "push_sweep.survived_online_must_be_zero_total"), 0)  # the failed pushes' 7 and 2 not counted
        self.assertAlmostEqual(value(self.s, "sideways.nominal.drift_x_abs_m"), 0.024)
        self.assertEqual(value(self.s, "sideways.other_cases_achieved_min_pct"), 69.0)
        self.assertIs(value(self.s, "sideways.any_fall"), False)
        self.assertEqual(value(self.s, "planner.candidates"), 224)
        self.assertEqual(value(self.s, "planner.robust.conditions"), 4)
        self.assertAlmostEqual(value(self.s, "planner.robust.search_wall_s"), 1700.0)
        self.assertAlmostEqual(value(self.s, "planner.robust.verify.achieved_m"), 0.11)
        self.assertEqual(value(self.s, "planner.candidates_fell"), 4)
        self.assertAlmostEqual(value(self.s, "planner.template_fitness"), 3.39)
        self.assertAlmostEqual(value(self.s, "planner.template.lift"), 0.02)
        self.assertEqual(value(self.s, "planner.stage.0.population"), 16)
        self.assertIsNone(value(self.s, "planner.stage.1.population"))
        self.assertAlmostEqual(value(self.s, "planner.verify.achieved_m"), 0.113)
        self.assertEqual(value(self.s, "firmware.insn_worst_steady_mode"), "current_torque_fc")
        self.assertEqual(list(k for k in self.s if k.startswith("firmware.profile.")),
                         ["firmware.profile." + k for k in ("dmc_fw_tick", "current_loop", "dmc_fw_receive", "crc16")])

    def test_absent_sources_leave_null(self):
        res = scratch("partial_results")
        write_fake_results(res)
        shutil.rmtree(res + "/bench")
        shutil.rmtree(res + "/impact_front")
        os.remove(res + "/sideways/sideways.json")
        s = summarize(res)
        self.assertEqual(set(self.s) - set(s), {k for k in self.s if k.startswith("impact.front.height.")})
        for k in ("online.step_p50_us", "perf.dmc_jaxon.rnea_us", "cosim.step_us", "impact.front.reduction_min_pct",
                  "sideways.nominal.achieved_pct", "sideways.any_fall", "estimation.sideways_landing_thigh_fz_rms_N"):
            self.assertIsNone(value(s, k), k)
        self.assertIsNotNone(value(s, "impact.side.reduction_min_pct"))
        rc, out = run("check_targets.py", res)
        self.assertEqual(rc, 1, out)
        self.assertIn("not measured", out)

    def test_a_missing_case_leaves_the_every_case_figures_unmeasured(self):
        res = scratch("four_cases")
        write_fake_results(res)
        p = res + "/sideways/sideways.json"
        d = edit_json(p, lambda d: d.update(cases=[c for c in d["cases"] if c["case"] != "friction+40"]))
        s = summarize(res)
        self.assertIsNone(value(s, "sideways.other_cases_achieved_min_pct"))
        self.assertIsNone(value(s, "sideways.any_fall"))
        self.assertIsNone(value(s, "sideways.online_must_be_zero_total"))  # four healthy cases are not five
        self.assertEqual(value(s, "sideways_planned.online_must_be_zero_total"), 0)
        d["cases"][2]["fell"] = True
        write_json(p, d)
        self.assertIs(value(summarize(res), "sideways.any_fall"), True)  # a fall is a fall, whatever is missing

    def test_an_online_refusal_anywhere_is_a_miss_named_by_its_run(self):
        res = scratch("online_refusal")
        write_fake_results(res)
        edit_json(res + "/sitting_push/summary.json", lambda d: d["online"].update(plan_refusals=2, must_be_zero_total=2))
        p = res + "/robots/robots.json"
        edit_json(p, lambda d: d["robots"][2]["impact"]["torque"].update(online_must_be_zero=1))
        edit_json(res + "/robustness/robustness.json", lambda d: d["summary"].update(online_unhealthy_runs=1))
        edit_json(res + "/sideways_planned/sideways.json", lambda d: d["cases"][4].update(online_must_be_zero=4))
        edit_json(res + "/impact_front/impact.json", lambda d: d.update(online_must_be_zero_total=1))
        edit_json(res + "/push_sweep/sweep.json", lambda d: d["trials"][3].update(online_must_be_zero=1))
        edit_json(res + "/detection/detection.json", lambda d: d["cases"][1].update(online_must_be_zero=5))
        s = summarize(res)
        self.assertEqual(value(s, "sitting_push.online_must_be_zero"), 2)
        self.assertEqual(value(s, "robots.talos.impact.torque.online_must_be_zero"), 1)
        self.assertIsNone(value(s, "robots.talos.sitting.online_must_be_zero"))  # POSITION: no online system
        rc, out = run("check_targets.py", res)
        self.assertEqual(rc, 1, out)
        self.assertEqual(value(s, "sideways_planned.online_must_be_zero_total"), 4)
        for key in ("sitting_push.online_must_be_zero", "robots.talos.impact.torque.online_must_be_zero",
                    "robustness.online_unhealthy_runs", "sideways_planned.online_must_be_zero_total",
                    "impact.front.online_must_be_zero_total", "push_sweep.survived_online_must_be_zero_total",
                    "detection.online_must_be_zero_total"):
            self.assertRegex(out, r"\| %s +\|.*MISS" % key.replace(".", r"\."))
        self.assertNotRegex(out, r"\| sitting_torque\.online_must_be_zero +\|.*MISS")

    def test_a_present_source_without_a_promised_field_is_an_error(self):
        res = scratch("broken_source")
        write_fake_results(res)
        edit_json(res + "/impact/impact.json", lambda d: d["heights"][2].pop("torque_peak_N"))
        rc, out = run("summarize.py", res)
        self.assertEqual(rc, 1, out)
        self.assertIn("impact.json", out)
        self.assertIn("heights.2.torque_peak_N", out)

    def test_readme_renders_the_fake_results(self):
        readme = os.path.join(WORK, "fake_README.md")
        shutil.copy(README, readme)
        rc, out = run("readme.py", os.path.join(self.res, "summary.json"), readme)
        self.assertEqual(rc, 0, out)
        with open(readme, encoding="utf-8") as f:
            text = f.read()
        for expected in ("| `dmc_fw_tick` | 120.5 | 41 % |", "CURRENT_TORQUE + friction comp.", "**296**",
                         "| 25.0 cm | 380 N |", "| 20.0 cm (nominal) | 360 N |", "3.0e-15",
                         "ESCH 176 evaluations (population 16) + Sbplx 48", "4 of the 224 candidates fell",
                         "(bisection to 1.2 N s)", "**0.16 / 0.25 s**", "held; 400 N → 300 N (−25 %)"):
            self.assertIn(expected, text)
        rc, out = run("readme.py", os.path.join(self.res, "summary.json"), readme, "--check")
        self.assertEqual(rc, 0, out)
        self.assertNotIn("**missed**", text)  # every fake figure meets its target

    def readme_with(self, name, figures):
        """The README rendered from the fake summary with these figures changed."""
        summary = os.path.join(WORK, name + "_summary.json")
        with open(os.path.join(self.res, "summary.json")) as f:
            d = json.load(f)
        for key, v in figures.items():
            self.assertIn(key, d, "the fake summary carries %s" % key)
            d[key]["dmc"] = v
        write_json(summary, d)
        readme = os.path.join(WORK, name + "_README.md")
        shutil.copy(README, readme)
        rc, out = run("readme.py", summary, readme)
        self.assertEqual(rc, 0, out)
        with open(readme, encoding="utf-8") as f:
            return f.read()

    def test_a_table_marks_a_figure_that_misses_its_target(self):
        # 4.996 prints as 5.00 beside "≥ 5×": the target column says it is missed (check_targets' rule).
        text = self.readme_with("missed", {"cosim.torque.speedup": 4.996})
        self.assertIn("/ **5.00×** | ≥ 5× — **missed** |", text)
        self.assertEqual(text.count("**missed**"), 1, "only the missed figure is marked")

    def test_every_kind_of_cell_marks_its_own_miss(self):
        # A bound among several in one cell (struct sizes, the online step's p50/p99, push settling) and a
        # value whose bound sits in its row's label (the robots' table): each marks the one that misses.
        misses = {"firmware.config_bytes": 300, "online.step_p99_us": 150.0, "push.1.settling_time_s": 1.5,
                  "robots.dmc_jaxon.torque.thigh_fz_rms_pct_bw": 7.5}
        text = self.readme_with("missed_cells", misses)
        self.assertIn("/ ≤ 256 B — **missed** /", text)  # config, not state or static data
        self.assertIn("≤ 100 µs — **missed** |", text)  # p99, not p50
        self.assertIn("≤ 1 s / ≤ 1 s — **missed**", text)  # the second push, not the first
        self.assertIn("**7.5 %** — **missed** |", text)
        self.assertEqual(text.count("**missed**"), len(misses), "only the missed figures are marked")


class FeedbackSweepTest(unittest.TestCase):
    """feedback_sweep.py's per-variant figures from known rows (a failed run counts as a fall at 0 %)."""

    def test_a_variant_row_and_its_table_line(self):
        import feedback_sweep
        import robustness
        rows = [{"achieved_pct": p, "drift_x_m": dx, "tipped": t, "fell": False, "faults": 0}
                for p, dx, t in ((100.0, 0.01, False), (90.0, -0.03, True), (110.0, 0.02, False))]
        rows.append(dict(robustness.FAILED_RUN))
        v = feedback_sweep.variant_row("x", rows)
        self.assertEqual((v["median_pct"], v["worst_pct"], v["rocked"], v["falls"], v["faults"]), (95.0, 0.0, 1, 1, 1))
        self.assertAlmostEqual(v["drift_abs_median_m"], 0.02)  # over the runs that ran
        md = feedback_sweep.markdown({"first": 21, "draws": 4, "budget": "b.yaml", "variants": [v]})
        self.assertIn("Draws 21-24 of b.yaml", md)
        self.assertIn("| x | 95 % | 0 % | 2.0 cm | 1 | 1 |", md)


class DetectionTest(unittest.TestCase):
    """detection.py's touchdowns and phantom time on hand-made 10 ms logs."""

    def setUp(self):
        import detection
        self.d = detection
        self.t = [0.01 * i for i in range(100)]

    def test_a_touchdown_its_latency_and_the_plans_lag(self):
        fz = [0.0] * 60 + [100.0] * 40      # true load from 0.60 s
        det = [0.0] * 62 + [1.0] * 38       # detected at 0.62 s
        plan = [0.0] * 55 + [1.0] * 45      # the plan closed it at 0.55 s
        (t0, lat, lag), = self.d.touchdowns(self.t, fz, det, plan)
        self.assertAlmostEqual(t0, 0.60)
        self.assertAlmostEqual(lat, 0.02)
        self.assertAlmostEqual(lag, -0.05)  # since the first closed sample, not the last open one
        late = [0.0] * 70 + [1.0] * 30
        self.assertAlmostEqual(self.d.touchdowns(self.t, fz, det, late)[0][2], 0.10)
        self.assertIsNone(self.d.touchdowns(self.t, fz, [0.0] * 100, plan)[0][1])  # never detected
        self.assertEqual(self.d.touchdowns(self.t, [100.0] * 100, det, plan), [])  # never quiet: no touchdown

    def test_phantom_time_counts_only_long_unloaded_detections(self):
        fz = [0.0] * 100
        det = [0.0] * 60 + [1.0] * 5 + [0.0] * 15 + [1.0] * 1 + [0.0] * 19   # 50 ms and 10 ms detected
        est = [0.0] * 60 + [300.0] * 5 + [0.0] * 15 + [900.0] + [0.0] * 19
        total, top = self.d.phantom(self.t, fz, det, est)
        self.assertAlmostEqual(total, 0.04)  # from the first to the last sample of the 5-sample stretch
        self.assertEqual(top, 300.0)         # the 1-sample stretch is below PHANTOM_MIN_S


class ContactCheckTest(unittest.TestCase):
    """contact_check.py's figures from hand-made runs' contacts."""

    def test_twin_contacts_left_and_right(self):
        import contact_check
        contacts = {"rarm_palm": {"mesh_fz_N": 250.0}, "larm_palm": {"mesh_fz_N": 280.0},
                    "rleg_thigh_back": {"mesh_fz_N": 330.0}, "lleg_thigh_back": {"mesh_fz_N": 300.0},
                    "rleg_sole": {"mesh_fz_N": 0.0}, "head": {"mesh_fz_N": 10.0}}
        self.assertAlmostEqual(contact_check.left_right(contacts, "mesh", 1000.0), 3.0)  # the palms' and the thighs' 30 N
        self.assertIsNone(contact_check.left_right({"head": {"mesh_fz_N": 1.0}}, "mesh", 1000.0))  # no twins


class PushSettlingTest(unittest.TestCase):
    """push.py's settling rule and band exits on a hand-made 500 Hz tracking error."""

    def series(self, out_until, length):
        """t from 0 (the push's end) over `length` s; the error 10 mm until out_until, 1 mm after it."""
        t = [i / 500.0 for i in range(int(length * 500))]
        return t, [0.010 if ti < out_until else 0.001 for ti in t]

    def test_a_return_well_before_the_end_settles_at_its_last_exit(self):
        import push
        t, err = self.series(0.3, 2.0)
        last, observed = push.band_exit(t, err, 0.0, 2.0)
        self.assertAlmostEqual(observed, 1.95)  # to 50 ms before the end: the smoothing's window
        self.assertTrue(0.3 <= last <= 0.3 + 0.05, last)  # the 50 ms average falls through 5 mm after the step
        self.assertEqual(push.settling_time(t, err, 0.0, 2.0), last)

    def test_a_return_inside_the_last_half_second_is_no_settling_but_keeps_its_exit(self):
        import push
        t, err = self.series(0.9, 1.3)
        last, observed = push.band_exit(t, err, 0.0, 1.3)
        self.assertAlmostEqual(observed, 1.25)
        self.assertTrue(0.9 <= last <= 0.95, last)
        self.assertIsNone(push.settling_time(t, err, 0.0, 1.3))  # 0.9 s is within 0.5 s of the window's end

    def test_never_out_settles_at_once_and_too_short_is_unseen(self):
        import push
        t, err = self.series(-1.0, 2.0)
        self.assertEqual(push.band_exit(t, err, 0.0, 2.0), (None, 1.95))
        self.assertEqual(push.settling_time(t, err, 0.0, 2.0), 0.0)
        self.assertIsNone(push.band_exit(t, err, 0.0, 0.06))  # 10 ms seen: fewer than 10 samples
        self.assertIsNone(push.settling_time(t, err, 0.0, 0.06))


class MachineTest(unittest.TestCase):
    """machine.py's CPU from /proc/cpuinfo's text."""

    def test_x86_model_with_its_generation_and_arm_hardware(self):
        import machine
        x86 = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\nmodel\t\t: 2\nmodel name\t: AMD EPYC\n\n" \
              "processor\t: 1\ncpu family\t: 26\nmodel\t\t: 2\nmodel name\t: AMD EPYC\n"
        self.assertEqual(machine.describe(x86), {"cpu": "AMD EPYC (family 26, model 2)", "logical_cpus": 2})
        arm = "processor\t: 0\nCPU part\t: 0xd0c\nHardware\t: BCM2711\n"
        self.assertEqual(machine.describe(arm), {"cpu": "BCM2711", "logical_cpus": 1})
        self.assertEqual(machine.describe(""), {"cpu": "unknown", "logical_cpus": None})


class RobotsTest(unittest.TestCase):
    """robots.py's robots file checks, push scaling and run figures."""

    def setUp(self):
        import robots
        self.r = robots
        self.dir = scratch("robots_" + self._testMethodName)

    def write(self, text):
        p = os.path.join(self.dir, "robots.yaml")
        with open(p, "w") as f:
            f.write(text)
        return p

    def test_the_committed_file_loads_and_a_mistake_names_the_key(self):
        ref, robots = self.r.load_robots(os.path.join(HERE, "robots.yaml"))
        self.assertIn(ref, [x["name"] for x in robots])
        for x in robots:  # C runs (its motion exists) or says why not, never both; B likewise but on the reference
            self.assertNotEqual(x["motion"] is None, "C" not in x["not_run"], x["name"])
            if x["name"] != ref:
                self.assertNotEqual(x["impact"] is None, "B" not in x["not_run"], x["name"])
        self.assertTrue(all(os.path.isabs(x["side_file"]) for x in robots))
        ok = "format: 1\nreference_robot: a\nrobots:\n  - {name: a, side_file: x.yaml, push: {link: L, point: [0, 0, 0]}}\n"
        self.assertEqual(self.r.load_robots(self.write(ok))[0], "a")
        for bad, part in [(ok.replace("push:", "colour: red, push:"), "colour"), (ok.replace("reference_robot: a", "reference_robot: b"), "reference_robot"),
                          (ok.replace("point: [0, 0, 0]", "point: [0, 0]"), "push"), (ok.replace("side_file: x.yaml, ", ""), "side_file"),
                          (ok + "  - {name: a, side_file: y.yaml, push: {link: L, point: [0, 0, 0]}}\n", "twice"),
                          (ok.replace("push:", "contacts: palm, push:"), "contacts"),
                          (ok.replace("push:", "sideways: {motion: no_such.yaml}, push:"), "no_such.yaml"),
                          (ok.replace("push:", "sideways: {file: m.yaml}, push:"), "sideways")]:
            with self.assertRaises(self.r.BadInput) as e:
                self.r.load_robots(self.write(bad))
            self.assertIn(part, str(e.exception))

    def test_a_robots_own_scene_for_c_is_a_list_of_edits(self):
        open(os.path.join(self.dir, "m.yaml"), "w").close()
        ok = ("format: 1\nreference_robot: a\nrobots:\n  - {name: a, side_file: x.yaml, push: {link: L, point: [0, 0, 0]},"
              " sideways: {motion: m.yaml, set: ['initial_posture=feet', 'scene.table.size=[1, 1, 0.02]']}}\n")
        robot = self.r.load_robots(self.write(ok))[1][0]
        self.assertEqual(robot["sideways_set"], ["initial_posture=feet", "scene.table.size=[1, 1, 0.02]"])
        for bad in ["set: feet", "set: ['feet']", "set: ['=1']", "set: ['robot=y.yaml']", "set: ['plan={}']",
                    "set: ['plan.keyframes=other.yaml']"]:
            with self.assertRaises(self.r.BadInput, msg=bad) as e:
                self.r.load_robots(self.write(ok.replace("set: ['initial_posture=feet', 'scene.table.size=[1, 1, 0.02]']", bad)))
            self.assertIn("sideways.set", str(e.exception))
        no_set = self.r.load_robots(self.write(ok.replace(", set: ['initial_posture=feet', 'scene.table.size=[1, 1, 0.02]']", "")))
        self.assertEqual(no_set[1][0]["sideways_set"], [])

    def test_a_robots_own_b_names_its_sensor_and_never_runs_on_the_reference(self):
        base = "format: 1\nreference_robot: a\nrobots:\n  - {name: a, side_file: x.yaml, push: {link: L, point: [0, 0, 0]}}\n"
        b = "  - {name: b, side_file: y.yaml, push: {link: L, point: [0, 0, 0]}, impact: IMPACT}\n"
        ok = base + b.replace("IMPACT", "{sensor: wrist, set: ['initial_joints={j: 1.0}']}")
        robot = self.r.load_robots(self.write(ok))[1][1]
        self.assertEqual(robot["impact"], {"sensor": "wrist", "set": ["initial_joints={j: 1.0}"]})
        self.assertEqual(self.r.load_robots(self.write(base + b.replace("IMPACT", "{sensor: wrist}")))[1][1]["impact"]["set"], [])
        for bad, part in [(base + b.replace("IMPACT", "{set: []}"), "needs sensor"), (base + b.replace("IMPACT", "{sensor: w, arm: x}"), "needs sensor"),
                          (base + b.replace("IMPACT", "{sensor: w, set: ['robot=z.yaml']}"), "impact.set"),
                          (base + b.replace("IMPACT", "{sensor: w, set: ['controller.mode=torque']}"), "would change what B compares"),
                          (base + b.replace("IMPACT", "{sensor: w, set: ['controller={mode: torque}']}"), "would change what B compares"),
                          (base + b.replace("IMPACT", "{sensor: w}, not_run: {B: why}"), "reason not to run B"),
                          (base.replace("}}\n", "}, impact: {sensor: w}}\n"), "reference robot")]:
            with self.assertRaises(self.r.BadInput, msg=bad) as e:
                self.r.load_robots(self.write(bad))
            self.assertIn(part, str(e.exception))

    def test_b_figures_take_the_struck_sensors_peak_and_the_reduction(self):
        s = {"fell": False, "firmware_faults": 0, "force_sensors": {"wrist": {"peak_fz_N": 1.0, "peak_force_N": 240.0}}}
        self.assertEqual(self.r.impact_figures(s, "wrist"), {"fell": False, "faults": 0, "peak_N": 240.0, "online_must_be_zero": None})
        s["online"] = dict(ONLINE, must_be_zero_total=3)  # an online run's refusals and fallbacks, summed by dmc-cosim
        self.assertEqual(self.r.impact_figures(s, "wrist")["online_must_be_zero"], 3)
        self.assertTrue(self.r.impact_figures({"failed": "boom"}, "wrist")["fell"])
        misnamed = self.r.impact_figures(s, "hand")  # held, but no peak: a failure, not a silent null
        self.assertIsNone(misnamed["peak_N"])
        self.assertIn("hand", misnamed["failed"])
        self.assertEqual(self.r.MODE_EDITS["compliance"][0], "controller.mode=compliance")  # impact.py's edits, flags gone
        row = self.r.impact_row({"compliance": {"peak_N": 400.0}, "torque": {"peak_N": 300.0}})
        self.assertAlmostEqual(row["reduction_pct"], 25.0)
        self.assertIsNone(self.r.impact_row({"compliance": {"peak_N": None}, "torque": {"peak_N": 300.0}})["reduction_pct"])

    def test_pushes_move_to_the_robots_link_and_scale_with_its_mass(self):
        pushes = self.r.scaled_pushes({"link": "chest", "point": [0.1, 0, 0.2]}, 0.5)
        with open(os.path.join(ROOT, "scenarios", "sitting_push.yaml")) as f:
            import yaml
            orig = yaml.safe_load(f)["disturbances"]
        self.assertEqual(len(pushes), len(orig))
        for p, o in zip(pushes, orig):
            self.assertEqual((p["link"], p["point"], p["start"], p["duration"]), ("chest", [0.1, 0, 0.2], o["start"], o["duration"]))
            self.assertEqual(p["force"], [0.5 * x for x in o["force"]])

    def test_figures_of_a_run_and_of_a_failed_one(self):
        summary = {"fell": False, "firmware_faults": 0, "faulted_joints": {}, "frames_rejected": 0,
                   "contacts": {"a": {"mean_fz_N": 600.0}, "b": {"mean_fz_N": 390.0}},
                   "estimation": {"thigh_fz_rms_N": 20.0}, "zmp": {"tracking_rms_m": 0.003},
                   "motion": {"torque_limited_fraction": 0.0, "hand_slip_m": 0.001}}
        f = self.r.figures(summary, 1000.0)
        self.assertAlmostEqual(f["fz_sum_error_pct"], -1.0)
        self.assertAlmostEqual(f["fz_sum_abs_error_pct"], 1.0)
        self.assertAlmostEqual(f["thigh_fz_rms_pct_bw"], 2.0)
        self.assertNotIn("achieved_pct", f)  # a static plan has no distance
        summary["plan"] = {"planned_root_dy_m": -0.12, "achieved_root_dy_m": -0.09, "achieved_root_dx_m": 0.02}
        f = self.r.figures(summary, 1000.0)
        self.assertAlmostEqual(f["achieved_pct"], 75.0)  # rightward (-y) counts positive
        self.assertAlmostEqual(f["drift_x_m"], 0.02)
        failed = self.r.figures({"failed": "boom"}, 1000.0)
        self.assertTrue(failed["fell"])  # a run that did not finish counts as a fall
        self.assertIsNone(failed["faults"])


class TargetsTest(unittest.TestCase):
    """check_targets.py on the committed snapshot, and on copies of it with a figure or a target broken."""

    def setUp(self):
        self.dir = scratch("targets_" + self._testMethodName)
        with open(SNAPSHOT) as f:
            self.snapshot = json.load(f)
        with open(TARGETS) as f:
            self.targets_text = f.read()

    def check(self, summary=None, targets_text=None):
        """Runs check_targets.py on (a copy of) the snapshot and targets; (exit status, output, targets.json)."""
        path = os.path.join(self.dir, "summary.json")
        write_json(path, self.snapshot if summary is None else summary)
        targets = TARGETS
        if targets_text is not None:
            targets = os.path.join(self.dir, "targets.yaml")
            with open(targets, "w") as f:
                f.write(targets_text)
        rc, out = run("check_targets.py", self.dir, "--targets", targets)
        result = None
        if rc in (0, 1):
            with open(os.path.join(self.dir, "targets.json")) as f:
                result = json.load(f)
            self.assertTrue(os.path.getsize(os.path.join(self.dir, "targets.md")) > 0)
        return rc, out, result

    def expected_misses(self, summary):
        """The misses, worked out here independently of check_targets.py's evaluation."""
        ops = {"<=": lambda a, b: a <= b, ">=": lambda a, b: a >= b, "<": lambda a, b: a < b, ">": lambda a, b: a > b,
               "==": lambda a, b: a == b}
        misses = []
        for t in check_targets.load_targets(TARGETS):
            v = summary.get(t["key"], {}).get("dmc")
            if t["comparison"] in ("true", "false"):
                ok = v is (t["comparison"] == "true")
            else:
                ok = isinstance(v, (int, float)) and not isinstance(v, bool) and ops[t["comparison"]](v, t["bound"])
            if not ok:
                misses.append(t["key"])
        return misses

    def test_snapshot_as_it_is(self):
        rc, out, result = self.check()
        misses = self.expected_misses(self.snapshot)
        self.assertEqual(result["misses"], misses, out)
        self.assertEqual(rc, 1 if misses else 0, out)
        for key in misses:
            self.assertRegex(out, r"\| %s +\|.*MISS" % key.replace(".", r"\."))

    def test_met_targets_pass(self):
        summary = copy.deepcopy(self.snapshot)
        met = {"firmware.insn_worst_steady": 294, "firmware.bit_exact": True, "sideways.any_fall": False}
        for k, v in met.items():
            summary[k]["dmc"] = v
        rc, out, result = self.check(summary)
        rows = {r["key"]: r for r in result["targets"]}
        for k in met:
            self.assertTrue(rows[k]["passed"], out)
            self.assertRegex(out, r"\| %s +\|[^\n]*\| pass" % k.replace(".", r"\."))

    def test_instruction_budget_below_the_measured_count_is_a_miss(self):
        measured = self.snapshot["firmware.insn_worst_steady"]["dmc"]
        self.assertIsNotNone(measured)
        bound = 250 if measured > 250 else measured // 2  # the example, or below whatever was measured
        text = self.targets_text.replace("    comparison: \"<=\"\n    bound: 300\n", "    comparison: \"<=\"\n    bound: %d\n" % bound)
        self.assertNotEqual(text, self.targets_text)
        rc, out, result = self.check(targets_text=text)
        self.assertEqual(rc, 1, out)
        self.assertIn("firmware.insn_worst_steady", result["misses"])
        self.assertRegex(out, r"\| firmware\.insn_worst_steady +\| ≤ %d instructions +\| %s instructions +\| MISS"
                         % (bound, check_targets.number(measured)))
        # ... and nothing else changed: the other misses are the snapshot's own.
        self.assertEqual(set(result["misses"]) - {"firmware.insn_worst_steady"}, set(self.expected_misses(self.snapshot)))

    def test_mean_reduction_bound_above_the_measured_mean_is_a_miss(self):
        measured = self.snapshot["impact.side.mean_reduction_pct"]["dmc"]
        self.assertIsNotNone(measured)
        old = "  - key: impact.side.mean_reduction_pct\n"
        i = self.targets_text.index(old)
        j = self.targets_text.index("    bound: 14\n", i)
        text = self.targets_text[:j] + "    bound: %r\n" % (measured + 0.1) + self.targets_text[j + len("    bound: 14\n"):]
        rc, out, result = self.check(targets_text=text)
        self.assertEqual(rc, 1, out)
        self.assertIn("impact.side.mean_reduction_pct", result["misses"])
        self.assertNotIn("impact.side.mean_reduction_pct", self.expected_misses(self.snapshot))
        # The same bound exactly at the measured mean passes (>= is inclusive).
        text = self.targets_text[:j] + "    bound: %r\n" % measured + self.targets_text[j + len("    bound: 14\n"):]
        rc, out, result = self.check(targets_text=text)
        self.assertNotIn("impact.side.mean_reduction_pct", result["misses"])

    def test_missing_or_null_figure_is_a_miss_never_a_pass(self):
        summary = copy.deepcopy(self.snapshot)
        summary["firmware.flash_bytes"]["dmc"] = None
        del summary["push.max_impulse_Ns"]
        rc, out, result = self.check(summary)
        self.assertEqual(rc, 1, out)
        rows = {r["key"]: r for r in result["targets"]}
        self.assertFalse(rows["firmware.flash_bytes"]["passed"])
        self.assertEqual(rows["firmware.flash_bytes"]["note"], "not measured")
        self.assertFalse(rows["push.max_impulse_Ns"]["passed"])
        self.assertIn("not measured", rows["push.max_impulse_Ns"]["note"])
        self.assertRegex(out, r"\| firmware\.flash_bytes +\|.*MISS \(not measured\)")

    def test_wrong_types_are_misses(self):
        summary = copy.deepcopy(self.snapshot)
        summary["firmware.bit_exact"]["dmc"] = 1          # a number where a boolean is bounded
        summary["sideways.any_fall"]["dmc"] = "no"        # a string
        summary["firmware.static_ram_bytes"]["dmc"] = False  # a boolean where a number is bounded (False == 0!)
        rc, out, result = self.check(summary)
        self.assertEqual(rc, 1, out)
        rows = {r["key"]: r for r in result["targets"]}
        self.assertEqual(rows["firmware.bit_exact"]["note"], "not a boolean")
        self.assertEqual(rows["sideways.any_fall"]["note"], "not a boolean")
        self.assertEqual(rows["firmware.static_ram_bytes"]["note"], "not a number")

    def bad(self, text, *expected):
        rc, out, _ = self.check(targets_text=text)
        self.assertEqual(rc, 2, out)
        self.assertIn("targets.yaml", out)
        for e in expected:
            self.assertIn(e, out)

    def test_bad_targets_files_exit_2_naming_the_entry(self):
        t = self.targets_text
        self.bad(t.replace('comparison: "<="\n    bound: 8192', 'comparison: "=<"\n    bound: 8192', 1),
                 "firmware.flash_bytes", "unknown comparison")
        self.bad(t.replace("    unit: B\n", "", 1), "firmware.flash_bytes", "missing field 'unit'")
        self.bad(t.replace("  - key: firmware.flash_bytes\n    what:", "  - key: firmware.flash_bytes\n    wat:", 1),
                 "firmware.flash_bytes", "missing field 'what'")
        self.bad(t + "extras: 1\n", "unknown top-level key 'extras'")
        self.bad(t.replace("    bound: 1.0e-9\n", "    bound: 1e-9\n", 1), "dynamics.dmc_jaxon.max_rel_error", "not a finite number")
        self.bad(t.replace("    comparison: true\n", "    comparison: true\n    bound: 1\n", 1), "firmware.bit_exact",
                 "unknown field 'bound'")
        self.bad(t + "  - key: ci.wall_s\n    what: again\n    comparison: \"<=\"\n    bound: 1\n    unit: s\n",
                 "ci.wall_s", "twice")
        self.bad("targets: [\n", "not valid YAML")

    def test_bad_summary_exits_2(self):
        path = os.path.join(self.dir, "summary.json")
        with open(path, "w") as f:
            f.write("{\"firmware.flash_bytes\": 4392}")
        rc, out = run("check_targets.py", self.dir)
        self.assertEqual(rc, 2, out)
        self.assertIn("firmware.flash_bytes", out)
        rc, out = run("check_targets.py", os.path.join(self.dir, "nowhere"))
        self.assertEqual(rc, 2, out)
        self.assertIn("summary.json", out)


class ReadmeTest(unittest.TestCase):
    """README.md states exactly the figures of the committed snapshot (docs/measured/summary.json)."""

    def setUp(self):
        self.dir = scratch("readme_" + self._testMethodName)
        with open(README, encoding="utf-8") as f:
            self.text = f.read()

    def check_copy(self, text, summary=SNAPSHOT):
        path = os.path.join(self.dir, "README.md")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return run("readme.py", summary, path, "--check")

    def test_readme_matches_the_snapshot(self):
        rc, out = run("readme.py", SNAPSHOT, README, "--check")
        self.assertEqual(rc, 0, out)

    def test_a_changed_figure_in_a_table_fails(self):
        lines = self.text.split("\n")
        n = next(i for i, l in enumerate(lines) if l.startswith("| dmc_jaxon, nv = "))  # the Performance table
        cells = lines[n].split(" | ")
        digit = re.search(r"\d", cells[1])
        self.assertIsNotNone(digit, "the snapshot has no RNEA time for dmc_jaxon: " + lines[n])
        cells[1] = cells[1][:digit.start()] + str((int(digit.group()) + 1) % 10) + cells[1][digit.end():]
        lines[n] = " | ".join(cells)
        rc, out = self.check_copy("\n".join(lines))
        self.assertEqual(rc, 1, out)
        self.assertIn("-" + lines[n], out)  # the diff shows the changed line

    def test_a_changed_figure_in_prose_fails(self):
        marker = "<!-- dmc:v push.max_impulse_Ns %.1f -->"
        self.assertIn(marker, self.text)
        i = self.text.index(marker) + len(marker)
        j = self.text.index("<!-- /dmc:v -->", i)
        rc, out = self.check_copy(self.text[:i] + "99.9" + self.text[j:])
        self.assertEqual(rc, 1, out)
        self.assertIn("99.9", out)

    def test_a_changed_snapshot_fails(self):
        with open(SNAPSHOT) as f:
            s = json.load(f)
        s["online.step_p99_us"]["dmc"] = 77.0
        path = os.path.join(self.dir, "summary.json")
        write_json(path, s)
        rc, out = self.check_copy(self.text, path)
        self.assertEqual(rc, 1, out)
        self.assertIn("77 µs", out)

    def test_broken_markers_are_errors(self):
        rc, out = self.check_copy(self.text.replace("<!-- dmc:end planner -->", "", 1))
        self.assertEqual(rc, 2, out)
        self.assertIn("dmc:begin", out)
        rc, out = self.check_copy(self.text.replace("<!-- dmc:v push.max_impulse_Ns", "<!-- dmc:v push.max_impulse_N", 1))
        self.assertEqual(rc, 2, out)
        self.assertIn("push.max_impulse_N", out)
        rc, out = self.check_copy(self.text.replace("<!-- dmc:begin cosim -->", "<!-- dmc:begin cosimm -->", 1)
                                  .replace("<!-- dmc:end cosim -->", "<!-- dmc:end cosimm -->", 1))
        self.assertEqual(rc, 2, out)
        self.assertIn("unknown block 'cosimm'", out)


CTEST_LISTS = os.path.join(ROOT, "tests", "CMakeLists.txt")


def ctest_selected_classes(text):
    """The TestCase classes the ctest entries of tests/CMakeLists.txt run: the arguments after `--work DIR` of
    every add_test that calls ${dmc_figures_test} (a `Class.test_method` argument selects its class)."""
    selected = set()
    for m in re.finditer(r"\$\{dmc_figures_test\}\s+--work\s+\S+([^)]*)\)", text):
        selected.update(arg.split(".")[0] for arg in m.group(1).split())
    return selected


def classes_without_ctest_entry():
    """This module's TestCase classes no ctest entry selects: they would never run in the build's tests."""
    with open(CTEST_LISTS, encoding="utf-8") as f:
        selected = ctest_selected_classes(f.read())
    mine = [n for n, c in globals().items()
            if isinstance(c, type) and issubclass(c, unittest.TestCase) and c.__module__ == __name__]
    return sorted(set(mine) - selected)


class CtestCoverageTest(unittest.TestCase):
    """The parser main() uses to require that ctest runs every class, on hand-made CMake text."""

    def test_selected_classes_and_negative_control(self):
        text = ("add_test(NAME a COMMAND ${dmc_figures_test} --work ${X}/a TargetsTest)\n"
                "add_test(NAME b\n  COMMAND ${dmc_figures_test} --work ${X}/b SummarizeTest DetectionTest.test_x)\n"
                "add_test(NAME c COMMAND ${other} --work ${X}/c ReadmeTest)\n")
        self.assertEqual(ctest_selected_classes(text), {"TargetsTest", "SummarizeTest", "DetectionTest"})
        self.assertEqual(classes_without_ctest_entry(), [])  # every class of this file runs in ctest


def main():
    global WORK
    argv = sys.argv[1:]
    if "--work" not in argv or argv.index("--work") + 1 >= len(argv):
        sys.exit("usage: test_targets.py --work DIR [unittest arguments]")
    k = argv.index("--work")
    WORK = os.path.abspath(argv[k + 1])
    del argv[k:k + 2]
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    orphans = classes_without_ctest_entry()
    if orphans:  # a class no ctest entry selects passes nothing, it just never runs
        sys.exit("test_targets.py: no ctest entry in %s runs %s; add it to an add_test there"
                 % (CTEST_LISTS, ", ".join(orphans)))
    result = unittest.main(argv=[sys.argv[0]] + argv, verbosity=2, exit=False).result
    if not result.testsRun:
        sys.exit("test_targets.py: no test ran (a misspelt test name?)")  # Python 3.11 calls that OK
    sys.exit(0 if result.wasSuccessful() else 1)


if __name__ == "__main__":
    main()
