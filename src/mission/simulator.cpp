// The mission simulation: events in time order (measurement arrivals, piece ends), each UAV
// planning from its own state, the measurements and the fleet board, replanning on the trigger.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "metrics.hpp"
#include "vigil/bernstein/distance.hpp"
#include "vigil/mission/mission.hpp"
#include "vigil/problems/dubins.hpp"

namespace vigil::mission {

namespace {

constexpr double kTwoPi = 6.283185307179586;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// A UAV's own planner and the piece it is flying. What the piece is for (its slot, flight or
/// monitoring) and the prediction it was planned with are in the piece itself.
struct UavRun {
  planner::Planner planner;
  int current = -1;  // index of the piece being flown
};

class Simulation {
 public:
  explicit Simulation(const Scenario& s)
      : s_(s),
        schedule_(static_cast<int>(s.uavs.size()), s.monitoring.first_start, s.monitoring.window,
                  s.duration),
        motion_(s.target, s.duration, s.seed),
        angles_(s.seed, streams::kEntryAngles),
        board_(static_cast<int>(s.uavs.size())) {
    result_.scenario = s;
    result_.measurements = target::measure(motion_, s.measurement, s.duration, s.seed);
    apply_measurement_faults(result_.measurements);
    result_.uavs.resize(s.uavs.size());
    const bool lossy = std::any_of(s.faults.begin(), s.faults.end(), [](const Fault& f) {
      return f.kind == Fault::Kind::kBroadcastLoss;
    });
    if (lossy) {
      views_.assign(s.uavs.size(), FleetBoard(static_cast<int>(s.uavs.size())));
      stale_.assign(s.uavs.size(), std::vector<bool>(s.uavs.size(), false));
    }
    for (size_t i = 0; i < s.uavs.size(); ++i) uavs_.push_back({planner::Planner(s.planner)});
    // What is known at t = 0 (the paper: the target's position at t0 is known).
    latest_.state = s.target.initial;
    latest_.state.time = 0.0;
    latest_.available = 0.0;
  }

  MissionResult run(const std::function<void(const Progress&)>& progress) {
    const auto wall = std::chrono::steady_clock::now();
    size_t next = 0;  // next measurement to arrive
    const auto receive = [&](double t) {
      bool any = false;
      while (next < result_.measurements.size() && result_.measurements[next].available <= t) {
        if (result_.measurements[next].state.time >= latest_.state.time)
          latest_ = result_.measurements[next];
        ++next;
        any = true;
      }
      return any;
    };
    receive(0.0);
    for (int i = 0; i < uavs(); ++i) {
      const UavInitial& u = s_.uavs[i];
      const auto start =
          problems::UavState::from_heading(0.0, u.position, u.heading, u.speed, u.turn_rate);
      const int slot = schedule_.next_slot(i, 0);
      plan(i, start, PieceKind::kFlight, slot, schedule_.slot_start(slot),
           entry_angle(start, schedule_.slot_start(slot)), false);
    }
    report(progress, 0.0);
    for (;;) {
      double t = kInf;
      if (next < result_.measurements.size()) t = result_.measurements[next].available;
      for (int i = 0; i < uavs(); ++i) t = std::min(t, piece(i).tf);
      if (!(t < s_.duration)) break;
      const bool measured = receive(t);
      // At a hand-off instant the UAV starting its window plans first: its monitoring piece must
      // keep the target in view, while the flight of the UAV leaving has the freedom to keep
      // clear of it (planned the other way round, the flight broadcast first could take the only
      // room the monitoring piece had).
      for (const PieceKind ending : {PieceKind::kFlight, PieceKind::kMonitoring})
        for (int i = 0; i < uavs(); ++i)
          if (piece(i).tf <= t && piece(i).intended == ending) plan_next(i, t);
      if (measured)
        for (int i = 0; i < uavs(); ++i) maybe_replan(i, t);
      report(progress, t);
    }
    for (auto& pieces : result_.uavs)
      for (Piece& p : pieces) {
        p.flown_from = std::min(p.flown_from, s_.duration);
        p.flown_to = std::min(p.flown_to, s_.duration);
      }
    report(progress, s_.duration);
    result_.metrics = compute_metrics(result_, motion_);
    result_.metrics.plans = plans_;
    result_.metrics.replans = replans_;
    result_.metrics.fallbacks = fallbacks_;
    result_.metrics.conflicts = conflicts_;
    result_.metrics.unresolved_conflicts = unresolved_conflicts_;
    result_.metrics.planning_wall_time = planning_time_;
    result_.metrics.wall_time = seconds_since(wall);
    return std::move(result_);
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  int uavs() const { return static_cast<int>(uavs_.size()); }
  const Piece& piece(int i) const {
    return result_.uavs[static_cast<size_t>(i)][static_cast<size_t>(uavs_[i].current)];
  }

  void report(const std::function<void(const Progress&)>& progress, double t) const {
    if (progress) progress({t, s_.duration, plans_, replans_});
  }

  // ---- faults ---------------------------------------------------------------------------------

  /// Measurement loss and delay: a lost measurement never arrives, a delayed one arrives later
  /// (they are still used by their time stamps, so a late one never replaces a newer one).
  void apply_measurement_faults(std::vector<target::Measurement>& ms) const {
    std::erase_if(ms, [this](const target::Measurement& m) {
      return std::any_of(s_.faults.begin(), s_.faults.end(), [&m](const Fault& f) {
        return f.kind == Fault::Kind::kMeasurementLoss && f.active(m.state.time);
      });
    });
    for (target::Measurement& m : ms)
      for (const Fault& f : s_.faults)
        if (f.kind == Fault::Kind::kMeasurementDelay && f.active(m.state.time))
          m.available += f.delay;
    std::stable_sort(ms.begin(), ms.end(),
                     [](const target::Measurement& a, const target::Measurement& b) {
                       return a.available < b.available;
                     });
  }

  /// Whether `listener` misses what `sender` broadcasts at t.
  bool lost(int listener, int sender, double t) const {
    return std::any_of(s_.faults.begin(), s_.faults.end(), [&](const Fault& f) {
      return f.kind == Fault::Kind::kBroadcastLoss && f.uav == listener && f.sender == sender &&
             f.active(t);
    });
  }

  /// What UAV i knows of the others' trajectories: the exact board, or with broadcast-loss faults
  /// its own copy, which misses what it did not hear.
  const FleetBoard& view(int i) const { return views_.empty() ? board_ : views_[i]; }

  /// Publishes UAV i's new piece to everyone who hears it at t.
  void broadcast(int i, const Curve2d& piece, double t) {
    board_.publish(i, piece);
    for (int j = 0; j < static_cast<int>(views_.size()); ++j) {
      if (j == i) continue;
      if (lost(j, i, t)) {
        stale_[j][i] = true;
        continue;
      }
      views_[j].publish(i, piece);
      stale_[j][i] = false;  // the new piece replaces everything from t on
    }
  }

  /// After UAV i published a piece planned against a stale view of the UAVs in `stale_senders`,
  /// each of them that hears it checks its own piece against it (certified, Eq. 22) and replans
  /// at once when they could come closer than D_s. Only the UAV whose view is exact can resolve
  /// the conflict; the cascade is bounded by the number of UAVs.
  void resolve_conflicts(int i, const std::vector<int>& stale_senders, double t) {
    if (stale_senders.empty() || conflict_depth_ > uavs()) return;
    ++conflict_depth_;
    const Curve2d mine = piece(i).trajectory;  // a copy: the replans below add pieces
    for (int k : stale_senders) {
      if (lost(k, i, t)) continue;  // k did not hear it either: nobody can tell (docs/mission.md)
      const Piece& theirs = piece(k);
      const double hi = std::min(theirs.tf, mine.tf());
      if (!(theirs.tf > t) || !(hi > t)) continue;  // k plans its next piece now anyway
      const auto check = bernstein::check_temporal_separation(
          theirs.trajectory.restrict(t, hi), mine.restrict(t, hi), s_.limits.separation_min);
      if (check.verdict == bernstein::Verdict::kSatisfied) continue;
      const problems::UavState start = problems::UavState::on(theirs.trajectory, t);
      const double alpha = theirs.intended == PieceKind::kFlight
                               ? entry_angle(start, theirs.tf, theirs.entry_angle)
                               : 0.0;
      ++conflicts_;
      plan(k, start, theirs.intended, theirs.slot, theirs.tf, alpha, true);
      const Piece& now = piece(k);
      const bool resolved = now.planned_at == t && now.replan && now.certificate.holds;
      if (!resolved) ++unresolved_conflicts_;
    }
    --conflict_depth_;
  }

  /// R_T + v_m/ω_max + v_T π/ω_max: the next flight turns away at v_m (advancing by at most one
  /// turn radius towards the target) while the target, at its measured speed v_T, closes in
  /// during the half turn.
  double default_end_clearance() const {
    const double w = s_.limits.turn_rate_max;
    return s_.monitoring.no_fly_radius + s_.monitoring.monitoring_speed / w +
           latest_.state.speed * 3.141592653589793 / w;
  }

  /// α_r, uniformly random (Sect. 2) among the entry angles the UAV can comfortably reach:
  /// rejection sampling on the length of the Dubins path (turn radius v_m/ω_max) from the start
  /// pose to the hand-off pose on the circle around the predicted target, accepted when it needs
  /// at most kBudget of what v_max allows. After kDraws rejections the shortest draw is taken.
  /// A draw consumes exactly kDraws numbers of the stream, so later angles do not depend on how
  /// many candidates this one rejected. A replanned flight keeps its angle (`keep`) when that is
  /// still comfortably reachable, and draws (consuming kDraws numbers) only when it is not.
  double entry_angle(const problems::UavState& start, double tf,
                     std::optional<double> keep = std::nullopt) {
    constexpr int kDraws = 16;
    const Eigen::Vector2d e = target::expected_position(latest_, tf, s_.prediction);
    if (keep && reachable(start, tf, e, *keep) <= 0.0) return *keep;
    double chosen = 0.0, shortest = kInf;
    bool accepted = false;
    for (int k = 0; k < kDraws; ++k) {
      const double alpha = angles_.uniform(0.0, kTwoPi);
      if (accepted) continue;
      const double length = reachable(start, tf, e, alpha);
      if (length <= 0.0) {
        chosen = alpha;
        accepted = true;
      } else if (length < shortest) {
        shortest = length;
        chosen = alpha;
      }
    }
    return chosen;
  }

  /// The length of the Dubins path to the hand-off pose at angle α minus the budget (≤ 0: within
  /// it), m.
  double reachable(const problems::UavState& start, double tf, const Eigen::Vector2d& e,
                   double alpha) const {
    constexpr double kBudget = 0.6;
    const double radius = s_.monitoring.monitoring_speed / s_.limits.turn_rate_max;
    const Eigen::Vector2d u(std::cos(alpha), std::sin(alpha));
    const auto path = problems::shortest_dubins(start.position, start.heading(),
                                                e - s_.monitoring.outer_radius * u, alpha, radius);
    const double budget = kBudget * s_.limits.speed_max * (tf - start.time);
    return path ? path->length() - budget : kInf;
  }

  /// The piece after the one ending at t: after a flight, the monitoring piece of its window;
  /// after a monitoring piece, a flight to the UAV's next window (new random entry angle).
  void plan_next(int i, double t) {
    const Piece& done = piece(i);
    const problems::UavState start = problems::UavState::on(done.trajectory, t);
    if (done.intended == PieceKind::kFlight) {
      plan(i, start, PieceKind::kMonitoring, done.slot, schedule_.slot_end(done.slot), 0.0, false);
    } else {
      const int slot = schedule_.next_slot(i, done.slot + 1);
      const double tf = schedule_.slot_start(slot);
      plan(i, start, PieceKind::kFlight, slot, tf, entry_angle(start, tf), false);
    }
  }

  /// Section 3.1's trigger: the expected end position has moved more than ε since the piece was
  /// planned; replan it from the exact current state with the same t_f.
  void maybe_replan(int i, double t) {
    const Piece& p = piece(i);
    if (p.planned_at >= t || p.tf - t < s_.monitoring.min_replan_horizon) return;
    const Eigen::Vector2d now = target::expected_position(latest_, p.tf, s_.prediction);
    if (!((now - p.prediction(p.tf)).norm() > s_.monitoring.replan_threshold)) return;
    const problems::UavState start = problems::UavState::on(p.trajectory, t);
    const double alpha =
        p.intended == PieceKind::kFlight ? entry_angle(start, p.tf, p.entry_angle) : 0.0;
    plan(i, start, p.intended, p.slot, p.tf, alpha, true);
  }

  void plan(int i, const problems::UavState& start, PieceKind kind, int slot, double tf,
            double alpha, bool replan) {
    UavRun& u = uavs_[i];
    const double t = start.time;
    const target::Prediction pred = target::predict(latest_, t, tf, s_.prediction);
    const double no_fly = s_.monitoring.no_fly_radius + pred.error_bound;
    std::optional<Curve2d> warm, previous;
    if (replan) {
      // The piece being flown is the fallback. It is a good warm start for a monitoring piece
      // (same end conditions, a moved target); a flight's end has moved by more than ε with the
      // target, and from the old path the solver needed 70–125 iterations (often ending locally
      // infeasible) where the fresh Dubins start guess needs 15–25 (scenario 3, t = 1 s).
      previous = piece(i).trajectory.restrict(t, tf);
      if (kind == PieceKind::kMonitoring) warm = previous;
    }
    for (const Fault& f : s_.faults)
      if ((f.kind == Fault::Kind::kSolverFailure || f.kind == Fault::Kind::kSolverTimeout) &&
          f.uav == i && f.active(t))
        u.planner.inject_failure(f.kind == Fault::Kind::kSolverTimeout
                                     ? solver::Status::kTimeLimit
                                     : solver::Status::kNumericalFailure);
    std::vector<int> stale_senders;  // whose broadcasts this plan may have missed
    for (int k = 0; k < static_cast<int>(stale_.size()); ++k)
      if (k != i && stale_[i][k]) stale_senders.push_back(k);
    const auto wall = std::chrono::steady_clock::now();
    std::vector<problems::Broadcast> others =
        view(i).others(i, t, tf, s_.monitoring.continuation_horizon);
    planner::PlanResult r;
    if (kind == PieceKind::kFlight) {
      problems::FlightSpec f;
      f.start = start;
      f.tf = tf;
      f.target = pred.curve;
      f.entry_angle = alpha;
      f.outer_radius = s_.monitoring.outer_radius;
      f.no_fly_radius = no_fly;
      f.monitoring_speed = s_.monitoring.monitoring_speed;
      f.limits = s_.limits;
      f.others = std::move(others);
      r = u.planner.plan_flight(f, warm, previous);
    } else {
      problems::MonitoringSpec m;
      m.start = start;
      m.tf = tf;
      m.target = pred.curve;
      m.camera_half_angle = s_.camera_half_angle;
      m.outer_radius = s_.monitoring.outer_radius;
      m.no_fly_radius = no_fly;
      m.monitoring_speed = s_.monitoring.monitoring_speed;
      m.limits = s_.limits;
      m.others = std::move(others);
      m.end_clearance = s_.monitoring.end_clearance.value_or(default_end_clearance());
      r = u.planner.plan_monitoring(m, warm, previous);
    }
    planning_time_ += seconds_since(wall);
    ++plans_;
    if (replan) ++replans_;
    for (const planner::SolveRecord& rec : r.solves) {
      SolveEntry e;
      e.uav = i;
      e.kind = rec.fallback ? PieceKind::kFallback : kind;
      e.time = t;
      e.wall_time = rec.wall_time;
      e.iterations = rec.iterations;
      e.status = rec.status;
      e.certified = rec.certified;
      e.backend = rec.backend;
      e.fallback = rec.fallback;
      result_.solves.push_back(e);
    }
    if (r.status != planner::PlanStatus::kSuccess) ++fallbacks_;
    // A replan that finds nothing certifiable keeps the piece being flown (certified when it was
    // planned); a nominal plan must fly something, so an uncertified candidate is flown and
    // reported (status kNoSafePlan; the audit and the metrics count it).
    if (!r.flyable() && replan) return;
    if (r.trajectory.degree() < 1 || r.trajectory.t0() != t || r.trajectory.tf() != tf)
      throw std::runtime_error("UAV " + std::to_string(i + 1) + ": the planner returned no " +
                               to_string(kind) + " at t = " + std::to_string(t) + " s (speed " +
                               std::to_string(start.speed()) + " m/s, acceleration " +
                               std::to_string(start.acceleration.norm()) + " m/s², turn rate " +
                               std::to_string(start.turn_rate()) + " rad/s): " + r.message);
    Piece p;
    p.intended = kind;
    p.kind = (r.status == planner::PlanStatus::kSuccess ||
              r.status == planner::PlanStatus::kFallbackPrevious)
                 ? kind
                 : PieceKind::kFallback;
    p.slot = slot;
    p.t0 = t;
    p.tf = tf;
    p.planned_at = t;
    p.flown_from = t;
    p.flown_to = tf;
    p.trajectory = r.trajectory;
    p.status = r.status;
    p.certificate = std::move(r.certificate);
    p.entry_angle = kind == PieceKind::kFlight ? r.entry_angle : 0.0;
    p.prediction = pred.curve;
    p.prediction_error = pred.error_bound;
    p.replan = replan;
    p.message = std::move(r.message);
    p.blocked_by = std::move(r.blocked_by);
    p.start_violated = r.start_violated;
    auto& pieces = result_.uavs[static_cast<size_t>(i)];
    if (u.current >= 0) pieces[static_cast<size_t>(u.current)].flown_to = t;
    pieces.push_back(std::move(p));
    u.current = static_cast<int>(pieces.size()) - 1;
    broadcast(i, pieces.back().trajectory, t);
    resolve_conflicts(i, stale_senders, t);
  }

  const Scenario& s_;
  Schedule schedule_;
  target::TargetMotion motion_;
  Rng angles_;
  FleetBoard board_;                      // what every UAV flies (exact)
  std::vector<FleetBoard> views_;         // per UAV, with broadcast-loss faults only
  std::vector<std::vector<bool>> stale_;  // stale_[i][k]: i missed k's latest broadcast
  int conflict_depth_ = 0, conflicts_ = 0, unresolved_conflicts_ = 0;
  std::vector<UavRun> uavs_;
  target::Measurement latest_;
  MissionResult result_;
  int plans_ = 0, replans_ = 0, fallbacks_ = 0;
  double planning_time_ = 0.0;
};

}  // namespace

MissionResult run_mission(const Scenario& scenario,
                          const std::function<void(const Progress&)>& progress) {
  if (auto why = scenario.validate()) throw std::invalid_argument(*why);
  return Simulation(scenario).run(progress);
}

}  // namespace vigil::mission
