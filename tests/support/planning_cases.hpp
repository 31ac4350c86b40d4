#pragma once
// Seeded random flight and monitoring problems around the paper's parameters (Section 4), shared by
// the planner tests and bench/bench_planner.cpp. Deterministic: the same seed gives the same cases
// (only std::mt19937_64's raw output is used, never library distributions).

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "vigil/problems/dubins.hpp"
#include "vigil/problems/trajectory_problem.hpp"

namespace vigil::testing {

inline constexpr double kPi = 3.141592653589793;

/// Uniform double in [lo, hi) from the raw generator (portable across standard libraries).
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

/// The expected target path of a target at `at` (time t0) moving at `speed` (m/s) along
/// `heading` (rad) and slowly turning at `bend` (rad/s), as a degree-2 curve on [t0, tf].
inline bernstein::Curve2d target_path(const Eigen::Vector2d& at, double speed, double heading,
                                      double bend, double t0, double tf) {
  bernstein::Curve2d::ControlPoints c(2, 3);
  const double T = tf - t0;
  const Eigen::Vector2d u(std::cos(heading), std::sin(heading)), w(-u.y(), u.x());
  c.col(0) = at;
  c.col(1) = at + 0.5 * T * speed * u;
  c.col(2) = at + T * speed * u + 0.5 * bend * speed * T * T * w;
  return bernstein::Curve2d(c, t0, tf);
}

/// A random expected target path covering [t0, tf]: speed [0, 4) m/s, any heading, turning at
/// most 0.02 rad/s.
inline bernstein::Curve2d random_target(std::mt19937_64& rng, double t0, double tf,
                                        const Eigen::Vector2d& at) {
  const double speed = uniform(rng, 0.0, 4.0), heading = uniform(rng, 0.0, 2 * kPi);
  const double bend = uniform(rng, -0.02, 0.02);
  return target_path(at, speed, heading, bend, t0, tf);
}

/// Other UAVs' broadcast pieces that cross the straight line from `a` to `b` around mid-time.
/// They keep at least 5 m from `a` at t0 and from `b` at tf, and from the UAV's start state
/// continued straight over its first 5 s (`start_velocity`): broadcast plans are themselves
/// separated from the plan being flown, so a conflict is never already unavoidable at t0.
inline std::vector<problems::Broadcast> crossing_traffic(std::mt19937_64& rng, int count, double t0,
                                                         double tf, const Eigen::Vector2d& a,
                                                         const Eigen::Vector2d& b,
                                                         const Eigen::Vector2d& start_velocity) {
  std::vector<problems::Broadcast> out;
  for (int i = 0, tries = 0; i < count && tries < 100 * count; ++tries) {
    const double tc = uniform(rng, t0 + 0.2 * (tf - t0), t0 + 0.8 * (tf - t0));
    const double f = (tc - t0) / (tf - t0);
    const Eigen::Vector2d meet =
        a + f * (b - a) + Eigen::Vector2d(uniform(rng, -15, 15), uniform(rng, -15, 15));
    const double heading = uniform(rng, 0.0, 2 * kPi), speed = uniform(rng, 2.0, 6.0);
    const Eigen::Vector2d v = speed * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    const double s0 = std::max(0.0, t0 - uniform(rng, 0.0, 10.0)),
                 s1 = tf + uniform(rng, 0.0, 10.0);
    bernstein::Curve2d::ControlPoints c(2, 2);
    c.col(0) = meet + v * (s0 - tc);
    c.col(1) = meet + v * (s1 - tc);
    const bernstein::Curve2d q(c, s0, s1);
    if ((q(tf) - b).norm() < 5.0) continue;
    bool early_conflict = false;
    for (int k = 0; k <= 20; ++k) {
      const double t = t0 + 0.25 * k;
      early_conflict = early_conflict || (q(t) - (a + start_velocity * (t - t0))).norm() < 5.0;
    }
    if (early_conflict) continue;
    out.push_back({100 + i, q.elevate(3)});
    ++i;
  }
  return out;
}

/// How the hand-off time of a random flight is chosen.
enum class Timing {
  /// As a mission schedules it: the flight lasts the length of the Dubins path between the end
  /// poses (turning radius at half the turn-rate limit) flown at an average speed drawn from
  /// [3, 7] m/s, within the limits [1, 10] m/s — always long enough and never absurdly long.
  kScheduled,
  /// Drawn from [18, 40] s regardless of the distance: many such flights are infeasible (too far
  /// for v_max, or the start state cannot reach the end pose); for the fallback tests.
  kArbitrary,
};

/// A flight from a random state to the circle around a random target, with 0–5 crossing UAVs.
inline problems::FlightSpec random_flight(std::mt19937_64& rng,
                                          Timing timing = Timing::kScheduled) {
  problems::FlightSpec f;
  const double t0 = uniform(rng, 0.0, 100.0);
  const double psi = uniform(rng, 0.0, 2 * kPi);
  f.start = problems::UavState::from_heading(
      t0, Eigen::Vector2d(uniform(rng, -100, 100), uniform(rng, -100, 100)), psi,
      uniform(rng, 2.0, 6.0), uniform(rng, -0.3, 0.3));
  const double arbitrary = t0 + uniform(rng, 18.0, 40.0);
  double average_speed = uniform(rng, 3.0, 7.0);
  const Eigen::Vector2d target_at(uniform(rng, -60, 60), uniform(rng, -60, 60));
  const double target_speed = uniform(rng, 0.0, 4.0), target_heading = uniform(rng, 0.0, 2 * kPi);
  const double bend = uniform(rng, -0.02, 0.02);
  // A scheduler catches a moving target: fly at least 1.5 m/s faster than it.
  average_speed = std::max(average_speed, target_speed + 1.5);
  f.entry_angle = uniform(rng, 0.0, 2 * kPi);
  const Eigen::Vector2d u(std::cos(f.entry_angle), std::sin(f.entry_angle));
  // The same target motion whatever tf (only the covered interval depends on it).
  auto target_for = [&](double tf) {
    return target_path(target_at, target_speed, target_heading, bend, t0, tf + 15.0);
  };
  if (timing == Timing::kArbitrary) {
    f.tf = arbitrary;
  } else {
    // Fixed point: the end pose moves with the target, so iterate tf = t0 + L(tf) / v̄.
    const double radius =
        std::max(f.start.speed(), f.monitoring_speed) / (0.5 * f.limits.turn_rate_max);
    double tf = t0 + 30.0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2d end = target_for(tf)(tf) - f.outer_radius * u;
      const auto path = problems::shortest_dubins(f.start.position, f.start.heading(), end,
                                                  f.entry_angle, radius);
      const double length = path ? path->length() : (end - f.start.position).norm();
      // Long transits are flown faster (a flight lasts at most ≈ 60 s, as in a mission whose
      // hand-offs are tens of seconds apart), never faster than 8 m/s on average.
      tf = t0 + std::max(5.0, length / std::clamp(length / 60.0, average_speed, 8.0));
    }
    f.tf = tf;
  }
  f.target = target_for(f.tf);
  // A UAV never starts inside the no-fly zone, nor on a course that enters it within 5 s (its
  // previous plan was certified): such starts are moved away from the target.
  for (int tries = 0; tries < 50; ++tries) {
    bool close = false;
    for (int k = 0; k <= 20; ++k) {
      const double t = t0 + 0.25 * k;
      close = close || (f.start.position + f.start.velocity * (t - t0) - f.target(t)).norm() <
                           f.no_fly_radius + 5.0;
    }
    if (!close) break;
    const Eigen::Vector2d d = f.start.position - f.target(t0);
    f.start.position += 5.0 * (d.norm() > 0 ? d.normalized() : Eigen::Vector2d::UnitX());
  }
  const Eigen::Vector2d end = f.target(f.tf) - f.outer_radius * u;
  f.others = crossing_traffic(rng, static_cast<int>(rng() % 6), t0, f.tf, f.start.position, end,
                              f.start.velocity);
  return f;
}

/// A monitoring window that starts as a flight hands off: on the circle, facing the target at v_m.
inline problems::MonitoringSpec random_monitoring(std::mt19937_64& rng) {
  problems::MonitoringSpec m;
  const double t0 = uniform(rng, 0.0, 100.0);
  m.tf = t0 + 10.0;
  m.target = random_target(rng, t0, m.tf + 5.0,
                           Eigen::Vector2d(uniform(rng, -60, 60), uniform(rng, -60, 60)));
  const double alpha = uniform(rng, 0.0, 2 * kPi);
  const Eigen::Vector2d u(std::cos(alpha), std::sin(alpha));
  const Eigen::Vector2d edot = m.target.derivative_at(t0, 1);
  const double los_rate = (u.x() * edot.y() - u.y() * edot.x()) / m.outer_radius;
  m.start = problems::UavState::from_heading(t0, m.target(t0) - m.outer_radius * u, alpha,
                                             m.monitoring_speed, std::clamp(los_rate, -0.3, 0.3));
  const Eigen::Vector2d end = m.start.position + 10.0 * m.monitoring_speed * u;
  m.others = crossing_traffic(rng, static_cast<int>(rng() % 6), t0, m.tf, m.start.position, end,
                              m.start.velocity);
  return m;
}

}  // namespace vigil::testing
