#pragma once
/// \file
/// A monitoring mission as plain values: the fleet, the schedule parameters, the target and how
/// it is measured and predicted, and the planner's options. The YAML scenario file (src/io) maps
/// onto this struct key for key; validate() names problems by those keys, so that a message reads
/// the same whether the scenario came from a file or from C++.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vigil/planner/planner.hpp"
#include "vigil/problems/state.hpp"
#include "vigil/target/target.hpp"

namespace vigil::mission {

/// A UAV's state at t = 0 (Eq. 6): position m, heading rad, speed m/s, turn rate rad/s.
struct UavInitial {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;
  double speed = 3.0;
  double turn_rate = 0.0;
};

/// The hand-off schedule and the monitoring geometry (Sects. 2, 3.1).
struct MonitoringOptions {
  double first_start = 30.0;      ///< t_1, s (> 0): UAV 1's first monitoring window starts here
  double window = 10.0;           ///< T_Δ, s (> 0)
  double outer_radius = 75.0;     ///< R_O, m (> no_fly_radius)
  double no_fly_radius = 5.0;     ///< R_T, m (≥ 0)
  double monitoring_speed = 3.0;  ///< v_m, m/s, in [speed_min, speed_max]
  double replan_threshold = 5.0;  ///< ε, m (> 0)
  /// A piece is not replanned when less than this is left of it, s (≥ 0): the replan could not
  /// change much and a very short polynomial is badly conditioned. Default 2 s.
  double min_replan_horizon = 2.0;
  /// A monitoring piece ends at least this far from the predicted target, m (≥ 0), so that the
  /// flight after it can turn away from the no-fly zone (a piece that ends at the no-fly radius
  /// heading at the target leaves no escape). nullopt: R_T + v_m/ω_max + v_T π/ω_max, with v_T the
  /// target's measured speed: the next flight turns away at v_m (advancing at most one turn
  /// radius) while the target closes in during the half turn. Default nullopt.
  std::optional<double> end_clearance;
  /// A UAV plans to keep D_s also from where each other UAV goes for this long after its last
  /// broadcast piece ends, s (≥ 0; 0: off): the Taylor polynomial of that piece's end state
  /// (FleetBoard::others). The next piece of the other UAV starts with that position, velocity
  /// and acceleration and is planned later; without this a flight could pass where the other UAV
  /// is bound to be just after its hand-off and leave its monitoring piece no certified start.
  /// Default 1 s.
  double continuation_horizon = 1.0;
};

/// A closed interval [lo, hi] from which a campaign draws a value uniformly (lo == hi: fixed).
struct Range {
  double lo = 0.0, hi = 0.0;
  bool operator==(const Range&) const = default;
};

/// What a campaign may change from one seed to the next (the scenario file's `variations:`
/// section, docs/scenario.md). mission::vary(scenario, seed) applies it; a key left out (nullopt,
/// or 0 for the jitters) leaves that part of the scenario as written. The seed itself always
/// varies the entry angles, the measurement noise and random manoeuvres (core/random.hpp streams).
struct Variations {
  /// Number of UAVs, drawn uniformly from the integers in [uavs[0], uavs[1]] ⊂ [2, 64]: the first
  /// n entries of uav.initial, and beyond them UAVs continuing the line of the last two entries
  /// (same spacing, heading, speed and turn rate).
  std::optional<std::array<int, 2>> uavs;
  double start_jitter = 0.0;    ///< m (≥ 0): each start position moves uniformly within this disc
  double heading_jitter = 0.0;  ///< rad (in [0, π]): each start heading moves uniformly by ± this
  /// uav.limits.
  std::optional<Range> speed_min, speed_max, turn_rate_max, separation_min;
  std::optional<Range> window;                        ///< monitoring.window, s
  std::optional<Range> target_speed, target_heading;  ///< target.initial, m/s and rad
  /// Probability (in [0, 1]) that a mission's target makes random manoeuvres (target.random
  /// enabled), drawn with the ranges below (left out: target.random's values as written).
  double random_probability = 0.0;
  std::optional<Range> random_mean_interval, random_speed_max, random_turn_rate_max,
      random_stop_probability;
  /// target.measurement: noise standard deviations (m, rad, m/s, rad/s) and latency (s).
  std::optional<Range> position_noise, heading_noise, speed_noise, turn_rate_noise, latency;

  /// True when nothing varies but the seed.
  bool empty() const;
  /// Empty when valid; otherwise a message naming the key (variations.limits.speed_max …), its
  /// value and what is allowed.
  std::optional<std::string> validate() const;
  bool operator==(const Variations&) const = default;
};

/// An injected fault (hardening tests, what-if studies). Each is active on [from, to] (s).
///  - kSolverFailure / kSolverTimeout: every plan of `uav` made in [from, to] has its solver runs
///    of the main attempts fail (reported as a numerical failure, resp. the time limit), so the
///    planner's fallback chain decides what is flown; the safe piece of that chain still solves.
///  - kMeasurementLoss: the measurements taken in [from, to] never arrive.
///  - kMeasurementDelay: the measurements taken in [from, to] arrive `delay` s later.
///  - kBroadcastLoss: `uav` does not hear what `sender` broadcasts in [from, to]; it keeps
///    planning against the last trajectory of `sender` it knew. Whoever hears a broadcast that
///    conflicts with its own plan replans (docs/mission.md).
/// A target that jumps is a target command (target::Command::jump), since the truth must be
/// rebuilt from the scenario by `vigil check`.
struct Fault {
  enum class Kind {
    kSolverFailure,
    kSolverTimeout,
    kMeasurementLoss,
    kMeasurementDelay,
    kBroadcastLoss
  };
  Kind kind = Kind::kSolverFailure;
  double from = 0.0, to = 0.0;  ///< s, 0 <= from <= to
  int uav = -1;        ///< solver faults: whose plans; broadcast loss: who does not hear (0-based)
  int sender = -1;     ///< broadcast loss: whose broadcasts are lost (0-based, != uav)
  double delay = 0.0;  ///< measurement delay, s (> 0)

  /// Whether the fault is active at t.
  bool active(double t) const { return t >= from && t <= to; }
};
const char* to_string(Fault::Kind k);

struct Scenario {
  /// Every member at its documented default (out of line: GCC 12 fails on the NSDMI form).
  Scenario();

  std::string name = "unnamed";
  std::uint64_t seed = 1;
  double duration = 120.0;       ///< T, s (> first_start)
  std::vector<UavInitial> uavs;  ///< m ≥ 2 UAVs; UAV i (0-based) monitors slot i, i + m, …
  problems::Limits limits;
  double camera_half_angle = 0.17453292519943295;  ///< β, rad, in (0, π/2)
  MonitoringOptions monitoring;
  target::MotionOptions target;
  target::MeasurementOptions measurement;
  target::PredictionOptions prediction;
  /// The planner of every UAV. Differs from planner::PlannerOptions' defaults in one point: no
  /// backup back end. On the paper's scenarios SLSQP as backup took 20–120 ms per failing flight
  /// solve (long flights have hundreds of constraints) and rescued none that the next start point
  /// of the interior-point method did not (bench/bench_mission.cpp).
  planner::PlannerOptions planner;
  /// Step of the sampled mission metrics (view fraction, line-of-sight error), s (> 0). The
  /// safety metrics are certified, not sampled. Default 0.01 s.
  double metrics_sample_period = 0.01;
  /// What a campaign varies per seed (mission::vary); empty by default. A single `vigil run`
  /// ignores it unless given --seed.
  Variations variations;
  /// Injected faults (none by default).
  std::vector<Fault> faults;

  /// Empty when the scenario can be run; otherwise a message naming the key (as in the YAML
  /// file, e.g. "uav.limits.speed_min"), its value and what is allowed. Includes the schedule
  /// check (mission::check_schedule).
  std::optional<std::string> validate() const;
};

/// The scenario of the paper's Section 4 (three UAVs at (0, 0), (0, 25), (0, 50) heading 0 at
/// 3 m/s; target at (25, 25); t_1 = 30 s, T_Δ = 10 s, R_O = 75 m, D_s = 1 m, v ∈ [1, 10] m/s,
/// ω_max = 0.6 rad/s, ε = 5 m, R_T = 5 m, β = 10°, 120 s). `number` 1: static target; 2: moves
/// at 3 m/s from t = 1 s; 3: also turns to heading π/4 at t = 1 s.
Scenario paper_scenario(int number);

}  // namespace vigil::mission
