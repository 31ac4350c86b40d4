#include "vigil/solver/nlopt_slsqp.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace vigil::solver {

using RowMajorMap =
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

namespace {

/// Callback context: the problem, preallocated buffers and counters.
struct Context {
  Problem* problem = nullptr;
  Result* result = nullptr;
  Vector x, c, h, lower, upper, tol_c, tol_h;
  Matrix eq_jac;
  bool non_finite = false;
};

}  // namespace

struct NloptSlsqp::Workspace : Context {};

NloptSlsqp::NloptSlsqp(Options options) : options_(options), ws_(std::make_unique<Workspace>()) {}
NloptSlsqp::~NloptSlsqp() = default;
NloptSlsqp::NloptSlsqp(NloptSlsqp&&) noexcept = default;
NloptSlsqp& NloptSlsqp::operator=(NloptSlsqp&&) noexcept = default;
bool NloptSlsqp::available() {
  return true;
}

extern "C" {
static double vigil_nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto& w = *static_cast<Context*>(data);
  Eigen::Map<const Vector> xm(x, n);
  ++w.result->function_evaluations;
  double f;
  if (grad != nullptr) {
    ++w.result->gradient_evaluations;
    ++w.result->iterations;
    Eigen::Map<Vector> g(grad, n);
    f = w.problem->objective_gradient(xm, g);
    if (!g.allFinite()) w.non_finite = true;
  } else {
    f = w.problem->objective(xm);
  }
  if (!std::isfinite(f)) w.non_finite = true;
  return f;
}

// NLopt's constraints are fc(x) ≤ 0 with a row-major m × n gradient: fc = −c.
static void vigil_nlopt_inequalities(unsigned m, double* out, unsigned n, const double* x,
                                     double* grad, void* data) {
  auto& w = *static_cast<Context*>(data);
  Eigen::Map<const Vector> xm(x, n);
  if (grad != nullptr) {
    // Row-major m × n is the column-major transposed Jacobian: written in place, then negated.
    Eigen::Map<Matrix> jt(grad, n, m);
    w.problem->constraints_jacobian_t(xm, w.c, jt);
    jt = -jt;
  } else {
    w.problem->constraints(xm, w.c);
  }
  Eigen::Map<Vector>(out, m) = -w.c;
}

static void vigil_nlopt_equalities(unsigned p, double* out, unsigned n, const double* x,
                                   double* grad, void* data) {
  auto& w = *static_cast<Context*>(data);
  Eigen::Map<const Vector> xm(x, n);
  if (grad != nullptr) {
    w.problem->equalities_jacobian(xm, w.h, w.eq_jac);
    RowMajorMap(grad, p, n) = w.eq_jac;
  } else {
    w.problem->equalities(xm, w.h);
  }
  Eigen::Map<Vector>(out, p) = w.h;
}
}

void NloptSlsqp::solve(Problem& problem, const ConstVectorRef& x0, const Multipliers* warm,
                       Result& result) {
  (void)warm;  // SLSQP has no multiplier warm start
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  result = Result{};
  auto finish = [&](Status st) {
    result.status = st;
    result.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (auto why = options_.validate()) {
    result.x = x0;
    result.message = *why;
    return finish(Status::kInvalidOptions);
  }
  if (auto why = check_problem(problem, x0)) {
    result.x = x0;
    result.message = *why;
    return finish(Status::kInvalidProblem);
  }
  const int n = problem.num_variables(), m = problem.num_constraints(),
            p = problem.num_equalities();
  Context& w = *ws_;
  w.problem = &problem;
  w.result = &result;
  w.non_finite = false;
  w.x = x0;
  w.c.resize(m);
  w.h.resize(p);
  w.eq_jac.resize(p, n);
  w.lower.resize(n);
  w.upper.resize(n);
  w.tol_c.setConstant(m, options_.constraint_tolerance);
  w.tol_h.setConstant(p, options_.constraint_tolerance);
  problem.variable_bounds(w.lower, w.upper);
  for (int k = 0; k < n; ++k) {
    if (w.lower[k] > w.upper[k]) {
      result.x = x0;
      result.message = "variable bounds: lower > upper";
      return finish(Status::kInvalidProblem);
    }
    w.x[k] = std::clamp(w.x[k], w.lower[k], w.upper[k]);
  }

  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(n));
  nlopt_set_min_objective(opt, vigil_nlopt_objective, &w);
  nlopt_set_lower_bounds(opt, w.lower.data());
  nlopt_set_upper_bounds(opt, w.upper.data());
  if (m > 0)
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(m), vigil_nlopt_inequalities, &w,
                                     w.tol_c.data());
  if (p > 0)
    nlopt_add_equality_mconstraint(opt, static_cast<unsigned>(p), vigil_nlopt_equalities, &w,
                                   w.tol_h.data());
  nlopt_set_ftol_rel(opt, 1e-2 * options_.tolerance);
  nlopt_set_maxeval(opt, std::max(1, 5 * options_.max_iterations));
  if (std::isfinite(options_.time_limit)) nlopt_set_maxtime(opt, options_.time_limit);

  double f = kInfinity;
  const nlopt_result code = nlopt_optimize(opt, w.x.data(), &f);
  nlopt_destroy(opt);

  result.x = w.x;
  result.objective = problem.objective(w.x);
  result.max_violation = max_violation(problem, w.x);
  const bool feasible = result.max_violation <= options_.constraint_tolerance;
  char buf[200];
  std::snprintf(buf, sizeof buf, "NLopt returned %s (%d); max violation %.3g",
                nlopt_result_to_string(code), static_cast<int>(code), result.max_violation);
  result.message = buf;
  if (w.non_finite && !std::isfinite(result.objective)) return finish(Status::kEvaluationError);
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      return finish(feasible ? Status::kConverged : Status::kInfeasibleResult);
    case NLOPT_MAXEVAL_REACHED:
      return finish(Status::kMaxIterations);
    case NLOPT_MAXTIME_REACHED:
      return finish(Status::kTimeLimit);
    case NLOPT_INVALID_ARGS:
      return finish(Status::kInvalidProblem);
    default:
      return finish(Status::kNumericalFailure);
  }
}

}  // namespace vigil::solver
