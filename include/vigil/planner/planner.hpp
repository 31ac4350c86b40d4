#pragma once
/// \file
/// The planner of one UAV: builds a flight or monitoring problem from plain values, solves it,
/// certifies the result, retries, and falls back to a certified safe plan. A failed solve is never
/// returned as flyable without a certificate that holds.
///
/// Retry and fallback chain, in order (each candidate is certified; the first that holds wins):
///  1. the problem as specified, from the warm start if one is given, else from the problem's own
///     initial guess, then from its alternative (time-warped) guesses — with the main back end;
///  2. flights: the entry angle rotated by ±k·retry_angle_step (k = 1, 2, …) — the paper draws α
///     at random, so a neighbouring angle is as good a hand-off; monitoring: the initial guess
///     with the speed regulariser raised (steps 1–2: max_attempts starts in all);
///  3. the backup back end, once, from the first start of step 1 (after the main back end's
///     attempts, so that its cost — SLSQP takes 5–40 ms — is paid only when they all failed);
///  4. `previous`: the plan the UAV is already flying on this interval (re-certified against the
///     current broadcasts and prediction) — status kFallbackPrevious;
///  5. a safe piece: same start state and interval, no end condition and no camera constraint,
///     cost = acceleration energy + speed regulariser, with every safety constraint — status
///     kFallbackSafe.
/// If nothing certifies, the result is kNoSafePlan and carries the least-bad candidate only for
/// diagnosis (flyable() is false).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vigil/problems/certificate.hpp"
#include "vigil/problems/trajectory_problem.hpp"
#include "vigil/solver/nlp.hpp"

namespace vigil::planner {

using problems::Curve2d;

enum class Backend {
  kDenseInteriorPoint,  ///< default: vigil's dense primal-dual interior-point method
  kNloptSlsqp,          ///< baseline: NLopt's SLSQP (when NLopt was found at build time)
};
const char* to_string(Backend b);

/// The solver options a planner starts from: solver::Options with the scaled KKT tolerance at
/// kPlannerSolverTolerance instead of the solver's general-purpose 1e-8, and the early exits of
/// kPlannerMaxInfeasibleIterations and kPlannerStallIterations.
///
/// A plan is accepted on its certificate, which is exact and independent of the solver's
/// tolerances (the constraint tolerance, 1e-7 absolute, is kept); the KKT tolerance only decides
/// how close to optimal the certified trajectory is. On the 1000 random problems of
/// bench/bench_planner.cpp, 1e-5 instead of 1e-8 took the mean interior-point iterations from
/// 19.6 to 16.9 (flights) and 5.1 to 4.3 (monitoring) with the same certified rate; the flights'
/// cost rose by a median 4e-5 (p99 0.4 %) of its optimum. On the paper's three scenarios the
/// missions' iterations fell by 17–19 % with the same coverage, view fraction and line-of-sight
/// error to 1e-4 rad (docs/formulation.md, "Solver tolerance").
inline constexpr double kPlannerSolverTolerance = 1e-5;
/// The planner has other starts and entry angles to try, so a solve that is still infeasible
/// after kPlannerMaxInfeasibleIterations iterations, or whose violation has not fallen by 10 % in
/// kPlannerStallIterations, gives up (solver::Options::max_infeasible_iterations,
/// stall_iterations) instead of spending the 80–170 iterations of tiny steps that such a start
/// used to take before it was declared locally infeasible (or, rarely, converged). Of the random
/// set's converged solves 99.1 % are feasible within 20 iterations. On its 1000 flights
/// (bench/bench_planner.cpp): single-solve p99 6.2 → 2.8 ms with 98.3 % instead of 98.6 %
/// certified, planner p99 10.2 → 3.9 ms, still 100 % certified (docs/formulation.md, "Giving up
/// early").
inline constexpr int kPlannerMaxInfeasibleIterations = 20;
inline constexpr int kPlannerStallIterations = 12;
/// solver::Options with the tolerance and the two limits above.
solver::Options planner_solver_options();

struct PlannerOptions {
  problems::FormulationOptions formulation;
  /// Default planner_solver_options().
  solver::Options solver = planner_solver_options();
  Backend backend = Backend::kDenseInteriorPoint;
  /// A second back end, tried once from the first start when no attempt of the main back end
  /// certifies (step 3 of the chain); nullopt for none. Default: SLSQP, when built.
  std::optional<Backend> backup_backend = Backend::kNloptSlsqp;
  /// Start points per plan for the main back end, retries included (≥ 1). Flights: the requested
  /// entry angle from the warm start (if any), the Dubins start guess and its two time-warped
  /// variants, then rotated entry angles. Default 7.
  int max_attempts = 7;
  /// Rotation of the entry angle between flight retries, rad (> 0). Default π/8.
  double retry_angle_step = 0.39269908169872414;
  /// Tolerance of the certificate's certified searches. Default 1e-9.
  double certificate_tolerance = 1e-9;

  std::optional<std::string> validate() const;
};

enum class PlanStatus {
  kSuccess,           ///< the requested piece, solved and certified
  kFallbackPrevious,  ///< the previously flown plan, re-certified, kept
  kFallbackSafe,      ///< a certified safe piece without the mission objective
  kNoSafePlan,        ///< nothing could be certified; not flyable
  kInvalidInput,      ///< the spec or options were invalid; nothing was solved
};
const char* to_string(PlanStatus s);

/// One solver run.
struct SolveRecord {
  int attempt = 0;
  bool fallback = false;  ///< the safe-piece problem
  Backend backend = Backend::kDenseInteriorPoint;
  solver::Status status = solver::Status::kInvalidProblem;
  bool certified = false;
  int iterations = 0;
  int evaluations = 0;
  double wall_time = 0.0;    ///< s, solver only
  double entry_angle = 0.0;  ///< rad (flights)
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::string message;
  Curve2d trajectory;
  problems::Certificate certificate;
  double cost = 0.0;         ///< objective of the returned piece (0 for a kept previous plan)
  int iterations = 0;        ///< summed over every solve
  int evaluations = 0;       ///< function evaluations, summed
  double wall_time = 0.0;    ///< s, everything: building, solving, certifying
  double entry_angle = 0.0;  ///< rad, of the returned flight
  std::vector<SolveRecord> solves;
  /// Why the requested piece was not certified (empty on success): the constraints the start
  /// state already violates (`start_violated`), else those the least-bad candidate of the
  /// requested problem failed to certify (empty when no solve returned a point, e.g. an injected
  /// solver failure).
  std::vector<problems::ConstraintKind> blocked_by;
  bool start_violated = false;

  bool flyable() const {
    return status == PlanStatus::kSuccess || status == PlanStatus::kFallbackPrevious ||
           status == PlanStatus::kFallbackSafe;
  }
};

/// Plans pieces for one UAV. Holds solver workspaces, so reuse one Planner per UAV (not
/// thread-safe).
class Planner {
 public:
  explicit Planner(PlannerOptions options = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  const PlannerOptions& options() const { return options_; }

  /// Problem 3.1. `warm_start`: a previous plan on [spec.start.time, spec.tf] of the formulation's
  /// degree (e.g. the piece being replanned, restricted). `previous`: the plan currently flown on
  /// this interval, kept if it still certifies and nothing better does.
  PlanResult plan_flight(const problems::FlightSpec& spec,
                         const std::optional<Curve2d>& warm_start = {},
                         const std::optional<Curve2d>& previous = {});
  /// Problem 3.2 (same arguments).
  PlanResult plan_monitoring(const problems::MonitoringSpec& spec,
                             const std::optional<Curve2d>& warm_start = {},
                             const std::optional<Curve2d>& previous = {});

  /// Fault injection (simulations and hardening tests): in the next plan only, every solver run of
  /// the main attempts ends with `status` and no usable point, as if the back end had failed
  /// (e.g. kNumericalFailure) or run out of time (kTimeLimit); nothing is solved. The safe piece
  /// of the fallback chain still solves, so the plan ends in a certified fallback (or kNoSafePlan
  /// when none certifies), exactly as after a real failure.
  void inject_failure(solver::Status status);

 private:
  struct Impl;
  PlannerOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vigil::planner
