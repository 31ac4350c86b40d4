#include "vigil/problems/dubins.hpp"

#include <cmath>
#include <limits>

namespace vigil::problems {

namespace {

constexpr double kTwoPi = 6.283185307179586;

double mod2pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

/// Advances (x, y, ψ) by arc length s along a segment of the given kind and radius.
Eigen::Vector3d advance(const Eigen::Vector3d& q, int kind, double s, double r) {
  if (kind == 0) return {q.x() + s * std::cos(q.z()), q.y() + s * std::sin(q.z()), q.z()};
  const double dpsi = kind * s / r;
  // Centre of the turning circle on the side of the turn.
  const double cx = q.x() - kind * r * std::sin(q.z()), cy = q.y() + kind * r * std::cos(q.z());
  const double psi = q.z() + dpsi;
  return {cx + kind * r * std::sin(psi), cy - kind * r * std::cos(psi), psi};
}

}  // namespace

Eigen::Vector3d DubinsPath::at(double s) const {
  s = std::clamp(s, 0.0, length());
  Eigen::Vector3d q(start.x(), start.y(), start_heading);
  for (int i = 0; i < 3; ++i) {
    const double step = std::min(s, lengths[i]);
    q = advance(q, kinds[i], step, radius);
    s -= step;
    if (s <= 0.0) break;
  }
  return q;
}

std::optional<DubinsPath> shortest_dubins(const Eigen::Vector2d& p0, double psi0,
                                          const Eigen::Vector2d& p1, double psi1, double radius) {
  if (!p0.allFinite() || !p1.allFinite() || !std::isfinite(psi0) || !std::isfinite(psi1) ||
      !(radius > 0.0) || !std::isfinite(radius))
    return std::nullopt;
  const Eigen::Vector2d delta = (p1 - p0) / radius;
  const double d = delta.norm();
  const double th = d > 0.0 ? std::atan2(delta.y(), delta.x()) : 0.0;
  const double a = mod2pi(psi0 - th), b = mod2pi(psi1 - th);
  const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b),
               cab = std::cos(a - b);

  struct Word {
    std::array<int, 3> kinds;
    double t, p, q;
    bool ok;
  };
  std::array<Word, 6> words{};
  {  // LSL
    const double p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb);
    const double tmp = std::atan2(cb - ca, d + sa - sb);
    words[0] = {
        {1, 0, 1}, mod2pi(-a + tmp), std::sqrt(std::max(p2, 0.0)), mod2pi(b - tmp), p2 >= 0};
  }
  {  // RSR
    const double p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa);
    const double tmp = std::atan2(ca - cb, d - sa + sb);
    words[1] = {
        {-1, 0, -1}, mod2pi(a - tmp), std::sqrt(std::max(p2, 0.0)), mod2pi(-b + tmp), p2 >= 0};
  }
  {  // LSR
    const double p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb);
    const double p = std::sqrt(std::max(p2, 0.0));
    const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    words[2] = {{1, 0, -1}, mod2pi(-a + tmp), p, mod2pi(-b + tmp), p2 >= 0};
  }
  {  // RSL
    const double p2 = d * d - 2 + 2 * cab - 2 * d * (sa + sb);
    const double p = std::sqrt(std::max(p2, 0.0));
    const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    words[3] = {{-1, 0, 1}, mod2pi(a - tmp), p, mod2pi(b - tmp), p2 >= 0};
  }
  {  // RLR
    const double tmp = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8;
    const double p = mod2pi(kTwoPi - std::acos(std::clamp(tmp, -1.0, 1.0)));
    const double t = mod2pi(a - std::atan2(ca - cb, d - sa + sb) + p / 2);
    words[4] = {{-1, 1, -1}, t, p, mod2pi(a - b - t + p), std::abs(tmp) <= 1};
  }
  {  // LRL
    const double tmp = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8;
    const double p = mod2pi(kTwoPi - std::acos(std::clamp(tmp, -1.0, 1.0)));
    const double t = mod2pi(-a - std::atan2(ca - cb, d + sa - sb) + p / 2);
    words[5] = {{1, -1, 1}, t, p, mod2pi(b - a - t + p), std::abs(tmp) <= 1};
  }

  // Keep the shortest word whose end pose is verified by integrating it (guards the formulas).
  std::optional<DubinsPath> best;
  const double tol = 1e-6 * std::max(1.0, d) * radius;
  for (const Word& w : words) {
    if (!w.ok) continue;
    DubinsPath path;
    path.start = p0;
    path.start_heading = psi0;
    path.radius = radius;
    path.kinds = w.kinds;
    path.lengths = {w.t * radius, w.p * radius, w.q * radius};
    const Eigen::Vector3d end = path.at(path.length());
    const double heading_err = std::abs(std::remainder(end.z() - psi1, kTwoPi));
    if ((end.head<2>() - p1).norm() > tol || heading_err > 1e-6) continue;
    if (!best || path.length() < best->length()) best = path;
  }
  return best;
}

}  // namespace vigil::problems
