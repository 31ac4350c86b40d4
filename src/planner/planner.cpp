#include "vigil/planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "vigil/solver/dense_interior_point.hpp"
#include "vigil/solver/nlopt_slsqp.hpp"

namespace vigil::planner {

using problems::Certificate;
using problems::CertificateSpec;
using problems::FlightSpec;
using problems::MonitoringSpec;
using problems::TrajectoryProblem;

namespace {

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

CertificateSpec certificate_spec(const problems::Limits& limits, const Curve2d& target,
                                 double no_fly_radius, std::optional<double> camera,
                                 const std::vector<problems::Broadcast>& others, double tolerance) {
  CertificateSpec c;
  c.limits = limits;
  c.target = target;
  c.no_fly_radius = no_fly_radius;
  c.camera_half_angle = camera;
  c.others = others;
  c.tolerance = tolerance;
  return c;
}

/// Whether a candidate keeps the UAV's own limits (speed, turn rate), whatever its clearances.
bool dynamics_hold(const Certificate& c) {
  if (c.checks.empty()) return false;
  for (const auto& k : c.checks) {
    const bool dynamics = k.kind == problems::ConstraintKind::kSpeedMin ||
                          k.kind == problems::ConstraintKind::kSpeedMax ||
                          k.kind == problems::ConstraintKind::kTurnRate;
    if (dynamics && k.verdict != bernstein::Verdict::kSatisfied) return false;
  }
  return true;
}

/// The kinds of the checks of `c` that are not satisfied, each once, in check order.
std::vector<problems::ConstraintKind> failing_kinds(const Certificate& c) {
  std::vector<problems::ConstraintKind> out;
  for (const auto& k : c.checks)
    if (k.verdict != bernstein::Verdict::kSatisfied &&
        std::find(out.begin(), out.end(), k.kind) == out.end())
      out.push_back(k.kind);
  return out;
}

/// The kinds of a problem's start violations, each once.
std::vector<problems::ConstraintKind> start_kinds(const TrajectoryProblem& p) {
  std::vector<problems::ConstraintKind> out;
  for (const auto& v : p.start_violations())
    if (std::find(out.begin(), out.end(), v.kind) == out.end()) out.push_back(v.kind);
  return out;
}

/// Records a problem's start violations in `out` (start_violated, blocked_by, the message).
void report_start_violations(const TrajectoryProblem& p, PlanResult& out) {
  out.start_violated = true;
  out.blocked_by = start_kinds(p);
  out.message = "start state violates " + problems::to_string(out.blocked_by) + "; ";
}

/// Candidate ordering when nothing certifies: the one whose tightest check fails least.
double badness(const Certificate& c) {
  const auto* t = c.tightest();
  return t ? -t->margin : 0.0;
}

}  // namespace

const char* to_string(Backend b) {
  switch (b) {
    case Backend::kDenseInteriorPoint:
      return "dense-interior-point";
    case Backend::kNloptSlsqp:
      return "nlopt-slsqp";
  }
  return "unknown";
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kFallbackPrevious:
      return "fallback_previous";
    case PlanStatus::kFallbackSafe:
      return "fallback_safe";
    case PlanStatus::kNoSafePlan:
      return "no_safe_plan";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

solver::Options planner_solver_options() {
  solver::Options o;
  o.tolerance = kPlannerSolverTolerance;
  o.max_infeasible_iterations = kPlannerMaxInfeasibleIterations;
  o.stall_iterations = kPlannerStallIterations;
  return o;
}

std::optional<std::string> PlannerOptions::validate() const {
  if (auto why = formulation.validate()) return why;
  if (auto why = solver.validate()) return why;
  if (max_attempts < 1)
    return "PlannerOptions.max_attempts = " + std::to_string(max_attempts) + " must be >= 1";
  if (!(retry_angle_step > 0.0) || !std::isfinite(retry_angle_step))
    return "PlannerOptions.retry_angle_step = " + num(retry_angle_step) +
           " rad must be finite and > 0";
  if (!(certificate_tolerance > 0.0) || !std::isfinite(certificate_tolerance))
    return "PlannerOptions.certificate_tolerance = " + num(certificate_tolerance) +
           " must be finite and > 0";
  if (backend == Backend::kNloptSlsqp && !solver::NloptSlsqp::available())
    return "PlannerOptions.backend = nlopt-slsqp, but vigil was built without NLopt";
  return std::nullopt;
}

struct Planner::Impl {
  std::unique_ptr<solver::Solver> main, backup;
  Backend main_kind = Backend::kDenseInteriorPoint, backup_kind = Backend::kDenseInteriorPoint;
  solver::Result result;

  struct Candidate {
    Curve2d trajectory;
    Certificate certificate;
    double cost = 0.0;
    double entry_angle = 0.0;
    /// The speed bound the end state leaves the next piece unable to keep
    /// (problems::end_speed_violation), if any.
    std::optional<problems::ConstraintKind> end_violation;

    /// Certified and ending in a state the next piece can start from: what a plan may be.
    bool acceptable() const { return certificate.holds && !end_violation; }
    /// Rank when nothing is acceptable, best first: certified; the UAV's own limits kept and a
    /// viable end; the limits kept; the rest.
    int rank() const {
      if (certificate.holds) return 0;
      if (dynamics_hold(certificate)) return end_violation ? 2 : 1;
      return 3;
    }
    /// Whether this is a better fallback than `o`: lower rank, then the least-bad certificate.
    bool better_than(const Candidate& o) const {
      if (rank() != o.rank()) return rank() < o.rank();
      return badness(certificate) < badness(o.certificate);
    }
  };

  /// `c` replaces `best` when there is none or it is better.
  static void consider(std::optional<Candidate>& best, Candidate c) {
    if (!best || c.better_than(*best)) best = std::move(c);
  }

  /// Solves one problem from x0 with the main back end, then (if that does not certify) the
  /// backup; certifies and records each. Returns the last candidate (certified or not). For the
  /// safe pieces of the fallback chain; the attempts of the requested piece run the main back
  /// end alone (run_with) and the backup once after them (try_backup).
  Candidate run(TrajectoryProblem& problem, const Eigen::VectorXd& x0, const CertificateSpec& cspec,
                int attempt, bool fallback, double entry_angle, PlanResult& out) {
    Candidate c =
        run_with(*main, main_kind, problem, x0, cspec, attempt, fallback, entry_angle, out);
    if (c.acceptable() || !backup) return c;
    return run_with(*backup, backup_kind, problem, x0, cspec, attempt, fallback, entry_angle, out);
  }

  Candidate run_with(solver::Solver& solver, Backend kind, TrajectoryProblem& problem,
                     const Eigen::VectorXd& x0, const CertificateSpec& cspec, int attempt,
                     bool fallback, double entry_angle, PlanResult& out) {
    if (active_failure && !fallback) return injected(kind, attempt, entry_angle, out);
    problems::solve(solver, problem, x0, nullptr, result);
    SolveRecord rec;
    rec.backend = kind;
    rec.attempt = attempt;
    rec.fallback = fallback;
    rec.status = result.status;
    rec.iterations = result.iterations;
    rec.evaluations = result.function_evaluations;
    rec.wall_time = result.wall_time;
    rec.entry_angle = entry_angle;
    out.iterations += result.iterations;
    out.evaluations += result.function_evaluations;
    Candidate c;
    c.entry_angle = entry_angle;
    c.cost = result.objective;
    if (result.x.size() == problem.num_variables() && result.x.allFinite()) {
      c.trajectory = problem.trajectory(result.x);
      // Every solver outcome is certified: a converged point may still violate the exact
      // constraints (tolerances), and an unconverged one may happen to satisfy them all.
      c.certificate = problems::certify(c.trajectory, cspec);
      c.end_violation = end_violation_of(c.trajectory, cspec.limits);
    } else {
      c.certificate.holds = false;
    }
    // Safety and the hand-off are in the certificate and the parametrisation; an unconverged but
    // certified point is a valid (if not optimal) plan.
    rec.certified = c.certificate.holds;
    out.solves.push_back(rec);
    return c;
  }

  /// Step 3 of the chain: the backup back end, once, on the requested problem from its first
  /// start. Returns the candidate if it is acceptable; otherwise it goes to `best`.
  std::optional<Candidate> try_backup(TrajectoryProblem& problem, const Eigen::VectorXd& x0,
                                      const CertificateSpec& cspec, double entry_angle,
                                      std::optional<Candidate>& best, PlanResult& out) {
    if (!backup) return std::nullopt;
    Candidate c = run_with(*backup, backup_kind, problem, x0, cspec, 0, false, entry_angle, out);
    if (c.acceptable()) return c;
    consider(best, std::move(c));
    return std::nullopt;
  }

  std::string backup_message() const {
    return std::string("solved by the backup back end ") + to_string(backup_kind);
  }

  /// `out` becomes the success `c` (acceptable), with `message`.
  static void succeed(Candidate&& c, std::string message, PlanResult& out) {
    out.status = PlanStatus::kSuccess;
    out.trajectory = std::move(c.trajectory);
    out.certificate = std::move(c.certificate);
    out.cost = c.cost;
    out.entry_angle = c.entry_angle;
    out.message = std::move(message);
  }

  /// A solver run that the fault injection makes fail: recorded like a failed solve, no point.
  Candidate injected(Backend kind, int attempt, double entry_angle, PlanResult& out) const {
    SolveRecord rec;
    rec.backend = kind;
    rec.attempt = attempt;
    rec.status = *active_failure;
    rec.entry_angle = entry_angle;
    rec.certified = false;
    out.solves.push_back(rec);
    Candidate c;
    c.entry_angle = entry_angle;
    c.certificate.holds = false;
    return c;
  }

  /// FormulationOptions::end_speed_horizon of the planner's options, s.
  double end_horizon = 0.0;

  /// The speed bound that the end of `p` leaves the next piece unable to keep, if any.
  std::optional<problems::ConstraintKind> end_violation_of(const Curve2d& p,
                                                           const problems::Limits& limits) const {
    return problems::end_speed_violation(problems::UavState::on(p, p.tf()), limits, end_horizon);
  }

  /// inject_failure(): pending until the next plan starts, active during it.
  std::optional<solver::Status> pending_failure, active_failure;

  /// Steps 3–4 of the fallback chain and the final verdict, shared by both kinds of piece: the
  /// previous plan if it still certifies against `spec`, else a certified safe piece, else
  /// kNoSafePlan with the least-bad candidate for diagnosis.
  void fall_back(const PlannerOptions& options, const problems::UavState& start, double tf,
                 const Curve2d& target, double no_fly_radius, const problems::Limits& limits,
                 const std::vector<problems::Broadcast>& others,
                 const std::optional<Curve2d>& previous, const CertificateSpec& spec,
                 const std::string& what, std::optional<Candidate>& best, PlanResult& out);
};

namespace {
std::unique_ptr<solver::Solver> make_solver(Backend b, const solver::Options& o) {
  if (b == Backend::kNloptSlsqp && solver::NloptSlsqp::available())
    return std::make_unique<solver::NloptSlsqp>(o);
  return std::make_unique<solver::DenseInteriorPoint>(o);
}
}  // namespace

Planner::Planner(PlannerOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  // An unavailable back end is reported by validate() on every plan; build something anyway.
  impl_->main_kind = options_.backend;
  impl_->end_horizon = options_.formulation.end_speed_horizon;
  impl_->main = make_solver(options_.backend, options_.solver);
  if (options_.backup_backend && *options_.backup_backend != options_.backend &&
      (*options_.backup_backend != Backend::kNloptSlsqp || solver::NloptSlsqp::available())) {
    impl_->backup_kind = *options_.backup_backend;
    impl_->backup = make_solver(*options_.backup_backend, options_.solver);
  }
}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

namespace {

/// The safe piece of the fallback chain: same start and interval, no objective but smoothness.
MonitoringSpec safe_spec(const problems::UavState& start, double tf, const Curve2d& target,
                         double no_fly_radius, const problems::Limits& limits,
                         const std::vector<problems::Broadcast>& others) {
  MonitoringSpec s;
  s.start = start;
  s.tf = tf;
  s.target = target;
  s.no_fly_radius = no_fly_radius;
  s.limits = limits;
  s.others = others;
  s.keep_in_view = false;
  s.monitoring_speed = std::clamp(start.speed(), limits.speed_min, limits.speed_max);
  s.weight_speed = 1.0;
  s.weight_acceleration = 0.1;
  return s;
}

}  // namespace

void Planner::Impl::fall_back(const PlannerOptions& options, const problems::UavState& start,
                              double tf, const Curve2d& target, double no_fly_radius,
                              const problems::Limits& limits,
                              const std::vector<problems::Broadcast>& others,
                              const std::optional<Curve2d>& previous, const CertificateSpec& spec,
                              const std::string& what, std::optional<Candidate>& best,
                              PlanResult& out) {
  if (!out.start_violated && best) {
    out.blocked_by = failing_kinds(best->certificate);
    if (!out.blocked_by.empty())
      out.message += "not certified: " + problems::to_string(out.blocked_by) + "; ";
    if (best->certificate.holds && best->end_violation) {
      out.blocked_by.push_back(*best->end_violation);
      out.message +=
          "end not viable: " + std::string(problems::to_string(*best->end_violation)) + "; ";
    }
  }
  if (previous) {
    Certificate cert = problems::certify(*previous, spec);
    if (cert.holds && !end_violation_of(*previous, limits)) {
      out.status = PlanStatus::kFallbackPrevious;
      out.trajectory = *previous;
      out.certificate = std::move(cert);
      out.message += "no certified " + what + "; kept the previous plan";
      return;
    }
  }
  MonitoringSpec ss = safe_spec(start, tf, target, no_fly_radius, limits, others);
  TrajectoryProblem safe = problems::make_monitoring_problem(ss, options.formulation);
  bool relaxed = false;
  if (!safe.start_violations().empty()) {
    // The start already breaks a clearance (another UAV or the target came too close, e.g. after
    // a fault): nothing can be certified, but the UAV must still fly something. Without the
    // clearances it breaks, the safe piece is the least-bad plan; it is solved, never certified
    // (the certificate below is the full one) and reported as kNoSafePlan.
    std::vector<problems::Broadcast> kept;
    bool drop_no_fly = false, other_kinds = false;
    for (const auto& v : safe.start_violations()) {
      if (v.kind == problems::ConstraintKind::kNoFly) drop_no_fly = true;
      if (v.kind != problems::ConstraintKind::kSeparation &&
          v.kind != problems::ConstraintKind::kNoFly)
        other_kinds = true;
    }
    for (size_t k = 0; k < others.size(); ++k) {
      const bool violated = std::any_of(safe.start_violations().begin(),
                                        safe.start_violations().end(), [k](const auto& v) {
                                          return v.kind == problems::ConstraintKind::kSeparation &&
                                                 v.other == static_cast<int>(k);
                                        });
      if (!violated) kept.push_back(others[k]);
    }
    if (!other_kinds) {
      ss = safe_spec(start, tf, target, drop_no_fly ? 0.0 : no_fly_radius, limits, kept);
      safe = problems::make_monitoring_problem(ss, options.formulation);
      relaxed = true;
    }
  }
  // Always certified against everything (a relaxed piece therefore never certifies).
  const CertificateSpec safe_cspec = certificate_spec(limits, target, no_fly_radius, std::nullopt,
                                                      others, options.certificate_tolerance);
  if (safe.start_violations().empty()) {
    // The start guess, then its alternatives (slower, faster).
    for (size_t g = 0; g <= safe.alternative_guesses().size(); ++g) {
      const Eigen::VectorXd& x0 = g == 0 ? safe.initial_guess() : safe.alternative_guesses()[g - 1];
      Candidate c =
          run(safe, x0, safe_cspec, options.max_attempts + static_cast<int>(g), true, 0.0, out);
      if (c.acceptable()) {
        out.status = PlanStatus::kFallbackSafe;
        out.trajectory = std::move(c.trajectory);
        out.certificate = std::move(c.certificate);
        out.cost = c.cost;
        out.message +=
            "no certified " + what + "; flying a certified safe piece (no hand-off, no camera)";
        return;
      }
      consider(best, std::move(c));
    }
  }
  // Nothing certifies. What is flown must at least be flyable: within the UAV's own speed and
  // turn-rate limits, even where a clearance is lost (reported). When the least-bad candidate is
  // not, the safe piece is solved with the clearances (no-fly radius, separation) halved, then
  // without them, and the first that keeps the limits is flown instead.
  int attempt = options.max_attempts + static_cast<int>(safe.alternative_guesses().size()) + 1;
  for (const double factor : {0.5, 0.0}) {
    if (best && best->rank() <= 1) break;
    problems::Limits reduced = limits;
    reduced.separation_min = factor * limits.separation_min;
    const MonitoringSpec relaxed_spec =
        safe_spec(start, tf, target, factor * no_fly_radius, reduced,
                  factor > 0.0 ? others : std::vector<problems::Broadcast>{});
    TrajectoryProblem fp = problems::make_monitoring_problem(relaxed_spec, options.formulation);
    if (!fp.start_violations().empty()) continue;
    Candidate c = run(fp, fp.initial_guess(), safe_cspec, attempt++, true, 0.0, out);
    if (c.acceptable()) {  // the full clearances hold after all
      out.status = PlanStatus::kFallbackSafe;
      out.trajectory = std::move(c.trajectory);
      out.certificate = std::move(c.certificate);
      out.cost = c.cost;
      out.message += "no certified " + what + "; flying a certified safe piece";
      return;
    }
    if (dynamics_hold(c.certificate)) consider(best, std::move(c));
  }
  out.status = PlanStatus::kNoSafePlan;
  if (relaxed) out.message += "the start state breaks a clearance; ";
  if (best) {
    out.trajectory = std::move(best->trajectory);
    out.certificate = std::move(best->certificate);
    out.entry_angle = best->entry_angle;
    if (out.certificate.holds)
      out.message += "nothing certified ends viably; flying a certified candidate";
    else
      out.message += "nothing certified; least-bad candidate: " + out.certificate.failures();
    if (best->end_violation)
      out.message +=
          "; its end will break " + std::string(problems::to_string(*best->end_violation));
  } else {
    out.message += "nothing certified";
  }
}

void Planner::inject_failure(solver::Status status) {
  impl_->pending_failure = status;
}

PlanResult Planner::plan_flight(const FlightSpec& spec, const std::optional<Curve2d>& warm_start,
                                const std::optional<Curve2d>& previous) {
  const auto t_start = std::chrono::steady_clock::now();
  impl_->active_failure = std::exchange(impl_->pending_failure, std::nullopt);
  PlanResult out;
  if (auto why = options_.validate()) {
    out.message = *why;
    return out;
  }
  if (auto why = spec.validate()) {
    out.message = *why;
    return out;
  }
  const CertificateSpec cspec =
      certificate_spec(spec.limits, spec.target, spec.no_fly_radius, std::nullopt, spec.others,
                       options_.certificate_tolerance);
  std::optional<Impl::Candidate> best;
  // The requested problem: built once, kept for the backup back end.
  TrajectoryProblem requested = problems::make_flight_problem(spec, options_.formulation);
  if (!requested.start_violations().empty()) {
    report_start_violations(requested, out);  // no entry angle changes the start
  } else {
    // Attempts as (entry angle index, start): index j ≥ 1 is α + δ, α − δ, α + 2δ, … for
    // j = 1, 2, 3, 4, …; start −1 is the warm start, 0 the problem's start guess, v ≥ 1 its
    // alternative guesses (the same path, time-warped). Order: every start at the requested α,
    // then the other angles from their start guesses. (Trying α ± δ before the time-warped
    // guesses made the planner's p99 0.3 ms shorter on the random set but rotated the hand-off
    // of 17 instead of 7 of its 1000 flights, and the 1000-seed campaign's full-coverage count
    // was 764 instead of 771.)
    const bool warm = warm_start && warm_start->degree() == options_.formulation.degree;
    std::vector<std::pair<int, int>> order;
    if (warm) order.push_back({0, -1});
    order.push_back({0, 0});
    for (int v = 1; v <= static_cast<int>(requested.alternative_guesses().size()); ++v)
      order.push_back({0, v});
    for (int j = 1; static_cast<int>(order.size()) < options_.max_attempts; ++j)
      order.push_back({j, 0});
    order.resize(std::min<size_t>(order.size(), static_cast<size_t>(options_.max_attempts)));
    // Start `variant` of `problem` (see above).
    auto start_of = [&warm_start](TrajectoryProblem& problem, int variant) -> Eigen::VectorXd {
      return variant < 0    ? problem.decision_from(*warm_start)
             : variant == 0 ? problem.initial_guess()
                            : problem.alternative_guesses()[variant - 1];
    };
    std::optional<TrajectoryProblem> rotated;
    int rotated_index = 0;
    for (size_t attempt = 0; attempt < order.size(); ++attempt) {
      const auto [j, variant] = order[attempt];
      const int k = (j + 1) / 2;
      const double alpha = spec.entry_angle + (j % 2 == 1 ? 1 : -1) * k * options_.retry_angle_step;
      if (j != 0 && j != rotated_index) {
        FlightSpec s = spec;
        s.entry_angle = alpha;
        rotated.emplace(problems::make_flight_problem(s, options_.formulation));
        rotated_index = j;
      }
      TrajectoryProblem& problem = j == 0 ? requested : *rotated;
      if (!problem.start_violations().empty()) continue;  // this angle's fixed end violates
      const Eigen::VectorXd x0 = start_of(problem, variant);
      Impl::Candidate c = impl_->run_with(*impl_->main, impl_->main_kind, problem, x0, cspec,
                                          static_cast<int>(attempt), false, alpha, out);
      if (c.acceptable()) {
        Impl::succeed(
            std::move(c),
            j == 0 ? "" : "entry angle rotated by " + num(alpha - spec.entry_angle) + " rad", out);
        out.wall_time = seconds_since(t_start);
        return out;
      }
      Impl::consider(best, std::move(c));
    }
    if (impl_->backup) {
      const Eigen::VectorXd x0 = start_of(requested, order.front().second);
      if (auto c = impl_->try_backup(requested, x0, cspec, spec.entry_angle, best, out)) {
        Impl::succeed(std::move(*c), impl_->backup_message(), out);
        out.wall_time = seconds_since(t_start);
        return out;
      }
    }
  }
  impl_->fall_back(options_, spec.start, spec.tf, spec.target, spec.no_fly_radius, spec.limits,
                   spec.others, previous, cspec, "flight", best, out);
  out.wall_time = seconds_since(t_start);
  return out;
}

PlanResult Planner::plan_monitoring(const MonitoringSpec& spec,
                                    const std::optional<Curve2d>& warm_start,
                                    const std::optional<Curve2d>& previous) {
  const auto t_start = std::chrono::steady_clock::now();
  impl_->active_failure = std::exchange(impl_->pending_failure, std::nullopt);
  PlanResult out;
  if (auto why = options_.validate()) {
    out.message = *why;
    return out;
  }
  if (auto why = spec.validate()) {
    out.message = *why;
    return out;
  }
  const CertificateSpec cspec = certificate_spec(
      spec.limits, spec.target, spec.no_fly_radius,
      spec.keep_in_view ? std::optional<double>(spec.camera_half_angle) : std::nullopt, spec.others,
      options_.certificate_tolerance);
  std::optional<Impl::Candidate> best;
  TrajectoryProblem problem = problems::make_monitoring_problem(spec, options_.formulation);
  Eigen::VectorXd first_start;  // attempt 0's, for the backup back end
  if (problem.start_violations().empty()) {
    // Attempts: the warm start (if any), the start guess, its alternatives (slower, faster),
    // then the start guess with a raised speed regulariser.
    const int first = warm_start && warm_start->degree() == problem.degree() ? 1 : 0;
    const int guesses = 1 + static_cast<int>(problem.alternative_guesses().size());
    for (int attempt = 0; attempt < options_.max_attempts; ++attempt) {
      Eigen::VectorXd x0;
      const int g = attempt - first;
      if (g < 0) {
        x0 = problem.decision_from(*warm_start);
      } else if (g < guesses) {
        x0 = g == 0 ? problem.initial_guess() : problem.alternative_guesses()[g - 1];
      } else {
        MonitoringSpec s = spec;
        s.weight_speed = spec.weight_speed * std::pow(10.0, g - guesses + 1);
        problem = problems::make_monitoring_problem(s, options_.formulation);
        x0 = problem.initial_guess();
      }
      if (attempt == 0) first_start = x0;
      Impl::Candidate c = impl_->run_with(*impl_->main, impl_->main_kind, problem, x0, cspec,
                                          attempt, false, 0.0, out);
      if (c.acceptable()) {
        Impl::succeed(std::move(c), "", out);
        out.wall_time = seconds_since(t_start);
        return out;
      }
      Impl::consider(best, std::move(c));
    }
    if (impl_->backup) {
      TrajectoryProblem requested = problems::make_monitoring_problem(spec, options_.formulation);
      if (auto c = impl_->try_backup(requested, first_start, cspec, 0.0, best, out)) {
        Impl::succeed(std::move(*c), impl_->backup_message(), out);
        out.wall_time = seconds_since(t_start);
        return out;
      }
    }
  } else {
    report_start_violations(problem, out);
  }
  impl_->fall_back(options_, spec.start, spec.tf, spec.target, spec.no_fly_radius, spec.limits,
                   spec.others, previous, cspec, "monitoring piece", best, out);
  out.wall_time = seconds_since(t_start);
  return out;
}

}  // namespace vigil::planner
