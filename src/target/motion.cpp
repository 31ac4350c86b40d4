// The true target motion (target.hpp): options validation, event resolution, closed-form
// propagation and certified polynomial pieces.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "detail.hpp"
#include "vigil/target/target.hpp"

namespace vigil::target {

namespace {

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

/// Largest turn of one arc piece of polynomial_pieces(), rad.
constexpr double kMaxPieceTurn = 0.5;
/// Largest degree of one arc piece before it is split further.
constexpr int kMaxPieceDegree = 16;
/// Halvings of an arc piece beyond which the bound is reported as it is. A 0.5 rad piece at
/// degree 16 already has a bound of ~5e-30·v·h, far below double precision, so halving only
/// happens for tolerances no computation can meet; the cap keeps the piece count sane.
constexpr int kMaxSplitDepth = 4;
/// Guards against run-away loops from extreme (valid but absurd) inputs.
constexpr long kMaxManoeuvres = 1'000'000;
constexpr double kMaxArcPieces = 1e7;

const double kSqrt2 = std::sqrt(2.0);

std::string point(const Eigen::Vector2d& p) {
  return bernstein::detail::format_point(p.x(), p.y());
}

/// The state after propagating `s` in closed form to time t (any t, also before s.time).
TargetState propagate(const TargetState& s, double t) {
  TargetState out = s;
  const double tau = t - s.time;
  out.time = t;
  out.position = s.position + detail::arc_displacement(s.speed, s.heading, s.turn_rate, tau);
  out.heading = s.heading + s.turn_rate * tau;
  return out;
}

/// Appends the certified pieces of one arc [state.time, r] (speed and turn rate non-zero).
void append_arc(const TargetState& start, double r, double tolerance, int depth,
                std::vector<TargetMotion::Piece>& out) {
  const double l = start.time;
  const double h = r - l;
  const double v = start.speed, w = start.turn_rate;
  const auto analytic = [&](int d) { return kSqrt2 * detail::chebyshev_bound(v, w, h, d); };
  int d = 1;
  while (d < kMaxPieceDegree && analytic(d) > tolerance) ++d;
  if (analytic(d) > tolerance && depth < kMaxSplitDepth) {
    const double mid = l + 0.5 * h;
    append_arc(start, mid, tolerance, depth + 1, out);
    append_arc(propagate(start, mid), r, tolerance, depth + 1, out);
    return;
  }
  // Interpolate the displacement from the piece's start (small numbers: better rounding).
  const auto displacement = [&](double s) {
    return detail::arc_displacement(v, start.heading, w, s * h);
  };
  const detail::CertifiedFit fit =
      detail::certified_fit(displacement, analytic, d, kMaxPieceDegree, tolerance);
  Curve2d::ControlPoints cp = fit.control_points.colwise() + start.position;
  const double bound = fit.bound + detail::translation_rounding(cp);
  out.push_back({Curve2d(std::move(cp), l, r), bound});
}

/// Appends the pieces of [lo, hi] within the segment that starts at `start`.
void append_segment(const TargetState& start, double lo, double hi, double tolerance,
                    std::vector<TargetMotion::Piece>& out) {
  if (start.speed == 0.0 || start.turn_rate == 0.0) {
    // A straight segment (or a standing target) is exactly a degree-1 polynomial.
    Curve2d::ControlPoints cp(2, 2);
    cp.col(0) = propagate(start, lo).position;
    cp.col(1) = propagate(start, hi).position;
    out.push_back({Curve2d(std::move(cp), lo, hi), 0.0});
    return;
  }
  const double turn = std::abs(start.turn_rate) * (hi - lo);
  const double count = std::ceil(turn / kMaxPieceTurn);
  if (!(count <= kMaxArcPieces)) {
    throw std::invalid_argument("TargetMotion::polynomial_pieces: the arc from t = " + num(lo) +
                                " s to " + num(hi) + " s turns by " + num(turn) +
                                " rad, more than " + num(kMaxArcPieces * kMaxPieceTurn) +
                                " rad can be represented");
  }
  const int n = std::max(1, static_cast<int>(count));
  for (int j = 0; j < n; ++j) {
    const double l = lo + (hi - lo) * j / n;
    const double r = j + 1 == n ? hi : lo + (hi - lo) * (j + 1) / n;
    append_arc(propagate(start, l), r, tolerance, 0, out);
  }
}

}  // namespace

std::optional<std::string> RandomManoeuvres::validate(const std::string& prefix) const {
  if (!std::isfinite(mean_interval) || !(mean_interval > 0.0))
    return prefix + "mean_interval = " + num(mean_interval) + " s must be finite and > 0";
  if (!std::isfinite(speed_min) || !(speed_min >= 0.0))
    return prefix + "speed_min = " + num(speed_min) + " m/s must be finite and >= 0";
  if (!std::isfinite(speed_max) || !(speed_max >= speed_min))
    return prefix + "speed_max = " + num(speed_max) +
           " m/s must be finite and >= speed_min = " + num(speed_min) + " m/s";
  if (!std::isfinite(turn_rate_max) || !(turn_rate_max >= 0.0))
    return prefix + "turn_rate_max = " + num(turn_rate_max) + " rad/s must be finite and >= 0";
  if (!(stop_probability >= 0.0 && stop_probability <= 1.0))
    return prefix + "stop_probability = " + num(stop_probability) + " must lie in [0, 1]";
  if (!std::isfinite(start) || !(start >= 0.0))
    return prefix + "start = " + num(start) + " s must be finite and >= 0";
  return std::nullopt;
}

std::optional<std::string> MotionOptions::validate(const std::string& prefix) const {
  const std::string in = prefix + "initial.";
  if (initial.time != 0.0) return in + "time = " + num(initial.time) + " s must be 0";
  if (!initial.position.allFinite())
    return in + "position = " + point(initial.position) + " m must be finite";
  if (!std::isfinite(initial.heading))
    return in + "heading = " + num(initial.heading) + " rad must be finite";
  if (!std::isfinite(initial.speed) || !(initial.speed >= 0.0))
    return in + "speed = " + num(initial.speed) + " m/s must be finite and >= 0";
  if (!std::isfinite(initial.turn_rate))
    return in + "turn_rate = " + num(initial.turn_rate) + " rad/s must be finite";
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const Command& c = commands[i];
    const std::string p = prefix + "commands[" + std::to_string(i) + "].";
    if (!std::isfinite(c.time) || !(c.time >= 0.0))
      return p + "t = " + num(c.time) + " s must be finite and >= 0";
    if (c.speed && (!std::isfinite(*c.speed) || !(*c.speed >= 0.0)))
      return p + "speed = " + num(*c.speed) + " m/s must be finite and >= 0";
    if (c.turn_rate && !std::isfinite(*c.turn_rate))
      return p + "turn_rate = " + num(*c.turn_rate) + " rad/s must be finite";
    if (c.heading && !std::isfinite(*c.heading))
      return p + "heading = " + num(*c.heading) + " rad must be finite";
    if (c.jump && !c.jump->allFinite()) return p + "jump = " + point(*c.jump) + " m must be finite";
  }
  return random.validate(prefix + "random.");
}

TargetMotion::TargetMotion(const MotionOptions& options, double duration, std::uint64_t seed) {
  if (auto why = options.validate()) throw std::invalid_argument(*why);
  if (!std::isfinite(duration) || !(duration >= 0.0)) {
    throw std::invalid_argument("TargetMotion: duration = " + num(duration) +
                                " s must be finite and >= 0");
  }
  duration_ = duration;

  std::vector<Command> events = options.commands;
  const auto earlier = [](const Command& x, const Command& y) { return x.time < y.time; };
  std::stable_sort(events.begin(), events.end(), earlier);

  if (options.random.enabled) {
    const RandomManoeuvres& r = options.random;
    Rng rng(seed, streams::kTargetManoeuvres);
    std::vector<Command> drawn;
    double t = r.start;
    for (long count = 0;; ++count) {
      if (count >= kMaxManoeuvres) {
        throw std::invalid_argument(
            "TargetMotion: target.random.mean_interval = " + num(r.mean_interval) +
            " s gives more than " + std::to_string(kMaxManoeuvres) +
            " random manoeuvres over duration = " + num(duration) + " s");
      }
      // Always four draws per manoeuvre, in this order: interval, stop, speed, turn rate.
      t += rng.exponential(r.mean_interval);
      if (!(t < duration)) break;
      const double stop = rng.uniform();
      const double speed = rng.uniform(r.speed_min, r.speed_max);
      const double turn_rate = rng.uniform(-r.turn_rate_max, r.turn_rate_max);
      Command c;
      c.time = t;
      c.speed = stop < r.stop_probability ? 0.0 : speed;
      c.turn_rate = turn_rate;
      drawn.push_back(c);
    }
    // std::merge is stable: at equal times the explicit commands come first.
    std::vector<Command> merged;
    merged.reserve(events.size() + drawn.size());
    std::merge(events.begin(), events.end(), drawn.begin(), drawn.end(), std::back_inserter(merged),
               earlier);
    events = std::move(merged);
  }

  TargetState current = options.initial;
  for (const Command& e : events) {
    if (e.time > duration) break;  // sorted: the rest are beyond the horizon too
    if (e.time > current.time) {
      segments_.push_back({current, e.time});
      current = propagate(current, e.time);
    }
    if (e.jump) current.position += *e.jump;
    if (e.speed) current.speed = *e.speed;
    if (e.turn_rate) current.turn_rate = *e.turn_rate;
    if (e.heading) current.heading = *e.heading;
  }
  // The last segment ends at `duration` (zero length when an event falls exactly on it, so that
  // at(duration) sees that event); at() extends it beyond.
  segments_.push_back({current, duration});
}

TargetState TargetMotion::at(double t) const {
  if (!std::isfinite(t) || !(t >= 0.0))
    throw std::invalid_argument("TargetMotion::at: t = " + num(t) + " s must be finite and >= 0");
  // The last segment starting at or before t (the first starts at 0).
  const auto after = std::upper_bound(segments_.begin(), segments_.end(), t,
                                      [](double x, const Segment& s) { return x < s.start.time; });
  return propagate(std::prev(after)->start, t);
}

std::vector<TargetMotion::Piece> TargetMotion::polynomial_pieces(double a, double b,
                                                                 double tolerance) const {
  if (!std::isfinite(a) || !std::isfinite(b) || !(a >= 0.0) || !(b > a)) {
    throw std::invalid_argument("TargetMotion::polynomial_pieces: interval [" + num(a) + ", " +
                                num(b) + "] s must be finite with 0 <= a < b");
  }
  if (!std::isfinite(tolerance) || !(tolerance > 0.0)) {
    throw std::invalid_argument("TargetMotion::polynomial_pieces: tolerance = " + num(tolerance) +
                                " m must be finite and > 0");
  }
  std::vector<Piece> out;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const bool last = i + 1 == segments_.size();
    const double lo = std::max(a, s.start.time);
    const double hi = last ? b : std::min(b, s.end_time);  // beyond duration: as at() does
    if (hi > lo) append_segment(s.start, lo, hi, tolerance, out);
  }
  return out;
}

}  // namespace vigil::target
