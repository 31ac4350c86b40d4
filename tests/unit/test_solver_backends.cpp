// Both back ends on the same problems: Hock–Schittkowski and other small problems with known
// optima, infeasible starts, degenerate optima, local infeasibility, random convex QCQPs (KKT
// conditions checked at the solution), warm starts and option validation.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <functional>
#include <memory>
#include <random>

#include "unit/test_solver_problems.hpp"
#include "vigil/solver/dense_interior_point.hpp"
#include "vigil/solver/nlopt_slsqp.hpp"

namespace vigil::solver::testing {
namespace {

struct Backend {
  std::string name;
  std::function<std::unique_ptr<Solver>(const Options&)> make;
};

std::vector<Backend> backends() {
  std::vector<Backend> b{{"DenseInteriorPoint", [](const Options& o) {
                            return std::unique_ptr<Solver>(new DenseInteriorPoint(o));
                          }}};
  if (NloptSlsqp::available())
    b.push_back({"NloptSlsqp",
                 [](const Options& o) { return std::unique_ptr<Solver>(new NloptSlsqp(o)); }});
  return b;
}

class SolverBackends : public ::testing::TestWithParam<Backend> {};

TEST_P(SolverBackends, KnownOptima) {
  auto solver = GetParam().make(Options{});
  for (KnownProblem& kp : known_problems()) {
    const Result r = solver->solve(*kp.problem, kp.x0);
    SCOPED_TRACE(kp.name + ": " + r.brief_report());
    ASSERT_EQ(r.status, Status::kConverged);
    EXPECT_NEAR(r.objective, kp.f_star, 1e-6 * (1 + std::abs(kp.f_star)));
    if (kp.x_star.size() > 0) {
      EXPECT_LE((r.x - kp.x_star).cwiseAbs().maxCoeff(), 1e-4);
    }
    EXPECT_LE(max_violation(*kp.problem, r.x), 1e-7);
    EXPECT_GT(r.iterations, 0);
    EXPECT_GT(r.gradient_evaluations, 0);
    EXPECT_GT(r.wall_time, 0.0);
  }
}

TEST_P(SolverBackends, LocallyInfeasibleIsNotConverged) {
  auto solver = GetParam().make(Options{});
  auto pb = disjoint_discs();
  for (const Vector& x0 : {vec({0.0, 0.0}), vec({1.5, 0.3}), vec({5.0, -2.0})}) {
    const Result r = solver->solve(*pb, x0);
    SCOPED_TRACE(r.brief_report());
    EXPECT_NE(r.status, Status::kConverged);
    EXPECT_GT(max_violation(*pb, r.x), 0.1);
    if (GetParam().name == "DenseInteriorPoint") {
      EXPECT_EQ(r.status, Status::kLocallyInfeasible);
    }
  }
}

TEST_P(SolverBackends, RandomConvexQcqpSatisfyKkt) {
  auto solver = GetParam().make(Options{});
  std::mt19937_64 rng(0x9cdc'2024);
  std::uniform_int_distribution<int> nd(2, 12), md(1, 40);
  const int kProblems = GetParam().name == "DenseInteriorPoint" ? 300 : 100;
  int converged = 0;
  for (int t = 0; t < kProblems; ++t) {
    const int n = nd(rng), m = md(rng);
    auto pb = random_convex_qcqp(rng, n, m);
    const Vector x0 = Vector::Zero(n);
    const Result r = solver->solve(*pb, x0);
    SCOPED_TRACE("problem " + std::to_string(t) + ": " + r.brief_report());
    ASSERT_EQ(r.status, Status::kConverged);
    ++converged;
    // Convex: the KKT point is the global optimum. Check the KKT conditions afresh. For SLSQP (no
    // multipliers) estimate λ ≥ 0 on the active set by least squares, then check stationarity.
    Vector g(n), c(m);
    Matrix J(m, n);
    pb->objective_gradient(r.x, g);
    pb->constraints_jacobian(r.x, c, J);
    EXPECT_GE(c.minCoeff(), -1e-7);
    Vector lambda = r.multipliers.inequality;
    if (lambda.size() != m) {
      lambda.setZero(m);
      std::vector<int> active;
      for (int i = 0; i < m; ++i)
        if (c[i] < 1e-6) active.push_back(i);
      if (!active.empty()) {
        Matrix Ja(static_cast<int>(active.size()), n);
        for (size_t a = 0; a < active.size(); ++a) Ja.row(a) = J.row(active[a]);
        const Vector la = Ja.transpose().colPivHouseholderQr().solve(g);
        for (size_t a = 0; a < active.size(); ++a) lambda[active[a]] = la[a];
      }
    }
    const double scale = 1.0 + g.cwiseAbs().maxCoeff();
    // SLSQP stops on ftol_rel, so its stationarity is only ~1e-4 relative.
    const double stat_tol = r.multipliers.inequality.size() == m ? 1e-5 : 1e-3;
    EXPECT_LE((g - J.transpose() * lambda).cwiseAbs().maxCoeff(), stat_tol * scale);
    EXPECT_GE(lambda.minCoeff(), -1e-6 * scale);
    EXPECT_LE((lambda.array() * c.array()).abs().maxCoeff(), 1e-5 * scale);
  }
  EXPECT_EQ(converged, kProblems);
}

TEST_P(SolverBackends, FlightLikeProblemsConvergeFeasible) {
  auto solver = GetParam().make(Options{});
  std::mt19937_64 rng(77);
  int converged = 0;
  constexpr int kProblems = 20;
  for (int t = 0; t < kProblems; ++t) {
    Vector x0;
    auto pb = flight_like(rng, &x0);
    const Result r = solver->solve(*pb, x0);
    if (r.converged()) {
      ++converged;
      EXPECT_LE(max_violation(*pb, r.x), 1e-7) << r.brief_report();
    } else {
      // Whatever the outcome, a non-converged result is never reported as converged.
      EXPECT_NE(r.status, Status::kConverged);
    }
  }
  // Measured: DenseInteriorPoint converges on ~80 % of these nonconvex, often infeasible starts
  // (SLSQP on all); the rest end as kMaxIterations, never as a false success. Known weakness.
  EXPECT_GE(converged, GetParam().name == "DenseInteriorPoint" ? 14 : kProblems - 1);
}

TEST_P(SolverBackends, InvalidOptionsAndProblem) {
  Options o;
  o.tolerance = -1.0;
  auto solver = GetParam().make(o);
  KnownProblem kp = hs35();
  Result r = solver->solve(*kp.problem, kp.x0);
  EXPECT_EQ(r.status, Status::kInvalidOptions);
  EXPECT_NE(r.message.find("tolerance"), std::string::npos) << r.message;
  auto ok = GetParam().make(Options{});
  r = ok->solve(*kp.problem, vec({1.0, 2.0}));  // wrong size
  EXPECT_EQ(r.status, Status::kInvalidProblem);
  EXPECT_NE(r.message.find("size 2"), std::string::npos) << r.message;
}

TEST_P(SolverBackends, IterationLimitIsReported) {
  Options o;
  o.max_iterations = 2;
  auto solver = GetParam().make(o);
  KnownProblem kp = hs100();
  const Result r = solver->solve(*kp.problem, kp.x0);
  EXPECT_NE(r.status, Status::kConverged) << r.brief_report();
}

INSTANTIATE_TEST_SUITE_P(Solver, SolverBackends, ::testing::ValuesIn(backends()),
                         [](const ::testing::TestParamInfo<Backend>& param_info) {
                           return param_info.param.name;
                         });

TEST(SolverOptions, ValidationNamesFieldValueAndRange) {
  EXPECT_FALSE(Options{}.validate().has_value());
  Options o;
  o.constraint_tolerance = 0.0;
  auto why = o.validate();
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("constraint_tolerance"), std::string::npos) << *why;
  EXPECT_NE(why->find("= 0"), std::string::npos) << *why;
  EXPECT_NE(why->find("> 0"), std::string::npos) << *why;
  o = Options{};
  o.slack_push = 0.7;
  why = o.validate();
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("slack_push = 0.7"), std::string::npos) << *why;
  EXPECT_NE(why->find("(0, 0.5)"), std::string::npos) << *why;
  o = Options{};
  o.max_iterations = -3;
  ASSERT_TRUE(o.validate().has_value());
  EXPECT_NE(o.validate()->find("max_iterations = -3"), std::string::npos);
  o = Options{};
  o.mu_init = std::nan("");
  ASSERT_TRUE(o.validate().has_value());
  o = Options{};
  o.time_limit = 0.0;
  ASSERT_TRUE(o.validate().has_value());
}

TEST(SolverOptions, TheEarlyExitLimitsAreValidated) {
  Options o;
  o.max_infeasible_iterations = -1;
  ASSERT_TRUE(o.validate().has_value());
  EXPECT_NE(o.validate()->find("max_infeasible_iterations = -1"), std::string::npos)
      << *o.validate();
  EXPECT_NE(o.validate()->find(">= 0"), std::string::npos) << *o.validate();
  o = Options{};
  o.stall_iterations = -2;
  ASSERT_TRUE(o.validate().has_value());
  EXPECT_NE(o.validate()->find("stall_iterations = -2"), std::string::npos) << *o.validate();
}

TEST(SolverInteriorPoint, AnInfeasibleSolveGivesUpAfterMaxInfeasibleIterations) {
  // Two disjoint discs: never feasible. With the limit, the solve ends after exactly that many
  // iterations, with its own status and message; without it, it runs on.
  auto pb = disjoint_discs();
  Options o;
  o.max_infeasible_iterations = 3;
  DenseInteriorPoint limited(o);
  const Result r = limited.solve(*pb, vec({5.0, -2.0}));
  EXPECT_EQ(r.status, Status::kMaxIterations) << r.brief_report();
  EXPECT_EQ(r.iterations, 3);
  EXPECT_NE(r.message.find("not feasible after 3 iterations"), std::string::npos) << r.message;
  EXPECT_TRUE(r.x.allFinite());
  DenseInteriorPoint unlimited;
  EXPECT_GT(unlimited.solve(*pb, vec({5.0, -2.0})).iterations, 3);
  // Problems that become feasible within the limit are not affected: every known problem
  // (several start infeasible) converges to the same optimum with the planner's limit of 20.
  o.max_infeasible_iterations = 20;
  DenseInteriorPoint planner_like(o);
  DenseInteriorPoint plain;
  for (KnownProblem& kp : known_problems()) {
    const Result a = planner_like.solve(*kp.problem, kp.x0), b = plain.solve(*kp.problem, kp.x0);
    SCOPED_TRACE(kp.name + ": " + a.brief_report());
    EXPECT_EQ(a.status, Status::kConverged);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.objective, b.objective);
  }
}

TEST(SolverInteriorPoint, AStalledInfeasibleSolveEnds) {
  // Two disjoint discs from their midpoint: the violation cannot fall. With stall_iterations = 2
  // the solve ends (an iteration limit) after 2 iterations without a 10 % decrease, before the
  // stationarity test would declare local infeasibility (4 iterations).
  auto pb = disjoint_discs();
  Options o;
  o.stall_iterations = 2;
  DenseInteriorPoint solver(o);
  const Result r = solver.solve(*pb, vec({1.5, 0.0}));
  EXPECT_EQ(r.status, Status::kMaxIterations) << r.brief_report();
  EXPECT_NE(r.message.find("no progress towards feasibility"), std::string::npos) << r.message;
  DenseInteriorPoint plain;
  EXPECT_EQ(plain.solve(*pb, vec({1.5, 0.0})).status, Status::kLocallyInfeasible);
  EXPECT_LE(r.iterations, 3);
  EXPECT_GT(max_violation(*pb, r.x), 0.1);
}

TEST(SolverInteriorPoint, WarmStartReducesIterations) {
  std::mt19937_64 rng(4242);
  DenseInteriorPoint solver;
  int cold_total = 0, warm_total = 0;
  for (int t = 0; t < 10; ++t) {
    Vector x0;
    auto pb = flight_like(rng, &x0);
    Result first = solver.solve(*pb, x0);
    if (!first.converged()) continue;
    // Replanning: the problem changes slightly (the reference pull moves), warm start from the
    // previous solution and multipliers versus a cold start from the same point.
    pb->objective_form().b *= 1.02;
    const Result cold = solver.solve(*pb, x0);
    const Result warm = solver.solve(*pb, first.x, &first.multipliers);
    EXPECT_NE(warm.status, Status::kInvalidProblem);
    if (cold.converged() && warm.converged()) {
      EXPECT_NEAR(warm.objective, cold.objective, 1e-3 * (1 + std::abs(cold.objective)));
      cold_total += cold.iterations;
      warm_total += warm.iterations;
    }
  }
  EXPECT_LT(warm_total, cold_total);
  std::printf("warm-start iterations %d vs cold %d\n", warm_total, cold_total);
}

TEST(SolverInteriorPoint, EveryBarrierRuleSolvesKnownProblems) {
  for (Options::Barrier b : {Options::Barrier::kMonotone, Options::Barrier::kAdaptive,
                             Options::Barrier::kPredictorCorrector}) {
    Options o;
    o.barrier = b;
    DenseInteriorPoint solver(o);
    for (KnownProblem& kp : known_problems()) {
      const Result r = solver.solve(*kp.problem, kp.x0);
      SCOPED_TRACE(kp.name + " (barrier rule " + std::to_string(static_cast<int>(b)) +
                   "): " + r.brief_report());
      ASSERT_EQ(r.status, Status::kConverged);
      EXPECT_NEAR(r.objective, kp.f_star, 1e-6 * (1 + std::abs(kp.f_star)));
    }
  }
}

TEST(SolverInteriorPoint, TimeLimitIsHonoured) {
  Options o;
  o.time_limit = 1e-9;
  DenseInteriorPoint solver(o);
  KnownProblem kp = hs100();
  const Result r = solver.solve(*kp.problem, kp.x0);
  EXPECT_EQ(r.status, Status::kTimeLimit) << r.brief_report();
}

TEST(SolverInteriorPoint, MissingHessianIsInvalidProblem) {
  struct NoHessian : QcqpProblem {
    NoHessian() : QcqpProblem(1, QuadraticForm{Matrix::Identity(1, 1), Vector::Zero(1), 0.0}) {}
    bool lagrangian_hessian(const ConstVectorRef&, double, const ConstVectorRef&,
                            const ConstVectorRef&, MatrixRef) override {
      return false;
    }
  } pb;
  DenseInteriorPoint solver;
  const Result r = solver.solve(pb, vec({1.0}));
  EXPECT_EQ(r.status, Status::kInvalidProblem) << r.brief_report();
}

TEST(SolverInteriorPoint, ResultReportsMultipliersOfBounds) {
  KnownProblem kp = hs21();  // x1 = 2 at its lower bound, with z_l = ∂f/∂x1 = 0.04
  DenseInteriorPoint solver;
  const Result r = solver.solve(*kp.problem, kp.x0);
  ASSERT_TRUE(r.converged()) << r.brief_report();
  EXPECT_NEAR(r.multipliers.lower_bound[0], 0.04, 1e-6);
  EXPECT_NEAR(r.multipliers.inequality[0], 0.0, 1e-6);
}

}  // namespace
}  // namespace vigil::solver::testing
