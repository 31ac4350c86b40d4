// Planner benchmark: per problem kind and back end, the distribution of wall time (solve +
// certificate), iterations and the certified-success rate over a seeded random set of flight and
// monitoring problems (tests/support/planning_cases.hpp). Single solves, no retries: this measures
// the back ends, not the fallback chain.
//
//   vigil_bench_planner [--cases N] [--seed S] [--backend ipm|slsqp|all]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "support/planning_cases.hpp"
#include "vigil/planner/planner.hpp"
#include "vigil/problems/certificate.hpp"
#include "vigil/solver/dense_interior_point.hpp"
#include "vigil/solver/nlopt_slsqp.hpp"

namespace vp = vigil::problems;
namespace vs = vigil::solver;

namespace {

struct Row {
  std::vector<double> ms;
  std::vector<int> iterations;
  int certified = 0;
  int converged = 0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

void print(const char* kind, const char* backend, const Row& r) {
  const size_t n = r.ms.size();
  double it = 0;
  for (int i : r.iterations) it += i;
  std::printf(
      "| %-10s | %-20s | %5zu | %8.3f | %8.3f | %8.3f | %8.3f | %6.1f | %6.2f %% | %6.2f %% |\n",
      kind, backend, n, percentile(r.ms, 0.5), percentile(r.ms, 0.9), percentile(r.ms, 0.99),
      n ? *std::max_element(r.ms.begin(), r.ms.end()) : 0.0, n ? it / n : 0.0,
      n ? 100.0 * r.certified / n : 0.0, n ? 100.0 * r.converged / n : 0.0);
}

template <class Spec>
void run_one(vs::Solver& solver, vp::TrajectoryProblem& problem, const Spec& spec, bool camera,
             Row& row) {
  vp::CertificateSpec cs;
  cs.limits = spec.limits;
  cs.target = spec.target;
  cs.no_fly_radius = spec.no_fly_radius;
  if (camera) cs.camera_half_angle = 0.1745;
  cs.others = spec.others;
  const auto t0 = std::chrono::steady_clock::now();
  vs::Result r;
  vp::solve(solver, problem, problem.initial_guess(), nullptr, r);
  const vp::Certificate cert = vp::certify(problem.trajectory(r.x), cs);
  row.ms.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() *
                   1e3);
  row.iterations.push_back(r.iterations);
  row.certified += cert.holds;
  row.converged += r.converged();
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 300;
  std::uint64_t seed = 2026;
  std::string which = "all";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--cases") && i + 1 < argc)
      cases = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--backend") && i + 1 < argc)
      which = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--cases N] [--seed S] [--backend ipm|slsqp|all]\n", argv[0]);
      return 2;
    }
  }
  std::vector<std::pair<std::string, std::unique_ptr<vs::Solver>>> backends;
  if (which == "all" || which == "ipm")
    backends.emplace_back("dense-interior-point", std::make_unique<vs::DenseInteriorPoint>());
  if ((which == "all" || which == "slsqp") && vs::NloptSlsqp::available())
    backends.emplace_back("nlopt-slsqp", std::make_unique<vs::NloptSlsqp>());

  std::printf(
      "%d random problems of each kind, seed %llu; wall time per solve incl. certificate, ms\n\n",
      cases, static_cast<unsigned long long>(seed));
  std::printf(
      "| kind       | back end             | cases |   median |      p90 |      p99 |      max |  "
      "iters | certified | converged |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (auto& [name, solver] : backends) {
    Row flight, monitoring;
    std::mt19937_64 rng(seed);
    for (int i = 0; i < cases; ++i) {
      const vp::FlightSpec f = vigil::testing::random_flight(rng);
      vp::TrajectoryProblem p = vp::make_flight_problem(f);
      run_one(*solver, p, f, false, flight);
      const vp::MonitoringSpec m = vigil::testing::random_monitoring(rng);
      vp::TrajectoryProblem q = vp::make_monitoring_problem(m);
      run_one(*solver, q, m, true, monitoring);
    }
    print("flight", name.c_str(), flight);
    print("monitoring", name.c_str(), monitoring);
  }
  // The planner as a mission uses it: retries (time-warped start guesses, rotated entry angles,
  // the backup back end) and the certified fallbacks. "certified" = status success; the rest
  // ended in a certified fallback unless counted under "unsafe".
  {
    Row flight, monitoring;
    int unsafe_f = 0, unsafe_m = 0;
    vigil::planner::Planner planner;
    std::mt19937_64 rng(seed);
    auto record = [](const vigil::planner::PlanResult& r, Row& row, int& unsafe) {
      row.ms.push_back(r.wall_time * 1e3);
      row.iterations.push_back(r.iterations);
      row.certified += r.status == vigil::planner::PlanStatus::kSuccess;
      row.converged += r.flyable();
      unsafe += !r.flyable();
    };
    for (int i = 0; i < cases; ++i) {
      const vp::FlightSpec f = vigil::testing::random_flight(rng);
      record(planner.plan_flight(f), flight, unsafe_f);
      const vp::MonitoringSpec m = vigil::testing::random_monitoring(rng);
      record(planner.plan_monitoring(m), monitoring, unsafe_m);
    }
    print("flight", "planner (ipm+retries)", flight);
    print("monitoring", "planner (ipm+retries)", monitoring);
    std::printf(
        "\nplanner rows: wall time includes building the problems, every retry and the "
        "certificates; \"converged\" = flyable (success or certified fallback); no safe plan: "
        "%d flights, %d monitoring pieces\n",
        unsafe_f, unsafe_m);
  }
  return 0;
}
