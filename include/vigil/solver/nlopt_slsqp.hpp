#pragma once
/// \file
/// NloptSlsqp: NLopt's SLSQP (Kraft 1988, "A software package for sequential quadratic
/// programming") with analytic gradients: the baseline back end.
///
/// Always declared; when vigil was built without NLopt (VIGIL_HAVE_NLOPT undefined) every solve
/// returns Status::kBackendUnavailable and `available()` is false.
///
/// Settings (measured in /work/shared/solver-notes.md): maxeval = 5·max_iterations (1000 by
/// default), ftol_rel = 1e-2·tolerance (1e-10 by default), maxtime = time_limit; constraint
/// tolerances are passed to NLopt as constraint_tolerance. The second-order callback
/// lagrangian_hessian() is not used; the multipliers are not available (Result::multipliers stays
/// empty) and warm starts use x only. `iterations` counts the evaluations with gradient (≈ SLSQP
/// major iterations).
///
/// Honest reporting: NLopt reports success at infeasible points, so the adapter re-evaluates the
/// constraints at the returned point and reports kInfeasibleResult when the maximum violation
/// exceeds constraint_tolerance; NLOPT_ROUNDOFF_LIMITED and NLOPT_FAILURE become
/// kNumericalFailure (with the violation in the message).

#include <memory>

#include "vigil/solver/nlp.hpp"

namespace vigil::solver {

class NloptSlsqp final : public Solver {
 public:
  explicit NloptSlsqp(Options options = {});
  ~NloptSlsqp() override;
  NloptSlsqp(NloptSlsqp&&) noexcept;
  NloptSlsqp& operator=(NloptSlsqp&&) noexcept;

  /// False when vigil was built without NLopt.
  static bool available();

  std::string_view name() const override { return "nlopt-slsqp"; }
  const Options& options() const override { return options_; }
  void set_options(const Options& options) { options_ = options; }

  using Solver::solve;
  void solve(Problem& problem, const ConstVectorRef& x0, const Multipliers* warm,
             Result& result) override;

 private:
  struct Workspace;
  Options options_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace vigil::solver
