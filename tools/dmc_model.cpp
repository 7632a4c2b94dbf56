// dmc-model: inspect and validate a robot description.
//   dmc-model info FILE                         DOF, mass, links, joints, motors, sensors, contacts
//   dmc-model check FILE [--strict]             every warning of the load; --strict: they are errors
//   dmc-model init URDF --out SIDE.yaml         a side-file skeleton to fill in
//   dmc-model check-dynamics FILE [--samples N] [--tolerance T] [--seed S] [--json OUT]
//                                               M, g, ID against Simbody on N random states
// FILE is a dmc side file (.yaml) or a URDF. Exit status: 0 ok, 1 invalid input or failed check, 2 usage.
#include <dmc/dmc.hpp>
#include <dmc/urdf.hpp>

#include "cli_number.hpp"
#include "dynamics_check.hpp"

#include "../src/config/json.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <fstream>
#include <stdexcept>
#include <string>

namespace {

const char* jointTypeName(dmc::JointType t) {
  switch (t) {
    case dmc::JointType::FreeFlyer: return "free-flyer";
    case dmc::JointType::Fixed: return "fixed";
    case dmc::JointType::Revolute: return "revolute";
    case dmc::JointType::Prismatic: return "prismatic";
  }
  return "?";
}

int usage(FILE* out) {
  std::fprintf(out,
               "usage: dmc-model info FILE\n"
               "       dmc-model check FILE [--strict]\n"
               "       dmc-model init URDF --out SIDE.yaml\n"
               "       dmc-model check-dynamics FILE [--samples N] [--tolerance T] [--seed S] [--json OUT]\n"
               "FILE: a dmc robot side file (.yaml) or a URDF.\n");
  return out == stdout ? 0 : 2;
}

void printInfo(const dmc::Model& m) {
  std::printf("robot %s\n", m.name.c_str());
  std::printf("  nq %d  nv %d  bodies %d  actuated joints %d  root %s\n", m.nq, m.nv, m.nbodies, m.numActuated(),
              jointTypeName(m.rootJoint));
  std::printf("  total mass %.3f kg\n", m.totalMass());
  dmc::Data d(m);
  const dmc::VecX q0 = dmc::neutral(m);
  const dmc::Vec3 c = dmc::centerOfMass(m, d, q0);
  std::printf("  CoM at neutral (root frame) [%.4f %.4f %.4f] m\n", c.x(), c.y(), c.z());
  std::printf("bodies (links merged by fixed joints are listed under their body):\n");
  for (dmc::Index b = 0; b < m.nbodies; ++b) {
    const auto& I = m.inertia[b];
    std::printf("  %2d %-18s mass %7.3f kg  parent %-18s\n", b, m.bodyNames[b].c_str(), I.mass,
                b > 0 ? m.bodyNames[m.parent[b]].c_str() : "(world)");
    for (const auto& f : m.frames)
      if (f.type == dmc::FrameType::Link && f.body == b && f.name != m.bodyNames[b])
        std::printf("       + %s (fixed)\n", f.name.c_str());
  }
  std::printf("joints: name type axis [lower, upper] rad  vel rad/s  effort Nm | motor Kt gear J_rotor R L V\n");
  for (dmc::Index b = 1; b < m.nbodies; ++b) {
    const int iq = m.idxQ[b], iv = m.idxV[b];
    const auto& ax = m.jointAxis[b];
    std::printf("  %-14s %-9s [%5.2f %5.2f %5.2f] [%7.3f, %7.3f] %5.1f %6.1f", m.jointNames[b].c_str(),
                jointTypeName(m.jointType[b]), ax.x(), ax.y(), ax.z(), m.lowerPositionLimit[iq],
                m.upperPositionLimit[iq], m.velocityLimit[iv], m.effortLimit[iv]);
    const auto& mo = m.motors[b];
    if (mo.present)
      std::printf(" | %s %.4f %.2f %.1e %.3f %.1e %.0f\n", mo.type.c_str(), mo.torque_constant, mo.gear_ratio,
                  mo.rotor_inertia, mo.resistance, mo.inductance, mo.bus_voltage);
    else
      std::printf(" | (no motor data)\n");
  }
  std::printf("force sensors:\n");
  for (const auto& s : m.forceSensors) {
    const auto& f = m.frames[s.frame];
    std::printf("  %-12s on %-14s at [%.4f %.4f %.4f]\n", s.name.c_str(), m.bodyNames[f.body].c_str(),
                f.placement.p.x(), f.placement.p.y(), f.placement.p.z());
  }
  std::printf("IMUs:\n");
  for (const auto& s : m.imus) std::printf("  %-12s on %s\n", s.name.c_str(), m.bodyNames[m.frames[s.frame].body].c_str());
  std::printf("contacts: name body size(m) sensor\n");
  for (const auto& c : m.contacts) {
    const auto& f = m.frames[c.frame];
    std::printf("  %-16s on %-14s %.3f x %.3f  %s", c.name.c_str(), m.bodyNames[f.body].c_str(), c.size_x, c.size_y,
                c.sensed() ? m.forceSensors[c.sensor].name.c_str() : "(unsensed: estimated)");
    if (std::isfinite(c.maxNormalForce)) std::printf("  f_z <= %.0f N", c.maxNormalForce);
    std::printf("\n");
  }
  std::printf("contact spheres: %zu\n", m.contactSpheres.size());
}

/// dmc-model check: the load's warnings, one a line; under --strict the load fails listing them.
int runCheck(const std::string& file, bool strict) {
  dmc::urdf::LoadReport report;
  dmc::urdf::LoadOptions o;
  o.report = &report;
  o.strict = strict;
  const dmc::Model m = dmc::urdf::loadRobot(file, o);
  for (const auto& w : report.warnings) std::printf("warning [%s] %s\n", w.code.c_str(), w.message.c_str());
  std::size_t resolved = 0;
  for (const auto& f : report.meshes) resolved += f.path.empty() ? 0 : 1;
  std::printf("%s: loads: nq %d nv %d, %d bodies, %.3f kg; %zu warning(s); meshes %zu of %zu resolve\n", file.c_str(),
              m.nq, m.nv, m.nbodies, m.totalMass(), report.warnings.size(), resolved, report.meshes.size());
  return 0;
}

/// dmc-model init: writes the skeleton (never over an existing file).
int runInit(const std::string& urdf, const std::string& out) {
  namespace fs = std::filesystem;
  if (out.empty()) {
    std::fprintf(stderr, "dmc-model: init needs --out SIDE.yaml\n");
    return 2;
  }
  if (fs::exists(out)) throw dmc::RuntimeError(out + ": exists; init does not overwrite a side file");
  const fs::path outDir = fs::absolute(out).parent_path();
  const std::string rel = fs::relative(fs::absolute(urdf), outDir).generic_string();
  std::vector<std::string> warnings;
  const std::string text = dmc::urdf::sideFileSkeleton(urdf, rel, &warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "warning [imu_not_on_root] %s: %s\n", urdf.c_str(), w.c_str());
  std::ofstream f(out);
  f << text;
  if (!f) throw dmc::RuntimeError(out + ": cannot be written");
  std::printf("%s: skeleton for %s written; replace every %s, then `dmc-model check %s`\n", out.c_str(),
              urdf.c_str(), dmc::urdf::kFillIn, out.c_str());
  return 0;
}

}  // namespace

namespace {
/// The check's figures for the results summary (tools/experiments/summarize.py).
void writeDynamicsReport(const std::string& path, const std::string& robot, const dmc::sim::DynamicsCheckResult& r, double tol) {
  using dmc::config::jsonNumber;
  std::ofstream js(path);
  js << "{\"robot\": " << dmc::config::jsonString(robot) << ", \"samples\": " << r.samples
     << ", \"max_rel_error\": " << jsonNumber(r.worst()) << ", \"max_rel_error_M\": " << jsonNumber(r.massMatrix)
     << ", \"max_rel_error_g\": " << jsonNumber(r.gravity) << ", \"max_rel_error_id\": " << jsonNumber(r.inverseDynamics)
     << ", \"tolerance\": " << jsonNumber(tol) << "}\n";
  if (!js) throw dmc::RuntimeError(path + ": cannot write the dynamics report");
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(stderr);
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") return usage(stdout);
  if (argc < 3) return usage(stderr);
  const std::string file = argv[2];
  int samples = 100;
  double tol = 1e-9;
  unsigned long long seed = 1;
  std::string jsonOut, out;
  bool strict = false;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "dmc-model: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--samples") samples = static_cast<int>(dmc::sim::cli::whole(value("--samples"), 1, 10000000));
      else if (a == "--tolerance") tol = dmc::sim::cli::number(value("--tolerance"), 1e-300, 1.0);
      else if (a == "--seed") seed = static_cast<unsigned long long>(dmc::sim::cli::whole(value("--seed"), 0, std::numeric_limits<long long>::max()));
      else if (a == "--json") jsonOut = value("--json");
      else if (a == "--out") out = value("--out");
      else if (a == "--strict") strict = true;
      else {
        std::fprintf(stderr, "dmc-model: unknown option '%s'\n", a.c_str());
        return usage(stderr);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dmc-model: bad value for %s: %s\n", a.c_str(), e.what());
      return 2;
    }
  }
  if (samples < 1) {
    std::fprintf(stderr, "dmc-model: --samples must be >= 1\n");
    return 2;
  }
  try {
    if (cmd == "check") return runCheck(file, strict);
    if (cmd == "init") return runInit(file, out);
    const dmc::Model m = dmc::urdf::loadRobot(file);
    if (cmd == "info") {
      printInfo(m);
      return 0;
    }
    if (cmd == "check-dynamics") {
      const auto r = dmc::sim::checkDynamicsAgainstSimbody(m, dmc::urdf::resolveUrdfPath(file), samples, seed);
      std::printf("%s: %d random states against Simbody (relative Frobenius error, largest)\n", file.c_str(), r.samples);
      std::printf("  mass matrix        %.3e\n  gravity            %.3e\n  inverse dynamics   %.3e\n", r.massMatrix,
                  r.gravity, r.inverseDynamics);
      std::printf("  largest relative error %.3e (tolerance %.1e): %s\n", r.worst(), tol, r.worst() <= tol ? "PASS" : "FAIL");
      if (!jsonOut.empty()) writeDynamicsReport(jsonOut, file, r, tol);
      return r.worst() <= tol ? 0 : 1;
    }
    std::fprintf(stderr, "dmc-model: unknown command '%s'\n", cmd.c_str());
    return usage(stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dmc-model: error: %s\n", e.what());
    return 1;
  }
}
