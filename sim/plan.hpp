// Time-varying plans for dmc::OnlineSystem: uniformly sampled references (q, v, a, planned joint torques,
// contact states and reference wrenches), the plan file that carries them between the motion generators
// (keyframes, the planner) and dmc-cosim, and sampling at any instant.
//
// Plan file (CSV, one row per sample, strictly increasing t_s; a header row of column names; lines that
// start with '#' are comments). Columns, for a floating-base robot (dmc conventions, docs/conventions):
//   t_s | root_x_m root_y_m root_z_m root_qx root_qy root_qz root_qw | <joint>_q_rad ...
//   | root_vx_local_mps .. root_wz_local_radps | <joint>_dq_radps ...
//   | root_ax_local_mps2 .. root_dwz_local_radps2 | <joint>_ddq_radps2 ...
//   | <joint>_tau_Nm ... (planned torques added to the inverse dynamics' -- the planner's own torque trajectory)
//   | per contact: <contact>_in_contact (0/1), <contact>_{fx,fy,fz}_N, <contact>_{nx,ny,nz}_Nm (contact frame),
//     <contact>_fzmax_N
// Joints in model order (actuated one-degree-of-freedom joints), contacts in model.contacts order.
#pragma once

#include <dmc/model.hpp>
#include <dmc/online_system.hpp>

#include <string>
#include <vector>

namespace dmc::sim {

struct PlanTrajectory {
  double dt = 0.002;                 ///< s between samples
  bool floatingBase = true;          ///< q[3..6] is the root quaternion (interpolated as one)
  std::vector<PlanSample> samples;   ///< samples[k] at t = k dt
  double duration() const { return samples.empty() ? 0.0 : dt * static_cast<double>(samples.size() - 1); }

  /// The plan at time t (clamped to [0, duration]): q, v, a, tau and the wrenches interpolated linearly
  /// (root orientation by normalized quaternion interpolation), contact states and fzMax of the sample at
  /// or before t - contactShift; a contact out of contact has a zero wrench. A positive contactShift makes
  /// the controller believe in each contact change that much later than the motion brings it (contacts
  /// "early" for the robot); its wrenches then come stepwise from that earlier sample, consistent with the
  /// believed contact states. `out` must have the plan's sizes (it is reused: no allocation).
  void sampleAt(double t, PlanSample& out, double contactShift = 0.0) const;
};

/// Column names of the plan file for this model, in file order.
std::vector<std::string> planColumns(const Model& m);
/// Writes a plan file; a header comment carries `comment` (RuntimeError when it cannot be written).
void writePlanCsv(const Model& m, const PlanTrajectory& plan, const std::string& path, const std::string& comment = "");
/// Reads a plan file for this model. Errors (ConfigError) name the file, the line and the column: missing
/// or unknown columns, non-numbers, non-finite values, time steps that are not uniform, a root quaternion
/// that is not unit length, an in_contact value other than 0 or 1.
PlanTrajectory readPlanCsv(const Model& m, const std::string& path);

}  // namespace dmc::sim
