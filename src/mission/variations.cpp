// A campaign's seed-derived variation of a scenario (mission::vary) and the checks of the
// scenario file's `variations:` section.
#include <algorithm>
#include <cmath>

#include "vigil/bernstein/curve.hpp"
#include "vigil/core/random.hpp"
#include "vigil/mission/campaign.hpp"

namespace vigil::mission {

namespace {

constexpr auto num = &vigil::bernstein::detail::format_number;
constexpr double kPi = 3.141592653589793;
constexpr int kMaxUavs = 64;

/// Why `r` is not a range of values `lo_ok` accepts (at both ends), or empty.
std::optional<std::string> check_range(const std::optional<Range>& r, const std::string& key,
                                       bool (*lo_ok)(double), const char* allowed) {
  if (!r) return std::nullopt;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "literal" + std::string.
  std::string m("variations.");
  m += key;
  m += " = [";
  m += num(r->lo);
  m += ", ";
  m += num(r->hi);
  m += "]";
  if (!std::isfinite(r->lo) || !std::isfinite(r->hi) || !(r->lo <= r->hi))
    return m + " must be finite with lo <= hi";
  if (!lo_ok(r->lo) || !lo_ok(r->hi)) return m + " must lie in " + allowed;
  return std::nullopt;
}

/// A uniform draw from the range when it is given, else `keep`. Always consumes one number, so
/// that the draws of the other keys do not depend on which keys a file gives.
double draw(Rng& rng, const std::optional<Range>& r, double keep) {
  const double u = rng.uniform();
  return r ? r->lo + (r->hi - r->lo) * u : keep;
}

}  // namespace

bool Variations::empty() const {
  return *this == Variations{};
}

std::optional<std::string> Variations::validate() const {
  if (uavs) {
    const auto [lo, hi] = *uavs;
    if (!(lo >= 2 && hi <= kMaxUavs && lo <= hi))
      return "variations.uavs = [" + std::to_string(lo) + ", " + std::to_string(hi) +
             "] must be integers with 2 <= lo <= hi <= " + std::to_string(kMaxUavs);
  }
  if (!std::isfinite(start_jitter) || !(start_jitter >= 0.0))
    return "variations.start_jitter = " + num(start_jitter) + " m must be finite and >= 0";
  if (!(heading_jitter >= 0.0 && heading_jitter <= kPi))
    return "variations.heading_jitter = " + num(heading_jitter) + " rad must lie in [0, pi]";
  using Ok = bool (*)(double);
  const Ok positive = [](double v) { return v > 0.0; };
  const Ok nonnegative = [](double v) { return v >= 0.0; };
  const Ok probability = [](double v) { return v >= 0.0 && v <= 1.0; };
  const Ok any = [](double) { return true; };
  struct Key {
    const std::optional<Range>* range;
    const char* key;
    Ok ok;
    const char* allowed;
  };
  const Key keys[] = {
      {&speed_min, "limits.speed_min", positive, "(0, inf)"},
      {&speed_max, "limits.speed_max", positive, "(0, inf)"},
      {&turn_rate_max, "limits.turn_rate_max", positive, "(0, inf)"},
      {&separation_min, "limits.separation_min", nonnegative, "[0, inf)"},
      {&window, "monitoring.window", positive, "(0, inf)"},
      {&target_speed, "target.speed", nonnegative, "[0, inf)"},
      {&target_heading, "target.heading", any, "(-inf, inf)"},
      {&random_mean_interval, "random_target.mean_interval", positive, "(0, inf)"},
      {&random_speed_max, "random_target.speed_max", nonnegative, "[0, inf)"},
      {&random_turn_rate_max, "random_target.turn_rate_max", nonnegative, "[0, inf)"},
      {&random_stop_probability, "random_target.stop_probability", probability, "[0, 1]"},
      {&position_noise, "measurement.position_noise", nonnegative, "[0, inf)"},
      {&heading_noise, "measurement.heading_noise", nonnegative, "[0, inf)"},
      {&speed_noise, "measurement.speed_noise", nonnegative, "[0, inf)"},
      {&turn_rate_noise, "measurement.turn_rate_noise", nonnegative, "[0, inf)"},
      {&latency, "measurement.latency", nonnegative, "[0, inf)"}};
  for (const Key& k : keys)
    if (auto why = check_range(*k.range, k.key, k.ok, k.allowed)) return why;
  if (!(random_probability >= 0.0 && random_probability <= 1.0))
    return "variations.random_target.probability = " + num(random_probability) +
           " must lie in [0, 1]";
  return std::nullopt;
}

Scenario vary(const Scenario& base, std::uint64_t seed) {
  Scenario s = base;
  s.seed = seed;
  s.variations = Variations{};
  const Variations& v = base.variations;
  if (v.empty()) return s;
  // The order of the draws is fixed (docs/scenario.md); every key consumes its numbers whether
  // or not the file gives it.
  Rng rng(seed, streams::kVariations);
  const double u_count = rng.uniform();
  if (v.uavs) {
    const int lo = (*v.uavs)[0], hi = (*v.uavs)[1];
    const int n = std::min(hi, lo + static_cast<int>(u_count * (hi - lo + 1)));
    const std::vector<UavInitial> listed = base.uavs;
    s.uavs.resize(static_cast<size_t>(n));
    const size_t k = listed.size();
    for (size_t i = k; i < s.uavs.size(); ++i) {
      // Continue the line of the last two listed UAVs.
      UavInitial u = listed[k - 1];
      u.position +=
          static_cast<double>(i - k + 1) * (listed[k - 1].position - listed[k - 2].position);
      s.uavs[i] = u;
    }
  }
  for (int i = 0; i < kMaxUavs; ++i) {
    const double r = v.start_jitter * std::sqrt(rng.uniform());
    const double a = 2.0 * kPi * rng.uniform();
    const double h = v.heading_jitter * (2.0 * rng.uniform() - 1.0);
    if (static_cast<size_t>(i) >= s.uavs.size()) continue;
    s.uavs[static_cast<size_t>(i)].position += r * Eigen::Vector2d(std::cos(a), std::sin(a));
    s.uavs[static_cast<size_t>(i)].heading += h;
  }
  s.limits.speed_min = draw(rng, v.speed_min, s.limits.speed_min);
  s.limits.speed_max = draw(rng, v.speed_max, s.limits.speed_max);
  s.limits.turn_rate_max = draw(rng, v.turn_rate_max, s.limits.turn_rate_max);
  s.limits.separation_min = draw(rng, v.separation_min, s.limits.separation_min);
  s.monitoring.window = draw(rng, v.window, s.monitoring.window);
  s.target.initial.speed = draw(rng, v.target_speed, s.target.initial.speed);
  s.target.initial.heading = draw(rng, v.target_heading, s.target.initial.heading);
  const bool random = rng.uniform() < v.random_probability;
  auto& rt = s.target.random;
  const double mean_interval = draw(rng, v.random_mean_interval, rt.mean_interval);
  const double speed_max = draw(rng, v.random_speed_max, rt.speed_max);
  const double turn_rate_max = draw(rng, v.random_turn_rate_max, rt.turn_rate_max);
  const double stop_probability = draw(rng, v.random_stop_probability, rt.stop_probability);
  if (random) {
    rt.enabled = true;
    rt.mean_interval = mean_interval;
    rt.speed_max = speed_max;
    rt.speed_min = std::min(rt.speed_min, rt.speed_max);
    rt.turn_rate_max = turn_rate_max;
    rt.stop_probability = stop_probability;
  }
  auto& me = s.measurement;
  me.position_noise = draw(rng, v.position_noise, me.position_noise);
  me.heading_noise = draw(rng, v.heading_noise, me.heading_noise);
  me.speed_noise = draw(rng, v.speed_noise, me.speed_noise);
  me.turn_rate_noise = draw(rng, v.turn_rate_noise, me.turn_rate_noise);
  me.latency = draw(rng, v.latency, me.latency);
  return s;
}

}  // namespace vigil::mission
