#pragma once
/// \file
/// The one NLP interface of vigil's solver layer, the options every back end understands and the
/// result every back end returns.
///
/// Problem form (n variables, m inequalities, p equalities):
///
///     minimise f(x)  subject to  c_i(x) ≥ 0 (i < m),  h_j(x) = 0 (j < p),  l ≤ x ≤ u.
///
/// Problems are small and dense (n ≲ 50, m ≲ 1000): Jacobians are dense m × n column-major
/// matrices and Hessians dense n × n. Every callback writes into a caller-provided, correctly sized
/// buffer and must not resize it; a back end preallocates every buffer once per problem size, so a
/// problem whose callbacks do not allocate gives an allocation-free solver iteration.
///
/// Multiplier sign convention (the usual one for c ≥ 0): at a KKT point
///     ∇f(x) − J_c(x)ᵀ λ − J_h(x)ᵀ ν − z_l + z_u = 0,  λ ≥ 0,  λ_i c_i(x) = 0,
/// with z_l, z_u ≥ 0 the bound multipliers. Equality multipliers ν have either sign.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace vigil::solver {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;  // column-major
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A smooth NLP. Callbacks are non-const so that an implementation may keep mutable,
/// preallocated scratch (a pinocchio-style Data) inside; a back end calls them from one thread.
/// Non-finite outputs are treated by the back ends as "undefined here" (the step is shortened or
/// the solve ends with kEvaluationError), never as valid numbers.
class Problem {
 public:
  virtual ~Problem() = default;

  /// n ≥ 1.
  virtual int num_variables() const = 0;
  /// m ≥ 0, the number of inequalities c_i(x) ≥ 0.
  virtual int num_constraints() const { return 0; }
  /// p ≥ 0, the number of equalities h_j(x) = 0 (p ≤ n for a well-posed problem).
  virtual int num_equalities() const { return 0; }

  /// Writes the variable bounds (size n each); ±kInfinity where a side is unbounded. Default: free.
  /// Back ends require lower ≤ upper (kInvalidProblem otherwise).
  virtual void variable_bounds(VectorRef lower, VectorRef upper) const {
    lower.setConstant(-kInfinity);
    upper.setConstant(kInfinity);
  }

  /// f(x).
  virtual double objective(const ConstVectorRef& x) = 0;
  /// f(x), and ∇f(x) into `gradient` (size n).
  virtual double objective_gradient(const ConstVectorRef& x, VectorRef gradient) = 0;

  /// c(x) into `values` (size m). Not called when m = 0.
  virtual void constraints(const ConstVectorRef& x, VectorRef values) {
    (void)x;
    (void)values;
  }
  /// c(x) into `values` (size m) and ∂c/∂x into `jacobian` (m × n, row i = ∇c_iᵀ).
  virtual void constraints_jacobian(const ConstVectorRef& x, VectorRef values, MatrixRef jacobian) {
    (void)x;
    (void)values;
    (void)jacobian;
  }
  /// c(x) into `values` and the transposed Jacobian into `jacobian_t` (n × m, column i = ∇c_i):
  /// the layout the back ends work with (each gradient contiguous). The default calls
  /// constraints_jacobian() and transposes through a scratch matrix kept in the problem (sized on
  /// the first call, so still allocation-free afterwards); override it when the gradients are
  /// naturally produced row by row.
  virtual void constraints_jacobian_t(const ConstVectorRef& x, VectorRef values,
                                      MatrixRef jacobian_t) {
    if (jacobian_scratch_.rows() != jacobian_t.cols() ||
        jacobian_scratch_.cols() != jacobian_t.rows())
      jacobian_scratch_.resize(jacobian_t.cols(), jacobian_t.rows());
    constraints_jacobian(x, values, jacobian_scratch_);
    jacobian_t = jacobian_scratch_.transpose();
  }

  /// h(x) into `values` (size p). Not called when p = 0.
  virtual void equalities(const ConstVectorRef& x, VectorRef values) {
    (void)x;
    (void)values;
  }
  /// h(x) into `values` (size p) and ∂h/∂x into `jacobian` (p × n).
  virtual void equalities_jacobian(const ConstVectorRef& x, VectorRef values, MatrixRef jacobian) {
    (void)x;
    (void)values;
    (void)jacobian;
  }

  /// The weighted sum of Hessians σ ∇²f(x) + Σ_i w_c[i] ∇²c_i(x) + Σ_j w_h[j] ∇²h_j(x) into
  /// `hessian` (n × n; write the full symmetric matrix, back ends read the lower triangle).
  /// The weights have no sign restriction (a back end passes w_c = −λ for the Lagrangian
  /// f − λᵀc). Only second-order back ends call this; the default leaves hessian untouched and
  /// reports false, which makes DenseInteriorPoint fail with kInvalidProblem.
  virtual bool lagrangian_hessian(const ConstVectorRef& x, double sigma,
                                  const ConstVectorRef& weights_c, const ConstVectorRef& weights_h,
                                  MatrixRef hessian) {
    (void)x;
    (void)sigma;
    (void)weights_c;
    (void)weights_h;
    (void)hessian;
    return false;
  }

 private:
  Eigen::MatrixXd jacobian_scratch_;  // for the default constraints_jacobian_t()
};

/// How a solve ended. Solver status only: API misuse (bad options, wrong sizes) is kInvalidOptions
/// or kInvalidProblem, reported before any iteration.
enum class Status {
  kConverged,      ///< scaled KKT error ≤ tolerance and max violation ≤ constraint_tolerance.
  kMaxIterations,  ///< iteration (or evaluation) limit reached before convergence.
  kTimeLimit,      ///< wall-time limit reached before convergence.
  kLocallyInfeasible,   ///< converged to a stationary point of the constraint violation that
                        ///< violates the constraints: (locally) no feasible point nearby.
  kInfeasibleResult,    ///< the back end claimed success but the point violates the constraints
                        ///< by more than constraint_tolerance (SLSQP does this).
  kNumericalFailure,    ///< no acceptable step could be computed (line search or factorisation).
  kEvaluationError,     ///< a callback returned non-finite values at the start point.
  kInvalidProblem,      ///< sizes, bounds or starting point inconsistent; nothing was solved.
  kInvalidOptions,      ///< Options::validate() failed; nothing was solved.
  kBackendUnavailable,  ///< the back end's library was not found at build time.
};

/// A short name for logs ("converged", "max iterations", …).
const char* to_string(Status s);

/// Options understood by every back end (back-end-specific fields say so).
struct Options {
  /// Scaled KKT tolerance (stationarity and complementarity, scaled as in Ipopt, Wächter & Biegler
  /// 2006, Eq. 5). SLSQP: used as its relative objective tolerance ftol_rel. Default 1e-8.
  double tolerance = 1e-8;
  /// Absolute tolerance on max(0, −c_i), |h_j| and bound violation at an accepted solution, in the
  /// units of the constraints. Default 1e-7.
  double constraint_tolerance = 1e-7;
  /// Iteration limit (SLSQP: the evaluation limit maxeval is 5·max_iterations, 1000 by default).
  int max_iterations = 200;
  /// Wall-time limit per solve, s; kInfinity for none.
  double time_limit = kInfinity;
  /// 0: silent; 1: one line per iteration on stderr (DenseInteriorPoint only; for debugging).
  int verbosity = 0;

  // ---- DenseInteriorPoint only --------------------------------------------------------------
  /// Barrier parameter update rule. Default kPredictorCorrector: on vigil's trajectory problems
  /// (300 cases of bench/bench_planner.cpp, single cold solves) the median/p90 iterations were
  /// flight 17/47, monitoring 4/10, against kAdaptive 23/51 and 9/16 and kMonotone 21/62 and
  /// 13/25, with the same number of converged solves.
  enum class Barrier {
    kMonotone,            ///< Fiacco–McCormick (Ipopt's default; Wächter & Biegler 2006, Eq. 7).
    kAdaptive,            ///< LOQO's rule μ = σ(ξ)·sᵀz/m (Vanderbei & Shanno 1999, Eq. 7.1).
    kPredictorCorrector,  ///< Mehrotra's predictor–corrector: σ = (μ_aff/μ)³ from an
                          ///< affine-scaling step, plus the second-order corrector.
  };
  Barrier barrier = Barrier::kPredictorCorrector;
  /// Initial barrier parameter for a cold start (> 0). Default 0.1 (Ipopt's mu_init).
  double mu_init = 0.1;
  /// Initial barrier parameter when warm-started with multipliers (> 0). Default 1e-4.
  double mu_warm = 1e-4;
  /// Minimum initial slack relative to max(1, |c_i(x0)|) for a cold start, in (0, 0.5). Ipopt's
  /// bound_push. Default 1e-2.
  double slack_push = 1e-2;
  /// Iterations allowed before the first iterate whose max violation is within
  /// constraint_tolerance (≥ 0; 0: no limit, the default). A solve still infeasible after this
  /// many ends with kMaxIterations ("not feasible after N iterations"). For callers that have
  /// other starts to try: from a start in the wrong homotopy class (a path through another UAV
  /// near a fixed end) the method can spend 100+ iterations of tiny steps before it gives up.
  int max_infeasible_iterations = 0;
  /// A solve whose iterate violates the constraints and whose max violation has not fallen by
  /// 10 % in this many iterations ends with kMaxIterations ("no progress towards feasibility";
  /// ≥ 0; 0: off, the default).
  int stall_iterations = 0;

  /// Empty when valid, otherwise a message naming the field, its value and the allowed range.
  std::optional<std::string> validate() const;
};

/// Multipliers of a previous solve, to warm-start the next (sizes m, p, n, n; an empty vector
/// means "not available").
struct Multipliers {
  Vector inequality;   ///< λ ≥ 0, size m.
  Vector equality;     ///< ν, size p.
  Vector lower_bound;  ///< z_l ≥ 0, size n (0 where there is no lower bound).
  Vector upper_bound;  ///< z_u ≥ 0, size n (0 where there is no upper bound).
};

/// Outcome of one solve. Every field is filled for every status (x is the last iterate when the
/// solve did not converge, the start point when nothing was solved).
struct Result {
  Status status = Status::kInvalidProblem;
  std::string message;           ///< human-readable detail (names the failing value or limit).
  Vector x;                      ///< final iterate, size n.
  Multipliers multipliers;       ///< at x (SLSQP: not available, vectors left empty).
  double objective = 0.0;        ///< f(x).
  double max_violation = 0.0;    ///< max over max(0, −c_i(x)), |h_j(x)|, bound violations.
  double kkt_error = kInfinity;  ///< final scaled KKT error (DenseInteriorPoint only).
  int iterations = 0;
  int function_evaluations = 0;  ///< calls that returned f and c/h values.
  int gradient_evaluations = 0;  ///< calls that returned ∇f and Jacobians.
  int hessian_evaluations = 0;
  double wall_time = 0.0;  ///< s, measured by the back end around the whole solve.

  bool converged() const { return status == Status::kConverged; }
  /// One line: status, objective, violation, iterations, evaluations, time.
  std::string brief_report() const;
};

/// A back end: solves Problems, reusing its internal workspace between calls of equal size.
/// Not thread-safe; use one Solver per thread.
class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  virtual const Options& options() const = 0;

  /// Solves from x0 (size n; projected into the bounds), optionally warm-started with the
  /// multipliers of a previous solve (nullptr: cold start). `result` is overwritten; reusing the
  /// same Result object across solves of equal size avoids reallocating its vectors.
  virtual void solve(Problem& problem, const ConstVectorRef& x0, const Multipliers* warm,
                     Result& result) = 0;

  /// Convenience: cold (or warm) solve returning a fresh Result.
  Result solve(Problem& problem, const ConstVectorRef& x0, const Multipliers* warm = nullptr) {
    Result r;
    solve(problem, x0, warm, r);
    return r;
  }
};

/// max over max(0, −c_i(x)), |h_j(x)| and bound violations, evaluated afresh with the problem's
/// value callbacks. Allocates scratch; meant for checks outside the solver loop.
double max_violation(Problem& problem, const ConstVectorRef& x);

/// Empty when the problem's sizes and bounds are consistent and x0 has size n and is finite,
/// otherwise the reason.
std::optional<std::string> check_problem(const Problem& problem, const ConstVectorRef& x0);

}  // namespace vigil::solver
