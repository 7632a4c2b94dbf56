#include "planning.hpp"

#include "../../src/config/yaml_reader.hpp"

#include <dmc/errors.hpp>
#include <dmc/urdf.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace dmc::plan {

const char* const kTermNames[kTerms] = {"fitness", "goal",   "tracking", "fall",    "slip",     "torque",    "velocity",
                                        "force",   "effort", "invalid",  "dx_m",    "dy_m",     "planned_dy_m"};

namespace {

using config::Yaml;

std::string absolute(const std::string& base, const std::string& rel) {
  const std::filesystem::path p(rel);
  return (p.is_absolute() ? p : std::filesystem::absolute(std::filesystem::path(base).parent_path() / p)).lexically_normal().string();
}

std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);  // round-trips
  return b;
}

std::vector<std::string> stringList(const Yaml& y) {
  std::vector<std::string> r;
  y.forEachListItem([&](const Yaml& i) { r.push_back(i.str()); });
  return r;
}

double rounded(const Variable& v, double x) {
  if (v.step > 0) x = std::clamp(std::round(x / v.step) * v.step, v.lower, v.upper);
  return x;
}

void readGoal(const Yaml& g, Planning& p) {
  g.allowOnly({"root_displacement_m"});
  const Yaml d = g.child("root_displacement_m");
  std::vector<double> v;
  d.forEachListItem([&](const Yaml& i) { v.push_back(i.num()); });
  if (v.size() != 2) d.fail("must be [x, y] (m, world)");
  p.goalX = v[0];
  p.goalY = v[1];
  if (std::hypot(p.goalX, p.goalY) < 1e-3) d.fail("the goal must move the root (at least 1 mm)");
}

/// The template: its cycles (the verification runs them all). `key`: the planning file's motion key.
void readTemplate(const Yaml& key, Planning& p) {
  p.motionTemplate = sim::MotionTemplate::load(p.motion);
  const std::optional<double> cycles = p.motionTemplate.number("cycles");
  if (!cycles || !p.motionTemplate.has("cycle")) key.fail("the motion template must have cycle keyframes and cycles: N");
  p.motionCycles = static_cast<int>(*cycles);
}

void readEvaluation(const Yaml& e, Planning& p) {
  e.allowOnly({"cycles", "end_hold_s", "scenario_edits", "motion_edits"});
  if (e.has("cycles")) {
    const double c = e.child("cycles").positive();
    if (c != std::floor(c) || c > p.motionCycles)
      e.child("cycles").fail("must be a whole number 1 .. the motion's cycles (" + std::to_string(p.motionCycles) + ")");
    p.evalCycles = static_cast<int>(c);
  }
  if (e.has("end_hold_s")) {
    p.evalEndHold = e.child("end_hold_s").num();
    if (p.evalEndHold < 0) e.child("end_hold_s").fail("must be >= 0");
  }
  if (e.has("scenario_edits")) p.scenarioEdits = stringList(e.child("scenario_edits"));
  if (e.has("motion_edits")) p.motionEdits = stringList(e.child("motion_edits"));
}

void readLimits(const Yaml& l, Planning& p) {
  l.allowOnly({"contact_force_N", "slip_scale_m", "slip_load_N"});
  if (l.has("contact_force_N")) p.contactForceLimit = l.child("contact_force_N").positive();
  if (l.has("slip_scale_m")) p.slipScale = l.child("slip_scale_m").positive();
  if (l.has("slip_load_N")) p.slipLoadN = l.child("slip_load_N").positive();
}

void readWeights(const Yaml& w, Weights& W) {
  w.allowOnly({"goal", "tracking", "fall", "slip", "torque", "velocity", "force", "effort", "invalid"});
  auto rd = [&](const char* k, double& v) {
    if (!w.has(k)) return;
    v = w.child(k).num();
    if (v < 0) w.child(k).fail("must be >= 0");
  };
  rd("goal", W.goal); rd("tracking", W.tracking); rd("fall", W.fall); rd("slip", W.slip); rd("torque", W.torque);
  rd("velocity", W.velocity); rd("force", W.force); rd("effort", W.effort); rd("invalid", W.invalid);
}

/// One variable; its start value defaults to the template's own (the search starts from the hand-made motion).
Variable readVariable(const Yaml& y, const Planning& p) {
  y.allowOnly({"name", "lower", "upper", "initial", "step", "keys"});
  Variable v;
  v.name = y.child("name").str();
  for (const Variable& o : p.variables)
    if (o.name == v.name) y.child("name").fail("'" + v.name + "' is already a variable");
  v.lower = y.child("lower").num();
  v.upper = y.child("upper").num();
  if (!(v.lower < v.upper)) y.fail("needs lower < upper");
  if (y.has("step")) v.step = y.child("step").positive();
  y.child("keys").forEachMapItem([&](const std::string& k, const Yaml& f) {
    try {
      config::splitKeyPath(k, "keys");
    } catch (const ConfigError&) {
      f.fail("'" + k + "' has an empty key in its path");
    }
    v.keys.emplace_back(k, f.num());
  });
  if (v.keys.empty()) y.child("keys").fail("a variable must set at least one key of the motion");
  std::string from;
  if (y.has("initial")) {
    v.initial = y.child("initial").num();
  } else {
    const std::optional<double> t = p.motionTemplate.number(v.keys[0].first);
    if (t && v.keys[0].second != 0) v.initial = *t / v.keys[0].second;
    else from = " (no number at " + v.keys[0].first + " in the template)";
  }
  if (!(v.initial >= v.lower && v.initial <= v.upper))
    y.fail("the start value " + exact(v.initial) + from + " is outside [lower, upper] (give initial:)");
  return v;
}

/// A whole number in [0, max] (the message's range text), as T.
template <class T>
T wholeNumber(const Yaml& y, double max, const std::string& range) {
  const double v = y.num();
  if (v < 0 || v != std::floor(v) || v > max) y.fail("must be a whole number " + range);
  return static_cast<T>(v);
}

Stage readStage(const Yaml& y, bool first, std::size_t variables) {
  y.allowOnly({"algorithm", "evaluations", "population"});
  Stage st;
  st.algorithm = y.child("algorithm").str();
  if (!knownAlgorithm(st.algorithm)) y.child("algorithm").fail("unknown (isres, esch, crs2; local: bobyqa, sbplx, neldermead, cobyla)");
  if (first && !globalAlgorithm(st.algorithm)) y.child("algorithm").fail("the first stage must be a global method");
  const double e = y.child("evaluations").positive();
  if (e != std::floor(e) || e > 1e7) y.child("evaluations").fail("must be a whole number");
  st.evaluations = static_cast<int>(e);
  if (y.has("population")) {
    const double pop = y.child("population").positive();
    if (pop != std::floor(pop) || pop < 2 || pop > 1e5) y.child("population").fail("must be a whole number >= 2");
    st.population = static_cast<int>(pop);
    if (st.algorithm == "crs2" && pop < static_cast<double>(variables + 1))
      y.child("population").fail("CRS2 needs a population of at least the variables + 1 (" + std::to_string(variables + 1) + ")");
  }
  return st;
}

void readRobust(const Yaml& r, Planning& p) {
  r.allowOnly({"conditions", "budget", "fitness", "seed"});
  p.robust.conditions = wholeNumber<int>(r.child("conditions"), 1000, "1 .. 1000");
  if (p.robust.conditions < 1) r.child("conditions").fail("must be a whole number 1 .. 1000");
  p.robust.budgetAsGiven = r.child("budget").str();
  p.robust.budget = absolute(p.path, p.robust.budgetAsGiven);
  if (!std::filesystem::is_regular_file(p.robust.budget)) r.child("budget").fail("no such file: " + p.robust.budget);
  if (r.has("fitness")) {
    const std::string f = r.child("fitness").str();
    if (f != "worst" && f != "mean") r.child("fitness").fail("must be worst or mean");
    p.robust.worst = f == "worst";
  }
  if (r.has("seed")) p.robust.seed = wholeNumber<std::uint64_t>(r.child("seed"), 4e9, "0 .. 4e9");
}

/// A scenario fragment as --set edits: one per scalar, sequences of scalars as flow lists.
void fragmentEdits(const YAML::Node& n, const std::string& prefix, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) fragmentEdits(kv.second, (prefix.empty() ? "" : prefix + ".") + kv.first.as<std::string>(), out);
  } else if (n.IsSequence()) {
    std::string list;
    for (const auto& item : n) list += (list.empty() ? "" : ", ") + item.as<std::string>();
    out.push_back(prefix + "=[" + list + "]");
  } else if (n.IsScalar()) {
    out.push_back(prefix + "=" + n.as<std::string>());
  }
}

void readSearch(const Yaml& s, Planning& p) {
  s.allowOnly({"seed", "batch", "stages"});
  if (s.has("seed")) p.search.seed = wholeNumber<std::uint64_t>(s.child("seed"), 4e9, "0 .. 4e9");
  if (s.has("batch")) p.batch = wholeNumber<std::size_t>(s.child("batch"), 1e4, "0 .. 10000 (0: the worker count)");
  s.child("stages").forEachListItem(
      [&](const Yaml& y) { p.search.stages.push_back(readStage(y, p.search.stages.empty(), p.variables.size())); });
  if (p.search.stages.empty()) s.child("stages").fail("needs at least one stage");
  for (const Variable& v : p.variables) {
    p.search.lower.push_back(v.lower);
    p.search.upper.push_back(v.upper);
    p.search.x0.push_back(v.initial);
  }
}

}  // namespace

Planning loadPlanning(const std::string& path, const std::vector<std::string>& edits) {
  YAML::Node root = config::parseConfigFile(path);
  config::applyEdits(root, edits);
  const Yaml top = Yaml::config(root, edits.empty() ? path : path + " (with --set edits)");
  top.allowOnly({"format", "scenario", "motion", "goal", "evaluation", "limits", "weights", "variables", "search", "robust"});
  if (top.child("format").num() != 1.0) top.child("format").fail("unsupported format (this dmc reads format 1)");
  Planning p;
  p.path = path;
  p.scenario = absolute(path, top.child("scenario").str());
  p.motion = absolute(path, top.child("motion").str());
  readGoal(top.child("goal"), p);
  readTemplate(top.child("motion"), p);
  if (top.has("evaluation")) readEvaluation(top.child("evaluation"), p);
  if (top.has("limits")) readLimits(top.child("limits"), p);
  if (top.has("weights")) readWeights(top.child("weights"), p.weights);
  top.child("variables").forEachListItem([&](const Yaml& y) { p.variables.push_back(readVariable(y, p)); });
  if (p.variables.empty()) top.child("variables").fail("needs at least one variable");
  readSearch(top.child("search"), p);
  if (top.has("robust")) readRobust(top.child("robust"), p);
  // Every key must exist where the motion reader expects it: read the starting candidate now, so a typo
  // fails here, naming the key, and not as an invalid candidate in every evaluation.
  sim::loadScenario(p.scenario, p.scenarioEdits);
  if (p.robust.conditions > 0) sim::loadScenario(p.scenario, conditionEdits(p, 1));  // the fragment's keys too
  for (bool full : {false, true}) p.motionTemplate.withEdits(candidateEdits(p, p.search.x0, full));
  return p;
}

std::vector<std::string> candidateEdits(const Planning& p, const std::vector<double>& x, bool full) {
  if (x.size() != p.variables.size()) throw std::logic_error("candidate of the wrong size");
  std::vector<std::string> e = p.motionEdits;
  if (!full) {
    e.push_back("cycles=" + std::to_string(p.evalCycles));
    e.push_back("end_hold_s=" + exact(p.evalEndHold));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Variable& v = p.variables[i];
    const double value = rounded(v, x[i]);
    for (const auto& [key, factor] : v.keys) e.push_back(key + "=" + exact(factor * value));
  }
  return e;
}

std::vector<std::string> conditionEdits(const Planning& p, int k) {
  std::vector<std::string> e = p.scenarioEdits;
  fragmentEdits(config::parseConfigFile(p.robust.budget), "", e);
  const std::string seed = std::to_string(p.robust.seed + static_cast<std::uint64_t>(k));
  e.push_back("plant_errors.seed=" + seed);
  e.push_back("seed=" + seed);
  return e;
}

EvaluationInputs loadEvaluationInputs(const Planning& p) {
  EvaluationInputs in{sim::loadScenario(p.scenario, p.scenarioEdits), {}, nullptr};
  for (int k = 1; k <= p.robust.conditions; ++k) in.conditions.push_back(sim::loadScenario(p.scenario, conditionEdits(p, k)));
  in.robot = sim::Robot::load(in.scenario.robot);
  return in;
}

namespace {
/// One run of candidate x in scenario `scenario` (evaluateCandidate's values).
std::vector<double> evaluateIn(const Planning& p, const sim::Robot& robot, const sim::Scenario& scenario,
                               const std::vector<double>& x, bool full, const std::string& outDir, std::string* failure) {
  std::vector<double> v(kTerms, 0.0);
  try {
    const Model& model = robot.model;
    sim::Scenario s = scenario;
    const sim::KeyframeMotion mo = p.motionTemplate.withEdits(candidateEdits(p, x, full));
    sim::RunOptions o;
    const sim::PlanTrajectory traj = sim::planFromKeyframes(model, mo, sim::initialConfiguration(model, s), &o.planReport);
    s.duration = traj.duration();
    o.outDir = outDir;
    o.plan = &traj;
    o.slipLoadN = p.slipLoadN;
    o.stopOnFall = outDir.empty();  // a fall ends an evaluation; a verification run is kept whole
    const sim::RunSummary r = sim::runScenario(robot, s, o);
    const double scale = full ? 1.0 : static_cast<double>(p.evalCycles) / p.motionCycles;
    const double gx = p.goalX * scale, gy = p.goalY * scale;
    v[kGoal] = std::hypot(r.achievedRootDx - gx, r.achievedRootDy - gy) / std::hypot(gx, gy);
    v[kTracking] = std::abs(r.achievedRootDy - r.plannedRootDy) / std::max(std::abs(r.plannedRootDy), 0.01);
    v[kFall] = (r.fell || r.faults) ? 1.0 : 0.0;
    v[kSlip] = r.handSlip / p.slipScale;
    v[kTorque] = std::max(0.0, o.planReport.torqueRatioMax - 1.0) + r.torqueLimitedFraction;
    v[kVelocity] = std::max(0.0, r.velocityRatioMax - 1.0);
    v[kForce] = std::max(0.0, r.peakContactForce / p.contactForceLimit - 1.0);
    v[kEffort] = r.effort;
    v[kDx] = r.achievedRootDx;
    v[kDy] = r.achievedRootDy;
    v[kPlannedDy] = r.plannedRootDy;
    for (int t = kGoal; t < kTerms; ++t)
      if (!std::isfinite(v[t])) throw dmc::RuntimeError(std::string("the ") + kTermNames[t] + " term is not finite");
  } catch (const std::exception& e) {
    v.assign(kTerms, 0.0);
    v[kInvalid] = 1.0;
    if (failure) *failure = e.what();
  }
  const Weights& w = p.weights;
  v[kFitness] = w.goal * v[kGoal] + w.tracking * v[kTracking] + w.fall * v[kFall] + w.slip * v[kSlip] + w.torque * v[kTorque] +
                w.velocity * v[kVelocity] + w.force * v[kForce] + w.effort * v[kEffort] + w.invalid * v[kInvalid];
  return v;
}
}  // namespace

std::vector<double> evaluateCandidate(const Planning& p, const EvaluationInputs& in, const std::vector<double>& x,
                                      bool full, const std::string& outDir, std::string* failure) {
  if (full || in.conditions.empty()) return evaluateIn(p, *in.robot, in.scenario, x, full, outDir, failure);
  std::vector<double> worst, mean(kTerms, 0.0);
  for (const sim::Scenario& s : in.conditions) {
    std::string why;
    const std::vector<double> v = evaluateIn(p, *in.robot, s, x, false, "", &why);
    if (failure && !why.empty() && failure->empty()) *failure = why;
    if (worst.empty() || v[kFitness] > worst[kFitness]) worst = v;
    for (int t = 0; t < kTerms; ++t) mean[t] += v[t] / static_cast<double>(in.conditions.size());
  }
  return p.robust.worst ? worst : mean;
}

std::string candidateMotionYaml(const Planning& p, const std::vector<double>& x) {
  return "# Written by dmc-plan from " + p.path + ": the template " + p.motion +
         " with the best candidate's values (sim/keyframes.hpp).\n" + p.motionTemplate.yamlWithEdits(candidateEdits(p, x, true)) +
         "\n";
}

}  // namespace dmc::plan
