// Measurements of the target (target.hpp): periodic, noisy, delayed.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vigil/target/target.hpp"

namespace vigil::target {

namespace {

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

/// Guard against a period so small that the measurements would not fit in memory.
constexpr double kMaxMeasurements = 1e7;

std::optional<std::string> non_negative(const std::string& name, double v, const char* unit) {
  if (!std::isfinite(v) || !(v >= 0.0))
    return name + " = " + num(v) + " " + unit + " must be finite and >= 0";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> MeasurementOptions::validate(const std::string& prefix) const {
  if (!std::isfinite(period) || !(period > 0.0))
    return prefix + "period = " + num(period) + " s must be finite and > 0";
  if (auto why = non_negative(prefix + "position_noise", position_noise, "m")) return why;
  if (auto why = non_negative(prefix + "heading_noise", heading_noise, "rad")) return why;
  if (auto why = non_negative(prefix + "speed_noise", speed_noise, "m/s")) return why;
  if (auto why = non_negative(prefix + "turn_rate_noise", turn_rate_noise, "rad/s")) return why;
  if (auto why = non_negative(prefix + "latency", latency, "s")) return why;
  return std::nullopt;
}

std::vector<Measurement> measure(const TargetMotion& motion, const MeasurementOptions& options,
                                 double duration, std::uint64_t seed) {
  if (auto why = options.validate()) throw std::invalid_argument(*why);
  if (!std::isfinite(duration) || !(duration >= 0.0))
    throw std::invalid_argument("measure: duration = " + num(duration) +
                                " s must be finite and >= 0");
  if (!(duration / options.period < kMaxMeasurements)) {
    throw std::invalid_argument("measure: duration = " + num(duration) +
                                " s with period = " + num(options.period) + " s gives more than " +
                                num(kMaxMeasurements) + " measurements");
  }
  // k·period ≤ duration, with a slack of 1e-9 period so that e.g. 100 · 0.1 = 10.000000000000002
  // still counts as ≤ 10 (the time stamp stays k·period).
  const double last = duration + 1e-9 * options.period;
  Rng rng(seed, streams::kMeasurementNoise);
  std::vector<Measurement> out;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * options.period;
    if (!(t <= last)) break;
    Measurement m;
    m.state = motion.at(t);
    // Five draws per measurement, always, in this order: the noise of one quantity does not
    // depend on which others are noisy.
    const double nx = rng.normal();
    const double ny = rng.normal();
    const double nh = rng.normal();
    const double nv = rng.normal();
    const double nw = rng.normal();
    m.state.position.x() += options.position_noise * nx;
    m.state.position.y() += options.position_noise * ny;
    m.state.heading += options.heading_noise * nh;
    m.state.speed = std::max(0.0, m.state.speed + options.speed_noise * nv);
    m.state.turn_rate += options.turn_rate_noise * nw;
    m.available = t + options.latency;
    out.push_back(m);
  }
  return out;
}

}  // namespace vigil::target
