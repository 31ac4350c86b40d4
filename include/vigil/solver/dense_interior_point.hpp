#pragma once
/// \file
/// DenseInteriorPoint: a primal-dual interior-point method for small dense NLPs (n ≲ 50 variables,
/// m ≲ 1000 inequalities, a few equalities), the default back end of vigil's trajectory problems.
///
/// Method (Nocedal & Wright 2006, Ch. 19; Wächter & Biegler 2006 "On the implementation of an
/// interior-point filter line-search algorithm", hereafter W&B):
///  - slacks s > 0 for the inequalities, c(x) − s = 0; variable bounds are treated as inequalities
///    whose slack is x − l (or u − x) itself, so iterates stay strictly inside the bounds;
///  - Newton steps on the primal-dual system for the barrier problem, with the slacks and
///    inequality multipliers eliminated: the reduced n × n matrix K = W + Jᵀ Σ J, Σ = Z S⁻¹, W the
///    exact Hessian of the Lagrangian, is factorised by Cholesky; equalities are handled by the
///    p × p Schur complement A K⁻¹ Aᵀ (N&W Eq. 19.12 with Eq. 16.5);
///  - inertia correction: K + δ I with δ chosen as in W&B Algorithm IC until Cholesky succeeds
///    (this makes K positive definite, slightly stronger than the correct inertia);
///  - fraction-to-the-boundary rule τ = max(0.99, 1 − μ) for slacks and multipliers (W&B Eq. 15),
///    separate primal and dual step lengths;
///  - globalisation by backtracking on the ℓ1 merit function
///    φ(x, s) = f − μ Σ log s + ν (‖c − s‖₁ + ‖h‖₁) with the penalty update of N&W Eq. 18.36 and a
///    slack reset s ← max(s, c(x)) after each step (which can only lower φ);
///  - barrier update: monotone Fiacco–McCormick (W&B Eq. 7) by default, or LOQO's adaptive rule;
///  - termination on the scaled KKT error of W&B Eq. 5 (tolerance) together with an absolute
///    constraint violation test (constraint_tolerance); local infeasibility is declared when the
///    iterate stalls at a stationary point of ½‖max(0, −c)‖² + ½‖h‖² that violates the
///    constraints.
///
/// Memory: every matrix and vector lives in a workspace sized on the first solve of a given
/// (n, m, p, bounds) and reused afterwards; with a reused Result, a solve of an already-seen size
/// performs no heap allocation (tests/unit/test_solver_allocation.cpp checks this).

#include <memory>

#include "vigil/solver/nlp.hpp"

namespace vigil::solver {

class DenseInteriorPoint final : public Solver {
 public:
  /// Invalid options are not an exception: every solve then returns kInvalidOptions with the
  /// message of Options::validate().
  explicit DenseInteriorPoint(Options options = {});
  ~DenseInteriorPoint() override;
  DenseInteriorPoint(DenseInteriorPoint&&) noexcept;
  DenseInteriorPoint& operator=(DenseInteriorPoint&&) noexcept;

  std::string_view name() const override { return "dense-interior-point"; }
  const Options& options() const override { return options_; }
  void set_options(const Options& options) { options_ = options; }

  /// Preallocates the workspace for a problem of these sizes (num_bounds = number of finite
  /// variable bounds, lower and upper counted separately), so that even the first solve allocates
  /// only for the Result. Optional: solve() resizes when needed.
  void reserve(int n, int m, int p, int num_bounds);

  using Solver::solve;
  void solve(Problem& problem, const ConstVectorRef& x0, const Multipliers* warm,
             Result& result) override;

 private:
  struct Workspace;
  Options options_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace vigil::solver
