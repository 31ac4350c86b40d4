#include "vigil/solver/nlp.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace vigil::solver {

const char* to_string(Status s) {
  switch (s) {
    case Status::kConverged:
      return "converged";
    case Status::kMaxIterations:
      return "max iterations";
    case Status::kTimeLimit:
      return "time limit";
    case Status::kLocallyInfeasible:
      return "locally infeasible";
    case Status::kInfeasibleResult:
      return "infeasible result";
    case Status::kNumericalFailure:
      return "numerical failure";
    case Status::kEvaluationError:
      return "evaluation error";
    case Status::kInvalidProblem:
      return "invalid problem";
    case Status::kInvalidOptions:
      return "invalid options";
    case Status::kBackendUnavailable:
      return "back end unavailable";
  }
  return "unknown";
}

namespace {

std::string out_of_range(const char* field, double value, const char* range) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "Options::%s = %g is invalid: it must be %s", field, value, range);
  return buf;
}

}  // namespace

std::optional<std::string> Options::validate() const {
  // `!(x > 0)` also rejects NaN.
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    return out_of_range("tolerance", tolerance, "finite and > 0");
  if (!(constraint_tolerance > 0.0) || !std::isfinite(constraint_tolerance))
    return out_of_range("constraint_tolerance", constraint_tolerance, "finite and > 0");
  if (max_iterations < 0)
    return out_of_range("max_iterations", static_cast<double>(max_iterations), ">= 0");
  if (!(time_limit > 0.0)) return out_of_range("time_limit", time_limit, "> 0 (or kInfinity)");
  if (verbosity < 0 || verbosity > 1)
    return out_of_range("verbosity", static_cast<double>(verbosity), "0 or 1");
  if (!(mu_init > 0.0) || !std::isfinite(mu_init))
    return out_of_range("mu_init", mu_init, "finite and > 0");
  if (!(mu_warm > 0.0) || !std::isfinite(mu_warm))
    return out_of_range("mu_warm", mu_warm, "finite and > 0");
  if (!(slack_push > 0.0 && slack_push < 0.5))
    return out_of_range("slack_push", slack_push, "in (0, 0.5)");
  if (max_infeasible_iterations < 0)
    return out_of_range("max_infeasible_iterations", static_cast<double>(max_infeasible_iterations),
                        ">= 0 (0: no limit)");
  if (stall_iterations < 0)
    return out_of_range("stall_iterations", static_cast<double>(stall_iterations), ">= 0 (0: off)");
  if (barrier != Barrier::kMonotone && barrier != Barrier::kAdaptive &&
      barrier != Barrier::kPredictorCorrector)
    return out_of_range("barrier", static_cast<double>(barrier),
                        "kMonotone, kAdaptive or kPredictorCorrector");
  return std::nullopt;
}

std::string Result::brief_report() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: f = %.10g, max violation %.3g, KKT error %.3g, %d iterations, %d/%d/%d "
                "function/gradient/Hessian evaluations, %.3f ms",
                to_string(status), objective, max_violation, kkt_error, iterations,
                function_evaluations, gradient_evaluations, hessian_evaluations, 1e3 * wall_time);
  return std::string(buf) + (message.empty() ? "" : " — " + message);
}

double max_violation(Problem& problem, const ConstVectorRef& x) {
  const int n = problem.num_variables(), m = problem.num_constraints(),
            p = problem.num_equalities();
  double v = 0.0;
  if (m > 0) {
    Vector c(m);
    problem.constraints(x, c);
    for (int i = 0; i < m; ++i) v = std::max(v, std::isfinite(c[i]) ? -c[i] : kInfinity);
  }
  if (p > 0) {
    Vector h(p);
    problem.equalities(x, h);
    for (int j = 0; j < p; ++j) v = std::max(v, std::isfinite(h[j]) ? std::abs(h[j]) : kInfinity);
  }
  Vector lo(n), up(n);
  problem.variable_bounds(lo, up);
  for (int k = 0; k < n; ++k) v = std::max({v, lo[k] - x[k], x[k] - up[k]});
  return v;
}

std::optional<std::string> check_problem(const Problem& problem, const ConstVectorRef& x0) {
  const int n = problem.num_variables(), m = problem.num_constraints(),
            p = problem.num_equalities();
  char buf[200];
  if (n < 1) {
    std::snprintf(buf, sizeof buf, "num_variables() = %d must be >= 1", n);
    return std::string(buf);
  }
  if (m < 0 || p < 0) {
    std::snprintf(buf, sizeof buf, "num_constraints() = %d and num_equalities() = %d must be >= 0",
                  m, p);
    return std::string(buf);
  }
  if (x0.size() != n) {
    std::snprintf(buf, sizeof buf, "start point has size %d, expected num_variables() = %d",
                  static_cast<int>(x0.size()), n);
    return std::string(buf);
  }
  if (!x0.allFinite()) return std::string("start point has a non-finite entry");
  return std::nullopt;
}

}  // namespace vigil::solver
