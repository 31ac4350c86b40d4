#include "vigil/solver/dense_interior_point.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>
#include <vector>

namespace vigil::solver {

namespace {

// W&B Section 3 constants (names follow the paper).
constexpr double kKappaEpsilon = 10.0;  // barrier subproblem tolerance factor, Eq. 7
constexpr double kKappaMu = 0.2;        // linear barrier decrease, Eq. 7
constexpr double kThetaMu = 1.5;        // superlinear barrier decrease, Eq. 7
constexpr double kTauMin = 0.99;        // fraction to the boundary, Eq. 8
constexpr double kKappaSigma = 1e10;    // multiplier safeguard, Eq. 16
constexpr double kScaleMax = 100.0;     // s_max of the KKT error scaling, Eq. 5
constexpr double kDeltaInit = 1e-4;     // Algorithm IC: first regularisation
constexpr double kDeltaMin = 1e-20;     // Algorithm IC
constexpr double kDeltaMax = 1e40;      // Algorithm IC
constexpr double kDeltaDecrease = 1.0 / 3.0;
constexpr double kDeltaIncrease = 8.0;
constexpr double kDeltaIncreaseFirst = 100.0;
constexpr double kArmijo = 1e-4;      // sufficient decrease of the merit function
constexpr double kPenaltyRho = 0.1;   // N&W Eq. 18.36
constexpr double kPenaltyMax = 1e12;  // beyond this the constraints are deemed incompatible
constexpr int kMaxBacktracks = 40;
constexpr double kPcInfeasibleFraction = 1e-2;  // predictor–corrector μ ≥ this × max violation
// Filter line search, W&B Sect. 3 (their values).
constexpr double kGammaTheta = 1e-5;
constexpr double kGammaPhi = 1e-8;
constexpr double kGammaAlpha = 0.05;
constexpr double kSwitchDelta = 1.0;
constexpr double kSTheta = 1.1;
constexpr double kSPhi = 2.3;
constexpr double kThetaMaxFactor = 1e4;
constexpr double kThetaMinFactor = 1e-4;
constexpr int kMaxRecoveries = 4;           // line-search failures retried with more regularisation
constexpr double kInfeasStationary = 1e-6;  // relative stationarity of the infeasibility
constexpr int kInfeasStallIterations = 4;
constexpr double kStallDecrease = 0.1;  // Options::stall_iterations: the decrease looked for

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

/// Every scratch array of an iteration; sized once per problem size.
struct DenseInteriorPoint::Workspace {
  int n = -1, m = -1, p = -1, nb = -1;
  int mt = 0;  // m + nb: general inequalities first, then bound rows

  Vector lower, upper;
  Eigen::VectorXi bound_index;  // variable of bound row k
  Vector bound_sign;            // +1 lower (x − l), −1 upper (u − x)
  Vector bound_value;

  Vector x, x_trial, dx, dx2, grad, r_d, r1, u, tmp_n;
  Vector h, h_trial, h2, y, dy, dy2, wh, rhs_p;  // p
  Matrix eq_jac, v_np;                           // p × n, n × p
  Matrix schur;                                  // p × p
  Matrix hess, kkt;                              // n × n
  // Everything whose size depends on m lives in one pool that only grows: trajectory problems of
  // different sizes (the constraint count changes from problem to problem) then reuse it instead
  // of freeing and reallocating ≈ 100 KB per solve.
  using VMap = Eigen::Map<Vector>;
  using MMap = Eigen::Map<Matrix>;
  std::unique_ptr<double[]> pool;  // uninitialised: see resize()
  size_t pool_size = 0;
  VMap c{nullptr, 0}, c_trial{nullptr, 0}, wc{nullptr, 0}, root_sigma{nullptr, 0};  // m
  MMap jt{nullptr, 0, 0}, jt_scaled{nullptr, 0, 0};  // n × m: transposed Jacobian, column i = ∇c_i
  VMap g{nullptr, 0}, s{nullptr, 0}, z{nullptr, 0}, ds{nullptr, 0}, ds2{nullptr, 0}, dz{nullptr, 0},
      r_p{nullptr, 0}, rp2{nullptr, 0}, sigma{nullptr, 0}, s_trial{nullptr, 0}, viol{nullptr, 0},
      corr{nullptr, 0};  // mt
  Eigen::LLT<Matrix> llt;
  Eigen::LLT<Matrix> llt_schur;
  struct FilterEntry {
    double theta, phi;
  };
  std::vector<FilterEntry> filter;  // capacity kept between solves

  /// Sizes everything for (n, m, p, nb); lower/upper are the caller's. Allocates only when n or
  /// p change or the pool must grow.
  void resize(int n_, int m_, int p_, int nb_) {
    if (n == n_ && m == m_ && p == p_ && nb == nb_) return;
    const bool new_n = n != n_, new_p = p != p_ || new_n;
    n = n_, m = m_, p = p_, nb = nb_, mt = m_ + nb_;
    if (new_n) {
      for (Vector* v : {&x, &x_trial, &dx, &dx2, &grad, &r_d, &r1, &u, &tmp_n}) v->setZero(n);
      hess.setZero(n, n);
      kkt.setZero(n, n);
      // Factorising an identity sizes the decomposition's storage (and initialises its state).
      llt.compute(Matrix::Identity(n, n));
    }
    if (new_p) {
      for (Vector* v : {&h, &h_trial, &h2, &y, &dy, &dy2, &wh, &rhs_p}) v->setZero(p);
      eq_jac.setZero(p, n);
      v_np.setZero(n, p);
      schur.setZero(p, p);
      llt_schur.compute(Matrix::Identity(p, p));
    }
    bound_index.setZero(nb);
    bound_sign.setZero(nb);
    bound_value.setZero(nb);
    const size_t need = static_cast<size_t>(4 * m + 2 * m * n + 12 * mt);
    if (pool_size < need) {
      // Grows at least 4× (and to 32 Ki doubles at first) so that a planner's first few problems
      // do not each pay for a larger allocation and its first-touch page faults.
      pool_size = std::max({need, 4 * pool_size, size_t{32768}});
      pool.reset(new double[pool_size]);
    }
    // The m-sized arrays are not cleared: every one is written before it is read, and clearing
    // ≈ 200 KB per solve was 8 % of a mission's time. The sanitizer build fills them with NaN
    // instead, so that a read before a write shows up as a failing test.
#ifdef VIGIL_POISON_WORKSPACES
    std::fill(pool.get(), pool.get() + pool_size, std::numeric_limits<double>::quiet_NaN());
#endif
    double* at = pool.get();
    auto take = [&at](VMap& v, int size) {
      new (&v) VMap(at, size);
      at += size;
    };
    for (VMap* v : {&c, &c_trial, &wc, &root_sigma}) take(*v, m);
    for (MMap* a : {&jt, &jt_scaled}) {
      new (a) MMap(at, n, m);
      at += static_cast<size_t>(m) * n;
    }
    for (VMap* v : {&g, &s, &z, &ds, &ds2, &dz, &r_p, &rp2, &sigma, &s_trial, &viol, &corr})
      take(*v, mt);
  }
};

DenseInteriorPoint::DenseInteriorPoint(Options options)
    : options_(options), ws_(std::make_unique<Workspace>()) {}
DenseInteriorPoint::~DenseInteriorPoint() = default;
DenseInteriorPoint::DenseInteriorPoint(DenseInteriorPoint&&) noexcept = default;
DenseInteriorPoint& DenseInteriorPoint::operator=(DenseInteriorPoint&&) noexcept = default;

void DenseInteriorPoint::reserve(int n, int m, int p, int num_bounds) {
  ws_->resize(n, m, p, num_bounds);
}

namespace {

/// Sets the message without allocating when the Result's string already has the capacity.
void set_message(Result& r, const char* fmt, double a = 0.0, double b = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  r.message.assign(buf);
}

void resize_result(Result& r, int n, int m, int p) {
  r.x.resize(n);
  r.multipliers.inequality.resize(m);
  r.multipliers.equality.resize(p);
  r.multipliers.lower_bound.resize(n);
  r.multipliers.upper_bound.resize(n);
  if (r.message.capacity() < 255) r.message.reserve(255);
}

}  // namespace

void DenseInteriorPoint::solve(Problem& problem, const ConstVectorRef& x0, const Multipliers* warm,
                               Result& result) {
  const Clock::time_point t_start = Clock::now();
  const Options& opt = options_;
  result.iterations = 0;
  result.function_evaluations = result.gradient_evaluations = result.hessian_evaluations = 0;
  result.kkt_error = kInfinity;
  result.max_violation = kInfinity;
  result.message.clear();  // keeps its capacity
  result.objective = kInfinity;
  auto finish = [&](Status st) {
    result.status = st;
    result.wall_time = seconds_since(t_start);
  };

  if (auto why = opt.validate()) {
    result.x = x0;
    result.message = *why;
    return finish(Status::kInvalidOptions);
  }
  if (auto why = check_problem(problem, x0)) {
    result.x = x0;
    result.message = *why;
    return finish(Status::kInvalidProblem);
  }
  const int n = problem.num_variables();
  const int m = problem.num_constraints();
  const int p = problem.num_equalities();

  // ---- bounds → bound rows (need the count before sizing the workspace) -------------------------
  Workspace& w = *ws_;
  if (w.n != n) {
    w.lower.resize(n);
    w.upper.resize(n);
  }
  problem.variable_bounds(w.lower, w.upper);
  int nb = 0;
  for (int k = 0; k < n; ++k) {
    if (!(w.lower[k] < w.upper[k])) {
      result.x = x0;
      set_message(result,
                  "variable bounds: lower %g must be < upper %g (fix a variable with an "
                  "equality instead)",
                  w.lower[k], w.upper[k]);
      return finish(Status::kInvalidProblem);
    }
    nb += std::isfinite(w.lower[k]) + std::isfinite(w.upper[k]);
  }
  w.resize(n, m, p, nb);
  resize_result(result, n, m, p);
  const int mt = w.mt;
  {
    int k = 0;
    for (int i = 0; i < n; ++i) {
      if (std::isfinite(w.lower[i]))
        w.bound_index[k] = i, w.bound_sign[k] = 1.0, w.bound_value[k++] = w.lower[i];
      if (std::isfinite(w.upper[i]))
        w.bound_index[k] = i, w.bound_sign[k] = -1.0, w.bound_value[k++] = w.upper[i];
    }
  }

  // ---- helpers
  // ------------------------------------------------------------------------------------
  auto bound_rows = [&](const Vector& x, auto& g) {
    for (int k = 0; k < nb; ++k)
      g[m + k] = w.bound_sign[k] * (x[w.bound_index[k]] - w.bound_value[k]);
  };
  // Values at x_trial into c_trial/h_trial; returns f (NaN when any value is not finite).
  auto eval_values = [&](const Vector& x) -> double {
    ++result.function_evaluations;
    double f = problem.objective(x);
    if (m > 0) problem.constraints(x, w.c_trial);
    if (p > 0) problem.equalities(x, w.h_trial);
    if (!std::isfinite(f) || !w.c_trial.allFinite() || !w.h_trial.allFinite())
      return std::numeric_limits<double>::quiet_NaN();
    return f;
  };
  // Values and first derivatives at w.x.
  auto eval_derivatives = [&]() -> double {
    ++result.function_evaluations;
    ++result.gradient_evaluations;
    double f = problem.objective_gradient(w.x, w.grad);
    if (m > 0) problem.constraints_jacobian_t(w.x, w.c, w.jt);
    if (p > 0) problem.equalities_jacobian(w.x, w.h, w.eq_jac);
    if (!std::isfinite(f) || !w.grad.allFinite() || !w.c.allFinite() || !w.jt.allFinite() ||
        !w.h.allFinite() || !w.eq_jac.allFinite())
      return std::numeric_limits<double>::quiet_NaN();
    w.g.head(m) = w.c;
    bound_rows(w.x, w.g);
    return f;
  };
  // Jᵀ v over general and bound rows, accumulated into out (out += sign · Jᵀ v).
  auto add_jt = [&](const auto& v, double sign, Vector& out) {
    if (m > 0) out.noalias() += sign * (w.jt * v.head(m));
    for (int k = 0; k < nb; ++k) out[w.bound_index[k]] += sign * w.bound_sign[k] * v[m + k];
  };
  auto violation_at = [&](const auto& gv, const Vector& hv) {
    double v = 0.0;
    for (int i = 0; i < m; ++i) v = std::max(v, -gv[i]);
    if (p > 0) v = std::max(v, hv.cwiseAbs().maxCoeff());
    return v;
  };

  // ---- starting point -------------------------------------------------------------------------
  w.x = x0;
  for (int k = 0; k < n; ++k) {
    // Push strictly inside the bounds (W&B Eq. 11 style).
    const double lo = w.lower[k], up = w.upper[k];
    double push_lo = opt.slack_push * std::max(1.0, std::abs(lo));
    double push_up = opt.slack_push * std::max(1.0, std::abs(up));
    if (std::isfinite(lo) && std::isfinite(up)) {
      push_lo = std::min(push_lo, 0.5 * (up - lo));
      push_up = std::min(push_up, 0.5 * (up - lo));
    }
    if (std::isfinite(lo)) w.x[k] = std::max(w.x[k], lo + push_lo);
    if (std::isfinite(up)) w.x[k] = std::min(w.x[k], up - push_up);
  }
  double f = eval_derivatives();
  if (!std::isfinite(f)) {
    result.x = w.x;
    result.message.assign("non-finite objective, constraint or derivative at the start point");
    return finish(Status::kEvaluationError);
  }
  const bool warm_z = warm != nullptr && warm->inequality.size() == m;
  const bool warm_b =
      warm != nullptr && warm->lower_bound.size() == n && warm->upper_bound.size() == n;
  const bool is_warm = warm != nullptr && (warm_z || warm_b || m + nb == 0);
  double mu = is_warm ? opt.mu_warm : opt.mu_init;
  for (int i = 0; i < mt; ++i) {
    double zw = -1.0;
    if (i < m && warm_z) zw = std::max(0.0, warm->inequality[i]);
    if (i >= m && warm_b) {
      const int k = i - m;
      zw = std::max(0.0, w.bound_sign[k] > 0 ? warm->lower_bound[w.bound_index[k]]
                                             : warm->upper_bound[w.bound_index[k]]);
    }
    if (i >= m) {
      w.s[i] = w.g[i];  // already strictly positive
    } else if (zw >= 0.0) {
      // Warm: keep s·z ≈ μ_warm on active constraints, s ≈ c on inactive ones.
      w.s[i] = std::max(w.g[i], mu / std::max(zw, std::sqrt(mu)));
    } else {
      w.s[i] = std::max(w.g[i], opt.slack_push * std::max(1.0, std::abs(w.g[i])));
    }
    // Cold: centred (s·z = μ) but at most 1 (Ipopt starts at z = 1), so that violated
    // constraints with small pushed slacks do not start with large multipliers.
    w.z[i] = zw >= 0.0 ? std::max(zw, mu / w.s[i]) : std::min(1.0, mu / w.s[i]);
  }
  if (p > 0) {
    if (warm != nullptr && warm->equality.size() == p)
      w.y = warm->equality;
    else
      w.y.setZero();
  }

  // ---- main loop --------------------------------------------------------------------------------
  const double mu_min = std::min(opt.mu_init, opt.tolerance / 10.0);
  double nu = 1.0;          // ℓ1 penalty
  double delta_last = 0.0;  // last nonzero regularisation (Algorithm IC)
  int infeasible_stall = 0;
  int recoveries = 0;
  double delta_floor = 0.0;                  // raised after a line-search failure
  double theta_max = -1.0, theta_min = 0.0;  // set from θ at the first iteration
  w.filter.clear();
  if (w.filter.capacity() < static_cast<size_t>(opt.max_iterations) + 2)
    w.filter.reserve(static_cast<size_t>(opt.max_iterations) + 2);
  Status status = Status::kMaxIterations;
  double kkt0 = kInfinity;
  double stall_ref = kInfinity;  // stall_iterations: the violation last improved on by 10 %
  int stall_at = 0;              // and the iteration it was reached
  int first_feasible = -1;       // the first iteration within constraint_tolerance

  auto kkt_error = [&](double mu_e) {
    // W&B Eq. 5 with r_d, r_p and complementarity.
    const double z1 = mt > 0 ? w.z.lpNorm<1>() : 0.0;
    const double y1 = p > 0 ? w.y.lpNorm<1>() : 0.0;
    const double sd = std::max(kScaleMax, (z1 + y1) / std::max(1, mt + p)) / kScaleMax;
    const double sc = std::max(kScaleMax, z1 / std::max(1, mt)) / kScaleMax;
    double e = w.r_d.lpNorm<Eigen::Infinity>() / sd;
    if (mt > 0) {
      e = std::max(e, w.r_p.lpNorm<Eigen::Infinity>());
      double comp = 0.0;
      for (int i = 0; i < mt; ++i) comp = std::max(comp, std::abs(w.s[i] * w.z[i] - mu_e));
      e = std::max(e, comp / sc);
    }
    if (p > 0) e = std::max(e, w.h.lpNorm<Eigen::Infinity>());
    return e;
  };

  for (;;) {
    // Residuals of the primal-dual system at the current iterate.
    w.r_d = w.grad;
    add_jt(w.z, -1.0, w.r_d);
    if (p > 0) w.r_d.noalias() -= w.eq_jac.transpose() * w.y;
    w.r_p = w.g - w.s;
    w.r_p.tail(nb).setZero();  // bound slacks are the bound rows themselves
    kkt0 = kkt_error(0.0);
    result.max_violation = violation_at(w.g, w.h);
    if (first_feasible < 0 && result.max_violation <= opt.constraint_tolerance)
      first_feasible = result.iterations;
    if (kkt0 <= opt.tolerance && result.max_violation <= opt.constraint_tolerance) {
      status = Status::kConverged;
      break;
    }

    // Local infeasibility: stationary point of ½‖max(0,−c)‖² + ½‖h‖² that violates constraints.
    if (result.max_violation > opt.constraint_tolerance) {
      w.tmp_n.setZero();
      double vnorm2 = 0.0;
      for (int i = 0; i < m; ++i) {
        w.viol[i] = std::max(0.0, -w.g[i]);
        vnorm2 += w.viol[i] * w.viol[i];
      }
      if (m > 0) w.tmp_n.noalias() -= w.jt * w.viol.head(m);
      if (p > 0) {
        w.tmp_n.noalias() += w.eq_jac.transpose() * w.h;
        vnorm2 += w.h.squaredNorm();
      }
      double jscale = 1.0;
      if (m > 0) jscale = std::max(jscale, w.jt.colwise().norm().maxCoeff());
      if (p > 0) jscale = std::max(jscale, w.eq_jac.rowwise().norm().maxCoeff());
      const bool stationary =
          w.tmp_n.lpNorm<Eigen::Infinity>() <= kInfeasStationary * jscale * std::sqrt(vnorm2);
      infeasible_stall = stationary ? infeasible_stall + 1 : 0;
      if (infeasible_stall >= kInfeasStallIterations) {
        status = Status::kLocallyInfeasible;
        break;
      }
    } else {
      infeasible_stall = 0;
    }

    // Stall: still infeasible, and the violation has not fallen by kStallDecrease in the last
    // stall_iterations iterations.
    if (opt.stall_iterations > 0 && result.max_violation > opt.constraint_tolerance) {
      if (result.max_violation < (1.0 - kStallDecrease) * stall_ref) {
        stall_ref = result.max_violation;
        stall_at = result.iterations;
      } else if (result.iterations - stall_at >= opt.stall_iterations) {
        status = Status::kMaxIterations;  // a limit, not a proof of local infeasibility
        set_message(result,
                    "no progress towards feasibility: the max violation %.3g has not fallen by "
                    "10 %% in %g iterations",
                    result.max_violation, static_cast<double>(opt.stall_iterations));
        break;
      }
    }
    if (opt.max_infeasible_iterations > 0 && first_feasible < 0 &&
        result.iterations >= opt.max_infeasible_iterations) {
      status = Status::kMaxIterations;
      set_message(result, "not feasible after %g iterations (max violation %.3g)",
                  static_cast<double>(opt.max_infeasible_iterations), result.max_violation);
      break;
    }
    if (result.iterations >= opt.max_iterations) {
      status = Status::kMaxIterations;
      break;
    }
    if (seconds_since(t_start) >= opt.time_limit) {
      status = Status::kTimeLimit;
      break;
    }
    ++result.iterations;

    // Barrier update; the filter restarts whenever μ changes (W&B Sect. 2.3).
    const double mu_before = mu;
    if (mt > 0) {
      if (opt.barrier == Options::Barrier::kMonotone) {
        while (mu > mu_min && kkt_error(mu) <= kKappaEpsilon * mu)
          mu = std::max(mu_min, std::min(kKappaMu * mu, std::pow(mu, kThetaMu)));
      } else if (opt.barrier == Options::Barrier::kAdaptive) {
        // LOQO (Vanderbei & Shanno 1999): centrality ξ = min s_i z_i / mean, σ = 0.1 min(.05
        // (1−ξ)/ξ, 2)³, never below the tolerance-driven floor.
        const double avg = w.s.dot(w.z) / mt;
        const double xi = (w.s.array() * w.z.array()).minCoeff() / avg;
        const double sig = 0.1 * std::pow(std::min(0.05 * (1.0 - xi) / xi, 2.0), 3.0);
        mu = std::max(mu_min, sig * avg);
      }
      // kPredictorCorrector: set below, once the Newton matrix is factorised.
    }

    // Hessian of the Lagrangian f − zᵀc − yᵀh.
    if (m > 0) w.wc = -w.z.head(m);
    if (p > 0) w.wh = -w.y;
    ++result.hessian_evaluations;
    if (!problem.lagrangian_hessian(w.x, 1.0, w.wc, w.wh, w.hess)) {
      result.message.assign("the problem does not provide lagrangian_hessian()");
      status = Status::kInvalidProblem;
      break;
    }
    if (!w.hess.allFinite()) {
      result.message.assign("non-finite Hessian of the Lagrangian");
      status = Status::kNumericalFailure;
      break;
    }

    // Reduced matrix K = W + Jᵀ Σ J (lower triangle), Σ = Z S⁻¹.
    w.sigma = w.z.cwiseQuotient(w.s);
    w.kkt.triangularView<Eigen::Lower>() = w.hess;
    if (m > 0) {
      // √Σ once per constraint (inside the product expression it was taken once per entry).
      w.root_sigma = w.sigma.head(m).cwiseSqrt();
      w.jt_scaled = w.jt * w.root_sigma.asDiagonal();
      w.kkt.selfadjointView<Eigen::Lower>().rankUpdate(w.jt_scaled);
    }
    for (int k = 0; k < nb; ++k) {
      const int i = w.bound_index[k];
      w.kkt(i, i) += w.sigma[m + k];
    }
    // Inertia correction (W&B Algorithm IC, on K alone).
    double delta = delta_floor;
    bool factored = false;
    for (;;) {
      if (delta == 0.0)
        w.llt.compute(w.kkt);
      else
        w.llt.compute(w.kkt + delta * Matrix::Identity(n, n));
      if (w.llt.info() == Eigen::Success) {
        factored = true;
        break;
      }
      if (delta == 0.0)
        delta = delta_last == 0.0 ? kDeltaInit : std::max(kDeltaMin, kDeltaDecrease * delta_last);
      else
        delta *= delta_last == 0.0 ? kDeltaIncreaseFirst : kDeltaIncrease;
      if (delta > kDeltaMax) break;
    }
    if (!factored) {
      result.message.assign("no regularisation made the reduced matrix positive definite");
      status = Status::kNumericalFailure;
      break;
    }
    if (delta > 0.0) delta_last = delta;

    if (p > 0) {
      // Schur complement A K⁻¹ Aᵀ of the equalities.
      w.v_np = w.eq_jac.transpose();
      w.llt.solveInPlace(w.v_np);
      w.schur.noalias() = w.eq_jac * w.v_np;
      w.llt_schur.compute(w.schur);
      if (w.llt_schur.info() != Eigen::Success) {
        // Rank-deficient equality Jacobian: regularise (W&B δ_c).
        const double dc = 1e-8 * std::max(1.0, w.schur.diagonal().maxCoeff());
        w.llt_schur.compute(w.schur + dc * Matrix::Identity(p, p));
      }
    }
    // Primal step for primal residuals (rp, hres): K dx − Aᵀ dy = r1, A dx = −hres, with
    // r1 = −r_d + Jᵀ(μ/s − z − Σ rp), and ds = J dx + rp (N&W Eq. 19.12 eliminated).
    auto primal_step = [&](const auto& rp, const Vector& hres, Vector& dx, auto& ds, Vector& dy) {
      w.r1 = -w.r_d;
      ds = ((mu - w.corr.array()) / w.s.array() - w.z.array() - w.sigma.array() * rp.array())
               .matrix();
      add_jt(ds, 1.0, w.r1);
      w.u = w.r1;
      w.llt.solveInPlace(w.u);
      if (p > 0) {
        w.rhs_p = -hres;
        w.rhs_p.noalias() -= w.eq_jac * w.u;
        dy = w.rhs_p;
        w.llt_schur.solveInPlace(dy);
        dx = w.u;
        dx.noalias() += w.v_np * dy;
      } else {
        dx = w.u;
      }
      if (m > 0) ds.head(m).noalias() = w.jt.transpose() * dx;
      for (int k = 0; k < nb; ++k) ds[m + k] = w.bound_sign[k] * dx[w.bound_index[k]];
      ds += rp;
    };
    auto dual_step = [&]() {
      w.dz = ((mu - w.corr.array()) / w.s.array() - w.z.array() - w.sigma.array() * w.ds.array())
                 .matrix();
    };
    w.corr.setZero();
    if (opt.barrier == Options::Barrier::kPredictorCorrector && mt > 0) {
      // Mehrotra (1992): the affine-scaling step (μ = 0) predicts how far complementarity can
      // fall; μ = σ·sᵀz/m with σ = (μ_aff / μ_avg)³, and the corrector adds the second-order term
      // Δs_aff ∘ Δz_aff to the complementarity equations. K does not depend on μ, so this costs
      // one more back-substitution.
      const double avg = w.s.dot(w.z) / mt;
      mu = 0.0;
      primal_step(w.r_p, w.h, w.dx, w.ds, w.dy);
      dual_step();
      double ap = 1.0, ad = 1.0;
      for (int i = 0; i < mt; ++i) {
        if (w.ds[i] < 0.0) ap = std::min(ap, -w.s[i] / w.ds[i]);
        if (w.dz[i] < 0.0) ad = std::min(ad, -w.z[i] / w.dz[i]);
      }
      double mu_aff = 0.0;
      for (int i = 0; i < mt; ++i) mu_aff += (w.s[i] + ap * w.ds[i]) * (w.z[i] + ad * w.dz[i]);
      mu_aff /= mt;
      const double sig = std::min(1.0, std::pow(std::max(0.0, mu_aff) / avg, 3.0));
      // Safeguard: while the iterate is infeasible, μ stays above a fraction of the violation
      // (a small μ far from feasibility pins the slacks of violated constraints to zero).
      mu = std::max({mu_min, sig * avg, kPcInfeasibleFraction * result.max_violation});
      if (std::isfinite(mu_aff)) w.corr = w.ds.cwiseProduct(w.dz);
    }
    if (mu != mu_before) w.filter.clear();
    primal_step(w.r_p, w.h, w.dx, w.ds, w.dy);
    dual_step();
    if (opt.barrier == Options::Barrier::kPredictorCorrector && mt > 0) {
      // The corrector can destroy the descent property of the step for φ_μ; then drop it.
      double gd = w.grad.dot(w.dx);
      for (int i = 0; i < mt; ++i) gd -= mu * w.ds[i] / w.s[i];
      if (!(gd < 0.0) && w.corr.lpNorm<Eigen::Infinity>() > 0.0) {
        w.corr.setZero();
        primal_step(w.r_p, w.h, w.dx, w.ds, w.dy);
        dual_step();
      }
    }
    if (!w.dx.allFinite() || !w.ds.allFinite() || !w.dz.allFinite()) {
      result.message.assign("non-finite Newton step");
      status = Status::kNumericalFailure;
      break;
    }

    // Fraction to the boundary (W&B Eq. 15).
    const double tau = std::max(kTauMin, 1.0 - mu);
    double alpha_p = 1.0, alpha_d = 1.0;
    for (int i = 0; i < mt; ++i) {
      if (w.ds[i] < 0.0) alpha_p = std::min(alpha_p, -tau * w.s[i] / w.ds[i]);
      if (w.dz[i] < 0.0) alpha_d = std::min(alpha_d, -tau * w.z[i] / w.dz[i]);
    }

    // Line search (W&B Sect. 2.3–2.4): a filter on (θ, φ_μ), θ = ‖c − s‖₁ + ‖h‖₁ the
    // infeasibility and φ_μ = f − μ Σ log s the barrier objective, with one second-order
    // correction. Unlike an ℓ1 merit function with a large penalty, the filter does not reject a
    // good step because the curvature of many nearly inactive constraints adds up to a small
    // increase of θ. When the filter rejects every trial down to α_min, the ℓ1 merit function
    // f − μ Σ log s + ν θ decides instead (our substitute for W&B's restoration phase).
    double theta0 = m > 0 ? w.r_p.head(m).lpNorm<1>() : 0.0;
    if (p > 0) theta0 += w.h.lpNorm<1>();
    double barrier0 = 0.0, dbarrier = 0.0;
    for (int i = 0; i < mt; ++i) {
      barrier0 -= std::log(w.s[i]);
      dbarrier -= w.ds[i] / w.s[i];
    }
    const double gdx = w.grad.dot(w.dx) + mu * dbarrier;  // ∇φ_μᵀ d
    const double phi0 = f + mu * barrier0;
    if (theta_max < 0.0) {
      theta_max = kThetaMaxFactor * std::max(1.0, theta0);
      theta_min = kThetaMinFactor * std::max(1.0, theta0);
    }
    if (theta0 > 0.0) {
      // N&W Eq. 18.36 with σ = 0: ν ≥ ∇φ_μᵀd / ((1 − ρ) θ) makes Dφ ≤ −ρ ν θ. (σ = 1 would add
      // ½ dᵀ(W + Σ)d, which is huge when the slacks of violated constraints are small.)
      const double nu_trial = gdx / ((1.0 - kPenaltyRho) * theta0);
      if (nu < nu_trial) nu = nu_trial + 1.0;
    }
    if (nu > kPenaltyMax) {
      result.message.assign("penalty parameter exceeded 1e12: constraints look incompatible");
      status = Status::kLocallyInfeasible;
      break;
    }

    // θ and φ_μ at (x_trial, s_trial); false where undefined (non-finite values, a bound row at or
    // beyond its bound).
    auto evaluate_trial = [&](double& f_out, double& theta, double& phi) -> bool {
      f_out = eval_values(w.x_trial);
      if (!std::isfinite(f_out)) return false;
      theta = 0.0;
      double barrier = 0.0;
      for (int i = 0; i < m; ++i) {
        // Slack reset inside the line search: s ← max(s, c(x)) lowers both θ and φ_μ, and keeps
        // the curvature of constraints that the step moves away from their bound out of θ.
        w.s_trial[i] = std::max(w.s_trial[i], w.c_trial[i]);
        theta += std::abs(w.c_trial[i] - w.s_trial[i]);
      }
      if (p > 0) theta += w.h_trial.lpNorm<1>();
      for (int k = 0; k < nb; ++k) {
        // Bound slacks recomputed from x (they are x − l exactly).
        const double sb = w.bound_sign[k] * (w.x_trial[w.bound_index[k]] - w.bound_value[k]);
        if (!(sb > 0.0)) return false;
        w.s_trial[m + k] = sb;
      }
      for (int i = 0; i < mt; ++i) barrier -= std::log(w.s_trial[i]);
      phi = f_out + mu * barrier;
      return std::isfinite(phi);
    };
    // Allowance for rounding in φ_μ (sums of up to m logarithms), so that the last steps of a
    // converging solve are not rejected by noise.
    const double armijo_slack = 1e-13 * (1.0 + std::abs(f) + mu * std::abs(barrier0) + nu * theta0);
    // W&B Eq. 19 (switching condition) and Eq. 23 (smallest step before giving up).
    auto switching = [&](double a) {
      return gdx < 0.0 && a * std::pow(-gdx, kSPhi) > kSwitchDelta * std::pow(theta0, kSTheta);
    };
    double alpha_min = kGammaAlpha * kGammaTheta;
    if (gdx < 0.0)
      alpha_min = kGammaAlpha *
                  std::min({kGammaTheta, kGammaPhi * theta0 / -gdx,
                            kSwitchDelta * std::pow(theta0, kSTheta) / std::pow(-gdx, kSPhi)});
    bool f_type = false;
    auto acceptable = [&](double a, double theta, double phi) {
      if (!(theta <= theta_max)) return false;
      for (const auto& e : w.filter)
        if (theta >= e.theta && phi >= e.phi) return false;
      if (theta0 <= theta_min && switching(a)) {
        f_type = true;  // W&B Eq. 20: Armijo on φ_μ
        return phi <= phi0 + kArmijo * a * gdx + armijo_slack;
      }
      f_type = false;  // W&B Eq. 18: sufficient progress in θ or φ_μ
      return theta <= (1.0 - kGammaTheta) * theta0 ||
             phi <= phi0 - kGammaPhi * theta0 + armijo_slack;
    };
    // One second-order correction (W&B Eq. 27): residual c^soc = α r_p + (c(x_t) − s_t); leaves
    // the corrected trial in x_trial/s_trial and returns its step length (0 when unusable).
    auto second_order_correction = [&](double a) -> double {
      w.rp2 = a * w.r_p;
      for (int i = 0; i < m; ++i) w.rp2[i] += w.c_trial[i] - w.s_trial[i];
      if (p > 0) w.h2 = a * w.h + w.h_trial;
      primal_step(w.rp2, w.h2, w.dx2, w.ds2, w.dy2);
      if (!w.dx2.allFinite() || !w.ds2.allFinite()) return 0.0;
      double alpha_soc = 1.0;
      for (int i = 0; i < mt; ++i)
        if (w.ds2[i] < 0.0) alpha_soc = std::min(alpha_soc, -tau * w.s[i] / w.ds2[i]);
      w.x_trial = w.x + alpha_soc * w.dx2;
      w.s_trial = w.s + alpha_soc * w.ds2;
      return alpha_soc;
    };
    auto take_soc = [&](double alpha_soc) {
      w.dx = w.dx2;
      w.ds = w.ds2;
      if (p > 0) w.dy = w.dy2;
      return alpha_soc;
    };

    double alpha = alpha_p;
    bool accepted = false;
    double f_trial = 0.0, theta_t = 0.0, phi_t = 0.0;
    for (int bt = 0; bt < kMaxBacktracks && alpha >= alpha_min; ++bt) {
      w.x_trial = w.x + alpha * w.dx;
      w.s_trial = w.s + alpha * w.ds;
      const bool defined = evaluate_trial(f_trial, theta_t, phi_t);
      if (defined && acceptable(alpha, theta_t, phi_t)) {
        accepted = true;
        break;
      }
      if (bt == 0 && defined && theta_t >= theta0 && mt + p > 0) {
        const double alpha_soc = second_order_correction(alpha);
        if (alpha_soc > 0.0 && evaluate_trial(f_trial, theta_t, phi_t) &&
            acceptable(alpha, theta_t, phi_t)) {
          alpha = take_soc(alpha_soc);
          accepted = true;
          break;
        }
      }
      alpha *= 0.5;
    }
    if (accepted && !f_type)
      w.filter.push_back({(1.0 - kGammaTheta) * theta0, phi0 - kGammaPhi * theta0});
    if (!accepted) {
      // Fall-back: backtracking (Armijo) on the ℓ1 merit function; a step it accepts restarts the
      // filter from the point it leaves.
      const double merit0 = phi0 + nu * theta0;
      const double dmerit = std::min(gdx - nu * theta0, 0.0);
      alpha = alpha_p;
      for (int bt = 0; bt < kMaxBacktracks; ++bt) {
        w.x_trial = w.x + alpha * w.dx;
        w.s_trial = w.s + alpha * w.ds;
        if (evaluate_trial(f_trial, theta_t, phi_t) &&
            phi_t + nu * theta_t <= merit0 + kArmijo * alpha * dmerit + armijo_slack) {
          accepted = true;
          break;
        }
        if (bt == 0 && mt + p > 0 && std::isfinite(f_trial)) {
          const double alpha_soc = second_order_correction(alpha);
          if (alpha_soc > 0.0 && evaluate_trial(f_trial, theta_t, phi_t) &&
              phi_t + nu * theta_t <= merit0 + kArmijo * alpha * dmerit + armijo_slack) {
            alpha = take_soc(alpha_soc);
            accepted = true;
            break;
          }
        }
        alpha *= 0.5;
      }
      if (accepted) {
        w.filter.clear();
        w.filter.push_back({(1.0 - kGammaTheta) * theta0, phi0 - kGammaPhi * theta0});
      }
    }
    if (!accepted) {
      if (recoveries < kMaxRecoveries) {
        // Retry with a more gradient-like step (heavier regularisation).
        ++recoveries;
        delta_floor = std::max(1e-4, 100.0 * std::max(delta_floor, delta));
        continue;
      }
      result.message.assign(
          "line search failed: no step acceptable to the filter or the merit function");
      status = result.max_violation > opt.constraint_tolerance && infeasible_stall > 0
                   ? Status::kLocallyInfeasible
                   : Status::kNumericalFailure;
      break;
    }
    // Levenberg–Marquardt-style adaptation of a regularisation floor (a trust-region surrogate):
    // heavy backtracking means the Newton model is poor over the step, so the next steps are
    // regularised; full steps relax the floor again.
    {
      const double diag = 1.0 + w.kkt.diagonal().cwiseAbs().maxCoeff();
      // Capped at μ·diag so that it vanishes as μ → 0 and fast local convergence is kept.
      if (alpha < 0.25 * alpha_p)
        delta_floor = std::min(std::max(4.0 * delta_floor, 1e-3 * diag), mu * diag);
      else if (alpha >= 0.9 * alpha_p)
        delta_floor *= 0.25;
      if (delta_floor < 1e-8 * diag) delta_floor = 0.0;
    }

    if (opt.verbosity > 0)
      std::fprintf(stderr,
                   "ipm %3d f %+.6e kkt %.2e viol %.2e mu %.1e nu %.1e delta %.1e |dx| %.2e "
                   "alpha %.2e/%.2e (max %.2e) gdx %.2e theta0 %.2e %s\n",
                   result.iterations, f, kkt0, result.max_violation, mu, nu, delta,
                   w.dx.lpNorm<Eigen::Infinity>(), alpha, alpha_d, alpha_p, gdx, theta0,
                   f_type ? "f" : "h");
    // Accept: primal step α, dual step α_d (W&B Eq. 14), equality multipliers with α.
    w.x = w.x_trial;
    w.s = w.s_trial;
    w.z += alpha_d * w.dz;
    if (p > 0) w.y += alpha * w.dy;
    f = eval_derivatives();
    if (!std::isfinite(f)) {
      result.message.assign("non-finite derivatives at an accepted point");
      status = Status::kNumericalFailure;
      break;
    }
    for (int i = 0; i < m; ++i) w.s[i] = std::max(w.s[i], w.g[i]);  // slack reset
    for (int k = 0; k < nb; ++k) w.s[m + k] = w.g[m + k];
    // Multiplier safeguard (W&B Eq. 16).
    for (int i = 0; i < mt; ++i)
      w.z[i] = std::clamp(w.z[i], mu / (kKappaSigma * w.s[i]), kKappaSigma * mu / w.s[i]);
  }

  // ---- result
  // -------------------------------------------------------------------------------------
  result.x = w.x;
  result.objective = f;
  result.kkt_error = kkt0;
  result.max_violation = violation_at(w.g, w.h);
  result.multipliers.inequality = w.z.head(m);
  result.multipliers.equality = w.y;
  result.multipliers.lower_bound.setZero();
  result.multipliers.upper_bound.setZero();
  for (int k = 0; k < nb; ++k) {
    if (w.bound_sign[k] > 0)
      result.multipliers.lower_bound[w.bound_index[k]] = w.z[m + k];
    else
      result.multipliers.upper_bound[w.bound_index[k]] = w.z[m + k];
  }
  switch (status) {
    case Status::kConverged:
      set_message(result, "converged: scaled KKT error %.3g, max violation %.3g", kkt0,
                  result.max_violation);
      break;
    case Status::kMaxIterations:
      if (result.message.empty())
        set_message(result, "iteration limit %g reached (scaled KKT error %.3g)",
                    static_cast<double>(opt.max_iterations), kkt0);
      break;
    case Status::kTimeLimit:
      set_message(result, "time limit %g s reached (scaled KKT error %.3g)", opt.time_limit, kkt0);
      break;
    case Status::kLocallyInfeasible:
      if (result.message.empty() || infeasible_stall >= kInfeasStallIterations)
        set_message(result,
                    "locally infeasible: stationary point of the constraint violation, max "
                    "violation %.3g",
                    result.max_violation);
      break;
    default:
      break;
  }
  finish(status);
}

}  // namespace vigil::solver
