# Every quantitative target of dmc, as data: tools/experiments/check_targets.py RESULTS_DIR checks them
# against RESULTS_DIR/summary.json (tools/experiments/summarize.py) and exits 1 on any miss; a figure that
# is missing or null is a miss ("not measured"), never a pass. readme.py states the bounds in the README.
#
# Each entry: key (a key of summary.json), what (one line: the figure and where its bound comes from),
# comparison ("<=", ">=", "<", ">", "==", or true / false for a boolean), bound and unit (numeric
# comparisons only; unit may be ""). Quote the comparisons: a bare > starts a YAML block scalar. Write
# small bounds with a dot (1.0e-9): YAML 1.1 reads 1e-9 as a string.
#
# Where each group's figures come from (under the results folder; summarize.py's docstring has the list):
#   firmware     firmware/fw_cost.json          firmware/target/check_target.sh on qemu (Cortex-M4)
#   dynamics     dynamics/<robot>.json          dmc-model check-dynamics --samples 1000 (against Simbody)
#   online       bench/online.json              bench/dmc_bench_online (google-benchmark, median of 5)
#   estimation   sitting_torque/, sitting_push/ dmc-cosim summary.json; sideways/sideways.json (C's landings)
#   runs         sitting/, sitting_torque/      dmc-cosim summary.json
#   A            sitting_push/push.json         push.py; push_sweep/sweep.json: push_sweep.py
#   B            impact/, impact_front/         impact.py (impact.json), arm out to the side / forearm in front
#   C            sideways/, sideways_planned/   sideways.py (sideways.json), hand-made motion / planner's plan
#   planner      plan/sideways/best.json        dmc-plan; sideways_planned/sideways.json
#   co-sim       bench/cosim.json               bench/dmc_bench_cosim; cosim/convergence.json (all-40 kHz run)
#   contact      contact/contact.json           contact_check.py (analytic vs mesh contact, same scenes)
#   integrator   integrators/integrators.json   integrator_check.py (each integrator vs rk3 at a quarter step)
#   robustness   robustness/robustness.json     robustness.py (A and C under scenarios/fragments/error_budget.yaml)
#   detection    detection/detection.json       detection.py (C with the contact detection on, three timing cases)
#   robots       robots/robots.json             robots.py (the sitting runs and A on every robot)
#   replay       sideways/nominal/replay.json   dmc-cosim's replay.html of C's 22 s run
#   CI           ci_wall_s.json                 the clean-clone CI run's wall time
format: 1
targets:
  # --- firmware (issue 3) ---
  - key: firmware.insn_worst_steady
    what: Cortex-M4 instructions per joint per tick, worst steady mode; the per-joint budget of issue 3
    comparison: "<="
    bound: 300
    unit: instructions
  - key: firmware.flash_bytes
    what: controller flash (joint_controller.o + protocol.o text); the flash budget of issue 3, 8 KiB
    comparison: "<="
    bound: 8192
    unit: B
  - key: firmware.state_bytes
    what: RAM per joint (dmc_fw_state, on the target); the per-joint RAM budget of issue 3
    comparison: "<="
    bound: 256
    unit: B
  - key: firmware.config_bytes
    what: configuration per joint (dmc_fw_config, on the target); the same per-joint budget of issue 3
    comparison: "<="
    bound: 256
    unit: B
  - key: firmware.static_ram_bytes
    what: controller static data; none, so every joint's state is the caller's (no globals)
    comparison: "=="
    bound: 0
    unit: B
  - key: firmware.bit_exact
    what: host, Cortex-M3 and Cortex-M4 outputs identical word for word (the host build is what the co-simulation runs)
    comparison: true

  # --- dynamics against Simbody ---
  - key: dynamics.dmc_jaxon.max_rel_error
    what: dmc_jaxon, M, g and ID vs Simbody on 1,000 random states; dmc-model check-dynamics' default tolerance
    comparison: "<="
    bound: 1.0e-9
    unit: ""
  - key: dynamics.jaxon_jvrc.max_rel_error
    what: the shared JAXON URDF, the same check (measured when ../shared/models/jaxon/ exists)
    comparison: "<="
    bound: 1.0e-9
    unit: ""
  - key: dynamics.talos.max_rel_error
    what: the shared TALOS URDF, the same check (measured when ../shared/models/talos/ exists)
    comparison: "<="
    bound: 1.0e-9
    unit: ""

  # --- the 500 Hz online step ---
  - key: online.step_p50_us
    what: OnlineSystem::step median; the 500 Hz period is 2,000 us, this leaves the rest of the cycle a 40x margin
    comparison: "<="
    bound: 50
    unit: us
  - key: online.step_p99_us
    what: OnlineSystem::step 99th percentile; a 20x margin on the 2,000 us period
    comparison: "<="
    bound: 100
    unit: us
  - key: online.allocations_per_step
    what: heap allocations per step; none, so a real-time thread never waits on the allocator
    comparison: "=="
    bound: 0
    unit: ""

  # --- contact-wrench estimation (issue 5) ---
  - key: estimation.static_thigh_fz_rms_pct_bw
    what: thigh normal force estimated vs true, RMS, sitting still (sitting_torque.yaml); issue 5's 5 % of the body weight
    comparison: "<="
    bound: 5
    unit: "%"
  - key: estimation.push_thigh_fz_rms_pct_bw
    what: the same from the first push on (experiment A, sitting_push.yaml); issue 5's 10 % under disturbance
    comparison: "<="
    bound: 10
    unit: "%"
  - key: estimation.sideways_landing_thigh_fz_rms_pct_bw
    what: the same over C's thigh landings (hand-made motion, planning friction), impacts like a push; the pushed bound
    comparison: "<="
    bound: 10
    unit: "%"

  # --- the runs the README says hold ---
  - key: sitting.fell
    what: the default co-simulation (POSITION joints) holds its 10 s sitting on the table
    comparison: false
  - key: sitting.frames_rejected
    what: the default co-simulation's firmware rejects no frame (CRC, sequence and range checks all pass)
    comparison: "=="
    bound: 0
    unit: ""
  - key: sitting.firmware_faults
    what: the default co-simulation latches no firmware fault
    comparison: "=="
    bound: 0
    unit: ""
  - key: sitting_torque.fell
    what: sitting in CURRENT_TORQUE under the online system holds its 10 s
    comparison: false

  # --- A: posture stabilization while sitting ---
  - key: push.0.settling_time_s
    what: A, the measured ZMP settles after the 12 N s push; the paper's robot took about 4 s, the simulation should be far faster
    comparison: "<="
    bound: 1.0
    unit: s
  - key: push.1.settling_time_s
    what: A, the same after the 16 N s push
    comparison: "<="
    bound: 1.0
    unit: s
  - key: push.max_impulse_Ns
    what: A, largest 0.2 s chest push after which the robot still sits as planned; well above the scenario's 16 N s
    comparison: ">="
    bound: 40
    unit: N s

  # --- B: impact absorption ---
  - key: impact.side.reduction_min_pct
    what: B, arm out to the side, torque control lowers the peak at every height (the paper's claim)
    comparison: ">"
    bound: 0
    unit: "%"
  - key: impact.side.mean_reduction_pct
    what: B, arm out to the side, mean reduction over the heights at least the paper's 14 %
    comparison: ">="
    bound: 14
    unit: "%"
  - key: impact.side.friction_comp_gain_min_pct
    what: B, arm out to the side, friction compensation lowers the peak further at every height (the paper's next step)
    comparison: ">"
    bound: 0
    unit: "%"
  - key: impact.front.reduction_min_pct
    what: B, forearm level in front, torque control still lowers the peak at every height
    comparison: ">"
    bound: 0
    unit: "%"

  # --- C: sideways locomotion, hand-made motion ---
  - key: sideways.nominal.achieved_pct
    what: C hand-made, planning friction, achieved / planned; the same 90 % as the planner's plan (issue 7)
    comparison: ">="
    bound: 90
    unit: "%"
  - key: sideways.nominal.drift_x_abs_m
    what: C hand-made, planning friction, |x drift|; the shuffle is sideways, 3 cm of creep is the tolerance
    comparison: "<="
    bound: 0.03
    unit: m
  - key: sideways.other_cases_achieved_min_pct
    what: C hand-made, the four off-nominal cases, worst achieved / planned; a regression bound (issue 16 raises it to 90 %)
    comparison: ">="
    bound: 60
    unit: "%"
  - key: sideways.any_fall
    what: C hand-made, no case falls
    comparison: false

  # --- C: on the planner's plan ---
  - key: sideways_planned.nominal.achieved_pct
    what: C on the plan, planning friction, achieved / planned; issue 7's 90 %
    comparison: ">="
    bound: 90
    unit: "%"
  - key: sideways_planned.nominal.drift_x_abs_m
    what: C on the plan, planning friction, |x drift|; the same 3 cm
    comparison: "<="
    bound: 0.03
    unit: m
  - key: sideways_planned.other_cases_achieved_min_pct
    what: C on the plan, the four off-nominal cases, worst achieved / planned; the same regression bound (issue 16)
    comparison: ">="
    bound: 60
    unit: "%"
  - key: sideways_planned.any_fall
    what: C on the plan, no case falls
    comparison: false

  # --- the planner (issue 7) ---
  - key: planner.achieved_pct
    what: the plan run by dmc-cosim achieves 90 % of its planned distance (issue 7)
    comparison: ">="
    bound: 90
    unit: "%"
  - key: planner.search_wall_s
    what: the search finishes within 30 min on 2 cores (issue 7)
    comparison: "<="
    bound: 1800
    unit: s
  - key: planner.robust.search_wall_s
    what: the robust search (each candidate under 4 perturbed plants) finishes within 30 min on 2 cores (issue 17)
    comparison: "<="
    bound: 1800
    unit: s

  # --- co-simulation ---
  - key: cosim.real_time_factor
    what: the default sitting scenario at 5x real time on one core of the developers' machine (issue 17; bench/dmc_bench_cosim)
    comparison: ">="
    bound: 5.0
    unit: x
  - key: cosim.torque.real_time_factor
    what: the torque-controlled sitting scenario, the same (issue 17)
    comparison: ">="
    bound: 5.0
    unit: x
  - key: cosim.speedup
    what: the default sitting scenario 5x faster than the previous path (mesh contact, armature per stage), same run (issue 17)
    comparison: ">="
    bound: 5.0
    unit: x
  - key: cosim.torque.speedup
    what: the torque-controlled sitting scenario, the same (issue 17)
    comparison: ">="
    bound: 5.0
    unit: x
  - key: cosim.allocations_per_step
    what: the default sitting scenario's heap allocations per mechanical step, in the benchmark's timed steps (issue 17)
    comparison: "=="
    bound: 0
    unit: ""
  - key: cosim.torque.allocations_per_step
    what: the same, torque-controlled sitting
    comparison: "=="
    bound: 0
    unit: ""
  - key: contact.sitting_diff_pct_bw
    what: analytic vs mesh contact, sitting, each contact's mean f_z within 2 % of the body weight (issue 17)
    comparison: "<="
    bound: 2
    unit: "%"
  - key: contact.sitting_fine_mesh_diff_pct_bw
    what: the same against the mesh of mesh_edge_length 0.005, 9.9 mm faces (the scenarios' 19.7 mm halved)
    comparison: "<="
    bound: 2
    unit: "%"
  - key: contact.sitting_torque_diff_pct_bw
    what: the same, torque-controlled sitting, against the scenarios' mesh (19.7 mm faces)
    comparison: "<="
    bound: 2
    unit: "%"
  - key: contact.impact_peak_diff_pct
    what: analytic vs mesh contact, experiment B's peak force within 2 % (issue 17)
    comparison: "<="
    bound: 2
    unit: "%"
  - key: integrator.implicit_euler.C_landing_diff_pct
    what: the default integrator at 0.5 ms vs rk3 at 0.125 ms, C's landing estimation error within 2 % (the contact check's bound)
    comparison: "<="
    bound: 2
    unit: "%"
  - key: integrator.implicit_euler.C_zmp_diff_pct
    what: the same, C's ZMP tracking within 2 %
    comparison: "<="
    bound: 2
    unit: "%"
  - key: integrator.implicit_euler.C_distance_diff_pct
    what: the same, C's distance within 2 %
    comparison: "<="
    bound: 2
    unit: "%"
  - key: integrator.implicit_euler.B_peak_diff_pct
    what: the same, B's largest true contact force within 2 %
    comparison: "<="
    bound: 2
    unit: "%"
  - key: cosim.trajectory_max_pct
    what: 0.5 ms mechanics vs an all-40 kHz run, trajectories within 5 % of their range (the multi-rate coupling is converged)
    comparison: "<="
    bound: 5
    unit: "%"
  - key: cosim.impulse_max_pct
    what: the same for 10 ms contact impulses
    comparison: "<="
    bound: 5
    unit: "%"
  - key: cosim.sample_max_pct
    what: the same for single 2 ms samples (noisier than the impulses, so a wider bound)
    comparison: "<="
    bound: 10
    unit: "%"

  # --- contact detection in C (issue 16; detection.py) ---
  - key: detection.latency_max_ms
    what: C with contact detection, every touchdown of three timing cases; issue 16's "detected within 20 ms whatever the plan says"
    comparison: "<="
    bound: 20
    unit: ms
  - key: detection.any_fall
    what: C with contact detection, no case falls
    comparison: false

  # --- every robot (issue 15; robots.py, tools/experiments/robots.yaml): the sitting runs, A, B and C ---
  - key: robots.dmc_jaxon.sitting.fell
    what: "dmc_jaxon, default sitting (POSITION): no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.dmc_jaxon.sitting.faults
    what: "dmc_jaxon, default sitting (POSITION): no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.dmc_jaxon.torque.fell
    what: "dmc_jaxon, torque-controlled sitting: no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.dmc_jaxon.torque.faults
    what: "dmc_jaxon, torque-controlled sitting: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.dmc_jaxon.push.fell
    what: "dmc_jaxon, A, pushes scaled to the weight: no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.dmc_jaxon.push.faults
    what: "dmc_jaxon, A, pushes scaled to the weight: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.dmc_jaxon.torque.thigh_fz_rms_pct_bw
    what: "dmc_jaxon, torque-controlled sitting, thighs' estimate RMS; issue 15: dmc_jaxon's bound (issue 5), 5 % static"
    comparison: "<="
    bound: 5
    unit: "%"
  - key: robots.dmc_jaxon.push.thigh_fz_rms_pct_bw
    what: "dmc_jaxon, A, thighs' estimate RMS from the first push; issue 15: 10 % pushed"
    comparison: "<="
    bound: 10
    unit: "%"
  - key: robots.dmc_jaxon.torque.fz_sum_abs_error_pct
    what: "dmc_jaxon, torque-controlled sitting, summed contact f_z vs the weight; issue 15: within 2 %"
    comparison: "<="
    bound: 2
    unit: "%"
  - key: robots.jaxon_jvrc.sitting.fell
    what: "jaxon_jvrc, default sitting (POSITION): no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.jaxon_jvrc.sitting.faults
    what: "jaxon_jvrc, default sitting (POSITION): no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.torque.fell
    what: "jaxon_jvrc, torque-controlled sitting: no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.jaxon_jvrc.torque.faults
    what: "jaxon_jvrc, torque-controlled sitting: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.push.fell
    what: "jaxon_jvrc, A, pushes scaled to the weight: no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.jaxon_jvrc.push.faults
    what: "jaxon_jvrc, A, pushes scaled to the weight: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.torque.thigh_fz_rms_pct_bw
    what: "jaxon_jvrc, torque-controlled sitting, thighs' estimate RMS; issue 15: dmc_jaxon's bound (issue 5), 5 % static"
    comparison: "<="
    bound: 5
    unit: "%"
  - key: robots.jaxon_jvrc.push.thigh_fz_rms_pct_bw
    what: "jaxon_jvrc, A, thighs' estimate RMS from the first push; issue 15: 10 % pushed"
    comparison: "<="
    bound: 10
    unit: "%"
  - key: robots.jaxon_jvrc.torque.fz_sum_abs_error_pct
    what: "jaxon_jvrc, torque-controlled sitting, summed contact f_z vs the weight; issue 15: within 2 %"
    comparison: "<="
    bound: 2
    unit: "%"
  - key: robots.talos.sitting.fell
    what: "talos, default sitting (POSITION): no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.talos.sitting.faults
    what: "talos, default sitting (POSITION): no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.torque.fell
    what: "talos, torque-controlled sitting: no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.talos.torque.faults
    what: "talos, torque-controlled sitting: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.push.fell
    what: "talos, A, pushes scaled to the weight: no fall (issue 15: sitting_torque and A hold)"
    comparison: false
  - key: robots.talos.push.faults
    what: "talos, A, pushes scaled to the weight: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.torque.thigh_fz_rms_pct_bw
    what: "talos, torque-controlled sitting, thighs' estimate RMS; issue 15: dmc_jaxon's bound (issue 5), 5 % static"
    comparison: "<="
    bound: 5
    unit: "%"
  - key: robots.talos.push.thigh_fz_rms_pct_bw
    what: "talos, A, thighs' estimate RMS from the first push; issue 15: 10 % pushed"
    comparison: "<="
    bound: 10
    unit: "%"
  - key: robots.talos.torque.fz_sum_abs_error_pct
    what: "talos, torque-controlled sitting, summed contact f_z vs the weight; issue 15: within 2 %"
    comparison: "<="
    bound: 2
    unit: "%"
  - key: robots.jaxon_jvrc.impact.compliance.fell
    what: "jaxon_jvrc, B with its own arm posture (robots.yaml), compliance control, nominal strike: no fall"
    comparison: false
  - key: robots.jaxon_jvrc.impact.compliance.faults
    what: "jaxon_jvrc, B with its own arm posture, compliance control: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.impact.torque.fell
    what: "jaxon_jvrc, B with its own arm posture (robots.yaml), torque control, nominal strike: no fall"
    comparison: false
  - key: robots.jaxon_jvrc.impact.torque.faults
    what: "jaxon_jvrc, B with its own arm posture, torque control: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.impact.compliance.fell
    what: "talos, B with its own arm posture (robots.yaml), compliance control, nominal strike: no fall"
    comparison: false
  - key: robots.talos.impact.compliance.faults
    what: "talos, B with its own arm posture, compliance control: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.impact.torque.fell
    what: "talos, B with its own arm posture (robots.yaml), torque control, nominal strike: no fall"
    comparison: false
  - key: robots.talos.impact.torque.faults
    what: "talos, B with its own arm posture, torque control: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.impact.reduction_pct
    what: "jaxon_jvrc, B with its own arm posture, nominal strike: torque control's peak force below compliance control's (the paper's Fig. 7 claim; null: B did not run or a mode gave no peak, a miss)"
    comparison: ">"
    bound: 0
    unit: "%"
  - key: robots.talos.impact.reduction_pct
    what: "talos, B with its own arm posture, nominal strike: torque control's peak force below compliance control's (the paper's Fig. 7 claim; null: B did not run or a mode gave no peak, a miss)"
    comparison: ">"
    bound: 0
    unit: "%"
  - key: robots.dmc_jaxon.sideways.achieved_pct
    what: "dmc_jaxon, C with its own motion file (robots.yaml), nominal plant; issue 15: C >= 90 % of its planned distance on each robot (not run: not measured, a miss)"
    comparison: ">="
    bound: 90
    unit: "%"
  - key: robots.dmc_jaxon.sideways.fell
    what: "dmc_jaxon, C with its own motion file: no fall"
    comparison: false
  - key: robots.dmc_jaxon.sideways.faults
    what: "dmc_jaxon, C with its own motion file: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.sideways.achieved_pct
    what: "jaxon_jvrc, C with its own motion file (robots.yaml), nominal plant; issue 15: C >= 90 % of its planned distance on each robot (not run: not measured, a miss)"
    comparison: ">="
    bound: 90
    unit: "%"
  - key: robots.jaxon_jvrc.sideways.fell
    what: "jaxon_jvrc, C with its own motion file: no fall"
    comparison: false
  - key: robots.jaxon_jvrc.sideways.faults
    what: "jaxon_jvrc, C with its own motion file: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.sideways.achieved_pct
    what: "talos, C with its own motion file (robots.yaml), nominal plant; issue 15: C >= 90 % of its planned distance on each robot (not run: not measured, a miss)"
    comparison: ">="
    bound: 90
    unit: "%"
  - key: robots.talos.sideways.fell
    what: "talos, C with its own motion file: no fall"
    comparison: false
  - key: robots.talos.sideways.faults
    what: "talos, C with its own motion file: no firmware fault"
    comparison: "<="
    bound: 0
    unit: ""

  # --- robustness under the error budget (issue 16; robustness.py, scenarios/fragments/error_budget.yaml) ---
  - key: robustness.C.median_pct
    what: C hand-made over 20 whole-budget draws, median achieved / planned
    comparison: ">="
    bound: 95
    unit: "%"
  - key: robustness.C.worst_pct
    what: C hand-made over the draws, worst achieved / planned
    comparison: ">="
    bound: 85
    unit: "%"
  - key: robustness.C.drift_abs_median_m
    what: C hand-made over the draws, median |x drift|
    comparison: "<="
    bound: 0.03
    unit: m
  - key: robustness.C.falls
    what: C hand-made, no draw falls
    comparison: "<="
    bound: 0
    unit: ""
  - key: robustness.C.faults
    what: C hand-made, no draw faults
    comparison: "<="
    bound: 0
    unit: ""
  - key: robustness.C.single_min_pct
    what: C hand-made, every budget entry alone achieves 90 % of the plan
    comparison: ">="
    bound: 90
    unit: "%"
  - key: robustness.C.thigh_loaded_err_median_pct_bw
    what: C hand-made, thighs loaded, median |error| of their summed f_z estimate (median over the draws)
    comparison: "<="
    bound: 3
    unit: "%"
  - key: robustness.C.thigh_loaded_err_p90_pct_bw
    what: C hand-made, thighs loaded, 90th percentile of that error (median over the draws)
    comparison: "<="
    bound: 8
    unit: "%"
  - key: robustness.A.falls
    what: A, no draw or single entry falls
    comparison: "<="
    bound: 0
    unit: ""
  - key: robustness.A.thigh_fz_rms_median_pct_bw
    what: A, thigh f_z estimation error RMS, median over the draws (the pushed bound; issue 16 asks 5 % static)
    comparison: "<="
    bound: 10
    unit: "%"
  - key: robustness.A.static_thigh_fz_rms_median_pct_bw
    what: A, thigh f_z estimation error RMS before the first push, median over the draws; issue 16's 5 % static
    comparison: "<="
    bound: 5
    unit: "%"
  - key: robustness.A.unsettled
    what: A, every push of every draw and single entry followed by the ZMP's return within 1 s (issue 16)
    comparison: "<="
    bound: 0
    unit: ""

  # --- the online layer's health on every online run (summary.json online, sim/metrics.hpp OnlineHealth): in a
  # healthy run it refuses nothing and never falls back; a moment-relaxed distribution can be by design ---
  - key: sitting_torque.online_must_be_zero
    what: "the torque-controlled sitting: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: sitting_push.online_must_be_zero
    what: "experiment A's run: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: impact.side.online_must_be_zero_total
    what: "B, arm out to the side, the torque-controlled runs at every height: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: impact.front.online_must_be_zero_total
    what: "B, forearm in front, the torque-controlled runs at every height: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: push_sweep.survived_online_must_be_zero_total
    what: "A's push sweep, the pushes survived: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (the failed ones fall: not checked)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: detection.online_must_be_zero_total
    what: "C with the contact detection on, every timing case: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command"
    comparison: "<="
    bound: 0
    unit: ""
  - key: sideways.online_must_be_zero_total
    what: "C hand-made, the five cases summed: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: sideways_planned.online_must_be_zero_total
    what: "C on the planner's plan, the five cases summed: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robustness.online_unhealthy_runs
    what: "A and C hand-made under the error budget, draws and single entries: no run with an online refusal or fallback, or without a summary"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.dmc_jaxon.torque.online_must_be_zero
    what: "dmc_jaxon, torque-controlled sitting: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.dmc_jaxon.push.online_must_be_zero
    what: "dmc_jaxon, A, pushes scaled to the weight: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.dmc_jaxon.sideways.online_must_be_zero
    what: "dmc_jaxon, C with its own motion file: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.torque.online_must_be_zero
    what: "jaxon_jvrc, torque-controlled sitting: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.push.online_must_be_zero
    what: "jaxon_jvrc, A, pushes scaled to the weight: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.sideways.online_must_be_zero
    what: "jaxon_jvrc, C with its own motion file: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.torque.online_must_be_zero
    what: "talos, torque-controlled sitting: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.push.online_must_be_zero
    what: "talos, A, pushes scaled to the weight: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.sideways.online_must_be_zero
    what: "talos, C with its own motion file: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.jaxon_jvrc.impact.torque.online_must_be_zero
    what: "jaxon_jvrc, B with its own arm posture, torque control: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""
  - key: robots.talos.impact.torque.online_must_be_zero
    what: "talos, B with its own arm posture, torque control: no refused plan sample, held joint sample, skipped IMU sample, non-finite force reading, distribution fallback or replaced command (summary.json online.must_be_zero_total)"
    comparison: "<="
    bound: 0
    unit: ""

  # --- the replay page (issue 18) ---
  - key: replay.page_MB
    what: the replay page of a 22 s run stays small enough to open and mail (three.js and 50 frames/s inlined)
    comparison: "<="
    bound: 10
    unit: MB

  # --- CI ---
  - key: ci.wall_s
    what: the clean-clone CI run (scripts/test.sh) within an hour
    comparison: "<="
    bound: 3600
    unit: s
  # --- the main job (issue 17: within 60 minutes on this 2-core machine) ---
  - key: main.wall_s
    what: the main job (scripts/main.sh) up to the summary, its build step included (incremental on a checkout that has built before)
    comparison: "<="
    bound: 3600
    unit: s
