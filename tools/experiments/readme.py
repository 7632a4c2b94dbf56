#!/usr/bin/env python3
"""Writes the README's measured figures from a results summary (summarize.py's summary.json).

Usage: readme.py SUMMARY_JSON README.md [--check] [--targets FILE]

Three kinds of marker comments in the README (invisible when rendered):
  <!-- dmc:begin NAME --> ... <!-- dmc:end NAME -->
      a table, rewritten whole by this script's renderer NAME (every renderer appears exactly once);
  <!-- dmc:v KEY FORMAT [*SCALE] -->TEXT<!-- /dmc:v -->
      one figure in prose: TEXT becomes the summary's KEY, times SCALE, in the printf FORMAT ("%.1f"; "%,d"
      for thousands separators; SCALE e.g. 100 for m -> cm); a null figure reads "—";
  <!-- dmc:t KEY -->TEXT<!-- /dmc:t -->
      the bound of KEY's target in targets.yaml ("≤ 5 %").
Bounds in the tables come from targets.yaml, so the README states what check_targets.py checks.

With --check nothing is written: exit 1 with a diff when the README differs from what the summary gives,
0 when it matches. A marker naming an unknown key or renderer, or a broken marker, is an error: exit 2.
"""
import argparse
import difflib
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_targets  # noqa: E402  (the targets file's reader)

MINUS = "\u2212"
MISSED = " — **missed**"  # after a target, or a value whose target sits in its row's label
# Families of keys that summarize.py writes only when their source is there (one key per row of a table whose
# rows come from the results; a robot's keys when its description is there); a figure of one that is missing
# reads "—". Any other missing key is an error.
ROWS_FROM_RESULTS = ("planner.variables.", "planner.template.", "planner.stage.", "impact.side.height.",
                     "impact.front.height.", "firmware.profile.", "robots.")
UNITS = {"us": " µs", "x": "×", "%": " %", "k": " k", "": ""}  # the README's spelling of a unit after a number


class BadInput(Exception):
    pass


def number(v, fmt, scale=1.0):
    """v * scale in a printf format; "%,d" / "%,.1f" group thousands; a leading minus is U+2212."""
    v = v * scale
    if fmt.endswith("d"):
        v = int(round(v))
    s = format(v, fmt[1:]) if "," in fmt else fmt % v
    if re.fullmatch(r"-[0.]+", s):  # -0.0 after rounding: no sign
        s = s[1:]
    return MINUS + s[1:] if s.startswith("-") else s


def trimmed(v, decimals, signed=False):
    """v with at most `decimals` decimals, trailing zeros dropped (3.0 -> "3", 2.42 -> "2.42")."""
    s = ("%+.*f" if signed else "%.*f") % (decimals, v)
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    if s in ("+0", "-0"):
        s = "0"
    return MINUS + s[1:] if s.startswith("-") else s


class View:
    """The summary's figures, formatted the README's way; every key asked for must exist."""

    def __init__(self, summary, targets, name):
        self.rows, self.name = summary, name
        self.targets = {}
        for t in targets:
            self.targets.setdefault(t["key"], []).append(t)
        self.values = {k: r["dmc"] for k, r in summary.items()}

    def v(self, key):
        if key not in self.rows:
            if key.startswith(ROWS_FROM_RESULTS):
                return None
            raise BadInput("%s has no key %s" % (self.name, key))
        return self.rows[key]["dmc"]

    def paper(self, key):
        self.v(key)
        return self.rows[key]["paper"]

    def keys(self, prefix, suffix=""):
        return [k for k in self.rows if k.startswith(prefix) and k.endswith(suffix)]

    def names(self, prefix, suffix):
        """What stands between prefix and suffix in those keys: "robustness.C.single.bus.case" -> "bus"."""
        return [k[len(prefix):-len(suffix)] for k in self.keys(prefix, suffix)]

    def f(self, key, fmt, unit="", scale=1.0):
        """The figure with its unit; "—" when not measured."""
        v = self.v(key)
        if v is None:
            return "—"
        if isinstance(v, bool):
            return "yes" if v else "no"
        if isinstance(v, str):
            return v
        return number(v, fmt, scale) + UNITS.get(unit, " " + unit)

    def bound(self, key, unit=None):
        """The target's bound, "≤ 300"; "" when the key has no target."""
        out = []
        for t in self.targets.get(key, []):
            if t["comparison"] in check_targets.BOOLEAN:
                out.append(t["comparison"])
                continue
            u = t["unit"] if unit is None else unit
            b = t["bound"]
            if u == "B" and b >= 1024 and b % 1024 == 0:
                text = "%d KiB" % (b // 1024)  # the budgets are whole KiB
            else:
                text = re.sub(r"e([+-])0*(\d)", r"e\1\2", "%g" % b) + UNITS.get(u, " " + u)  # 1e-09 -> 1e-9
            out.append(check_targets.SYMBOL[t["comparison"]] + " " + text)
        return " and ".join(out)

    def missed(self, key):
        """True when this summary's figure misses any of its targets (check_targets' own evaluation)."""
        return any(not check_targets.evaluate(t, self.values)[0] for t in self.targets.get(key, []))

    def target(self, key, unit=None):
        """bound() for a table's target column, marked when this summary's figure misses it, so that a
        rounded figure beside its bound never reads as met."""
        text = self.bound(key, unit)
        return text + MISSED if text and self.missed(key) else text

    def checked(self, key, text):
        """A value cell marked as target() marks its bound: for the tables whose bound sits in the label."""
        return text + MISSED if self.missed(key) else text


def table(head, rows):
    line = lambda cells: " ".join(["|"] + [c + " |" if c else "|" for c in cells])  # an empty cell is "| |"
    return "\n".join([line(head), "|" + "---|" * len(head)] + [line(r) for r in rows])


def typeset(label):
    """A label from a results file in the README's typography: "friction -40 %" -> "friction −40 %"."""
    return re.sub(r"(?<![\w.])-(?=\d)", MINUS, label)


def bold(s):
    return s if s == "—" else "**%s**" % s


def join(parts, sep=" / ", unit=""):
    """ "2.8 / 8.5 / 5.1 µs": one unit after the numbers, or "—" when none was measured."""
    if all(p == "—" for p in parts):
        return "—"
    return sep.join(parts) + unit


# --- the renderers: one per block, each a function of the summary ----------------------------------------

RENDERERS = {}


def renderer(fn):
    RENDERERS[fn.__name__] = fn
    return fn


def mode_name(mode):
    """fw_cost.json's mode names in the README's spelling: current_torque_fc -> CURRENT_TORQUE + friction comp."""
    if mode is None:
        return "—"
    return mode[:-3].upper() + " + friction comp." if mode.endswith("_fc") else mode.upper()


@renderer
def firmware_cost(s):
    modes = [k[len("firmware.insn."):] for k in s.keys("firmware.insn.") if s.v(k) is not None] or \
            ["current_torque", "position", "damp", "off"]
    exact = s.v("firmware.bit_exact")
    exact_text = "—" if exact is None else ("identical (%s lines)" % s.f("firmware.bit_exact_lines", "%,d")
                                            if exact else "**differ**")
    return table(["measured (Cortex-M4, gcc 12 -O2)", "value", "budget"], [
        ["instructions per joint per tick, worst steady mode (%s; tick + 500 Hz frame decoding, CRC, validation)"
         % mode_name(s.v("firmware.insn_worst_steady_mode")), bold(s.f("firmware.insn_worst_steady", "%.4g")),
         s.target("firmware.insn_worst_steady", "")],
        ["same, per mode: " + " / ".join(mode_name(m) for m in modes),
         join([s.f("firmware.insn." + m, "%.4g") for m in modes]), ""],
        ["instructions per joint per tick, randomized scenario average", s.f("firmware.insn_scenario_avg", "%.4g"), ""],
        ["controller flash (`joint_controller.o` + `protocol.o` text)", s.f("firmware.flash_bytes", "%,d", "B"),
         s.target("firmware.flash_bytes")],
        ["RAM per joint (`dmc_fw_state`) / configuration per joint (`dmc_fw_config`) / static data / `dmc_fw_tick` stack",
         join([s.f("firmware." + k, "%,d", "B") for k in ("state_bytes", "config_bytes", "static_ram_bytes", "tick_stack_bytes")]),
         " / ".join(s.target("firmware." + k) or "—" for k in ("state_bytes", "config_bytes", "static_ram_bytes"))],
        ["host vs M3 vs M4 outputs", exact_text, "bit-exact" if s.bound("firmware.bit_exact") == "true" else ""],
    ])


@renderer
def firmware_profile(s):
    stages = s.keys("firmware.profile.")
    mode = mode_name(s.v("firmware.insn_worst_steady_mode"))
    head = ["stage (worst steady mode, %s)" % mode, "instructions per joint per tick", "share"]
    values = [s.v(k) for k in stages]
    if not stages or None in values:
        return table(head, [["— (not measured yet)", "—", ""]])
    total = sum(values)
    rows = [["`%s`" % k[len("firmware.profile."):], "%.1f" % v, "%.0f %%" % (100.0 * v / total)] for k, v in zip(stages, values)]
    return table(head, rows + [["sum", "%.1f" % total, ""]])


@renderer
def online_step(s):
    stages = ["state_us", "estimation_us", "zmp_stabilizer_us", "distribution_us", "torque_us"]
    return table(["measured (`bench/dmc_bench_online`, this VM; dmc_jaxon, 2 sensed hands, 2 estimated thighs)", "value",
                  "target"], [
        ["the whole 500 Hz step, median / 99th percentile",
         bold(join([s.f("online.step_p50_us", "%.0f", "us"), s.f("online.step_p99_us", "%.0f", "us")])),
         join([s.target("online.step_p50_us"), s.target("online.step_p99_us")])],
        ["its stages: state / estimation / ZMP + stabilizer / distribution / torques",
         join([s.f("online." + k, "%.1f") for k in stages], unit=" µs"), ""],
        ["the distribution QP alone (%s variables)" % s.f("online.qp_variables", "%d"), bold(s.f("online.qp_us", "%.1f", "us")), ""],
        ["the estimation alone", s.f("online.estimation_alone_us", "%.1f", "us"), ""],
        ["heap allocations per step (also a test, with Eigen's malloc check on)", s.f("online.allocations_per_step", "%.3g"),
         s.target("online.allocations_per_step")],
    ])


def force_and_weight(s, key, pct_key, full):
    force = s.f(key, "%.0f", "N")
    if force == "—":
        return "—"
    pct = s.f(pct_key, "%.1f", "%")
    return bold(force) + ("" if pct == "—" else " (%s%s)" % (pct, " of the body weight" if full else ""))


@renderer
def estimation(s):
    return table(["estimated vs true normal force at the backs of the thighs, RMS (co-simulation)", "value", "target"], [
        ["sitting still in CURRENT_TORQUE (`sitting_torque.yaml`)",
         force_and_weight(s, "estimation.static_thigh_fz_rms_N", "estimation.static_thigh_fz_rms_pct_bw", True),
         s.target("estimation.static_thigh_fz_rms_pct_bw")],
        ["from the first push on (`sitting_push.yaml`, experiment A)",
         force_and_weight(s, "estimation.thigh_fz_rms_N", "estimation.push_thigh_fz_rms_pct_bw", False),
         s.target("estimation.push_thigh_fz_rms_pct_bw")],
        ["over the thigh landings of experiment C (hand-made motion, planning friction)",
         force_and_weight(s, "estimation.sideways_landing_thigh_fz_rms_N", "estimation.sideways_landing_thigh_fz_rms_pct_bw", False),
         s.target("estimation.sideways_landing_thigh_fz_rms_pct_bw")],
        ["measured vs modified ZMP, RMS: sitting still / pushed",
         join([s.f("zmp.static_tracking_rms_m", "%.1f", "mm", 1000), s.f("zmp.tracking_rms_m", "%.1f", "mm", 1000)]), ""],
    ])


PERF_COLUMNS = [("rnea_us", "RNEA"), ("crba_us", "CRBA"), ("gravity_us", "gravity"), ("joint_jacobians_us", "joint Jacobians"),
                ("contact_frame_jacobians_us", "contact/sensor frame Jacobians"), ("com_jacobian_us", "CoM + Jacobian"),
                ("fk_qva_us", "FK (q, v, a)"), ("tree_factor_us", "tree factor"), ("tree_solve_us", "tree solve")]
MODELS = [("dmc_jaxon", "dmc_jaxon"), ("jaxon_jvrc", "JAXON URDF")]
DYNAMICS_MODELS = MODELS + [("talos", "TALOS URDF")]  # the Simbody check runs on every robot description


@renderer
def performance(s):
    frames = {s.v("perf.%s.contact_frames" % r) for r, _ in MODELS} - {None}
    head = ["model"] + [("%d " % frames.pop() + label) if label.startswith("contact") and len(frames) == 1 else label
                        for _, label in PERF_COLUMNS]
    rows = []
    for robot, label in MODELS:
        nv = s.v("perf.%s.nv" % robot)
        rows.append([label + ("" if nv is None else ", nv = %d" % nv)] +
                    [s.f("perf.%s.%s" % (robot, k), "%.2f", "us") for k, _ in PERF_COLUMNS])
    return table(head, rows)


@renderer
def dynamics_agreement(s):
    rows = []
    for robot, label in DYNAMICS_MODELS:
        p = "dynamics.%s." % robot
        rows.append([label, s.f(p + "samples", "%,d")] + [s.f(p + k, "%.1e") for k in ("max_rel_error_M", "max_rel_error_g",
                                                                                     "max_rel_error_id")] +
                    [bold(s.f(p + "max_rel_error", "%.1e")), s.target(p + "max_rel_error")])
    return table(["model", "random states", "M", "g", "ID with external wrenches", "largest", "bound"], rows)


@renderer
def cosim(s):
    return table(["measured", "value", "target"], [
        ["`bench/dmc_bench_cosim`, the default scenario (POSITION sitting, with its log): wall time per 0.5 ms "
         "mechanical step", bold(s.f("cosim.step_us", "%.0f", "us")), ""],
        ["real-time factor, one core", bold(s.f("cosim.real_time_factor", "%.2f", "x")), s.target("cosim.real_time_factor")],
        ["the same on the previous path (Simbody's mesh contact, armature per stage, rk3, F/T plates and fixed links welded), same run: step / speed-up",
         s.f("cosim.mesh_step_us", "%.0f", "us") + " / " + bold(s.f("cosim.speedup", "%.2f", "x")), s.target("cosim.speedup")],
        ["torque-controlled sitting (the online system): step / real-time factor",
         s.f("cosim.torque.step_us", "%.0f", "us") + " / " + bold(s.f("cosim.torque.real_time_factor", "%.2f", "x")),
         s.target("cosim.torque.real_time_factor")],
        ["the same on the previous path: step / speed-up",
         s.f("cosim.torque.mesh_step_us", "%.0f", "us") + " / " + bold(s.f("cosim.torque.speedup", "%.2f", "x")),
         s.target("cosim.torque.speedup")],
        ["instructions per step (callgrind over the same benchmarks' timed steps, `step_instructions.py`: a count "
         "this VM does not move, though a ratio of counts is not one of times), default path / previous path, ratio: "
         "sitting; torque-controlled",
         "%s / %s, %s; %s / %s, %s" % (s.f("cosim.insn_per_step", "%.0f", "k", 1e-3), s.f("cosim.mesh_insn_per_step", "%.0f", "k", 1e-3),
                                     s.f("cosim.insn_ratio", "%.2f", "x"), s.f("cosim.torque.insn_per_step", "%.0f", "k", 1e-3),
                                     s.f("cosim.torque.mesh_insn_per_step", "%.0f", "k", 1e-3), s.f("cosim.torque.insn_ratio", "%.2f", "x")),
         ""],
        ["heap allocations per step, sitting / torque-controlled (also test `StepAllocations`)",
         s.f("cosim.allocations_per_step", "%.2f") + " / " + s.f("cosim.torque.allocations_per_step", "%.2f"),
         s.target("cosim.allocations_per_step")],
        ["against an all-40 kHz run (mechanics at 25 µs) of a 1 cm drop onto the table with a 150 N push on the chest "
         "(impacts, load shifting between hands and thighs, position loops): trajectories, largest deviation in % of "
         "their range (taken as at least 0.01 rad / 5 mm)", s.f("cosim.trajectory_max_pct", "%.1f", "%"),
         s.target("cosim.trajectory_max_pct")],
        ["the same, 10 ms contact impulses", s.f("cosim.impulse_max_pct", "%.1f", "%"), s.target("cosim.impulse_max_pct")],
        ["the same, single 2 ms samples", s.f("cosim.sample_max_pct", "%.1f", "%"), s.target("cosim.sample_max_pct")],
        ["analytic vs mesh contact (`contact_check.py`), sitting: largest difference of a contact's mean f_z, % of the "
         "body weight, against the scenarios' mesh (20 mm faces) / a 10 mm mesh",
         s.f("contact.sitting_diff_pct_bw", "%.2f", "%") + " / " + s.f("contact.sitting_fine_mesh_diff_pct_bw", "%.2f", "%"),
         s.target("contact.sitting_diff_pct_bw")],
        ["the 20 mm mesh's own error: against the 10 mm mesh, the same difference; and in this left-right symmetric "
         "scene, the largest right-left difference of twin contacts (analytic / 20 mm / 10 mm mesh)",
         s.f("contact.sitting_mesh_vs_fine_pct_bw", "%.2f", "%") + "; " +
         " / ".join(s.f("contact.sitting_left_right_pct_bw." + p, "%.2f", "%") for p in ("analytic", "mesh", "mesh_fine")),
         ""],
        ["what decides the 20 mm mesh's error: the same 20 mm faces with each quad split into four triangles around "
         "its centre (mirror symmetric; Simbody splits every quad along one diagonal), against the analytic contact, "
         "and their right-left difference; the 20 mm mesh against itself with the table moved sideways by half a face "
         "(where the grid falls)",
         s.f("contact.sitting_centroid_mesh_diff_pct_bw", "%.2f", "%") + ", " +
         s.f("contact.sitting_left_right_pct_bw.mesh_centroid", "%.2f", "%") + "; " +
         s.f("contact.sitting_mesh_shift_pct_bw", "%.2f", "%"), ""],
        ["the same, torque-controlled sitting (20 mm mesh)", s.f("contact.sitting_torque_diff_pct_bw", "%.2f", "%"),
         s.target("contact.sitting_torque_diff_pct_bw")],
        ["experiment B's peak force (torque control, nominal height): analytic / mesh, difference",
         s.f("contact.impact_peak_N", "%.0f", "N") + " / " + s.f("contact.impact_peak_mesh_N", "%.0f", "N") + ", " +
         s.f("contact.impact_peak_diff_pct", "%.2f", "%"), s.target("contact.impact_peak_diff_pct")],
    ])


STAGE_NAMES = ["firmware", "bus+sensors", "whole-body", "kinematics", "contact", "forces", "fwd dynamics", "armature",
               "integrator", "truth+metrics", "log", "other"]
STAGE_WHAT = {"firmware": "40 kHz: encoders, ADCs, firmware ticks, electrical model", "bus+sensors": "state frames, F/T and IMU sampling",
              "whole-body": "the controller layer, 500 Hz", "kinematics": "Simbody realize Position + Velocity",
              "contact": "contact forces; within forces on the mesh path", "forces": "Simbody's Dynamics stage",
              "fwd dynamics": "Simbody realize Acceleration, or the inverse dynamics at zero acceleration (the default: every step and every frame)",
              "armature": "rotor-inertia and contact-implicit factors and solves, M + D (+ h K)",
              "integrator": "the integrator's updates, checks, step acceptance", "truth+metrics": "the simulator's truth for metrics and log",
              "log": "log.csv rows", "other": "the loop itself"}


@renderer
def cosim_stages(s):
    cols = [("sitting", "analytic"), ("sitting", "mesh"), ("sitting_torque", "analytic"), ("sitting_torque", "mesh")]
    rows = []
    for st in STAGE_NAMES:
        rows.append(["%s: %s" % (st, STAGE_WHAT[st])] +
                    [s.f("cosim.stage.%s.%s.%s" % (sc, c, st), "%.1f") for sc, c in cols])
    return table(["µs per 0.5 ms step (bench/dmc_bench_cosim)", "sitting, analytic", "sitting, mesh",
                  "torque, analytic", "torque, mesh"], rows)


INTEGRATORS = [("implicit_euler", "implicit_euler (default)"), ("ros2", "ros2"), ("rk3", "rk3")]


@renderer
def integrators(s):
    def cell(v, key, value_key=None, fmt="%.0f", unit="N"):
        d = s.f("integrator.%s.%s_diff_pct" % (v, key), "%.1f", "%")
        if value_key is None:
            return d
        return "%s (%s)" % (s.f("integrator.%s.%s" % (v, value_key), fmt, unit), d)
    rows = []
    for key, value_key, what in (("C_landing", "C_landing_N", "C: thighs' estimation error at landings, RMS"),
                                 ("C_zmp", None, "C: ZMP tracking, RMS"),
                                 ("C_distance", None, "C: distance"),
                                 ("C_peak", "C_peak_N", "C: largest true contact force"),
                                 ("B_peak", "B_peak_N", "B: largest true contact force")):
        ref = s.f("integrator.reference.%s" % value_key, "%.0f", "N") if value_key else "—"
        rows.append([what] + [cell(v, key, value_key) for v, _ in INTEGRATORS] + [ref] +
                    [s.target("integrator.implicit_euler.%s_diff_pct" % key)])
    return table(["at 0.5 ms: value (difference from the reference)"] + [name for _, name in INTEGRATORS] +
                 ["reference: rk3 at 0.125 ms", "target (default)"], rows)


@renderer
def push(s):
    pushes = sorted({k.split(".")[1] for k in s.keys("push.", ".settling_time_s") if k.count(".") == 2}, key=int)
    impulses = " / ".join("the %s push" % s.f("push.%s.impulse_Ns" % i, "%.0f", "N s") for i in pushes)
    bands = [s.f("push.%s.settling_band_m" % i, "%.1f", scale=1000) for i in pushes]
    band = "" if all(b == "—" for b in bands) else " (into a band of %s mm)" % " / ".join(bands)
    paper = s.paper("push.settling_time_s")
    resolution = s.f("push.max_impulse_resolution_Ns", "%.1f", "N s")
    return table(["measured (`results/sitting_push/`, `results/push_sweep/`)", "value", "target"], [
        ["settling time of the measured ZMP after %s%s" % (impulses, band),
         bold(join([s.f("push.%s.settling_time_s" % i, "%.2f") for i in pushes], unit=" s")),
         join([s.target("push.%s.settling_time_s" % i) for i in pushes]) +
         ("" if paper is None else " (paper: about %s s)" % trimmed(paper, 2))],
        ["largest survived 0.2 s push on the chest%s" % ("" if resolution == "—" else " (bisection to %s)" % resolution),
         bold(s.f("push.max_impulse_Ns", "%.1f", "N s")), s.target("push.max_impulse_Ns")],
        ["estimated vs true thigh normal force, RMS from the first push on",
         force_and_weight(s, "estimation.thigh_fz_rms_N", "estimation.push_thigh_fz_rms_pct_bw", True),
         s.target("estimation.push_thigh_fz_rms_pct_bw")],
        ["measured vs modified ZMP, RMS from the first push on", s.f("zmp.tracking_rms_m", "%.1f", "mm", 1000), ""],
    ])


def impact_table(s, posture):
    p = "impact.%s." % posture
    n = len(s.keys(p + "height.", ".drop_m"))
    nominal = s.v(p + "nominal_drop_m")
    head = ["drop", "compliance control", "torque control", "reduction", "torque control + friction comp.", "reduction"]
    rows = []
    for i in range(n):
        h = "%sheight.%d." % (p, i)
        drop = s.f(h + "drop_m", "%.1f", "cm", 100)
        if nominal is not None and s.v(h + "drop_m") is not None and abs(s.v(h + "drop_m") - nominal) < 1e-9:
            drop += " (nominal)"
        rows.append([drop, s.f(h + "compliance_peak_N", "%.0f", "N"), s.f(h + "torque_peak_N", "%.0f", "N"),
                     s.f(h + "reduction_pct", "%.1f", "%"), s.f(h + "torque_fc_peak_N", "%.0f", "N"),
                     s.f(h + "reduction_with_friction_comp_pct", "%.1f", "%")])
    if not rows:
        rows.append(["—"] * 6)
    gain = s.f(p + "friction_comp_gain_min_pct", "%.1f")
    rows.append(["mean over the heights", "", "", bold(s.f(p + "mean_reduction_pct", "%.1f", "%")), "",
                 bold(s.f(p + "mean_reduction_with_friction_comp_pct", "%.1f", "%"))])
    rows.append(["smallest over the heights", "", "", s.f(p + "reduction_min_pct", "%.1f", "%"), "",
                 "—" if gain == "—" else "at least %s points more than torque control" % gain])
    return table(head, rows)


# One table per arm posture.
RENDERERS["impact_side"] = lambda s: impact_table(s, "side")
RENDERERS["impact_front"] = lambda s: impact_table(s, "front")


def sideways_table(s, run):
    cases = s.names(run + ".", ".case")
    rows = []
    for c in cases:
        k = "%s.%s." % (run, c)
        achieved = s.f(k + "achieved_m", "%.1f", "cm", 100)
        if achieved != "—":
            achieved += " (%s)" % s.f(k + "achieved_pct", "%.0f", "%")
        rows.append([typeset(s.v(k + "case")), s.f(k + "planned_m", "%.1f", "cm", 100), bold(achieved) if c == "nominal" else achieved,
                     s.f(k + "drift_x_m", "%+.1f", "cm", 100), s.f(k + "fell", "")])
    return table(["case", "planned", "achieved", "x drift", "fell"], rows)


# One table per motion: the hand-made one and the planner's plan.
RENDERERS["sideways"] = lambda s: sideways_table(s, "sideways")
RENDERERS["sideways_planned"] = lambda s: sideways_table(s, "sideways_planned")


@renderer
def detection(s):
    """C with the contact detection on, per timing case."""
    rows = []
    for n in s.names("detection.case.", ".what"):
        k = "detection.case.%s." % n
        rows.append([typeset(s.v(k + "what")), "%s (%s before the plan)" % (s.f(k + "touchdowns", "%d"), s.f(k + "touchdowns_before_plan", "%d")),
                     "%s / %s" % (s.f(k + "latency_median_ms", "%.0f", "ms"), s.f(k + "latency_max_ms", "%.0f", "ms")),
                     s.f(k + "phantom_s", "%.2f", "s"), s.f(k + "achieved_pct", "%.0f", "%"), s.f(k + "drift_x_m", "%+.1f", "cm", 100)])
    return table(["case", "touchdowns", "latency: median / max", "detected while unloaded", "achieved", "x drift"], rows)


def robot_state(s, k):
    """A run's outcome: held, fell, or the faults it latched."""
    fell, faults = s.v(k + "fell"), s.v(k + "faults")
    if fell is None:
        return "—"
    return "fell" if fell else ("held" if not faults else "faults 0x%x" % faults)


def sideways_cell(s, k):
    """C's outcome on a robot: the achieved share of the plan, or the fall; None when C did not run."""
    if s.v(k + "fell") is None:
        return None
    pct = bold(s.f(k + "achieved_pct", "%.0f", "%"))
    return ("fell (%s)" % pct) if s.v(k + "fell") else pct


@renderer
def robots(s):
    """The sitting runs and A on every robot, side by side; B and C where they run, else why not."""
    names = s.names("robots.", ".mass_kg")
    if not names:
        return "Not measured: robots.py has not run."
    ref = s.v("robots.reference")  # the main job's B and C run on it
    r = lambda n, key: "robots.%s.%s" % (n, key)  # noqa: E731
    not_run = lambda n, e: "not run (%s)" % e if s.v(r(n, "not_run." + e)) else None  # noqa: E731
    rows = [["mass"] + [s.f(r(n, "mass_kg"), "%.1f", "kg") for n in names],
            ["dynamics vs Simbody, largest relative error (%s)" % s.bound("dynamics.dmc_jaxon.max_rel_error")] +
            [s.f("dynamics.%s.max_rel_error" % n, "%.1e") for n in names],
            ["default sitting (POSITION), 10 s"] + [robot_state(s, r(n, "sitting.")) for n in names],
            ["torque-controlled sitting, 10 s"] + [robot_state(s, r(n, "torque.")) for n in names],
            ["torque: thighs' f_z estimate, RMS (%s of the weight)" % s.bound("robots.dmc_jaxon.torque.thigh_fz_rms_pct_bw")] +
            [s.checked(r(n, "torque.thigh_fz_rms_pct_bw"), bold(s.f(r(n, "torque.thigh_fz_rms_pct_bw"), "%.1f", "%"))) for n in names],
            ["torque: contacts' summed f_z − weight (%s)" % s.bound("robots.dmc_jaxon.torque.fz_sum_abs_error_pct")] +
            [s.checked(r(n, "torque.fz_sum_abs_error_pct"), s.f(r(n, "torque.fz_sum_error_pct"), "%+.2f", "%")) for n in names],
            ["torque: ZMP tracking, RMS"] + [s.f(r(n, "torque.zmp_tracking_rms_m"), "%.1f", "mm", 1000) for n in names],
            ["A: two pushes on the chest, scaled by weight"] +
            ["%s (×%s)" % (robot_state(s, r(n, "push.")), s.f(r(n, "push_scale"), "%.2f")) for n in names],
            ["A: thighs' f_z estimate, RMS (%s of the weight)" % s.bound("robots.dmc_jaxon.push.thigh_fz_rms_pct_bw")] +
            [s.checked(r(n, "push.thigh_fz_rms_pct_bw"), bold(s.f(r(n, "push.thigh_fz_rms_pct_bw"), "%.1f", "%"))) for n in names],
            ["A: slowest push's settling (ZMP within 5 mm)"] +
            [s.f(r(n, "push.settling_max_s"), "%.2f", "s") if s.v(r(n, "push.settling_max_s")) is not None else "did not settle"
             for n in names],
            ["B: pendulum strike (nominal), held; peak force, compliance → torque control"] +
            ["see experiment B" if n == ref else impact_cell(s, r(n, "impact.")) or not_run(n, "B") or "not run" for n in names],
            ["C: sideways shuffle, its own motion (%s of the plan)" % s.bound("robots.dmc_jaxon.sideways.achieved_pct")] +
            [sideways_cell(s, r(n, "sideways.")) or not_run(n, "C") or "not run" for n in names],
            ["C: the root's x drift"] + [s.f(r(n, "sideways.drift_x_m"), "%+.1f", "cm", 100) for n in names]]
    out = table(["figure"] + names, rows)
    why = ["* %s, %s: %s" % (n, e, s.v(r(n, "not_run." + e))) for n in names for e in ("B", "C") if s.v(r(n, "not_run." + e))]
    skipped = s.v("robots.skipped")
    return out + ("\n\nNot run, and why:\n\n" + "\n".join(why) if why else "") + \
        ("\n\nSkipped here (description absent): %s." % skipped if skipped else "")


def impact_cell(s, k):
    """A robot's B: held (both modes) and the peaks, or None when B did not run on it (its sensor is null)."""
    if s.v(k + "sensor") is None:
        return None
    if any(s.v(k + m + ".peak_N") is None for m in ("compliance", "torque")):
        return "**failed** (no peak in a mode)"
    state = "held" if not any(s.v(k + m + x) for m in ("compliance.", "torque.") for x in ("fell", "faults")) else "**fell or faulted**"
    return "%s; %s → %s (%s)" % (state, s.f(k + "compliance.peak_N", "%.0f", "N"), s.f(k + "torque.peak_N", "%.0f", "N"),
                                 s.f(k + "reduction_pct", "%+.0f", "%", -1))


@renderer
def robustness(s):
    """C and A per condition: nominal, each budget entry alone, then the draws' summary."""
    rows = []
    for n in s.names("robustness.C.single.", ".case"):
        k = "robustness.C.single.%s." % n
        label = "nominal (the ideal world)" if n == "nominal" else s.v(k + "case") + " alone"
        rows.append([label, s.f(k + "baseline_achieved_pct", "%.0f", "%"), s.f(k + "baseline_drift_x_m", "%+.1f", "cm", 100),
                     s.f(k + "achieved_pct", "%.0f", "%"), s.f(k + "drift_x_m", "%+.1f", "cm", 100)])
    rows.append([bold("%s draws of the whole budget" % s.f("robustness.draws", "%d")),
                 bold("median %s, worst %s" % (s.f("robustness.baseline.C.median_pct", "%.0f", "%"), s.f("robustness.baseline.C.worst_pct", "%.0f", "%"))),
                 "median %s (absolute)" % s.f("robustness.baseline.C.drift_abs_median_m", "%.1f", "cm", 100),
                 bold("median %s, worst %s" % (s.f("robustness.C.median_pct", "%.0f", "%"), s.f("robustness.C.worst_pct", "%.0f", "%"))),
                 "median %s (absolute)" % s.f("robustness.C.drift_abs_median_m", "%.1f", "cm", 100)])
    out = table(["condition", "open loop: achieved", "open loop: x drift", "cycle feedback: achieved", "cycle feedback: x drift"], rows)
    return out + ("\n\nOver the draws: C falls %s times, faults %s times, rocks past 0.06 rad of root pitch %s times (forward over its hands or back onto its buttocks; open loop %s);"
                  " while its thighs are loaded their summed f_z estimate is off by %s of the weight (median; 90th"
                  " percentile %s; medians over the draws). A falls %s times (draws and single entries), its thigh"
                  " estimate is off by %s of the weight (RMS, median; %s before the first push), and %s of them have a push"
                  " after which the measured ZMP is not back within 5 mm of the modified one within 1 s (target %s)." % (
                      s.f("robustness.C.falls", "%d"), s.f("robustness.C.faults", "%d"), s.f("robustness.C.tipped", "%d"),
                      s.f("robustness.baseline.C.tipped", "%d"), s.f("robustness.C.thigh_loaded_err_median_pct_bw", "%.1f", "%"),
                      s.f("robustness.C.thigh_loaded_err_p90_pct_bw", "%.1f", "%"), s.f("robustness.A.falls", "%d"),
                      s.f("robustness.A.thigh_fz_rms_median_pct_bw", "%.1f", "%"),
                      s.f("robustness.A.static_thigh_fz_rms_median_pct_bw", "%.1f", "%"), s.f("robustness.A.unsettled", "%d"),
                      s.bound("robustness.A.unsettled")))


ALGORITHMS = {"isres": "ISRES", "esch": "ESCH", "crs2": "CRS2", "bobyqa": "BOBYQA", "sbplx": "Sbplx",
              "neldermead": "Nelder–Mead", "cobyla": "COBYLA"}
# The planning file's variables in the README's words: label, scale to the shown unit, decimals, unit, signed.
VARIABLES = {"shift": ("shift", -100, 1, "cm", False),  # negative y is to the right, the way the README says it
             "forward": ("forward", 100, 2, "cm", True), "lift": ("lift", 100, 2, "cm", False),
             "shift_end_s": ("shift ends", 1, 3, "s", False), "hand_lift": ("hand lift", 100, 1, "cm", False),
             "shoulder_push_Nm": ("shoulder push", 1, 1, "N m", True), "hip_press_Nm": ("hip press", 1, 1, "N m", True)}


def variables(s, prefix):
    names = [k[len(prefix):] for k in s.keys(prefix)]
    if not names or any(s.v(prefix + n) is None for n in names):
        return "—"
    torques = [n for n in names if n.endswith("_Nm")]
    quiet = all(s.v(prefix + n) == 0 for n in torques)  # the hand-made motion: "no torques"
    parts = []
    for n in names:
        v = s.v(prefix + n)
        label, scale, decimals, unit, signed = VARIABLES.get(n, (n, 1, 3, "", False))
        if (n in torques and quiet) or (n not in torques and v == 0 and n in VARIABLES):
            continue  # a zero offset is no change to the template
        text = trimmed(v * scale, decimals, signed and v != 0)
        parts.append("%s %s%s" % (label, text, " " + unit if unit and (text != "0" or n not in torques) else ""))
    return ", ".join(parts + (["no torques"] if torques and quiet else []))


@renderer
def planner(s):
    stages = sorted({k.split(".")[2] for k in s.keys("planner.stage.", ".algorithm")}, key=int)
    parts = []
    for n, i in enumerate(stages):  # "ESCH 176 evaluations (population 16) + Sbplx 48"
        k = "planner.stage.%s." % i
        algo = ALGORITHMS.get(s.v(k + "algorithm"), s.v(k + "algorithm"))
        pop = s.v(k + "population")
        parts.append("%s %s%s%s" % (algo, s.f(k + "evaluations", "%d"), "" if n else " evaluations",
                                    "" if pop is None else " (population %d)" % pop))
    wall = s.v("planner.search_wall_s")
    workers, procs = s.v("planner.workers"), s.v("planner.processes")
    where = "" if workers is None else " on %d thread%s" % (workers, "s" if workers != 1 else "")
    if procs not in (None, 1):
        where = " on %d processes × %d thread%s" % (procs, workers, "s" if workers != 1 else "")
    search = "—" if not parts else "%s, %s%s; %s speculative evaluations discarded; %s of the %s candidates fell" % (
        " + ".join(parts), bold("—" if wall is None else "%.0f s (%.1f min)" % (wall, wall / 60)), where,
        s.f("planner.discarded_speculative", "%d"), s.f("planner.candidates_fell", "%d"), s.f("planner.candidates", "%d"))
    fell = s.v("planner.verify.fell")
    status = "" if fell is None else (", fell or faulted" if fell else ", no fall, no fault")
    return table(["", "hand-made (`motions/sideways.yaml`)", "planner's plan (`results/plan/sideways/`)"], [
        ["search", "—", search],
        ["fitness (2-cycle evaluation)", s.f("planner.template_fitness", "%.2f"), bold(s.f("planner.fitness", "%.2f"))],
        ["variables", variables(s, "planner.template."), variables(s, "planner.variables.")],
        ["planned (4 cycles)", s.f("sideways.nominal.planned_m", "%.1f", "cm", 100),
         s.f("sideways_planned.nominal.planned_m", "%.1f", "cm", 100)],
        ["achieved, `dmc-cosim`, full online system", achieved(s, "sideways"), bold(achieved(s, "sideways_planned")) + status],
    ])


def achieved(s, run):
    k = run + ".nominal."
    a = s.f(k + "achieved_m", "%.1f", "cm", 100)
    return "—" if a == "—" else "%s (%s), x drift %s" % (a, s.f(k + "achieved_pct", "%.0f", "%"), s.f(k + "drift_x_m", "%+.1f", "cm", 100))


# --- the README ------------------------------------------------------------------------------------------------

BLOCK = re.compile(r"<!-- dmc:begin (\S+) -->\n(.*?)<!-- dmc:end (\S+) -->", re.S)
VALUE = re.compile(r"<!-- dmc:v (\S+) (\S+)(?: \*(\S+))? -->(.*?)<!-- /dmc:v -->")
BOUND = re.compile(r"<!-- dmc:t (\S+) -->(.*?)<!-- /dmc:t -->")


def render(text, view, readme):
    for marker, pattern in (("<!-- dmc:begin ", BLOCK), ("<!-- dmc:end ", BLOCK), ("<!-- dmc:v ", VALUE), ("<!-- dmc:t ", BOUND)):
        if text.count(marker) != len(pattern.findall(text)):
            raise BadInput("%s: a '%s' marker without its end (or spanning lines)" % (readme, marker.strip()))
    seen = []

    def block(m):
        name, end = m.group(1), m.group(3)
        if end != name:
            raise BadInput("%s: block '%s' ends with 'dmc:end %s'" % (readme, name, end))
        if name not in RENDERERS:
            raise BadInput("%s: unknown block '%s' (known: %s)" % (readme, name, ", ".join(RENDERERS)))
        if name in seen:
            raise BadInput("%s: block '%s' appears twice" % (readme, name))
        seen.append(name)
        return "<!-- dmc:begin %s -->\n%s\n<!-- dmc:end %s -->" % (name, RENDERERS[name](view), name)

    def value(m):
        key, fmt, scale = m.group(1), m.group(2), m.group(3)
        try:
            text = view.f(key, fmt, scale=float(scale or 1))
        except (TypeError, ValueError) as e:
            raise BadInput("%s: marker for %s: format %r / scale %r do not fit (%s)" % (readme, key, fmt, scale, e))
        return m.group(0)[:m.start(4) - m.start(0)] + text + "<!-- /dmc:v -->"

    def bound(m):
        if not view.targets.get(m.group(1)):
            raise BadInput("%s: no target for %s in the targets file" % (readme, m.group(1)))
        return "<!-- dmc:t %s -->%s<!-- /dmc:t -->" % (m.group(1), view.bound(m.group(1)))

    out = BLOCK.sub(block, text)
    missing = [n for n in RENDERERS if n not in seen]
    if missing:
        raise BadInput("%s: no block for %s (each table has its <!-- dmc:begin NAME --> ... <!-- dmc:end NAME -->)"
                       % (readme, ", ".join(missing)))
    out = VALUE.sub(value, out)
    return BOUND.sub(bound, out)


def load_summary(path):
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        raise BadInput("%s: cannot be read as JSON (%s)" % (path, e))
    if not isinstance(doc, dict) or not all(isinstance(v, dict) and "dmc" in v for v in doc.values()):
        raise BadInput("%s: expected {key: {\"dmc\": value, ...}}" % path)
    return doc


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("summary")
    ap.add_argument("readme")
    ap.add_argument("--check", action="store_true", help="write nothing; exit 1 with a diff when the README differs")
    ap.add_argument("--targets", default=check_targets.DEFAULT_TARGETS)
    a = ap.parse_args(argv)
    try:
        view = View(load_summary(a.summary), check_targets.load_targets(a.targets), a.summary)
        with open(a.readme, encoding="utf-8") as f:
            old = f.read()
        new = render(old, view, a.readme)
    except (BadInput, check_targets.BadInput, OSError) as e:
        print("readme.py: error: %s" % e, file=sys.stderr)
        return 2
    if a.check:
        if new == old:
            print("readme.py: %s matches %s" % (a.readme, a.summary))
            return 0
        sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), new.splitlines(True), a.readme + " (as written)",
                                                   a.readme + " (from %s)" % a.summary))
        print("readme.py: %s differs from what %s gives (run readme.py without --check to rewrite it)" % (a.readme, a.summary))
        return 1
    if new != old:
        with open(a.readme, "w", encoding="utf-8") as f:
            f.write(new)
        changed = sum(1 for l in difflib.ndiff(old.splitlines(), new.splitlines()) if l.startswith("+ "))
        print("readme.py: %s rewritten from %s (%d lines changed)" % (a.readme, a.summary, changed))
    else:
        print("readme.py: %s already matches %s" % (a.readme, a.summary))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
