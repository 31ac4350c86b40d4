#pragma once
/// \file
/// The persistent-monitoring mission (Sects. 2, 3.1, 4): the hand-off schedule, each UAV's
/// sequential planning from what the fleet has broadcast, event-triggered replanning, the
/// simulation with ideal tracking (Remark 2.1) and the mission's metrics.
///
/// Decentralisation. A UAV's planner sees only its own state, the target measurements it has
/// received and the `FleetBoard`: the trajectories the other UAVs have broadcast. The board is
/// exact — a replanned piece replaces the old one from the replanning time on — so no UAV plans
/// against a stale trajectory. Nothing here reads another UAV's planner.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vigil/mission/scenario.hpp"
#include "vigil/planner/planner.hpp"
#include "vigil/problems/certificate.hpp"
#include "vigil/target/target.hpp"

namespace vigil::mission {

using bernstein::Curve2d;

// ---- schedule ----------------------------------------------------------------------------------

/// Monitoring windows that tile [t_1, T] without gaps: slot k (k = 0, 1, …) is
/// [t_1 + k T_Δ, t_1 + (k + 1) T_Δ] and belongs to UAV k mod m (UAV i monitors
/// [t_1 + (i + j m) T_Δ, … + T_Δ], j = 0, 1, …; Eq. 2 with the paper's I^[i]).
class Schedule {
 public:
  Schedule(int uavs, double first_start, double window, double duration);
  int uavs() const { return uavs_; }
  /// The end of the mission, T.
  double duration() const { return duration_; }
  /// Number of slots that start before the end of the mission.
  int slots() const { return slots_; }
  double slot_start(int k) const { return first_start_ + k * window_; }
  /// slot_start(k + 1) exactly (not slot_start(k) + T_Δ, which can differ from it by an ulp and
  /// leave a one-ulp overlap of consecutive windows that the clearance split cannot handle).
  double slot_end(int k) const { return slot_start(k + 1); }
  int owner(int k) const { return k % uavs_; }
  /// The first slot of UAV i at or after slot k (i.e. its next monitoring window), or -1.
  int next_slot(int uav, int from_slot = 0) const;

 private:
  int uavs_;
  double first_start_, window_, duration_;
  int slots_;
};

/// Why a scenario's schedule cannot be flown, or empty: every UAV must be able to reach the outer
/// circle (at some entry angle) by its first window at v_max, and a UAV must be able to fly from
/// the end of one window back to the circle within the (m − 1) T_Δ it has before its next one.
std::optional<std::string> check_schedule(const Scenario& scenario);

// ---- fleet board -------------------------------------------------------------------------------

/// The trajectories the UAVs have broadcast. Each UAV's entries are consecutive pieces, each valid
/// on [from, to]; publishing a piece that starts at t truncates that UAV's entries at t.
class FleetBoard {
 public:
  explicit FleetBoard(int uavs);
  /// Publishes UAV `uav`'s trajectory valid on [piece.t0(), piece.tf()].
  void publish(int uav, const Curve2d& piece);
  /// Every piece of every UAV except `self` that overlaps [a, b], restricted to the overlap; with
  /// `continuation` > 0 (s), also each UAV's predicted continuation for that long after its last
  /// piece ends (the Taylor polynomial of its end state), where it overlaps [a, b].
  std::vector<problems::Broadcast> others(int self, double a, double b,
                                          double continuation = 0.0) const;

 private:
  struct Entry {
    double from, to;
    Curve2d curve;
  };
  std::vector<std::vector<Entry>> entries_;
};

// ---- results -----------------------------------------------------------------------------------

enum class PieceKind { kFlight, kMonitoring, kFallback };
const char* to_string(PieceKind k);

/// One planned piece of one UAV, and how much of it was flown.
struct Piece {
  PieceKind kind = PieceKind::kFlight;      ///< kFallback: the planner's safe piece was flown
  PieceKind intended = PieceKind::kFlight;  ///< what was asked for (flight or monitoring)
  int slot = -1;              ///< the monitoring slot it leads to (flight) or serves (monitoring)
  double t0 = 0.0, tf = 0.0;  ///< s, the piece's interval
  double planned_at = 0.0;    ///< s (= t0: planning is instantaneous in simulated time)
  double flown_from = 0.0, flown_to = 0.0;  ///< s, the part that was flown (replans cut it)
  Curve2d trajectory;
  planner::PlanStatus status = planner::PlanStatus::kInvalidInput;
  problems::Certificate certificate;  ///< as certified when it was planned
  double entry_angle = 0.0;           ///< α_r, rad (flights)
  /// E[p_T] used to plan it, on [t0, tf], and its certified approximation error (m); the no-fly
  /// radius the planner used is R_T + that error.
  Curve2d prediction;
  double prediction_error = 0.0;
  bool replan = false;  ///< planned by the replanning trigger (not at the piece's nominal start)
  /// The planner's account (planner::PlanResult): its message, and for anything but a success
  /// the constraints that blocked the requested piece, already violated by the start state
  /// (`start_violated`) or not certified by the best candidate.
  std::string message;
  std::vector<problems::ConstraintKind> blocked_by;
  bool start_violated = false;
};

/// One solver run (retries and fallbacks included).
struct SolveEntry {
  int uav = 0;
  PieceKind kind = PieceKind::kFlight;
  double time = 0.0;       ///< s, simulated time of the planning
  double wall_time = 0.0;  ///< s
  int iterations = 0;
  solver::Status status = solver::Status::kInvalidProblem;
  bool certified = false;
  planner::Backend backend = planner::Backend::kDenseInteriorPoint;
  bool fallback = false;
};

struct Summary {
  double min, median, p90, max;
};

struct Metrics {
  double coverage = 0.0;  ///< fraction of [t_1, T] with a UAV flying a certified monitoring piece
  double view_fraction =
      0.0;  ///< fraction of [t_1, T] with the true target in a monitoring camera cone
  /// |line-of-sight angle to the true target − heading| of the monitoring UAV, rad, sampled
  /// during [t_1, T]: mean, RMS, 95th percentile, maximum.
  double los_error_mean = 0.0, los_error_rms = 0.0, los_error_p95 = 0.0, los_error_max = 0.0;
  /// Certified over every flown part of every piece (kernel extrema, not samples).
  double min_speed = 0.0, max_speed = 0.0, max_turn_rate = 0.0;  ///< m/s, m/s, rad/s
  double min_separation = 0.0;                                   ///< m, over every pair of UAVs
  double min_target_distance = 0.0;  ///< m, to the true target (certified, minus the fit error)
  int violations = 0;                ///< flown pieces whose audit fails (must be 0)
  bool all_certified = false;        ///< every flown piece passed its audit
  int plans = 0, replans = 0, fallbacks = 0, solves = 0;
  /// Broadcast-loss faults: replans forced because a UAV heard a piece, planned without its own
  /// latest broadcast, that could come closer than D_s to its plan; and those of them that found
  /// no certified plan (the conflict then stays, and the audit reports it).
  int conflicts = 0, unresolved_conflicts = 0;
  Summary solve_time{0, 0, 0, 0};   ///< s, per solver run
  double planning_wall_time = 0.0;  ///< s, all planner calls
  double wall_time = 0.0;           ///< s, the whole simulation
};

struct MissionResult {
  Scenario scenario;
  std::vector<std::vector<Piece>> uavs;  ///< per UAV, in time order; flown parts tile [0, T]
  std::vector<target::Measurement> measurements;
  std::vector<SolveEntry> solves;
  Metrics metrics;
};

// ---- audit (used by the simulator's metrics and by `vigil check`) ------------------------------

/// The re-certification of one flown part of a piece.
struct PieceAudit {
  int uav = 0;
  int index = 0;  ///< into MissionResult::uavs[uav]
  problems::Certificate certificate;
};

struct Audit {
  std::vector<PieceAudit> pieces;
  bool holds = false;
  /// Continuity at each hand-over (position, velocity, acceleration), worst jump over the mission.
  double max_position_jump = 0.0, max_velocity_jump = 0.0, max_acceleration_jump = 0.0;
  /// Whether each UAV's flown intervals tile [0, T] in order.
  bool tiles = false;
  double min_speed = 0.0, max_speed = 0.0, max_turn_rate = 0.0, min_separation = 0.0;
  double min_target_distance = 0.0;
  std::string failures;  ///< one line per problem (empty when it holds)
};

/// Re-certifies every flown part [flown_from, flown_to] of every piece with problems::certify:
/// limits; separation against every other UAV's flown parts; the no-fly zone around the
/// prediction it was planned with; the camera cone of monitoring pieces; continuity and tiling;
/// the certified distance to the true target (from `motion`).
Audit audit(const MissionResult& result, const target::TargetMotion& motion);

// ---- simulation --------------------------------------------------------------------------------

struct Progress {
  double time = 0.0;      ///< simulated s
  double duration = 0.0;  ///< s
  int plans = 0, replans = 0;
};

/// Runs the mission. Throws std::invalid_argument with scenario.validate()'s message. `progress`
/// (optional) is called after each simulated event.
MissionResult run_mission(const Scenario& scenario,
                          const std::function<void(const Progress&)>& progress = {});

}  // namespace vigil::mission
