// Planner benchmark: per problem kind and back end, the distribution of wall time (solve +
// certificate), iterations and the certified-success rate over a seeded random set of flight and
// monitoring problems (tests/support/planning_cases.hpp): single solves, no retries (the back
// ends), then the planner with each back end as its main one (retries and fallbacks: what a
// mission gets).
//
//   vigil_bench_planner [--cases N] [--seed S] [--backend ipm|slsqp|all] [--pieces K]
//                       [--degree N] [--end-grading G] [--worst K] [--planner-iterations N]
//                       [--trace K] [--tolerance T] [--reference-tolerance T] [--no-backup]
// --worst: list the K slowest single solves and planned flights (each flight's solver runs: I/S
// = interior point/SLSQP, f = fallback piece, start index, iterations, +/- certified);
// --trace: print the constraints the start guess of flight case K violates (value, gradient
// norm), its interior-point iterations and the constraint blocks of monitoring case K (to
// stderr); --no-backup: the interior-point planner without its SLSQP backup; --tolerance: the
// back ends' scaled KKT tolerance (default the planner's, planner::kPlannerSolverTolerance), for
// the single-solve and the planner rows; --reference-tolerance: one more interior-point row at
// this tolerance, and the cost difference between the two; --planner-iterations: the planner rows'
// iteration limit per solver run.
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
  std::vector<double> cost;  ///< objective of each case
  std::vector<bool> holds;   ///< its certificate held
  /// Per case (single-solve rows): solver status, whether the certificate held, others.
  std::vector<std::string> detail;
};

/// The `count` slowest cases of a row, one line each.
void print_worst(const char* kind, const char* backend, const Row& r, int count) {
  std::vector<size_t> order(r.ms.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&r](size_t a, size_t b) { return r.ms[a] > r.ms[b]; });
  std::printf("\nslowest %s solves (%s): case, ms, iterations, outcome\n", kind, backend);
  for (size_t k = 0; k < order.size() && static_cast<int>(k) < count; ++k) {
    const size_t i = order[k];
    std::printf("  %4zu %8.3f ms %4d it  %s\n", i, r.ms[i], r.iterations[i],
                i < r.detail.size() ? r.detail[i].c_str() : "");
  }
}

/// Conservatism of the coefficient constraints: for every constraint block with a tight
/// coefficient at the solution (scaled value ≤ 100 × the solver's KKT tolerance: the solver
/// pressed it against its bound; an interior-point solution stays ≈ μ inside),
/// the certified margin of the exact quantity relative to its bound, e.g. 0.02 = the certified
/// max |ω| is 2 % below ω_max. 0 would mean no conservatism at all.
struct Conservatism {
  std::vector<double> relative_margin[vp::kConstraintKinds];  // by ConstraintKind
};

const char* kind_name(int k) {
  return vp::to_string(static_cast<vp::ConstraintKind>(k));
}

void record_conservatism(vp::TrajectoryProblem& problem, const vs::Result& r,
                         const vp::Certificate& cert, double active_below, Conservatism& out) {
  if (!cert.holds || problem.num_constraints() == 0) return;
  vs::Vector c(problem.num_constraints());
  problem.constraints(r.x, c);
  for (const auto& b : problem.blocks()) {
    if (c.segment(b.first, b.count).minCoeff() > active_below) continue;
    for (const auto& k : cert.checks)
      if (k.kind == b.kind && k.other == b.other && k.limit != 0.0)
        out.relative_margin[static_cast<int>(b.kind)].push_back(k.margin / std::abs(k.limit));
  }
}

std::string fmt_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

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
             Row& row, Conservatism& conservatism) {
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
  row.cost.push_back(r.objective);
  row.holds.push_back(cert.holds);
  row.certified += cert.holds;
  row.converged += r.converged();
  std::string detail = std::string(vs::to_string(r.status)) +
                       (cert.holds ? ", certified" : ", NOT certified") + ", " +
                       std::to_string(spec.others.size()) + " others";
  if (!cert.holds) {
    for (const auto& k : cert.checks)
      if (k.verdict != vigil::bernstein::Verdict::kSatisfied)
        detail += std::string(", fails ") + vp::to_string(k.kind);
  }
  row.detail.push_back(std::move(detail));
  record_conservatism(problem, r, cert, 100.0 * solver.options().tolerance, conservatism);
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 300;
  std::uint64_t seed = 2026;
  std::string which = "all";
  int worst = 0;
  int planner_iterations = 0;  // 0: the solver's default
  bool no_backup = false;      // planner rows without the backup back end
  int trace = -1;              // case whose interior-point flight solve prints its iterations
  // The back ends run with the planner's solver options (its KKT tolerance, not the solver's
  // general-purpose default), so that these rows measure what a mission solves.
  vs::Options options = vigil::planner::planner_solver_options();
  double reference_tolerance = 0.0;  // > 0: also an interior-point row at this KKT tolerance
  vp::FormulationOptions formulation;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--cases") && i + 1 < argc)
      cases = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--backend") && i + 1 < argc)
      which = argv[++i];
    else if (!std::strcmp(argv[i], "--worst") && i + 1 < argc)
      worst = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-backup"))
      no_backup = true;
    else if (!std::strcmp(argv[i], "--planner-iterations") && i + 1 < argc)
      planner_iterations = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--pieces") && i + 1 < argc)
      formulation.pieces = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--degree") && i + 1 < argc)
      formulation.degree = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--tolerance") && i + 1 < argc)
      options.tolerance = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--reference-tolerance") && i + 1 < argc)
      reference_tolerance = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--trace") && i + 1 < argc)
      trace = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--end-grading") && i + 1 < argc)
      formulation.end_grading = std::atoi(argv[++i]);
    else {
      std::fprintf(
          stderr,
          "usage: %s [--cases N] [--seed S] [--backend ipm|slsqp|all] [--pieces K] "
          "[--degree N] [--end-grading G] [--worst K] [--planner-iterations N] [--trace K] "
          "[--tolerance T] [--reference-tolerance T] [--no-backup]\n",
          argv[0]);
      return 2;
    }
  }
  vs::Options reference = options;
  if (reference_tolerance != 0.0) reference.tolerance = reference_tolerance;
  for (const vs::Options* o : {&options, &reference}) {
    if (auto why = o->validate()) {
      std::fprintf(stderr, "%s\n", why->c_str());
      return 2;
    }
  }
  if (auto why = formulation.validate()) {
    std::fprintf(stderr, "%s\n", why->c_str());
    return 2;
  }
  std::vector<std::pair<std::string, std::unique_ptr<vs::Solver>>> backends;
  if (which == "all" || which == "ipm")
    backends.emplace_back("dense-interior-point",
                          std::make_unique<vs::DenseInteriorPoint>(options));
  // The reference row's index (it runs right after the interior point, before SLSQP), or 0.
  size_t reference_row = 0;
  if (reference_tolerance != 0.0 && !backends.empty()) {
    reference_row = backends.size();
    backends.emplace_back("ipm, tol " + fmt_g(reference_tolerance),
                          std::make_unique<vs::DenseInteriorPoint>(reference));
  }
  if ((which == "all" || which == "slsqp") && vs::NloptSlsqp::available())
    backends.emplace_back("nlopt-slsqp", std::make_unique<vs::NloptSlsqp>(options));

  std::printf(
      "%d random problems of each kind, seed %llu; wall time per solve incl. certificate, ms\n\n",
      cases, static_cast<unsigned long long>(seed));
  std::printf(
      "| kind       | back end             | cases |   median |      p90 |      p99 |      max |  "
      "iters | certified | converged |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  Conservatism conservatism;              // of the first back end's results
  std::vector<std::pair<Row, Row>> rows;  // (flight, monitoring) of each back end
  for (size_t b = 0; b < backends.size(); ++b) {
    auto& [name, solver] = backends[b];
    Row flight, monitoring;
    Conservatism scratch;
    Conservatism& cons = b == 0 ? conservatism : scratch;
    std::mt19937_64 rng(seed);
    for (int i = 0; i < cases; ++i) {
      const vp::FlightSpec f = vigil::testing::random_flight(rng);
      vp::TrajectoryProblem p = vp::make_flight_problem(f, formulation);
      if (i == trace && b == 0) {
        vs::Options traced = solver->options();
        traced.verbosity = 1;
        vs::DenseInteriorPoint verbose(traced);
        std::fprintf(stderr, "case %d: %d variables, %d constraints, %zu others\n", i,
                     p.num_variables(), p.num_constraints(), f.others.size());
        Row ignored;
        {
          // The violated constraints at the start: block, index, value, gradient norm.
          const int mm = p.num_constraints(), nn = p.num_variables();
          vs::Vector c(mm);
          vs::Matrix jt(nn, mm);
          p.constraints_jacobian_t(p.initial_guess(), c, jt);
          for (const auto& bl : p.blocks())
            for (int k = 0; k < bl.count; ++k)
              if (c[bl.first + k] < 0.0)
                std::fprintf(stderr,
                             "  start violates %s other %d coeff %d/%d: %.3g, |grad| %.3g\n",
                             vp::to_string(bl.kind), bl.other, k, bl.count, c[bl.first + k],
                             jt.col(bl.first + k).norm());
        }
        run_one(verbose, p, f, false, ignored, scratch);
      }
      run_one(*solver, p, f, false, flight, cons);
      const vp::MonitoringSpec m = vigil::testing::random_monitoring(rng);
      vp::TrajectoryProblem q = vp::make_monitoring_problem(m, formulation);
      if (i == trace && b == 0) {
        std::fprintf(stderr, "monitoring case %d: %d variables, %d constraints:", i,
                     q.num_variables(), q.num_constraints());
        for (const auto& bl : q.blocks())
          std::fprintf(stderr, " %s%d", vp::to_string(bl.kind), bl.count);
        std::fprintf(stderr, "\n");
      }
      run_one(*solver, q, m, true, monitoring, cons);
    }
    print("flight", name.c_str(), flight);
    print("monitoring", name.c_str(), monitoring);
    if (worst > 0) {
      print_worst("flight", name.c_str(), flight, worst);
      print_worst("monitoring", name.c_str(), monitoring, worst);
    }
    rows.emplace_back(std::move(flight), std::move(monitoring));
  }
  if (reference_row > 0) {
    // What the tolerance costs in optimality: over the cases both certify, the objective found at
    // `tolerance` minus the one at the reference tolerance (flights relative to the reference's;
    // monitoring absolute, its optimum being close to 0).
    std::printf("\ncost at tolerance %g minus cost at %g, cases both certify\n\n",
                options.tolerance, reference_tolerance);
    std::printf("| kind | cases | median | p90 | p99 | max |\n|---|---|---|---|---|---|\n");
    for (int kind = 0; kind < 2; ++kind) {
      const Row& a = kind == 0 ? rows.front().first : rows.front().second;
      const Row& ref = kind == 0 ? rows[reference_row].first : rows[reference_row].second;
      std::vector<double> gap;
      for (size_t i = 0; i < a.cost.size(); ++i)
        if (a.holds[i] && ref.holds[i])
          gap.push_back(kind == 0 ? (a.cost[i] - ref.cost[i]) / std::abs(ref.cost[i])
                                  : a.cost[i] - ref.cost[i]);
      if (gap.empty()) continue;
      std::printf("| %s | %zu | %.2e | %.2e | %.2e | %.2e |\n",
                  kind == 0 ? "flight (relative)" : "monitoring (absolute)", gap.size(),
                  percentile(gap, 0.5), percentile(gap, 0.9), percentile(gap, 0.99),
                  *std::max_element(gap.begin(), gap.end()));
    }
  }
  if (!backends.empty()) {
    std::printf(
        "\nconservatism (%s): certified margin of each active constraint relative to its bound\n\n"
        "| constraint | active cases | median | p90 | max |\n|---|---|---|---|---|\n",
        backends.front().first.c_str());
    for (int k = 0; k < vp::kConstraintKinds; ++k) {
      const auto& v = conservatism.relative_margin[k];
      if (v.empty()) continue;
      std::printf("| %-10s | %6zu | %7.4f | %7.4f | %7.4f |\n", kind_name(k), v.size(),
                  percentile(v, 0.5), percentile(v, 0.9), *std::max_element(v.begin(), v.end()));
    }
    std::printf("\n");
  }
  // The planner as a mission uses it: retries (time-warped start guesses, rotated entry angles,
  // the backup back end) and the certified fallbacks, with each selected back end as the main
  // one (the interior point with SLSQP as its backup unless --no-backup; SLSQP alone).
  // "certified" = status success; the rest ended in a certified fallback unless counted under
  // "unsafe".
  std::vector<vigil::planner::Backend> mains;
  if (which == "all" || which == "ipm")
    mains.push_back(vigil::planner::Backend::kDenseInteriorPoint);
  if ((which == "all" || which == "slsqp") && vs::NloptSlsqp::available())
    mains.push_back(vigil::planner::Backend::kNloptSlsqp);
  for (const auto main_backend : mains) {
    const bool ipm = main_backend == vigil::planner::Backend::kDenseInteriorPoint;
    const char* label = ipm ? "planner (ipm+retries)" : "planner (slsqp+retries)";
    Row flight, monitoring;
    int unsafe_f = 0, unsafe_m = 0;
    vigil::planner::PlannerOptions po;
    po.formulation = formulation;
    po.solver = options;
    po.backend = main_backend;
    if (planner_iterations > 0) po.solver.max_iterations = planner_iterations;
    if (no_backup || !ipm) po.backup_backend.reset();
    vigil::planner::Planner planner(po);
    std::mt19937_64 rng(seed);
    auto record = [](const vigil::planner::PlanResult& r, Row& row, int& unsafe) {
      row.ms.push_back(r.wall_time * 1e3);
      row.iterations.push_back(r.iterations);
      row.certified += r.status == vigil::planner::PlanStatus::kSuccess;
      row.converged += r.flyable();
      unsafe += !r.flyable();
    };
    // How the flight successes were reached: the first solve, a later start at the requested
    // entry angle (a feasible problem the first solve missed), or a rotated entry angle.
    int first_solve = 0, same_angle = 0, rotated = 0;
    for (int i = 0; i < cases; ++i) {
      const vp::FlightSpec f = vigil::testing::random_flight(rng);
      const vigil::planner::PlanResult r = planner.plan_flight(f);
      if (r.status == vigil::planner::PlanStatus::kSuccess) {
        if (r.solves.size() == 1)
          ++first_solve;
        else if (r.entry_angle == f.entry_angle)
          ++same_angle;
        else
          ++rotated;
      }
      record(r, flight, unsafe_f);
      // The solver runs in order: I = interior point, S = SLSQP; start index; iterations;
      // + certified, - not.
      std::string d = std::string(vigil::planner::to_string(r.status)) + ",";
      for (const auto& sr : r.solves)
        d += std::string(" ") + (sr.backend == vigil::planner::Backend::kNloptSlsqp ? "S" : "I") +
             (sr.fallback ? "f" : "") + std::to_string(sr.attempt) + ":" +
             std::to_string(sr.iterations) + (sr.certified ? "+" : "-");
      flight.detail.push_back(std::move(d));
      const vp::MonitoringSpec m = vigil::testing::random_monitoring(rng);
      record(planner.plan_monitoring(m), monitoring, unsafe_m);
    }
    print("flight", label, flight);
    print("monitoring", label, monitoring);
    std::printf(
        "\n%s: wall time includes building the problems, every retry and the certificates; "
        "\"converged\" = flyable (success or certified fallback); no safe plan: %d flights, %d "
        "monitoring pieces\n",
        label, unsafe_f, unsafe_m);
    std::printf(
        "flight successes: %d at the first solve, %d at a later start with the requested entry "
        "angle, %d at a rotated entry angle\n",
        first_solve, same_angle, rotated);
    if (worst > 0) print_worst("flight", label, flight, worst);
    std::printf("\n");
  }
  return 0;
}
