#pragma once
// Dense-sampling re-check of a trajectory piece, independent of the certificate's algorithms:
// the worst sampled value of every constraint. Used to catch a certificate that says "holds"
// for a piece that does not (the sampled worst can only be less severe than the true worst, so a
// sampled violation is a real one).

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vigil/problems/trajectory_problem.hpp"

namespace vigil::testing {

struct DenseCheck {
  double min_speed = std::numeric_limits<double>::infinity();            // m/s
  double max_speed = 0.0;                                                // m/s
  double max_turn_rate = 0.0;                                            // rad/s
  double min_target_distance = std::numeric_limits<double>::infinity();  // m
  double min_separation = std::numeric_limits<double>::infinity();       // m, over all others
  double max_view_angle = 0.0;  // rad, angle between ṗ and the line of sight

  /// Empty when every sampled value respects the limits (with a relative slack `rel` for
  /// rounding), else a description of the first violation.
  std::optional<std::string> violation(const problems::Limits& limits, double no_fly_radius,
                                       std::optional<double> camera_half_angle,
                                       double rel = 1e-9) const {
    auto bad = [&](const char* what, double v, double lim) {
      return std::string(what) + " " + std::to_string(v) + " beyond " + std::to_string(lim);
    };
    if (min_speed < limits.speed_min * (1 - rel)) return bad("speed", min_speed, limits.speed_min);
    if (max_speed > limits.speed_max * (1 + rel)) return bad("speed", max_speed, limits.speed_max);
    if (max_turn_rate > limits.turn_rate_max * (1 + rel))
      return bad("turn rate", max_turn_rate, limits.turn_rate_max);
    if (min_target_distance < no_fly_radius * (1 - rel))
      return bad("target distance", min_target_distance, no_fly_radius);
    if (min_separation < limits.separation_min * (1 - rel))
      return bad("separation", min_separation, limits.separation_min);
    if (camera_half_angle && max_view_angle > *camera_half_angle * (1 + rel))
      return bad("view angle", max_view_angle, *camera_half_angle);
    return std::nullopt;
  }
};

/// Samples p at `samples` equally spaced instants of its interval.
inline DenseCheck dense_check(const bernstein::Curve2d& p, const bernstein::Curve2d& target,
                              const std::vector<problems::Broadcast>& others, int samples = 2001) {
  DenseCheck d;
  for (int s = 0; s < samples; ++s) {
    const double t = p.t0() + (p.tf() - p.t0()) * s / (samples - 1);
    const Eigen::Vector2d x = p(t), v = p.derivative_at(t, 1), a = p.derivative_at(t, 2);
    const double speed = v.norm();
    d.min_speed = std::min(d.min_speed, speed);
    d.max_speed = std::max(d.max_speed, speed);
    if (speed > 0)
      d.max_turn_rate =
          std::max(d.max_turn_rate, std::abs(v.x() * a.y() - v.y() * a.x()) / (speed * speed));
    const Eigen::Vector2d los = target(t) - x;
    d.min_target_distance = std::min(d.min_target_distance, los.norm());
    if (speed > 0 && los.norm() > 0)
      d.max_view_angle = std::max(
          d.max_view_angle, std::acos(std::clamp(los.dot(v) / (los.norm() * speed), -1.0, 1.0)));
    for (const auto& o : others)
      if (t >= o.trajectory.t0() && t <= o.trajectory.tf())
        d.min_separation = std::min(d.min_separation, (o.trajectory(t) - x).norm());
  }
  return d;
}

}  // namespace vigil::testing
