// Solver back ends on a representative flight-like NLP: 16 variables, 315 quadratic inequality
// constraints (297 nonconvex obstacle-clearance constraints on sampled segment points, 18 segment
// length bounds), quadratic smoothness cost, perturbed (often infeasible) straight-line start.
// Each benchmark cycles through a fixed-seed pool of 16 problems; counters report iterations,
// evaluations and the fraction converged. Cold and warm (from the previous solution of a slightly
// perturbed problem) starts.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "../tests/unit/test_solver_problems.hpp"
#include "vigil/solver/dense_interior_point.hpp"
#include "vigil/solver/nlopt_slsqp.hpp"

namespace {

using namespace vigil::solver;
using vigil::solver::testing::flight_like;
using vigil::solver::testing::QcqpProblem;

constexpr int kPool = 16;

struct Pool {
  std::vector<std::shared_ptr<QcqpProblem>> problems;
  std::vector<Vector> starts;
  Pool() {
    std::mt19937_64 rng(0x5eed'2024'0611ULL);
    for (int i = 0; i < kPool; ++i) {
      Vector x0;
      problems.push_back(flight_like(rng, &x0));
      starts.push_back(x0);
    }
  }
};

const Pool& pool() {
  static const Pool p;
  return p;
}

template <class S>
void bm_cold(benchmark::State& state) {
  if constexpr (std::is_same_v<S, NloptSlsqp>) {
    if (!NloptSlsqp::available()) {
      state.SkipWithError("built without NLopt");
      return;
    }
  }
  S solver;
  Result r;
  long iters = 0, evals = 0, converged = 0, solves = 0;
  int i = 0;
  for (auto _ : state) {
    const int k = i++ & (kPool - 1);
    solver.solve(*pool().problems[k], pool().starts[k], nullptr, r);
    iters += r.iterations;
    evals += r.function_evaluations;
    converged += r.converged();
    ++solves;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["iterations"] = static_cast<double>(iters) / solves;
  state.counters["evaluations"] = static_cast<double>(evals) / solves;
  state.counters["converged"] = static_cast<double>(converged) / solves;
}

template <class S>
void bm_warm(benchmark::State& state) {
  if constexpr (std::is_same_v<S, NloptSlsqp>) {
    if (!NloptSlsqp::available()) {
      state.SkipWithError("built without NLopt");
      return;
    }
  }
  // Previous solutions of each problem, then the problem's reference pull is moved by 2 %.
  S solver;
  std::vector<Result> previous(kPool);
  std::vector<std::shared_ptr<QcqpProblem>> changed;
  std::mt19937_64 rng(0x5eed'2024'0611ULL);
  for (int k = 0; k < kPool; ++k) {
    solver.solve(*pool().problems[k], pool().starts[k], nullptr, previous[k]);
    Vector x0;
    changed.push_back(flight_like(rng, &x0));  // same sequence: same problem
    changed.back()->objective_form().b *= 1.02;
  }
  Result r;
  long iters = 0, converged = 0, solves = 0;
  int i = 0;
  for (auto _ : state) {
    const int k = i++ & (kPool - 1);
    solver.solve(*changed[k], previous[k].x, &previous[k].multipliers, r);
    iters += r.iterations;
    converged += r.converged();
    ++solves;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["iterations"] = static_cast<double>(iters) / solves;
  state.counters["converged"] = static_cast<double>(converged) / solves;
}

BENCHMARK(bm_cold<DenseInteriorPoint>)
    ->Name("solver/flight_like/cold/dense_interior_point")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(bm_warm<DenseInteriorPoint>)
    ->Name("solver/flight_like/warm/dense_interior_point")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(bm_cold<NloptSlsqp>)
    ->Name("solver/flight_like/cold/nlopt_slsqp")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(bm_warm<NloptSlsqp>)
    ->Name("solver/flight_like/warm/nlopt_slsqp")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
