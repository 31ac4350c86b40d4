#include "vigil/problems/certificate.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "vigil/bernstein/distance.hpp"
#include "vigil/bernstein/rational.hpp"

namespace vigil::problems {

namespace bz = vigil::bernstein;
using bz::Verdict;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Verdict of "quantity ≥ limit" from a certified interval [lower, upper] of its minimum.
Verdict at_least(double lower, double upper, double limit) {
  if (lower >= limit) return Verdict::kSatisfied;
  if (upper < limit) return Verdict::kViolated;
  return Verdict::kUndecided;
}

Check minimum_check(ConstraintKind kind, int other, const bz::Extremum& m, double limit2,
                    double limit) {
  // m: certified minimum of a squared quantity; the check is on its square root.
  Check c;
  c.kind = kind;
  c.other = other;
  c.limit = limit;
  if (!m.bounded()) {
    c.verdict = Verdict::kUndecided;
    c.worst = 0.0;
    c.margin = -kInf;
    c.note = m.message;
    return c;
  }
  c.verdict = at_least(m.lower, m.upper, limit2);
  c.worst = std::sqrt(std::max(m.lower, 0.0));
  c.margin = c.worst - limit;
  c.time = m.time;
  return c;
}

Check distance_check(ConstraintKind kind, int other, const bz::Distance& d, double limit) {
  Check c;
  c.kind = kind;
  c.other = other;
  c.limit = limit;
  if (!d.bounded()) {
    c.verdict = Verdict::kUndecided;
    c.margin = -kInf;
    c.note = d.message;
    return c;
  }
  c.verdict = at_least(d.lower, d.upper, limit);
  c.worst = d.lower;
  c.margin = d.lower - limit;
  c.time = d.time_a;
  return c;
}

/// max |N/W| on the interval, certified, with W > 0 required.
Check ratio_abs_max(ConstraintKind kind, const bz::Curve1d& num, const bz::Curve1d& den,
                    double limit, bool angle) {
  Check c;
  c.kind = kind;
  c.limit = limit;
  const auto r = bz::RationalCurve1d::ratio(num, den);
  const bz::Extremum hi = bz::maximum(r), lo = bz::minimum(r);
  if (!hi.bounded() || !lo.bounded()) {
    c.verdict = Verdict::kUndecided;
    c.margin = -kInf;
    c.note = hi.bounded() ? lo.message : hi.message;
    return c;
  }
  const bool hi_worse = hi.upper >= -lo.lower;
  const double bound = hi_worse ? hi.upper : -lo.lower;    // certified ≥ max |r|
  const double reached = hi_worse ? hi.value : -lo.value;  // attained
  const double lim = angle ? std::tan(limit) : limit;
  c.worst = angle ? std::atan(bound) : bound;
  c.margin = limit - c.worst;
  c.time = hi_worse ? hi.time : lo.time;
  c.verdict = bound <= lim ? Verdict::kSatisfied
                           : (reached > lim ? Verdict::kViolated : Verdict::kUndecided);
  return c;
}

}  // namespace

const Check* Certificate::tightest() const {
  const Check* best = nullptr;
  for (const auto& c : checks)
    if (!best || c.margin < best->margin) best = &c;
  return best;
}

std::string Certificate::failures() const {
  std::ostringstream os;
  os.precision(6);
  for (const auto& c : checks) {
    if (c.verdict == Verdict::kSatisfied) continue;
    os << to_string(c.kind);
    if (c.other >= 0) os << "[" << c.other << "]";
    os << " " << bz::to_string(c.verdict) << ": worst " << c.worst << " vs limit " << c.limit
       << " at t=" << c.time << " s";
    if (!c.note.empty()) os << " (" << c.note << ")";
    os << "\n";
  }
  return os.str();
}

Certificate certify(const Curve2d& p, const CertificateSpec& spec) {
  const auto start = std::chrono::steady_clock::now();
  Certificate cert;
  const bz::BoundOptions bo{.tolerance = spec.tolerance};
  const bz::DistanceOptions dopt{.tolerance = std::max(spec.tolerance, 1e-9)};

  // Speed (Eq. 20): certified extrema of ‖ṗ‖².
  const Curve2d v = p.derivative();
  const bz::Curve1d s = bz::squared_norm(v);
  const bz::Extremum smin = bz::minimum(s, bo), smax = bz::maximum(s, bo);
  const Limits& L = spec.limits;
  cert.checks.push_back(
      minimum_check(ConstraintKind::kSpeedMin, -1, smin, L.speed_min * L.speed_min, L.speed_min));
  {
    Check c;
    c.kind = ConstraintKind::kSpeedMax;
    c.limit = L.speed_max;
    if (smax.bounded()) {
      c.worst = std::sqrt(std::max(smax.upper, 0.0));
      c.margin = L.speed_max - c.worst;
      c.time = smax.time;
      const double lim2 = L.speed_max * L.speed_max;
      c.verdict = smax.upper <= lim2
                      ? Verdict::kSatisfied
                      : (smax.lower > lim2 ? Verdict::kViolated : Verdict::kUndecided);
    } else {
      c.margin = -kInf;
      c.note = smax.message;
    }
    cert.checks.push_back(c);
  }

  // Turn rate (Eq. 21): ω = (ṗ × p̈)/‖ṗ‖², a rational polynomial (Eq. 16, Property A.5).
  {
    const Curve2d a = v.derivative();
    const bz::Curve1d x = *bz::cross(v, a);
    cert.checks.push_back(ratio_abs_max(ConstraintKind::kTurnRate, x, s, L.turn_rate_max, false));
  }

  // No-fly zone (Eq. 23) and separation (Eq. 22): certified temporal minimum distances.
  if (spec.target && spec.no_fly_radius > 0.0) {
    cert.checks.push_back(distance_check(ConstraintKind::kNoFly, -1,
                                         bz::temporal_distance(p, *spec.target, dopt),
                                         spec.no_fly_radius));
  }
  for (size_t i = 0; i < spec.others.size(); ++i) {
    const Curve2d& q = spec.others[i].trajectory;
    if (!(std::max(p.t0(), q.t0()) < std::min(p.tf(), q.tf()))) continue;  // no common instant
    cert.checks.push_back(distance_check(ConstraintKind::kSeparation, static_cast<int>(i),
                                         bz::temporal_distance(p, q, dopt), L.separation_min));
  }

  // Camera: angle between ṗ and d = E − p at most β, i.e. d·ṗ > 0 and |d × ṗ|/(d·ṗ) ≤ tan β.
  if (spec.camera_half_angle && spec.target) {
    const auto d = bz::difference(*spec.target, p);
    if (!d || d->t0() > p.t0() || d->tf() < p.tf()) {
      Check c;
      c.kind = ConstraintKind::kCamera;
      c.limit = *spec.camera_half_angle;
      c.margin = -kInf;
      c.note = "target prediction does not cover the piece";
      cert.checks.push_back(c);
    } else {
      const Curve2d vv = v.restrict(d->t0(), d->tf());
      const bz::Curve1d dot = *bz::dot(*d, vv);
      const bz::Curve1d cr = *bz::cross(*d, vv);
      Check c = ratio_abs_max(ConstraintKind::kCamera, cr, dot, *spec.camera_half_angle, true);
      if (c.verdict == Verdict::kUndecided && !c.note.empty()) {
        // The denominator d·ṗ is not certified positive: is the target behind the UAV somewhere?
        const bz::Extremum dm = bz::minimum(dot, bo);
        if (dm.bounded() && dm.upper <= 0.0) {
          c.verdict = Verdict::kViolated;
          c.worst = std::acos(-1.0) / 2.0;
          c.time = dm.time;
          c.note = "the target is abeam or behind (d·ṗ ≤ 0)";
        }
      }
      cert.checks.push_back(c);
    }
  }

  cert.holds = true;
  for (const auto& c : cert.checks) cert.holds = cert.holds && c.verdict == Verdict::kSatisfied;
  cert.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cert;
}

}  // namespace vigil::problems
