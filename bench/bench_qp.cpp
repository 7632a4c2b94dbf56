// QpSolver on the contact-wrench distribution QP of the whole-body layer (target: ≤ 10 us per solve).
//
// 4 contacts (two feet, two hands) × (fz, nx, ny) = 12 variables; 3 equalities (total vertical force and the
// two moment rows that put the ZMP at its target); 34 inequalities: per contact fmin ≤ fz ≤ fmax and the CoP
// inside the contact rectangle (|nx| ≤ fz ly/2, |ny| ≤ fz lx/2), 8 rate limits |fz - fz_prev| ≤ 4 N
// (2 kN/s) against the previous cycle's solution, and the hands' share of the weight bounded above and
// below. Diagonal weights (fz 1, moments 50) towards a nominal 40/40/10/10 % split with zero moments.
// The ZMP target moves along a slow Lissajous curve at 500 Hz; 1000 consecutive cycles are precomputed (each
// cycle's rate limits use the previous cycle's solution) and every benchmark walks through them in order.
//
// Cases: Cold (warm start off, H factorized every solve), Warm (active set of the previous cycle added first),
// ReusedFactor (setHessian once, solve without H), WarmReusedFactor (both).
//
// Measured on this machine (2 cores at 2.6 GHz, shared with a parallel build, so results move by up to
// ±25 % between runs; g++ 12 -O3 -DNDEBUG as the release preset builds; --benchmark_repetitions=5, range of
// the median over 6 runs, and the lowest "min" aggregate seen):
//                        median           min        iterations/solve
//   Cold                 4.3 - 5.9 us     4.1 us     7.02
//   Warm                 3.9 - 5.0 us     3.7 us     5.36
//   ReusedFactor         3.2 - 4.6 us     3.1 us     7.02
//   WarmReusedFactor     2.6 - 3.8 us     2.6 us     5.36
// (-O2 with assertions on, as in a plain g++ -O2 build: 5.1 / 4.2 / 4.2 / 3.4 us medians.) All within the
// 10 us target.
// * Reusing the Hessian factor helps: it saves the checks of H, the Cholesky factorization and L⁻¹,
//   ~0.9 us per solve (setHessian alone costs 0.7 - 0.9 us at n = 12), whatever the active set does.
// * Warm start helps here because the rate limits make a cold start add rows it later drops (7.02 changes
//   per solve for 2.36 active inequalities + 3 equalities); starting from the previous active set removes
//   almost all drops (5.36) and saves ~0.5 us. With looser rate limits (25 N per cycle) a cold start makes
//   no drops at all and warm start gains nothing (both 5.32 iterations): it can only save drops.
#include <dmc/qp.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using namespace dmc;

constexpr int kContacts = 4, kN = 3 * kContacts, kNeq = 3, kNin = 34, kCycles = 1000;

struct Cycle {
  VecX g, beq, din;
};

struct ContactProblem {
  MatX H = MatX::Zero(kN, kN), Aeq = MatX::Zero(kNeq, kN), Cin = MatX::Zero(kNin, kN);
  std::vector<Cycle> cycles;
  double meanActive = 0.0;

  ContactProblem() {
    const double mg = 120.0 * 9.80665, fmin = 10.0, fmax = 800.0, rate = 4.0;
    const double px[kContacts] = {0.0, 0.0, 0.35, 0.35}, py[kContacts] = {0.11, -0.11, 0.3, -0.3};
    const double lx[kContacts] = {0.22, 0.22, 0.08, 0.08}, ly[kContacts] = {0.12, 0.12, 0.08, 0.08};
    const double share[kContacts] = {0.4, 0.4, 0.1, 0.1};
    const double wf = 1.0, wn = 50.0;
    for (int c = 0; c < kContacts; ++c) {
      const int f = 3 * c, nx = f + 1, ny = f + 2;
      H(f, f) = wf;
      H(nx, nx) = H(ny, ny) = wn;
      Aeq(0, f) = 1.0;                         // Σ fz = mg
      Aeq(1, f) = py[c], Aeq(1, nx) = 1.0;     // Σ (y fz + nx) = mg y_zmp
      Aeq(2, f) = -px[c], Aeq(2, ny) = 1.0;    // Σ (-x fz + ny) = -mg x_zmp
      int r = 6 * c;
      Cin(r++, f) = -1.0;                                  // fz ≥ fmin
      Cin(r++, f) = 1.0;                                   // fz ≤ fmax
      Cin(r, nx) = 1.0, Cin(r++, f) = -0.5 * ly[c];        // nx ≤ fz ly/2
      Cin(r, nx) = -1.0, Cin(r++, f) = -0.5 * ly[c];       // -nx ≤ fz ly/2
      Cin(r, ny) = 1.0, Cin(r++, f) = -0.5 * lx[c];        // ny ≤ fz lx/2
      Cin(r, ny) = -1.0, Cin(r++, f) = -0.5 * lx[c];       // -ny ≤ fz lx/2
      Cin(24 + 2 * c, f) = 1.0;                            // fz - fz_prev ≤ Δ
      Cin(25 + 2 * c, f) = -1.0;                           // fz_prev - fz ≤ Δ
    }
    Cin(32, 6) = Cin(32, 9) = 1.0;    // hands carry at most 35 % of the weight
    Cin(33, 6) = Cin(33, 9) = -1.0;   // and at least 5 %

    QpSolver s(kN, kNeq, kNin);
    VecX x(kN), prev(kN);
    for (int c = 0; c < kContacts; ++c) prev.segment<3>(3 * c) << share[c] * mg, 0.0, 0.0;
    int active = 0;
    for (int k = 0; k < kCycles; ++k) {
      const double t = 0.002 * k;
      const double xz = 0.06 + 0.09 * std::sin(2.0 * t), yz = 0.11 * std::sin(1.3 * t + 0.4);
      Cycle cy{VecX(kN), VecX(kNeq), VecX(kNin)};
      for (int c = 0; c < kContacts; ++c) cy.g.segment<3>(3 * c) << -wf * share[c] * mg, 0.0, 0.0;
      cy.beq << mg, mg * yz, -mg * xz;
      for (int c = 0; c < kContacts; ++c) {
        cy.din.segment<6>(6 * c) << -fmin, fmax, 0.0, 0.0, 0.0, 0.0;
        cy.din[24 + 2 * c] = prev[3 * c] + rate;
        cy.din[25 + 2 * c] = rate - prev[3 * c];
      }
      cy.din[32] = 0.35 * mg;
      cy.din[33] = -0.05 * mg;
      if (s.solve(H, cy.g, Aeq, cy.beq, Cin, cy.din, x) != QpStatus::Optimal) {
        std::fprintf(stderr, "bench_qp: cycle %d: %s\n", k, toString(s.status()));
        std::abort();
      }
      active += static_cast<int>(s.activeSet().size());
      prev = x;
      cycles.push_back(cy);
    }
    meanActive = static_cast<double>(active) / kCycles;
  }
};

const ContactProblem& problem() {
  static const ContactProblem p;
  return p;
}

void run(benchmark::State& st, bool warm, bool reuse) {
  const ContactProblem& p = problem();
  QpSolver s(kN, kNeq, kNin);
  s.setWarmStart(warm);
  if (reuse && s.setHessian(p.H) != QpStatus::Optimal) std::abort();
  VecX x = VecX::Zero(kN);
  int k = 0;
  long iterations = 0, solves = 0;
  for (auto _ : st) {
    const Cycle& c = p.cycles[k];
    const QpStatus r = reuse ? s.solve(c.g, p.Aeq, c.beq, p.Cin, c.din, x)
                             : s.solve(p.H, c.g, p.Aeq, c.beq, p.Cin, c.din, x);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(x.data());
    iterations += s.iterations();
    ++solves;
    if (++k == kCycles) k = 0;
  }
  st.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(solves);
  st.counters["active"] = p.meanActive;
}

void BM_QpContactCold(benchmark::State& st) { run(st, false, false); }
void BM_QpContactWarm(benchmark::State& st) { run(st, true, false); }
void BM_QpContactReusedFactor(benchmark::State& st) { run(st, false, true); }
void BM_QpContactWarmReusedFactor(benchmark::State& st) { run(st, true, true); }

double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

BENCHMARK(BM_QpContactCold)->ComputeStatistics("min", minimum);
BENCHMARK(BM_QpContactWarm)->ComputeStatistics("min", minimum);
BENCHMARK(BM_QpContactReusedFactor)->ComputeStatistics("min", minimum);
BENCHMARK(BM_QpContactWarmReusedFactor)->ComputeStatistics("min", minimum);

}  // namespace

BENCHMARK_MAIN();
