#pragma once
/// \file
/// Plain values a UAV's planner works from: its own kinematic state and its flight limits.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "vigil/bernstein/curve.hpp"

namespace vigil::problems {

/// Kinematic state of a UAV at one instant (ideal tracking, Remark 2.1: the state is that of the
/// trajectory being flown). Position m, velocity m/s, acceleration m/s², time s.
struct UavState {
  double time = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();

  /// From the paper's boundary quantities (Eq. 6): speed v (m/s), heading ψ (rad), turn rate ω
  /// (rad/s), with zero tangential acceleration: a = ω v (−sin ψ, cos ψ).
  static UavState from_heading(double time, const Eigen::Vector2d& position, double heading,
                               double speed, double turn_rate);
  /// The state of a UAV flying the trajectory p at time t (its position, velocity and
  /// acceleration there): where a replan or the next piece starts, C².
  static UavState on(const bernstein::Curve2d& p, double t);

  double speed() const { return velocity.norm(); }
  double heading() const;    ///< rad, ∠ṗ
  double turn_rate() const;  ///< rad/s, (ṗ × p̈)/‖ṗ‖² (Eq. 16); 0 when the speed is 0
};

/// Flight limits of Eqs. 7–9 (SI units).
struct Limits {
  double speed_min = 1.0;       ///< v_min, m/s, > 0
  double speed_max = 10.0;      ///< v_max, m/s, > v_min
  double turn_rate_max = 0.6;   ///< ω_max, rad/s, > 0
  double separation_min = 1.0;  ///< D_s, m, ≥ 0

  /// Empty when valid, otherwise a message naming the field, its value and the allowed range.
  std::optional<std::string> validate() const;
};

}  // namespace vigil::problems
