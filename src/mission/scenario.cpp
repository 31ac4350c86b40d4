#include "vigil/mission/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "vigil/bernstein/curve.hpp"
#include "vigil/mission/mission.hpp"

namespace vigil::mission {

namespace {
/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

bool finite(const Eigen::Vector2d& v) {
  return v.allFinite();
}

std::string point(const Eigen::Vector2d& p) {
  return bernstein::detail::format_point(p.x(), p.y());
}
}  // namespace

Scenario::Scenario() {
  planner.backup_backend = std::nullopt;
}

std::optional<std::string> Scenario::validate() const {
  if (name.empty()) return std::string("name must not be empty");
  if (!std::isfinite(duration) || !(duration > 0.0))
    return "duration = " + num(duration) + " s must be finite and > 0";
  if (uavs.size() < 2)
    return "uav.initial has " + std::to_string(uavs.size()) +
           " entries; the mission needs at least 2 UAVs (one monitors while the others fly)";
  if (uavs.size() > 64)
    return "uav.initial has " + std::to_string(uavs.size()) + " entries; at most 64 are supported";
  if (auto why = limits.validate()) return "uav.limits." + *why;
  if (!(camera_half_angle > 0.0 && camera_half_angle < 1.5707963267948966))
    return "uav.camera.half_angle = " + num(camera_half_angle) + " rad must lie in (0, pi/2)";
  for (size_t i = 0; i < uavs.size(); ++i) {
    const UavInitial& u = uavs[i];
    const std::string key = "uav.initial[" + std::to_string(i) + "].";
    if (!finite(u.position)) return key + "position = " + point(u.position) + " must be finite";
    if (!std::isfinite(u.heading))
      return key + "heading = " + num(u.heading) + " rad must be finite";
    if (!(u.speed >= limits.speed_min && u.speed <= limits.speed_max))
      return key + "speed = " + num(u.speed) + " m/s must lie in [uav.limits.speed_min, " +
             "uav.limits.speed_max] = [" + num(limits.speed_min) + ", " + num(limits.speed_max) +
             "]";
    if (!(std::abs(u.turn_rate) <= limits.turn_rate_max))
      return key + "turn_rate = " + num(u.turn_rate) +
             " rad/s must satisfy |turn_rate| <= uav.limits.turn_rate_max = " +
             num(limits.turn_rate_max);
    for (size_t j = 0; j < i; ++j) {
      const double d = (uavs[j].position - u.position).norm();
      if (!(d > limits.separation_min))
        return key + "position = " + point(u.position) + " is " + num(d) + " m from uav.initial[" +
               std::to_string(j) + "]; the UAVs must start more than uav.limits.separation_min = " +
               num(limits.separation_min) + " m apart";
    }
  }
  const MonitoringOptions& m = monitoring;
  if (!std::isfinite(m.first_start) || !(m.first_start > 0.0))
    return "monitoring.first_start = " + num(m.first_start) + " s must be finite and > 0";
  if (!(m.first_start < duration))
    return "monitoring.first_start = " + num(m.first_start) +
           " s must be < duration = " + num(duration) + " s";
  if (!std::isfinite(m.window) || !(m.window > 0.0))
    return "monitoring.window = " + num(m.window) + " s must be finite and > 0";
  if (!std::isfinite(m.no_fly_radius) || !(m.no_fly_radius >= 0.0))
    return "monitoring.no_fly_radius = " + num(m.no_fly_radius) + " m must be finite and >= 0";
  if (!std::isfinite(m.outer_radius) || !(m.outer_radius > m.no_fly_radius))
    return "monitoring.outer_radius = " + num(m.outer_radius) +
           " m must be finite and > monitoring.no_fly_radius = " + num(m.no_fly_radius) + " m";
  if (!(m.monitoring_speed >= limits.speed_min && m.monitoring_speed <= limits.speed_max))
    return "monitoring.monitoring_speed = " + num(m.monitoring_speed) +
           " m/s must lie in [uav.limits.speed_min, uav.limits.speed_max] = [" +
           num(limits.speed_min) + ", " + num(limits.speed_max) + "]";
  if (!std::isfinite(m.replan_threshold) || !(m.replan_threshold > 0.0))
    return "monitoring.replan_threshold = " + num(m.replan_threshold) + " m must be finite and > 0";
  if (!std::isfinite(m.min_replan_horizon) || !(m.min_replan_horizon >= 0.0))
    return "monitoring.min_replan_horizon = " + num(m.min_replan_horizon) +
           " s must be finite and >= 0";
  if (!std::isfinite(m.continuation_horizon) || !(m.continuation_horizon >= 0.0))
    return "monitoring.continuation_horizon = " + num(m.continuation_horizon) +
           " s must be finite and >= 0";
  if (m.end_clearance && (!std::isfinite(*m.end_clearance) || !(*m.end_clearance >= 0.0)))
    return "monitoring.end_clearance = " + num(*m.end_clearance) + " m must be finite and >= 0";
  if (auto why = target.validate("target.")) return why;
  for (size_t i = 0; i < uavs.size(); ++i) {
    const double d = (uavs[i].position - target.initial.position).norm();
    if (!(d > m.no_fly_radius))
      return "uav.initial[" + std::to_string(i) + "].position = " + point(uavs[i].position) +
             " is " + num(d) + " m from the target's initial position " +
             point(target.initial.position) +
             "; a UAV must start outside the no-fly zone (monitoring.no_fly_radius = " +
             num(m.no_fly_radius) + " m)";
  }
  if (auto why = measurement.validate("target.measurement.")) return why;
  if (auto why = prediction.validate("target.prediction.")) return why;
  if (auto why = planner.validate()) {
    // The planner names its fields as in C++; the scenario file's keys are planner.<field>.
    for (const char* cxx : {"FormulationOptions.", "PlannerOptions."})
      if (why->rfind(cxx, 0) == 0) return "planner." + why->substr(std::string(cxx).size());
    // The one solver option a scenario sets.
    constexpr std::string_view kTolerance = "Options::tolerance ";
    if (why->rfind(kTolerance, 0) == 0)
      return "planner.solver_tolerance " + why->substr(kTolerance.size());
    return "planner: " + *why;
  }
  if (!std::isfinite(metrics_sample_period) || !(metrics_sample_period > 0.0) ||
      !(metrics_sample_period <= m.window))
    return "metrics.sample_period = " + num(metrics_sample_period) +
           " s must be finite, > 0 and <= monitoring.window = " + num(m.window) + " s";
  for (size_t k = 0; k < faults.size(); ++k) {
    const Fault& f = faults[k];
    const std::string key = "faults[" + std::to_string(k) + "].";
    const int n = static_cast<int>(uavs.size());
    if (!std::isfinite(f.from) || !(f.from >= 0.0))
      return key + "from = " + num(f.from) + " s must be finite and >= 0";
    if (!std::isfinite(f.to) || !(f.to >= f.from))
      return key + "to = " + num(f.to) + " s must be finite and >= " + key +
             "from = " + num(f.from) + " s";
    const bool needs_uav = f.kind == Fault::Kind::kSolverFailure ||
                           f.kind == Fault::Kind::kSolverTimeout ||
                           f.kind == Fault::Kind::kBroadcastLoss;
    if (needs_uav && !(f.uav >= 0 && f.uav < n))
      return key + "uav = " + std::to_string(f.uav) + " must name a UAV: 0 to " +
             std::to_string(n - 1) + " (the index in uav.initial)";
    if (f.kind == Fault::Kind::kBroadcastLoss &&
        !(f.sender >= 0 && f.sender < n && f.sender != f.uav))
      return key + "sender = " + std::to_string(f.sender) + " must name another UAV: 0 to " +
             std::to_string(n - 1) + ", not uav = " + std::to_string(f.uav);
    if (f.kind == Fault::Kind::kMeasurementDelay && (!std::isfinite(f.delay) || !(f.delay > 0.0)))
      return key + "delay = " + num(f.delay) + " s must be finite and > 0";
  }
  if (auto why = variations.validate()) return why;
  return check_schedule(*this);
}

const char* to_string(Fault::Kind k) {
  switch (k) {
    case Fault::Kind::kSolverFailure:
      return "solver_failure";
    case Fault::Kind::kSolverTimeout:
      return "solver_timeout";
    case Fault::Kind::kMeasurementLoss:
      return "measurement_loss";
    case Fault::Kind::kMeasurementDelay:
      return "measurement_delay";
    case Fault::Kind::kBroadcastLoss:
      return "broadcast_loss";
  }
  return "unknown";
}

std::optional<std::string> check_schedule(const Scenario& s) {
  const MonitoringOptions& m = s.monitoring;
  const double vmax = s.limits.speed_max;
  const int uavs = static_cast<int>(s.uavs.size());
  // The target must not outrun the monitoring UAVs.
  double vt = s.target.initial.speed;
  for (const target::Command& c : s.target.commands)
    if (c.speed) vt = std::max(vt, *c.speed);
  if (s.target.random.enabled) vt = std::max(vt, s.target.random.speed_max);
  if (!(vt < vmax))
    return "the target's speed reaches " + num(vt) +
           " m/s, not below uav.limits.speed_max = " + num(vmax) +
           " m/s: no UAV could keep it in view";
  // First flights: reach the circle around the target's position predicted from t = 0 (straight
  // line at its initial speed and heading) by the UAV's first window, at v_max.
  const target::TargetState& t0 = s.target.initial;
  for (int i = 0; i < uavs; ++i) {
    const double ti = m.first_start + i * m.window;
    const Eigen::Vector2d c =
        t0.position + t0.speed * ti * Eigen::Vector2d(std::cos(t0.heading), std::sin(t0.heading));
    const double d = (s.uavs[i].position - c).norm();
    const double to_circle = std::abs(d - m.outer_radius);
    if (to_circle > vmax * ti)
      return "unreachable schedule: uav.initial[" + std::to_string(i) + "] is " + num(to_circle) +
             " m from the outer circle (monitoring.outer_radius = " + num(m.outer_radius) +
             " m) around the target's predicted position " + point(c) +
             " at its first window (t = " + num(ti) + " s), but can fly at most uav.limits." +
             "speed_max * t = " + num(vmax * ti) +
             " m by then; increase monitoring.first_start or move the UAV";
  }
  // A monitoring UAV faces the target, so it cannot end its window farther from it than the outer
  // circle; the end clearance (docs/mission.md) must therefore lie inside the circle.
  const double w = s.limits.turn_rate_max;
  const double clearance = m.end_clearance.value_or(m.no_fly_radius + m.monitoring_speed / w +
                                                    vt * 3.141592653589793 / w);
  if (!(clearance < m.outer_radius))
    return "monitoring.outer_radius = " + num(m.outer_radius) +
           " m must exceed the end clearance of a monitoring piece, " + num(clearance) +
           " m (monitoring.end_clearance, or by default monitoring.no_fly_radius + "
           "monitoring_speed / turn_rate_max + target speed * pi / turn_rate_max): a monitoring "
           "UAV faces the target and cannot end its window farther from it than where it began";
  // Between windows: (m − 1) T_Δ to get from inside the circle (where a window ends, at worst
  // next to the no-fly zone) back out to it while the target moves on.
  const double gap = (uavs - 1) * m.window;
  const double need = m.outer_radius - m.no_fly_radius + vt * gap;
  if (vmax * gap < need)
    return "unreachable schedule: between two windows a UAV has (m - 1) * monitoring.window = " +
           num(gap) + " s to get from the no-fly zone back out to the outer circle (" +
           num(m.outer_radius - m.no_fly_radius) + " m, plus " + num(vt * gap) +
           " m the target may move), but can fly at most " + num(vmax * gap) +
           " m; use more UAVs, a longer window or a smaller outer radius";
  return std::nullopt;
}

Scenario paper_scenario(int number) {
  Scenario s;
  s.name = "scenario" + std::to_string(number);
  s.seed = 1;
  s.duration = 120.0;
  for (int i = 0; i < 3; ++i) {
    UavInitial u;
    u.position = Eigen::Vector2d(0.0, 25.0 * i);
    s.uavs.push_back(u);
  }
  s.target.initial.position = Eigen::Vector2d(25.0, 25.0);
  s.target.initial.speed = 0.0;
  if (number == 2 || number == 3) {
    target::Command c;
    c.time = 1.0;
    c.speed = 3.0;
    if (number == 3) c.heading = 0.7853981633974483;
    s.target.commands.push_back(c);
  }
  return s;
}

}  // namespace vigil::mission
