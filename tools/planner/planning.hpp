// The planning problem (a planning file, YAML format 1; planning/sideways.yaml is the reference) and the
// fitness of a candidate, evaluated in the torque-controlled co-simulation.
//
// A candidate is a point of the variables' box. Each variable writes its value, times a factor, into one
// or more keys of the motion template (a keyframe motion, sim/keyframes.hpp): root and hand displacements,
// joint-angle and joint-torque offsets, keyframe times. One variable driving several keys is how symmetry
// and coupling keep the search small (both hands step by the pelvis' shift; both shoulders push alike).
// The template fixes the contact sequence. The edited motion becomes a plan (q, v, a, tau references,
// contacts, reference wrenches) and is run by dmc-cosim's machinery: every joint in CURRENT_TORQUE under
// the online system (stabilizer and estimator), the firmware at 40 kHz.
//
// The search evaluates `evaluation.cycles` of the motion's cycles (after its setup) instead of all of
// them -- the faster setting -- and scales the goal by cycles / the motion's cycles; the best candidate is
// then run with all of them (the verification). `dmc-plan --rank-check` measures how well the short
// evaluation ranks candidates like the full one.
#pragma once

#include "search.hpp"

#include <run.hpp>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dmc::plan {

struct Variable {
  std::string name;
  double lower = 0.0, upper = 0.0, initial = 0.0;
  double step = 0.0;  ///< > 0: the value is rounded to a multiple of it (keyframe times on the plan's dt)
  std::vector<std::pair<std::string, double>> keys;  ///< motion key path, factor
};

/// Fitness = sum of weight * term; every term is >= 0 and dimensionless.
struct Weights {
  double goal = 10, tracking = 5, fall = 20, slip = 2, torque = 5, velocity = 5, force = 5, effort = 1, invalid = 50;
};

/// The evaluation's values, in this order (values[0] the fitness).
enum Term : int {
  kFitness, kGoal, kTracking, kFall, kSlip, kTorque, kVelocity, kForce, kEffort, kInvalid, kDx, kDy, kPlannedDy, kTerms
};
extern const char* const kTermNames[kTerms];

/// Robust evaluation (planning file `robust:`): each candidate under `conditions` perturbed plants, plant k
/// (1 .. conditions) the scenario with the budget fragment (plant errors, sensor biases; a scenario
/// fragment such as scenarios/fragments/error_budget.yaml) drawn from plant-error and scenario seed
/// seed + k. The fitness is the worst condition's values (fitness = worst) or the mean of each value.
struct Robust {
  int conditions = 0;       ///< 0: the nominal evaluation only
  std::string budget;       ///< absolute path of the fragment
  std::string budgetAsGiven;  ///< as the planning file names it (relative to it), for reports
  bool worst = true;        ///< else the mean
  std::uint64_t seed = 1000;
};

struct Planning {
  std::string path;
  std::string scenario, motion;            ///< absolute
  sim::MotionTemplate motionTemplate;      ///< the motion file, read once (every candidate edits it)
  std::vector<std::string> scenarioEdits;  ///< evaluation.scenario_edits (--set style) for every run
  std::vector<std::string> motionEdits;    ///< fixed edits of the template, before the variables'
  double goalX = 0.0, goalY = 0.0;         ///< m, the root's displacement over the whole motion (world)
  int evalCycles = 1;                      ///< cycles simulated per search evaluation
  double evalEndHold = 0.5;                ///< s, held after the evaluated cycles
  int motionCycles = 1;                    ///< the template's cycles (the verification runs them all)
  double slipScale = 0.01;                 ///< m of hand slip that count 1
  double contactForceLimit = 1500.0;       ///< N, any contact
  double slipLoadN = 20.0;
  Weights weights;
  std::vector<Variable> variables;
  SearchProblem search;
  std::size_t batch = 0;  ///< evaluations per parallel batch; 0: the worker count
  Robust robust;
};

/// Reads a planning file (and its motion template) with `edits` applied first ("key.path=VALUE", as
/// dmc-cosim's --set); errors (dmc::ConfigError) name the file and the key.
Planning loadPlanning(const std::string& path, const std::vector<std::string>& edits = {});

/// The template edits for candidate x: the fixed ones, then the variables'; `full`: with the motion's own
/// cycles, else the evaluation's cycles and end hold.
std::vector<std::string> candidateEdits(const Planning& p, const std::vector<double>& x, bool full);

/// What every evaluation of a planning shares, loaded once by loadPlanning's caller: the scenario (with
/// the evaluation's scenario edits), the robust conditions' scenarios, and the robot. Read-only: the
/// evaluations' threads share it.
struct EvaluationInputs {
  sim::Scenario scenario;
  std::vector<sim::Scenario> conditions;  ///< robust evaluation: one per perturbed plant (empty: nominal)
  std::shared_ptr<const sim::Robot> robot;
};
EvaluationInputs loadEvaluationInputs(const Planning& p);

/// Robust condition k's scenario edits (k = 1 .. conditions): the evaluation's, the budget fragment's as
/// --set edits, and its seeds.
std::vector<std::string> conditionEdits(const Planning& p, int k);

/// The candidate's values (kTerms of them). Any failure of the candidate (its motion is not feasible, the
/// plan cannot be made) is the kInvalid term, not an exception; `outDir` non-empty: a run folder as
/// dmc-cosim writes. A search evaluation (not `full`) with robust conditions runs each of them and
/// returns the worst condition's values or the mean of each (Robust); the verification (`full`) runs the
/// nominal scenario. Thread-safe.
std::vector<double> evaluateCandidate(const Planning& p, const EvaluationInputs& in, const std::vector<double>& x,
                                      bool full, const std::string& outDir = "", std::string* failure = nullptr);

/// The candidate's motion as a standalone motion file (the template with its edits applied), YAML.
std::string candidateMotionYaml(const Planning& p, const std::vector<double>& x);

}  // namespace dmc::plan
