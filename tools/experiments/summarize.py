#!/usr/bin/env python3
"""Collects every measured figure the README states into RESULTS/summary.json (and a readable
RESULTS/summary.md), each next to the paper's value where the paper has one.

summary.json is flat: {key: {"dmc": value, "paper": p, "unit": u, "what": "..."}}, value a number, a
boolean, a string or null; tables are flat keys too (`sideways.nominal.achieved_pct`,
`impact.side.height.2.torque_peak_N`). It is the one home of the figures: tools/experiments/targets.yaml
bounds them (check_targets.py) and tools/experiments/readme.py writes the README's measured tables from it.
A source file that is absent leaves its keys null, so a partial results folder still summarizes; a source
that is present but lacks a field its writer promises is an error naming the file and the field.

Usage: summarize.py RESULTS_DIR

Sources under RESULTS_DIR (each optional):
  sitting/, sitting_torque/, sitting_push/summary.json   dmc-cosim runs (robot, falls, estimation, ZMP)
  sitting_push/push.json, push_sweep/sweep.json          experiment A (push.py, push_sweep.py)
  impact/impact.json, impact_front/impact.json           experiment B, arm out to the side / forearm in front
  sideways/sideways.json, sideways_planned/sideways.json experiment C, hand-made motion / the planner's plan
  plan/sideways/{best.json,journal.txt,planning.yaml}    the planner's search (dmc-plan)
  plan/sideways_robust/best.json                         the same search with robust evaluation (dmc-plan --set robust=...)
  firmware/fw_cost.json                                  Cortex-M cost (firmware/target/check_target.sh)
  firmware/fuzz.json                                     the frame fuzzer's run (firmware/tests/run_fuzz.sh)
  dynamics/<robot>.json                                  dmc-model check-dynamics against Simbody
  bench/{dynamics,online,cosim}.json                     google-benchmark JSON (median of the repetitions)
  cosim/convergence.json                                 the co-simulation against an all-40 kHz run
  contact/contact.json                                   analytic vs mesh contact on the same scenes (contact_check.py)
  integrators/integrators.json                           the integrators against a quarter step on C and B (integrator_check.py)
  robustness/robustness.json                             A and C under the error budget (robustness.py)
  detection/detection.json                               C with the contact detection on (detection.py)
  robots/robots.json                                     the sitting runs and A on every robot (robots.py)
  ci_wall_s.json                                         the clean-clone CI wall time (scripts/ci_time.sh)
  main_wall_s.json                                       the main job's wall time (scripts/main.sh)
  sideways/nominal/{replay,summary}.json                 the replay page of C's 22 s run (dmc-cosim)
"""
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from runlog import sum_or_none  # noqa: E402
from sideways import CASES as SIDEWAYS_CASES  # noqa: E402  (C's conditions, in Table I's order)

G = 9.81  # m/s^2: the README states estimation errors in % of the body weight, mass_kg * G
ROBOTS = {"dmc_jaxon": "dmc_jaxon", "jaxon_jvrc": "jaxon"}  # summary name -> bench_dynamics' model name
DYNAMICS_ROBOTS = list(ROBOTS) + ["talos"]  # dmc-model check-dynamics runs on every robot description
FIRMWARE_MODES = ["current_torque_fc", "current_torque", "position_fc", "position", "damp", "off"]


def fail(msg):
    sys.exit("summarize.py: error: " + msg)


class Summary:
    """The flat summary, in the order the keys were put."""

    def __init__(self):
        self.rows = {}

    def put(self, key, value, unit, what, paper=None):
        if key in self.rows:
            fail("key %s is written twice (a bug in summarize.py)" % key)
        if isinstance(value, float) and not math.isfinite(value):
            value = None  # JSON has no NaN; a non-finite figure was not measured
        self.rows[key] = {"dmc": value, "paper": paper, "unit": unit, "what": what}

    def value(self, key):
        return self.rows[key]["dmc"]


class Source:
    """One JSON results file. Absent: every field is None. Present: a missing field is an error."""

    def __init__(self, res, rel):
        self.path = os.path.join(res, rel)
        try:
            with open(self.path) as f:
                self.data = json.load(f)
        except FileNotFoundError:
            self.data = None
        except ValueError as e:
            fail("%s: not valid JSON (%s)" % (self.path, e))

    def __bool__(self):
        return self.data is not None

    def get(self, *path, optional=False):
        """The field at path (names and list indices); optional fields may be missing (then None)."""
        if self.data is None:
            return None
        node = self.data
        for part in path:
            ok = (isinstance(node, dict) and part in node) or \
                 (isinstance(node, list) and isinstance(part, int) and part < len(node))
            if not ok:
                if optional:
                    return None
                fail("%s: no field '%s'" % (self.path, ".".join(str(p) for p in path)))
            node = node[part]
        return node


def pct_of_weight(force_N, weight_N):
    return None if force_N is None or not weight_N else 100.0 * force_N / weight_N


def body_weight(run):
    """The robot's weight in N from a run's summary.json ("robot": {"mass_kg": ...}), None without it."""
    mass = run.get("robot", "mass_kg", optional=True)
    return None if mass is None else mass * G


def min_or_none(values):
    return min(values) if values and None not in values else None


# --- the runs and the robot -------------------------------------------------------------------------------

# The figure every online run reports (summary.json online.must_be_zero_total, sim/metrics.hpp OnlineHealth).
ONLINE_WHAT = ("the online layer's refused plan samples, held joint samples, skipped IMU samples, non-finite force "
               "readings, distribution fallbacks and replaced commands, summed")


def runs(s, res):
    found = [r for r in (Source(res, d + "/summary.json") for d in ("sitting_push", "sitting_torque", "sitting")) if r]
    robot = next((r for r in found if r.get("robot", optional=True)), None)
    s.put("robot.name", robot.get("robot", "name") if robot else None, "", "the robot of the runs")
    s.put("robot.mass_kg", robot.get("robot", "mass_kg") if robot else None, "kg",
          "its mass (the body weight behind every '%% of the body weight' is mass * %.2f m/s^2)" % G)
    what = {"sitting": "the default co-simulation (sitting, 33 joints in POSITION, firmware in the loop)",
            "sitting_torque": "sitting in CURRENT_TORQUE under the online system (sitting_torque.yaml)",
            "sitting_push": "experiment A's run, pushed twice (sitting_push.yaml)"}
    for name in ("sitting", "sitting_torque", "sitting_push"):
        run = Source(res, name + "/summary.json")
        s.put(name + ".duration_s", run.get("duration_s"), "s", what[name] + ": simulated time")
        s.put(name + ".fell", run.get("fell"), "", what[name] + ": the robot fell")
        s.put(name + ".frames_rejected", run.get("frames_rejected"), "", what[name] + ": frames the firmware rejected")
        s.put(name + ".firmware_faults", run.get("firmware_faults"), "", what[name] + ": firmware fault bits, all joints")
        if name != "sitting":  # the default run has no online system
            s.put(name + ".online_must_be_zero", run.get("online", "must_be_zero_total"), "", what[name] + ": " + ONLINE_WHAT)


# --- firmware, dynamics, benchmarks -------------------------------------------------------------------------

def firmware(s, res):
    fw = Source(res, "firmware/fw_cost.json")
    s.put("firmware.insn_worst_steady", fw.get("insn_worst_steady"), "instructions",
          "Cortex-M4 instructions per joint per tick, worst steady mode (tick + 500 Hz frame decoding, CRC, validation)")
    s.put("firmware.insn_worst_steady_mode", fw.get("insn_worst_steady_mode"), "", "that worst steady mode")
    modes = fw.get("insn_per_joint_tick") or {}
    for m in FIRMWARE_MODES + [m for m in modes if m not in FIRMWARE_MODES]:
        s.put("firmware.insn." + m, modes.get(m), "instructions", "instructions per joint per tick, steady " + m)
    s.put("firmware.insn_scenario_avg", fw.get("insn_scenario_avg"), "instructions",
          "instructions per joint per tick, randomized scenario average (tick code only)")
    s.put("firmware.flash_bytes", fw.get("flash_bytes"), "B", "controller flash (joint_controller.o + protocol.o text)")
    s.put("firmware.static_ram_bytes", fw.get("static_ram_bytes"), "B", "controller static data (.data + .bss)")
    s.put("firmware.state_bytes", fw.get("state_bytes"), "B", "RAM per joint (dmc_fw_state), on the target")
    s.put("firmware.config_bytes", fw.get("config_bytes"), "B", "configuration per joint (dmc_fw_config), on the target")
    s.put("firmware.tick_stack_bytes", fw.get("tick_stack_bytes"), "B", "dmc_fw_tick stack (gcc -fstack-usage)")
    s.put("firmware.bit_exact", fw.get("bit_exact"), "", "host, M3 and M4 outputs identical on the vector run")
    s.put("firmware.bit_exact_lines", fw.get("bit_exact_lines"), "lines", "output lines compared")
    for stage, n in (fw.get("profile") or {}).items():  # free names, largest first as insn_profile.py wrote them
        s.put("firmware.profile." + stage, n, "instructions", "worst steady mode, instructions per tick in " + stage)


def dynamics(s, res):
    for robot in DYNAMICS_ROBOTS:
        d = Source(res, "dynamics/%s.json" % robot)
        p = "dynamics.%s." % robot
        s.put(p + "samples", d.get("samples"), "", robot + ": random states compared with Simbody")
        s.put(p + "max_rel_error", d.get("max_rel_error"), "", robot + ": largest relative error of M, g and ID vs Simbody")
        for part, what in (("M", "mass matrix"), ("g", "gravity"), ("id", "inverse dynamics with external wrenches")):
            s.put(p + "max_rel_error_" + part, d.get("max_rel_error_" + part), "", robot + ": largest relative error, " + what)


class Bench:
    """A google-benchmark JSON file: each benchmark's median aggregate, or its only run without repetitions."""

    UNITS = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}

    def __init__(self, res, rel):
        src = Source(res, rel)
        self.path, self.runs = src.path, {}
        entries = src.get("benchmarks") or []
        for e in entries:
            if e.get("aggregate_name") == "median":
                self.runs[self.base_name(e.get("run_name", e["name"]))] = e
        for e in entries:
            if e.get("run_type", "iteration") == "iteration":
                self.runs.setdefault(self.base_name(e.get("run_name", e["name"])), e)

    @staticmethod
    def base_name(name):
        """The benchmark's name without google-benchmark's option suffixes (BM_X/min_time:2.000 -> BM_X)."""
        return re.sub(r"/(min_time|min_warmup_time|repeats|iterations|real_time|manual_time|threads):[^/]*", "", name)

    def group(self, names):
        """True when every benchmark is there, False when none is (not run); a partial group is an error."""
        have = [n in self.runs for n in names]
        if any(have) and not all(have):
            fail("%s: no benchmark %s" % (self.path, ", ".join(n for n, h in zip(names, have) if not h)))
        return all(have) and bool(names)

    def time_us(self, name):
        e = self.runs[name]
        return e["real_time"] * self.UNITS[e["time_unit"]]

    def counter(self, name, counter, optional=False):
        e = self.runs[name]
        if counter not in e and not optional:
            fail("%s: benchmark %s has no counter %s" % (self.path, name, counter))
        return e.get(counter)


PERF = [("rnea_us", "RNEA", "RNEA"), ("crba_us", "CRBA", "CRBA (mass matrix)"), ("gravity_us", "Gravity", "generalized gravity"),
        ("joint_jacobians_us", "JointJacobians", "all joint Jacobians"),
        ("contact_frame_jacobians_us", "ContactFrameJacobians", "joint Jacobians + every contact and sensor frame's Jacobian"),
        ("com_jacobian_us", "CoMAndJacobian", "centre of mass and its Jacobian"),
        ("fk_qva_us", "ForwardKinematicsQVA", "forward kinematics with q, v, a"),
        ("tree_factor_us", "TreeFactor", "tree factor of M + a rotor diagonal (the plant's armature step)"),
        ("tree_solve_us", "TreeSolve", "one solve with that factor")]


def bench_dynamics(s, res):
    b = Bench(res, "bench/dynamics.json")
    for robot, model in ROBOTS.items():
        names = {}
        for run_name in b.runs:  # "RNEA/dmc_jaxon_nv39": the model and its nv are in the name
            m = re.match(r"^(\w+)/(.+)_nv(\d+)$", run_name)
            if m and m.group(2) == model:
                names[m.group(1)] = run_name
        ok = b.group([names.get(family, "%s/%s_nv*" % (family, model)) for _, family, _ in PERF]) if names else False
        p = "perf.%s." % robot
        s.put(p + "nv", b.counter(names["RNEA"], "nv") if ok else None, "", robot + ": velocity dimension nv")
        for key, family, what in PERF:
            s.put(p + key, b.time_us(names[family]) if ok else None, "us", robot + ": " + what + " (median)")
        s.put(p + "contact_frames", b.counter(names["ContactFrameJacobians"], "frames") if ok else None, "",
              robot + ": contact and sensor frames in that Jacobian benchmark")


def bench_online(s, res):
    b = Bench(res, "bench/online.json")
    step, qp, est = "BM_OnlineStep", "BM_DistributionQp", "BM_Estimation"
    ok = b.group([step, qp, est])
    c = (lambda n, k, optional=False: b.counter(n, k, optional)) if ok else (lambda *a, **k: None)
    s.put("online.step_p50_us", c(step, "p50_us"), "us", "the whole 500 Hz OnlineSystem::step (dmc_jaxon, 2 sensed hands, "
          "2 estimated thighs): median step time")
    s.put("online.step_p99_us", c(step, "p99_us"), "us", "the same, 99th percentile step time")
    for key, what in (("state_us", "state estimate"), ("estimation_us", "contact-wrench estimation"),
                      ("zmp_stabilizer_us", "ZMP + stabilizer"), ("distribution_us", "wrench distribution"),
                      ("torque_us", "torque generation")):
        s.put("online." + key, c(step, key), "us", "the step's stage: " + what + " (mean per step)")
    s.put("online.allocations_per_step", c(step, "allocations_per_step", optional=True), "",
          "heap allocations per step (counted in the benchmark)")
    s.put("online.qp_us", b.time_us(qp) if ok else None, "us", "the distribution QP alone")
    s.put("online.qp_variables", c(qp, "variables"), "", "its variables")
    s.put("online.estimation_alone_us", b.time_us(est) if ok else None, "us", "the contact-wrench estimation alone")


STAGES = ["other", "firmware", "bus+sensors", "whole-body", "kinematics", "contact", "forces", "fwd dynamics",
          "armature", "integrator", "truth+metrics", "log"]  # sim/step_profile.hpp's stages, its order


def machine(s, res):
    """The machine of the timings: machine.py's CPU, and the co-simulation benchmark's own context (its clock,
    caches and the load average as it started)."""
    m, ctx = Source(res, "bench/machine.json"), Source(res, "bench/cosim.json").get("context", optional=True) or {}
    caches = {(c.get("type"), c.get("level")): c.get("size") for c in ctx.get("caches") or []}
    l2, l3 = caches.get(("Unified", 2)), caches.get(("Unified", 3))
    load = ctx.get("load_avg") or [None]
    s.put("bench.machine.cpu", m.get("cpu"), "", "the CPU of the timings (/proc/cpuinfo)")
    s.put("bench.machine.logical_cpus", m.get("logical_cpus"), "", "its logical CPUs")
    s.put("bench.machine.mhz", ctx.get("mhz_per_cpu"), "MHz", "its clock, as google-benchmark read it")
    s.put("bench.machine.l2_kib", l2 / 1024 if l2 else None, "KiB", "its L2 cache per core")
    s.put("bench.machine.l3_mib", l3 / 2 ** 20 if l3 else None, "MiB", "its L3 cache")
    s.put("bench.machine.load_avg_1min", load[0], "", "the 1-minute load average as the co-simulation benchmark started")


def cosim(s, res):
    b, ins = Bench(res, "bench/cosim.json"), Source(res, "bench/instructions.json")
    names = ["CosimStep/%s/%s" % (sc, c) for sc in ("sitting", "sitting_torque") for c in ("analytic", "mesh")]
    ok = b.group(names)
    for sc, label in (("sitting", "default sitting scenario"), ("sitting_torque", "torque-controlled sitting")):
        new, old = "CosimStep/%s/analytic" % sc, "CosimStep/%s/mesh" % sc
        key = "cosim" if sc == "sitting" else "cosim.torque"
        s.put(key + ".step_us", b.time_us(new) if ok else None, "us",
              "co-simulation wall time per 0.5 ms mechanical step, %s (bench/dmc_bench_cosim)" % label)
        s.put(key + ".real_time_factor", b.counter(new, "real_time_factor") if ok else None, "x",
              "simulated seconds per wall second, one core, %s" % label)
        s.put(key + ".mesh_step_us", b.time_us(old) if ok else None, "us",
              "the same on the previous path (mesh contact, armature per stage), measured in the same run")
        s.put(key + ".speedup", b.time_us(old) / b.time_us(new) if ok else None, "x",
              "previous path's step time over the analytic path's, same run, %s" % label)
        s.put(key + ".allocations_per_step", b.counter(new, "allocations_per_step") if ok else None, "",
              "heap allocations per mechanical step (the bench's timed steps), %s" % label)
        # Instructions per timed step under callgrind (step_instructions.py; absent: not measured).
        n_new, n_old = (ins.get("runs", "%s/%s" % (sc, c), "per_step") for c in ("analytic", "mesh"))
        s.put(key + ".insn_per_step", n_new, "", "instructions per mechanical step, callgrind, the bench's timed steps, %s" % label)
        s.put(key + ".mesh_insn_per_step", n_old, "", "the same on the previous path, %s" % label)
        s.put(key + ".insn_ratio", n_old / n_new if ins else None, "x",
              "previous path's instructions per step over the analytic path's, %s" % label)
        for c in ("analytic", "mesh"):
            for st in STAGES:
                name = "CosimStep/%s/%s" % (sc, c)
                s.put("cosim.stage.%s.%s.%s" % (sc, c, st), b.counter(name, "us_" + st) if ok else None, "us",
                      "per-stage wall time of one step: %s, %s, %s" % (sc, c, st))
    # The other integrators on the analytic path, the same run (optional: a bench from before session 15 has none).
    for path, what in (("ros2", "second-order Rosenbrock, two evaluations"), ("rk3", "Kutta's explicit third order, three")):
        for sc in ("sitting", "sitting_torque"):
            name = "CosimStep/%s/%s" % (sc, path)
            s.put("cosim.integrator.%s.%s_step_us" % (path, sc), b.time_us(name) if name in b.runs else None, "us",
                  "wall time per 0.5 ms step, %s, the defaults but the integrator: %s" % (sc, what))
    conv = Source(res, "cosim/convergence.json")
    s.put("cosim.trajectory_max_pct", conv.get("trajectory_max_pct"), "%",
          "against an all-40 kHz run: largest trajectory deviation, % of the signal's range")
    s.put("cosim.impulse_max_pct", conv.get("impulse_max_pct"), "%", "the same for 10 ms contact impulses")
    s.put("cosim.sample_max_pct", conv.get("sample_max_pct"), "%", "the same for single 2 ms samples")


# --- the experiments ----------------------------------------------------------------------------------------

def estimation(s, res):
    static, pushed = Source(res, "sitting_torque/summary.json"), Source(res, "sitting_push/summary.json")
    f_static = static.get("estimation", "thigh_fz_rms_N")
    f_push = pushed.get("estimation", "thigh_fz_rms_N")
    s.put("estimation.static_thigh_fz_rms_N", f_static, "N",
          "estimated vs true normal force at the thighs, RMS, sitting still (sitting_torque.yaml)")
    s.put("estimation.static_thigh_fz_rms_pct_bw", pct_of_weight(f_static, body_weight(static)), "% of the body weight",
          "the same in % of the body weight")
    s.put("estimation.thigh_fz_rms_N", f_push, "N", "A: estimated vs true normal force at the thighs, RMS from the first push on")
    s.put("estimation.push_thigh_fz_rms_pct_bw", pct_of_weight(f_push, body_weight(pushed)), "% of the body weight",
          "the same in % of the body weight")
    side = Source(res, "sideways/sideways.json")
    cases = range(len(side.get("cases") or []))
    f_land = next((side.get("cases", i, "landing_thigh_fz_rms_N", optional=True) for i in cases
                   if side.get("cases", i, "case") == "nominal"), None)
    s.put("estimation.sideways_landing_thigh_fz_rms_N", f_land, "N",
          "C (hand-made, planning friction): thigh normal force estimation error, RMS over the landing phases")
    s.put("estimation.sideways_landing_thigh_fz_rms_pct_bw",
          pct_of_weight(f_land, body_weight(Source(res, "sideways/nominal/summary.json"))), "% of the body weight",
          "the same in % of the body weight")
    s.put("zmp.static_tracking_rms_m", static.get("zmp", "tracking_rms_m"), "m", "measured vs modified ZMP, RMS, sitting still")
    s.put("zmp.tracking_rms_m", pushed.get("zmp", "tracking_rms_m"), "m", "A: measured vs modified ZMP, RMS from the first push on")


def push(s, res):
    pj = Source(res, "sitting_push/push.json")
    pushes = pj.get("pushes") or []
    first = pj.get("pushes", 0, "settling_time_s") if pushes else None
    s.put("push.settling_time_s", first, "s", "A: settling time of the measured ZMP after the first push (paper: about 4 s)",
          paper=4.0)
    for i in range(max(2, len(pushes))):  # the scenario pushes twice; a shortened run may hold fewer
        get = (lambda *f, **o: pj.get("pushes", i, *f, **o)) if i < len(pushes) else (lambda *f, **o: None)
        k = "push.%d." % i
        s.put(k + "impulse_Ns", get("impulse_Ns"), "N s", "A: push %d's impulse" % (i + 1))
        s.put(k + "settling_time_s", get("settling_time_s"), "s",
              "A: settling time of the measured ZMP after push %d (from its end)" % (i + 1), paper=4.0)
        s.put(k + "settling_band_m", get("settling_band_m", optional=True), "m",
              "A: the band that settling time is measured in")
    sweep = Source(res, "push_sweep/sweep.json")
    best = sweep.get("max_impulse_Ns")
    trials = range(len(sweep.get("trials") or []))
    failed = [sweep.get("trials", i, "impulse_Ns") for i in trials if not sweep.get("trials", i, "survived")]
    above = [x for x in failed if best is not None and x > best]
    s.put("push.max_impulse_Ns", best, "N s", "A: largest push impulse survived (0.2 s push on the chest; not in the paper)")
    s.put("push.max_impulse_resolution_Ns", min(above) - best if above else None, "N s",
          "A: the bisection's resolution (smallest failed impulse above it, minus it)")
    online = [sweep.get("trials", i, "online_must_be_zero") for i in trials if sweep.get("trials", i, "survived")]
    s.put("push_sweep.survived_online_must_be_zero_total", sum_or_none(online), "",
          "A's push sweep, the survived pushes: " + ONLINE_WHAT)


def impact(s, res, posture, rel, where):
    src = Source(res, rel)
    fields = ("release_angle_rad", "drop_height_m", "compliance_peak_N", "torque_peak_N", "reduction_pct", "torque_fc_peak_N",
              "reduction_with_friction_comp_pct")
    heights = [{f: src.get("heights", i, f) for f in fields} for i in range(len(src.get("heights") or []))]
    p = "impact.%s." % posture
    nominal_angle = src.get("nominal_release_angle_rad")
    nominal = next((h for h in heights if h["release_angle_rad"] == nominal_angle), None)
    s.put(p + "nominal_drop_m", nominal["drop_height_m"] if nominal else None, "m", "B, %s: the scenario's drop height" % where)
    for key, field, what, paper in (
            ("peak_compliance_N", "peak_compliance_N", "peak hand force, stiff joints + compliance control", 350.0),
            ("peak_torque_N", "peak_torque_N", "peak hand force, current-based torque control", 300.0),
            ("peak_torque_fc_N", "peak_torque_fc_N", "peak hand force, torque control + friction compensation", None),
            ("mean_reduction_pct", "mean_reduction_pct", "reduction of the peak by torque control, mean over the heights", 14.0),
            ("mean_reduction_with_friction_comp_pct", "mean_reduction_with_friction_comp_pct",
             "the same with the firmware's gear-friction compensation, mean", None)):
        unit = "N" if key.endswith("_N") else "%"
        s.put(p + key, src.get(field), unit, "B, %s: %s%s" % (where, what, " (nominal height)" if unit == "N" else ""),
              paper=paper if posture == "side" else None)
    s.put(p + "reduction_min_pct", min_or_none([h["reduction_pct"] for h in heights]) if heights else None, "%",
          "B, %s: smallest reduction by torque control over the heights (> 0: lower at every height)" % where)
    gains = [h["reduction_with_friction_comp_pct"] - h["reduction_pct"] for h in heights]
    s.put(p + "friction_comp_gain_min_pct", min_or_none(gains) if heights else None, "%",
          "B, %s: smallest extra reduction by friction compensation (> 0: better at every height)" % where)
    s.put(p + "any_fall", src.get("any_fall"), "", "B, %s: a fall in any run" % where)
    s.put(p + "online_must_be_zero_total", src.get("online_must_be_zero_total"), "",
          "B, %s, the torque-controlled runs at every height: %s" % (where, ONLINE_WHAT))
    for i, h in enumerate(heights):
        k = "%sheight.%d." % (p, i)
        s.put(k + "drop_m", h["drop_height_m"], "m", "B, %s: drop height %d" % (where, i + 1))
        for field, unit, what in (("compliance_peak_N", "N", "peak, compliance control"),
                                  ("torque_peak_N", "N", "peak, torque control"),
                                  ("reduction_pct", "%", "reduction by torque control"),
                                  ("torque_fc_peak_N", "N", "peak, torque control + friction compensation"),
                                  ("reduction_with_friction_comp_pct", "%", "reduction with friction compensation")):
            s.put(k + field, h[field], unit, "B, %s, height %d: %s" % (where, i + 1, what))


def sideways(s, res, run, rel, title):
    src = Source(res, rel)
    by_case = {}
    for i in range(len(src.get("cases") or [])):
        row = {f: src.get("cases", i, f) for f in ("case", "what", "planned_m", "achieved_m", "achieved_pct", "drift_x_m", "fell")}
        row["landing_thigh_fz_rms_N"] = src.get("cases", i, "landing_thigh_fz_rms_N", optional=True)
        row["online_must_be_zero"] = src.get("cases", i, "online_must_be_zero", optional=True)
        by_case[row["case"]] = row
    names = list(SIDEWAYS_CASES) + [c for c in by_case if c not in SIDEWAYS_CASES]
    for name in names:
        c = by_case.get(name, {})
        k = "%s.%s." % (run, name)
        label = c.get("what", SIDEWAYS_CASES[name][0] if name in SIDEWAYS_CASES else name)
        s.put(k + "case", label, "", "C, %s: the case's name" % title)
        for field, unit, what in (("planned_m", "m", "planned sideways distance"), ("achieved_m", "m", "achieved distance"),
                                  ("achieved_pct", "%", "achieved / planned"), ("drift_x_m", "m", "x drift (+ forward)"),
                                  ("fell", "", "the robot fell"),
                                  ("landing_thigh_fz_rms_N", "N", "thigh f_z estimation error, RMS over the landings"),
                                  ("online_must_be_zero", "", ONLINE_WHAT)):
            s.put(k + field, c.get(field), unit, "C, %s, %s: %s" % (title, label, what))
    nominal = by_case.get("nominal", {})
    drift = nominal.get("drift_x_m")
    s.put(run + ".nominal.drift_x_abs_m", abs(drift) if drift is not None else None, "m",
          "C, %s, planning friction: |x drift|" % title)
    # The bounds speak of every case: with one of the five missing they are not measured.
    others = [by_case.get(n, {}).get("achieved_pct") for n in SIDEWAYS_CASES if n != "nominal"]
    s.put(run + ".other_cases_achieved_min_pct", min_or_none(others), "%", "C, %s: worst achieved / planned off nominal" % title)
    s.put(run + ".other_cases_achieved_max_pct", max(others) if None not in others else None, "%",
          "C, %s: best achieved / planned off nominal" % title)
    # Over the five cases: with one missing (or run without the online system) it is not measured.
    online = [by_case.get(n, {}).get("online_must_be_zero") for n in SIDEWAYS_CASES]
    s.put(run + ".online_must_be_zero_total", sum_or_none(online), "",
          "C, %s, the five cases: %s" % (title, ONLINE_WHAT))
    fell = [by_case.get(n, {}).get("fell") for n in SIDEWAYS_CASES]
    s.put(run + ".any_fall", True if True in fell else (None if None in fell else False), "",
          "C, %s: any of the five cases fell" % title)


def read_journal(path, n, m):
    """dmc-plan's journal: [(x, values)] in request order, n variables and m terms a record (best.json's); a
    last line cut short is dropped as dmc-plan does."""
    try:
        with open(path) as f:
            text = f.read()
    except FileNotFoundError:
        return None
    records = []
    lines = text.split("\n")
    for i, line in enumerate(lines[1:-1], 2):  # line 1 is the header; the last piece has no newline
        try:
            x, v = line.split(";")
            rec = ([float.fromhex(t) for t in x.split()], [float.fromhex(t) for t in v.split()])
        except ValueError:
            fail("%s:%d: not a journal record" % (path, i))
        if len(rec[0]) != n or len(rec[1]) != m:
            fail("%s:%d: %d variables and %d terms, best.json has %d and %d" % (path, i, len(rec[0]), len(rec[1]), n, m))
        records.append(rec)
    return records


def planning_populations(path):
    """Each search stage's population from the planning file dmc-plan copied into its folder (not in best.json)."""
    import yaml
    try:
        with open(path) as f:
            doc = yaml.safe_load(f) or {}
    except FileNotFoundError:
        return []
    except yaml.YAMLError as e:
        fail("%s: not valid YAML (%s)" % (path, e))
    stages = doc.get("search", {}).get("stages", []) if isinstance(doc, dict) else []
    return [st.get("population") if isinstance(st, dict) else None for st in stages]


def robust_planner(s, res):
    """The same search with robust evaluation (the main job's second search: 4 perturbed plants, the worst)."""
    best = Source(res, "plan/sideways_robust/best.json")
    s.put("planner.robust.search_wall_s", best.get("search_wall_s"), "s",
          "robust planner: wall time of the search, each candidate under the robust conditions (issue 17: within 30 min)")
    s.put("planner.robust.conditions", best.get("robust", "conditions"), "", "robust planner: perturbed conditions per candidate")
    s.put("planner.robust.fitness", best.get("search_evaluation", "fitness"), "", "robust planner: the best candidate's fitness")
    neg = lambda x: None if x is None else -x  # noqa: E731
    s.put("planner.robust.verify.achieved_m", neg(best.get("verification", "dy_m", optional=True)), "m",
          "robust planner: the verification's achieved distance (nominal plant)")


def planner(s, res):
    robust_planner(s, res)
    d = "plan/sideways/"
    best = Source(res, d + "best.json")
    s.put("planner.search_wall_s", best.get("search_wall_s"), "s", "planner: wall time of the search (issue 7: within 30 min on 2 cores)")
    pops = planning_populations(os.path.join(res, d, "planning.yaml")) if best else []
    for i in range(len(best.get("stages") or [])):
        k = "planner.stage.%d." % i
        s.put(k + "algorithm", best.get("stages", i, "algorithm"), "", "planner: stage %d's NLopt method" % (i + 1))
        s.put(k + "evaluations", best.get("stages", i, "evaluations"), "", "planner: stage %d's evaluation budget" % (i + 1))
        s.put(k + "population", pops[i] if i < len(pops) else None, "", "planner: stage %d's population (planning file)" % (i + 1))
    for key, what in (("evaluations", "evaluations in the search"), ("discarded_speculative", "speculative evaluations discarded"),
                      ("batches", "evaluation batches"), ("workers", "worker threads"), ("processes", "processes (MPI ranks)")):
        s.put("planner." + key, best.get(key), "", "planner: " + what)
    s.put("planner.fitness", best.get("search_evaluation", "fitness"), "", "planner: the best candidate's fitness (search evaluation)")
    terms = list(best.get("search_evaluation") or {})  # the journal's values, in best.json's term order
    names = list(best.get("variables") or {})
    journal = read_journal(os.path.join(res, d, "journal.txt"), len(names), len(terms)) if best else None
    fall = terms.index("fall") if "fall" in terms else None
    s.put("planner.candidates", len(journal) if journal is not None else None, "", "planner: candidates in the journal")
    s.put("planner.candidates_fell", sum(1 for _, v in journal if v[fall] > 0) if journal is not None and fall is not None
          else None, "", "planner: candidates that fell or faulted")
    first = journal[0] if journal else None  # NLopt's first request is the initial point: the template's values
    s.put("planner.template_fitness", first[1][terms.index("fitness")] if first else None, "",
          "planner: fitness of the template (hand-made motion), the search's first evaluation")
    for name in names:
        s.put("planner.variables." + name, best.get("variables", name), "", "planner: the best candidate's " + name)
    for i, name in enumerate(names):
        s.put("planner.template." + name, first[0][i] if first else None, "", "planner: the template's " + name)
    verified = best.get("verification", optional=True) is not None  # absent after --no-verify
    term = lambda t: best.get("verification", t) if verified else None
    neg = lambda x: None if x is None else -x  # the shuffle goes to -y; distances are stated positive
    s.put("planner.verify.planned_m", neg(term("planned_dy_m")), "m", "planner: the verification's planned distance")
    s.put("planner.verify.achieved_m", neg(term("dy_m")), "m", "planner: the verification's achieved distance")
    s.put("planner.verify.drift_x_m", term("dx_m"), "m", "planner: the verification's x drift")
    s.put("planner.verify.fell", term("fall") > 0 if verified else None, "", "planner: the verification fell or faulted")
    planned = Source(res, "sideways_planned/sideways.json")
    s.put("planner.planned_m", planned.get("planned_m"), "m", "C on the planner's plan: planned sideways distance (issue 7: >= 10 cm)",
          paper=0.10)
    s.put("planner.achieved_m", planned.get("achieved_m"), "m", "C on the planner's plan, dmc-cosim at the planning friction")
    pct = 100.0 * planned.get("achieved_m") / planned.get("planned_m") if planned and planned.get("planned_m") else None
    s.put("planner.achieved_pct", pct, "%", "C on the planner's plan: achieved / planned (issue 7: >= 90 %)")


SNAPSHOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "measured", "summary.json")


def ci(s, res):
    """The clean-clone CI time is measured by scripts/ci_time.sh, not by the main job: without its file in
    RESULTS the committed snapshot's figure is carried over, and says so."""
    src = Source(res, "ci_wall_s.json")
    if src:
        s.put("ci.wall_s", src.get("ci_wall_s"), "s", "clean-clone CI wall time (scripts/ci_time.sh)")
    else:
        previous = None
        if os.path.exists(SNAPSHOT):
            with open(SNAPSHOT) as f:
                previous = json.load(f).get("ci.wall_s", {}).get("dmc")
        s.put("ci.wall_s", previous, "s", "clean-clone CI wall time, carried over from docs/measured/summary.json "
              "(scripts/ci_time.sh measures it; this main job did not)")
    s.put("main.wall_s", Source(res, "main_wall_s.json").get("main_wall_s"), "s",
          "the main job's wall time up to the summary (scripts/main.sh)")


def fuzz(s, res):
    f = Source(res, "firmware/fuzz.json")
    s.put("firmware.fuzz.seconds", f.get("seconds"), "s", "frame fuzzer (libFuzzer, ASan+UBSan): time per run")
    s.put("firmware.fuzz.executions", f.get("executions"), "", "frame fuzzer: inputs executed in that time")
    s.put("firmware.fuzz.seed_corpus", f.get("seed_corpus"), "", "frame fuzzer: checked-in seed inputs")
    s.put("firmware.fuzz.final_corpus", f.get("final_corpus"), "", "frame fuzzer: corpus size at the end of the run")


def contact(s, res):
    """The analytic contact against Simbody's mesh contact on the same scenes (contact_check.py)."""
    c = Source(res, "contact/contact.json")
    s.put("contact.sitting_diff_pct_bw", c.get("sitting", "mesh_max_diff_pct_bw"), "%",
          "sitting (POSITION): largest difference of a contact's mean f_z, analytic vs the scenarios' mesh (mesh_edge_length 0.01: 19.7 mm faces), % of body weight")
    s.put("contact.sitting_fine_mesh_diff_pct_bw", c.get("sitting", "mesh_fine_max_diff_pct_bw"), "%",
          "the same against the mesh of mesh_edge_length 0.005 (9.9 mm faces)")
    s.put("contact.sitting_mesh_vs_fine_pct_bw", c.get("sitting", "mesh_vs_fine_max_diff_pct_bw"), "%",
          "the same, the 20 mm mesh against the 10 mm mesh (the reference's own discretization)")
    for path, what in (("mesh", "the scenarios' mesh (mesh_edge_length 0.01)"), ("mesh_fine", "the fine mesh (0.005)")):
        e = c.get("sitting", "face_edge_m", path)
        s.put("contact.face_edge_mm.%s" % path, 1e3 * e if e is not None else None, "mm",
              "%s: its faces' edge along the table's longest side (Simbody's createBrickMesh)" % what)
    s.put("contact.sitting_centroid_mesh_diff_pct_bw", c.get("sitting", "mesh_centroid_max_diff_pct_bw"), "%",
          "the same against the 20 mm mesh with its quads split around their centres (mirror symmetric), not along "
          "Simbody's one diagonal")
    s.put("contact.sitting_mesh_shift_pct_bw", c.get("sitting", "mesh_shift_max_diff_pct_bw"), "%",
          "the same, the 20 mm mesh against itself with the table moved sideways by half a face (its grid's phase)")
    for path, what in (("analytic", "analytic contact"), ("mesh", "20 mm mesh"), ("mesh_fine", "10 mm mesh"),
                       ("mesh_centroid", "20 mm mesh split around the quads' centres")):
        s.put("contact.sitting_left_right_pct_bw.%s" % path, c.get("sitting", "left_right_pct_bw", path), "%",
              "sitting (a left-right symmetric scene): largest right-left difference of twin contacts' mean f_z, "
              "%% of body weight, %s" % what)
    s.put("contact.sitting_torque_diff_pct_bw", c.get("sitting_torque", "mesh_max_diff_pct_bw"), "%",
          "torque-controlled sitting: the same against the 20 mm mesh")
    s.put("contact.impact_peak_diff_pct", c.get("impact", "peak_diff_pct"), "%",
          "experiment B (torque control, nominal height): struck sensor's peak force, analytic vs mesh, % of the mesh's")
    s.put("contact.impact_peak_N", c.get("impact", "peak_force_N", "analytic"), "N", "that peak, analytic contact")
    s.put("contact.impact_peak_mesh_N", c.get("impact", "peak_force_N", "mesh"), "N", "that peak, mesh contact")
    for path, what in (("analytic", "analytic contact"), ("mesh", "20 mm mesh"), ("mesh_fine", "10 mm mesh")):
        s.put("contact.sideways.%s.achieved_pct" % path, c.get("sideways", path, "achieved_pct"), "%",
              "C's hand-made motion, nominal: distance achieved, %% of the plan, %s" % what)
        s.put("contact.sideways.%s.drift_x_m" % path, c.get("sideways", path, "drift_x_m"), "m",
              "C's hand-made motion, nominal: x drift, %s" % what)


INTEGRATOR_FIGURES = (("C.landing_thigh_fz_rms_N", "C_landing", "C's thighs' estimation error at landings (RMS)"),
                      ("C.zmp_tracking_rms_m", "C_zmp", "C's ZMP tracking (RMS)"),
                      ("C.achieved_dy_m", "C_distance", "C's distance"),
                      ("C.peak_contact_force_N", "C_peak", "C's largest true contact force"),
                      ("B.peak_contact_force_N", "B_peak", "B's largest true contact force"))


def integrators(s, res):
    """The plant's integrators against rk3 at a quarter step on C and B (integrator_check.py)."""
    c = Source(res, "integrators/integrators.json")
    for v in ("implicit_euler", "ros2", "rk3"):
        for path, key, what in INTEGRATOR_FIGURES:
            s.put("integrator.%s.%s_diff_pct" % (v, key), c.get("diff_pct_of_reference", v, path), "%",
                  "%s under %s at 0.5 ms: difference from rk3 at 0.125 ms, %% of it" % (what, v))
    for v in ("implicit_euler", "ros2", "rk3", "reference"):
        s.put("integrator.%s.C_landing_N" % v, c.get("C", v, "landing_thigh_fz_rms_N"), "N",
              "C's thighs' estimation error at landings (RMS), %s" % v)
        s.put("integrator.%s.C_peak_N" % v, c.get("C", v, "peak_contact_force_N"), "N", "C's largest true contact force, %s" % v)
        s.put("integrator.%s.B_peak_N" % v, c.get("B", v, "peak_contact_force_N"), "N", "B's largest true contact force, %s" % v)


def detection(s, res):
    """C with the contact detection on (detection.py): touchdown latency, phantom time, the motion."""
    d = Source(res, "detection/detection.json")
    s.put("detection.latency_max_ms", d.get("latency_max_ms"), "ms",
          "C with contact detection: the longest time from a contact's true load crossing 40 N to its detection, over every touchdown of three timing cases")
    s.put("detection.phantom_s_max", d.get("phantom_s_max"), "s",
          "C with contact detection: the most time a run had contacts detected while their true load stayed below 15 N (stretches >= 20 ms)")
    s.put("detection.phantom_fz_max_N", d.get("phantom_fz_max_N"), "N",
          "C with contact detection: the largest estimated f_z in those stretches")
    s.put("detection.achieved_min_pct", d.get("achieved_min_pct"), "%", "C with contact detection: the worst case's distance achieved / planned")
    s.put("detection.any_fall", d.get("any_fall"), "", "C with contact detection: a case fell")
    online = [d.get("cases", i, "online_must_be_zero") for i in range(len(d.get("cases") or []))]
    s.put("detection.online_must_be_zero_total", sum_or_none(online), "",
          "C with contact detection, every case: " + ONLINE_WHAT)
    for i, c in enumerate(d.get("cases") or []):
        k = "detection.case.%s." % c["case"]
        g = lambda f: d.get("cases", i, f)  # noqa: E731
        s.put(k + "what", g("what"), "", "the case")
        s.put(k + "touchdowns", g("touchdowns"), "", "touchdowns (true load above 40 N after >= 50 ms below 15 N)")
        s.put(k + "touchdowns_before_plan", g("touchdowns_before_plan"), "", "of them, before the plan had the contact closed")
        s.put(k + "latency_median_ms", g("latency_median_ms"), "ms", "median detection latency")
        s.put(k + "latency_max_ms", g("latency_max_ms"), "ms", "longest detection latency")
        s.put(k + "phantom_s", g("phantom_s"), "s", "time detected while unloaded")
        s.put(k + "achieved_pct", g("achieved_pct"), "%", "distance achieved / planned")
        s.put(k + "drift_x_m", g("drift_x_m"), "m", "x drift")


ROBOT_RUNS = [("sitting", "default sitting (POSITION)"), ("torque", "torque-controlled sitting"),
              ("push", "experiment A (pushes scaled to the weight)")]


def robot_run(s, k, fig, what):
    """One robot's run figures under k (robots.py's figures)."""
    s.put(k + "fell", fig.get("fell"), "", what + ": fell (or did not finish)")
    s.put(k + "faults", fig.get("faults"), "", what + ": firmware faults latched (bit mask)")
    s.put(k + "fz_sum_error_pct", fig.get("fz_sum_error_pct"), "%",
          what + ": planned contacts' summed mean true f_z minus the weight, % of the weight")
    s.put(k + "fz_sum_abs_error_pct", fig.get("fz_sum_abs_error_pct"), "%", what + ": the same, absolute")
    s.put(k + "thigh_fz_rms_pct_bw", fig.get("thigh_fz_rms_pct_bw"), "%", what + ": thighs' estimate vs truth, RMS, % of the weight")
    s.put(k + "zmp_tracking_rms_m", fig.get("zmp_tracking_rms_m"), "m", what + ": measured vs modified ZMP, RMS")
    s.put(k + "torque_limited_fraction", fig.get("torque_limited_fraction"), "", what + ": fraction of frames with a torque or current limit acting")
    s.put(k + "hand_slip_m", fig.get("hand_slip_m"), "m", what + ": largest sensed-contact slip")
    s.put(k + "online_must_be_zero", fig.get("online_must_be_zero"), "", what + ": " + ONLINE_WHAT + " (null: no online system)")


def robot_sideways(s, k, fig, name):
    """One robot's experiment C with its own motion file (robots.py); every key null when C is not run."""
    fig = fig or {}
    what = "%s, C (its own motion file, nominal plant)" % name
    s.put(k + "fell", fig.get("fell"), "", what + ": fell (or did not finish)")
    s.put(k + "faults", fig.get("faults"), "", what + ": firmware faults latched (bit mask)")
    s.put(k + "planned_m", fig.get("planned_m"), "m", what + ": planned rightward distance")
    s.put(k + "achieved_pct", fig.get("achieved_pct"), "%", what + ": achieved distance, % of the planned")
    s.put(k + "drift_x_m", fig.get("drift_x_m"), "m", what + ": the root's x drift")
    s.put(k + "thigh_fz_rms_pct_bw", fig.get("thigh_fz_rms_pct_bw"), "%", what + ": unsensed contacts' estimate vs truth, RMS, % of the weight")
    s.put(k + "online_must_be_zero", fig.get("online_must_be_zero"), "", what + ": " + ONLINE_WHAT)


def robot_impact(s, k, fig, name, reference):
    """One robot's experiment B at the nominal strike (robots.py); every key null when B is not run there
    (on the reference robot: the main job's experiment B stands for it)."""
    fig = fig or {}
    what = "%s, B (%s)" % (name, "null: the main job's experiment B" if reference else "its own arm posture, nominal strike")
    for mode in ("compliance", "torque"):
        m = fig.get(mode) or {}
        s.put(k + mode + ".fell", m.get("fell"), "", "%s, %s control: fell (or did not finish)" % (what, mode))
        s.put(k + mode + ".faults", m.get("faults"), "", "%s, %s control: firmware faults latched (bit mask)" % (what, mode))
        s.put(k + mode + ".peak_N", m.get("peak_N"), "N", "%s, %s control: the struck sensor's peak force (magnitude)" % (what, mode))
        s.put(k + mode + ".online_must_be_zero", m.get("online_must_be_zero"), "",
              "%s, %s control: %s (null: no online system)" % (what, mode, ONLINE_WHAT))
    s.put(k + "reduction_pct", fig.get("reduction_pct"), "%", what + ": torque control's peak below compliance control's, %")
    s.put(k + "sensor", fig.get("sensor"), "", what + ": the struck force sensor")


def robot_push_exits(s, k, settle, exits, name):
    """A's first settling, and the last push's last exit from the band (settled or not) and how long after
    that push the run goes on (null: no push or no log)."""
    last = exits[-1] if exits else None
    s.put(k + "first_settling_s", settle[0] if settle else None, "s",
          "%s, A: the first push's settling time (null: it did not settle)" % name)
    s.put(k + "last_exit_s", last["last_exit_s"] if last else None, "s",
          "%s, A: after the last push, when the smoothed measured ZMP last left the 5 mm band, settled or not" % name)
    s.put(k + "last_observed_s", last["observed_s"] if last else None, "s",
          "%s, A: how long after the last push the settling rule sees the run (to 50 ms before its end)" % name)


def robots(s, res):
    """The sitting runs, A, B and C on every robot (robots.py), keyed by robot."""
    r = Source(res, "robots/robots.json")
    for i, x in enumerate(r.get("robots") or []):
        base = "robots.%s." % x["name"]
        s.put(base + "mass_kg", r.get("robots", i, "mass_kg"), "kg", "total mass (the loader's)")
        s.put(base + "push_scale", r.get("robots", i, "push_scale"), "", "A's push forces, times the reference robot's")
        for run, what in ROBOT_RUNS:
            robot_run(s, base + run + ".", r.get("robots", i, run), "%s, %s" % (x["name"], what))
        settle = r.get("robots", i, "push", "settling_s")
        s.put(base + "push.settling_max_s", None if not settle or None in settle else max(settle), "s",
              "%s, A: the slowest push's settling time (measured ZMP within 5 mm of the modified one; null: one did not settle)" % x["name"])
        s.put(base + "push.settled_within_1s", r.get("robots", i, "push", "settled_within_1s"), "", "%s, A: every push settled within 1 s" % x["name"])
        robot_push_exits(s, base + "push.", settle, r.get("robots", i, "push", "band_exits", optional=True), x["name"])
        robot_sideways(s, base + "sideways.", r.get("robots", i, "sideways", optional=True), x["name"])
        robot_impact(s, base + "impact.", r.get("robots", i, "impact", optional=True), x["name"],
                     x["name"] == r.get("reference_robot"))
        for e in ("B", "C"):
            s.put(base + "not_run." + e, (x.get("not_run") or {}).get(e), "", "%s: why experiment %s is not run on it" % (x["name"], e))
    s.put("robots.skipped", ", ".join(r.get("skipped") or []) if r else None, "", "robots whose description is absent here")
    s.put("robots.reference", r.get("reference_robot"), "", "the robot the scenarios are written for (the main job's B and C run on it)")


def robustness(s, res):
    """A and C under the error budget (robustness.py): each entry alone and seeded draws of all of it."""
    r = Source(res, "robustness/robustness.json")
    g = lambda k: r.get("summary", k)  # noqa: E731
    n = g("draws")
    s.put("robustness.draws", n, "", "whole-budget draws (scenarios/fragments/error_budget.yaml)")
    s.put("robustness.C.median_pct", g("C_median_pct"), "%", "C hand-made, over the draws: median achieved / planned")
    s.put("robustness.C.worst_pct", g("C_worst_pct"), "%", "C hand-made, over the draws: worst achieved / planned")
    s.put("robustness.C.drift_abs_median_m", g("C_drift_abs_median_m"), "m", "C hand-made, over the draws: median |x drift|")
    s.put("robustness.C.falls", g("C_falls"), "", "C hand-made: draws that fell")
    s.put("robustness.C.faults", g("C_faults"), "", "C hand-made: draws with a firmware fault")
    s.put("robustness.C.single_min_pct", g("C_single_min_pct"), "%", "C hand-made: worst budget entry alone, achieved / planned")
    s.put("robustness.C.single_worst", g("C_single_worst"), "", "C hand-made: that entry")
    s.put("robustness.C.tipped", g("C_tipped"), "", "C hand-made: draws whose root pitched over 0.06 rad either way (forward over the hands, back onto the buttocks)")
    s.put("robustness.C.thigh_loaded_err_median_pct_bw", g("C_thigh_loaded_err_median_pct_bw"), "%",
          "C hand-made, thighs loaded (true sum > 2 % BW): median |error| of their summed f_z estimate, median over the draws, % BW")
    s.put("robustness.C.thigh_loaded_err_p90_pct_bw", g("C_thigh_loaded_err_p90_pct_bw"), "%",
          "C hand-made, thighs loaded: 90th percentile of that error, median over the draws, % BW")
    s.put("robustness.A.falls", g("A_falls"), "", "A: draws and single entries that fell")
    s.put("robustness.A.thigh_fz_rms_median_pct_bw", g("A_thigh_fz_rms_median_pct_bw"), "%",
          "A: thigh f_z estimation error RMS (whole run, pushes included), median over the draws, % of body weight")
    s.put("robustness.A.static_thigh_fz_rms_median_pct_bw", g("A_static_thigh_fz_rms_median_pct_bw"), "%",
          "A: thigh f_z estimation error RMS before the first push (static), median over the draws, % of body weight")
    s.put("robustness.A.unsettled", g("A_unsettled"), "",
          "A: draws and single entries with a push after which the measured ZMP was not back within 5 mm of the modified one within 1 s")
    s.put("robustness.A.settling_max_s", g("A_settling_max_s"), "s", "A: the slowest settling that did come, over draws and single entries")
    s.put("robustness.online_unhealthy_runs", g("online_unhealthy_runs"), "",
          "runs of C hand-made and A, draws and single entries, with a nonzero online must-be-zero sum (%s) or no summary" % ONLINE_WHAT)
    b = lambda k: r.get("baseline", k)  # noqa: E731
    s.put("robustness.baseline.C.median_pct", b("C_median_pct"), "%", "the same, C's open-loop baseline (no cycle feedback): median")
    s.put("robustness.baseline.C.worst_pct", b("C_worst_pct"), "%", "C's open-loop baseline: worst")
    s.put("robustness.baseline.C.drift_abs_median_m", b("C_drift_abs_median_m"), "m", "C's open-loop baseline: median |x drift|")
    s.put("robustness.baseline.C.falls", b("C_falls"), "", "C's open-loop baseline: draws that fell")
    s.put("robustness.baseline.C.single_min_pct", b("C_single_min_pct"), "%", "C's open-loop baseline: worst entry alone")
    s.put("robustness.baseline.C.tipped", b("C_tipped"), "", "C's open-loop baseline: draws whose root pitched over 0.06 rad")
    nominal = next((c.get("C_baseline") for c in (r.get("conditions") or []) if c["kind"] == "nominal"), None) or {}
    s.put("robustness.baseline.C.nominal_pct", nominal.get("achieved_pct"), "%", "C's open-loop baseline, nominal: achieved / planned")
    s.put("robustness.baseline.C.nominal_drift_x_m", nominal.get("drift_x_m"), "m", "C's open-loop baseline, nominal: x drift")
    for c in (r.get("conditions") or []):
        if c["kind"] in ("single", "nominal"):
            k = "robustness.C.single.%s." % c["name"]
            s.put(k + "case", c.get("what", c["name"]), "", "a budget entry alone (nominal: none)")
            for arm, key in (("C", ""), ("C_baseline", "baseline_")):
                if arm in c:
                    s.put(k + key + "achieved_pct", c[arm]["achieved_pct"], "%", "C hand-made (%s), %s: achieved / planned" % (arm, c["name"]))
                    s.put(k + key + "drift_x_m", c[arm]["drift_x_m"], "m", "C hand-made (%s), %s: x drift" % (arm, c["name"]))


def replay(s, res):
    """The replay page dmc-cosim writes beside C's nominal log (the longest run of the main job)."""
    page = Source(res, "sideways/nominal/replay.json")
    run = Source(res, "sideways/nominal/summary.json")
    b = page.get("page_bytes")
    s.put("replay.page_MB", b / 1e6 if b is not None else None, "MB",
          "replay.html of C's nominal run: size (three.js and the data inlined)")
    s.put("replay.write_s", page.get("write_s"), "s", "replay.html of C's nominal run: time to read the log and write it")
    s.put("replay.frames", page.get("frames"), "", "replay.html of C's nominal run: frames of replay data")
    s.put("replay.run_s", run.get("duration_s") if page else None, "s", "replay.html of C's nominal run: simulated time")


def collect(res):
    s = Summary()
    runs(s, res)
    firmware(s, res)
    fuzz(s, res)
    dynamics(s, res)
    bench_dynamics(s, res)
    bench_online(s, res)
    estimation(s, res)
    push(s, res)
    impact(s, res, "side", "impact/impact.json", "arm out to the side")
    s.put("impact.peak_compliance_N", s.value("impact.side.peak_compliance_N"), "N",
          "B: peak hand force, stiff joints + compliance control (nominal height; = impact.side)", paper=350.0)
    s.put("impact.peak_torque_N", s.value("impact.side.peak_torque_N"), "N",
          "B: peak hand force, current-based torque control (nominal height; = impact.side)", paper=300.0)
    s.put("impact.reduction_pct", s.value("impact.side.mean_reduction_pct"), "%",
          "B: reduction of the peak by torque control, mean over the release heights (= impact.side)", paper=14.0)
    s.put("impact.reduction_with_friction_comp_pct", s.value("impact.side.mean_reduction_with_friction_comp_pct"), "%",
          "B: the same with the firmware's gear-friction compensation (the paper's next step; = impact.side)")
    impact(s, res, "front", "impact_front/impact.json", "forearm level in front")
    side = Source(res, "sideways/sideways.json")
    s.put("sideways.planned_m", side.get("planned_m"), "m", "C: planned sideways distance (paper: 10 cm in simulation)", paper=0.10)
    s.put("sideways.achieved_m", side.get("achieved_m"), "m",
          "C: achieved distance at the planning friction (paper: 2.5 cm on the real robot)", paper=0.025)
    sideways(s, res, "sideways", "sideways/sideways.json", "hand-made motion")
    sideways(s, res, "sideways_planned", "sideways_planned/sideways.json", "the planner's plan")
    planner(s, res)
    machine(s, res)
    cosim(s, res)
    replay(s, res)
    contact(s, res)
    integrators(s, res)
    robustness(s, res)
    detection(s, res)
    robots(s, res)
    ci(s, res)
    return s


# --- output ---------------------------------------------------------------------------------------------------

def fmt(v):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return "%.4g" % v
    return str(v)


def markdown(s):
    rows = s.rows
    lines = ["# dmc results against the paper", "", "| key | what | paper | dmc | unit |", "|---|---|---|---|---|"]
    for k, r in rows.items():
        lines.append("| `%s` | %s | %s | %s | %s |" % (k, r["what"], fmt(r["paper"]),
                                                     "not run yet" if r["dmc"] is None else fmt(r["dmc"]), r["unit"]))
    for run, title in (("sideways", "C: moved distance per case (Table I), hand-made motion"),
                       ("sideways_planned", "C: moved distance per case, the planner's plan")):
        cases = [k[len(run) + 1:-len(".case")] for k in rows if k.startswith(run + ".") and k.endswith(".case")]
        if all(rows["%s.%s.achieved_m" % (run, c)]["dmc"] is None for c in cases):
            continue
        lines += ["", "## " + title, "", "| case | planned [m] | achieved [m] | achieved [%] | x drift [m] | fell |",
                  "|---|---|---|---|---|---|"]
        for c in cases:
            v = lambda f: rows["%s.%s.%s" % (run, c, f)]["dmc"]
            lines.append("| %s | %s | %s | %s | %s | %s |" % (v("case"), fmt(v("planned_m")), fmt(v("achieved_m")),
                                                          fmt(v("achieved_pct")), fmt(v("drift_x_m")), fmt(v("fell"))))
    for posture in ("side", "front"):
        p = "impact.%s.height." % posture
        n = len([k for k in rows if k.startswith(p) and k.endswith(".drop_m")])
        if not n:
            continue
        lines += ["", "## B: peak hand force per release height (%s)" % posture, "",
                  "| drop [cm] | compliance [N] | torque [N] | reduction [%] | torque + friction comp. [N] | reduction [%] |",
                  "|---|---|---|---|---|---|"]
        for i in range(n):
            v = lambda f: rows["%s%d.%s" % (p, i, f)]["dmc"]
            lines.append("| %.1f | %.0f | %.0f | %.1f | %.0f | %.1f |" % (100 * v("drop_m"), v("compliance_peak_N"),
                                                                      v("torque_peak_N"), v("reduction_pct"),
                                                                      v("torque_fc_peak_N"),
                                                                      v("reduction_with_friction_comp_pct")))
    return "\n".join(lines) + "\n"


def main(argv):
    if len(argv) != 1:
        sys.exit("usage: summarize.py RESULTS_DIR")
    res = argv[0]
    if not os.path.isdir(res):
        fail("%s: no such folder" % res)
    s = collect(res)
    out = {"_source": {"dmc": "measured: tools/experiments/summarize.py on a results folder", "paper": None, "unit": "",
                       "what": "where these figures come from"}}
    out.update(s.rows)
    with open(os.path.join(res, "summary.json"), "w") as f:
        json.dump(out, f, indent=2, ensure_ascii=False)
        f.write("\n")
    text = markdown(s)
    with open(os.path.join(res, "summary.md"), "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main(sys.argv[1:])
