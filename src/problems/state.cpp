#include "vigil/problems/state.hpp"

#include <cmath>

#include "vigil/bernstein/curve.hpp"

namespace vigil::problems {

namespace {
/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;
}  // namespace

UavState UavState::from_heading(double time, const Eigen::Vector2d& position, double heading,
                                double speed, double turn_rate) {
  UavState s;
  s.time = time;
  s.position = position;
  const Eigen::Vector2d u(std::cos(heading), std::sin(heading));
  s.velocity = speed * u;
  s.acceleration = turn_rate * speed * Eigen::Vector2d(-u.y(), u.x());
  return s;
}

UavState UavState::on(const bernstein::Curve2d& p, double t) {
  UavState s;
  s.time = t;
  s.position = p(t);
  s.velocity = p.derivative_at(t, 1);
  s.acceleration = p.derivative_at(t, 2);
  return s;
}

double UavState::heading() const {
  return std::atan2(velocity.y(), velocity.x());
}

double UavState::turn_rate() const {
  const double v2 = velocity.squaredNorm();
  if (!(v2 > 0.0)) return 0.0;
  return (velocity.x() * acceleration.y() - velocity.y() * acceleration.x()) / v2;
}

std::optional<std::string> Limits::validate() const {
  if (!(speed_min > 0.0) || !std::isfinite(speed_min))
    return "speed_min = " + num(speed_min) + " m/s must be finite and > 0";
  if (!(speed_max > speed_min) || !std::isfinite(speed_max))
    return "speed_max = " + num(speed_max) +
           " m/s must be finite and > speed_min = " + num(speed_min) + " m/s";
  if (!(turn_rate_max > 0.0) || !std::isfinite(turn_rate_max))
    return "turn_rate_max = " + num(turn_rate_max) + " rad/s must be finite and > 0";
  if (!(separation_min >= 0.0) || !std::isfinite(separation_min))
    return "separation_min = " + num(separation_min) + " m must be finite and >= 0";
  return std::nullopt;
}

}  // namespace vigil::problems
