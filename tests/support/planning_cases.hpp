#pragma once
// Seeded random flight and monitoring problems around the paper's parameters (Section 4), shared by
// the planner tests and bench/bench_planner.cpp. Deterministic: the same seed gives the same cases
// (only std::mt19937_64's raw output is used, never library distributions).

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "vigil/problems/trajectory_problem.hpp"

namespace vigil::testing {

inline constexpr double kPi = 3.141592653589793;

/// Uniform double in [lo, hi) from the raw generator (portable across standard libraries).
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

/// A degree-1 (constant velocity) or degree-2 (turning) expected target path covering [t0, tf].
inline bernstein::Curve2d random_target(std::mt19937_64& rng, double t0, double tf,
                                        const Eigen::Vector2d& at) {
  const double speed = uniform(rng, 0.0, 4.0), heading = uniform(rng, 0.0, 2 * kPi);
  const double bend = uniform(rng, -0.02, 0.02);  // rad/s: a slowly curving path
  bernstein::Curve2d::ControlPoints c(2, 3);
  const double T = tf - t0;
  const Eigen::Vector2d u(std::cos(heading), std::sin(heading)), w(-u.y(), u.x());
  c.col(0) = at;
  c.col(1) = at + 0.5 * T * speed * u;
  c.col(2) = at + T * speed * u + 0.5 * bend * speed * T * T * w;
  return bernstein::Curve2d(c, t0, tf);
}

/// Other UAVs' broadcast pieces that cross the straight line from `a` to `b` around mid-time.
inline std::vector<problems::Broadcast> crossing_traffic(std::mt19937_64& rng, int count, double t0,
                                                         double tf, const Eigen::Vector2d& a,
                                                         const Eigen::Vector2d& b) {
  std::vector<problems::Broadcast> out;
  for (int i = 0; i < count; ++i) {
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
    out.push_back({100 + i, bernstein::Curve2d(c, s0, s1).elevate(3)});
  }
  return out;
}

/// A flight from a random state to the circle around a random target, with 0–5 crossing UAVs.
inline problems::FlightSpec random_flight(std::mt19937_64& rng) {
  problems::FlightSpec f;
  const double t0 = uniform(rng, 0.0, 100.0);
  const double psi = uniform(rng, 0.0, 2 * kPi);
  f.start = problems::UavState::from_heading(
      t0, Eigen::Vector2d(uniform(rng, -100, 100), uniform(rng, -100, 100)), psi,
      uniform(rng, 2.0, 6.0), uniform(rng, -0.3, 0.3));
  f.tf = t0 + uniform(rng, 18.0, 40.0);
  f.target = random_target(rng, t0, f.tf + 15.0,
                           Eigen::Vector2d(uniform(rng, -60, 60), uniform(rng, -60, 60)));
  f.entry_angle = uniform(rng, 0.0, 2 * kPi);
  const Eigen::Vector2d u(std::cos(f.entry_angle), std::sin(f.entry_angle));
  const Eigen::Vector2d end = f.target(f.tf) - f.outer_radius * u;
  f.others = crossing_traffic(rng, static_cast<int>(rng() % 6), t0, f.tf, f.start.position, end);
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
  m.others = crossing_traffic(rng, static_cast<int>(rng() % 6), t0, m.tf, m.start.position, end);
  return m;
}

}  // namespace vigil::testing
