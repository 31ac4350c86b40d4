// The audit of a flown mission and its metrics. The certified quantities come from the same
// problems::certify that certifies each plan after its solve.
#include <algorithm>
#include <cmath>
#include <limits>

#include "metrics.hpp"
#include "vigil/bernstein/binomial.hpp"
#include "vigil/bernstein/distance.hpp"
#include "vigil/mission/mission.hpp"

namespace vigil::mission {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Hand-overs are continuous by construction (the next piece's first three control points come
/// from the state); these only absorb rounding. m, m/s, m/s².
constexpr double kPositionJump = 1e-6, kVelocityJump = 1e-6, kAccelerationJump = 1e-5;

constexpr auto num = &vigil::bernstein::detail::format_number;

/// A curve in the power basis of its normalised parameter, for sampling it many times: position
/// and velocity by Horner's rule in O(n) instead of de Casteljau's O(n²). The conversion loses
/// about 2ⁿ in relative accuracy (≈ 1e-12 m at degree 10 and 100 m), irrelevant to sampled
/// metrics; certified quantities never use it.
class PowerForm {
 public:
  explicit PowerForm(const Curve2d& c)
      : a_(2, c.degree() + 1), t0_(c.t0()), inv_duration_(1.0 / (c.tf() - c.t0())) {
    const int n = c.degree();
    const auto& cp = c.control_points();
    // a_k = C(n, k) Σ_{i ≤ k} (−1)^{k−i} C(k, i) c_i.
    for (int k = 0; k <= n; ++k) {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (int i = 0; i <= k; ++i)
        sum += ((k - i) % 2 == 0 ? 1.0 : -1.0) * bernstein::binomial(k, i) * cp.col(i);
      a_.col(k) = bernstein::binomial(n, k) * sum;
    }
  }
  void evaluate(double t, Eigen::Vector2d& position, Eigen::Vector2d& velocity) const {
    const double u = (t - t0_) * inv_duration_;
    const int n = static_cast<int>(a_.cols()) - 1;
    Eigen::Vector2d p = a_.col(n), v = Eigen::Vector2d::Zero();
    for (int k = n - 1; k >= 0; --k) {
      v = v * u + p;  // d/du of the partial Horner sum
      p = p * u + a_.col(k);
    }
    position = p;
    velocity = v * inv_duration_;
  }

 private:
  Eigen::Matrix2Xd a_;
  double t0_, inv_duration_;
};

/// The flown part of one piece.
struct Part {
  int uav = 0;
  int index = 0;
  double from = 0.0, to = 0.0;
  Curve2d curve;
};

std::vector<std::vector<Part>> flown_parts(const MissionResult& r) {
  std::vector<std::vector<Part>> parts(r.uavs.size());
  for (size_t i = 0; i < r.uavs.size(); ++i)
    for (size_t k = 0; k < r.uavs[i].size(); ++k) {
      const Piece& p = r.uavs[i][k];
      if (!(p.flown_to > p.flown_from)) continue;
      parts[i].push_back({static_cast<int>(i), static_cast<int>(k), p.flown_from, p.flown_to,
                          p.trajectory.restrict(p.flown_from, p.flown_to)});
    }
  return parts;
}

std::string where(const Part& p) {
  return "UAV " + std::to_string(p.uav + 1) + " piece " + std::to_string(p.index) + " [" +
         num(p.from) + ", " + num(p.to) + "] s";
}

}  // namespace

Audit audit(const MissionResult& r, const target::TargetMotion& motion) {
  Audit a;
  const Scenario& s = r.scenario;
  const auto parts = flown_parts(r);
  a.min_speed = kInf;
  a.max_speed = 0.0;
  a.max_turn_rate = 0.0;
  a.min_separation = kInf;
  a.min_target_distance = kInf;
  a.tiles = true;
  std::string failures;
  // Tiling and continuity of each UAV's flown parts.
  for (size_t i = 0; i < parts.size(); ++i) {
    const auto& u = parts[i];
    const bool tiles = !u.empty() && u.front().from == 0.0 && u.back().to == s.duration &&
                       std::adjacent_find(u.begin(), u.end(), [](const Part& x, const Part& y) {
                         return x.to != y.from;
                       }) == u.end();
    if (!tiles) {
      a.tiles = false;
      failures += "UAV " + std::to_string(i + 1) + ": the flown parts do not tile [0, " +
                  num(s.duration) + "] s\n";
    }
    for (size_t k = 1; k < u.size(); ++k) {
      const double t = u[k].from;
      const Curve2d& x = u[k - 1].curve;
      const Curve2d& y = u[k].curve;
      a.max_position_jump = std::max(a.max_position_jump, (x(t) - y(t)).norm());
      a.max_velocity_jump =
          std::max(a.max_velocity_jump, (x.derivative_at(t, 1) - y.derivative_at(t, 1)).norm());
      a.max_acceleration_jump =
          std::max(a.max_acceleration_jump, (x.derivative_at(t, 2) - y.derivative_at(t, 2)).norm());
    }
  }
  const bool continuous = a.max_position_jump <= kPositionJump &&
                          a.max_velocity_jump <= kVelocityJump &&
                          a.max_acceleration_jump <= kAccelerationJump;
  if (!continuous)
    failures += "hand-overs jump by up to " + num(a.max_position_jump) + " m, " +
                num(a.max_velocity_jump) + " m/s, " + num(a.max_acceleration_jump) + " m/s²\n";

  // Every flown part: limits, the no-fly zone of its own prediction, the camera cone of a
  // monitoring piece, and separation from every later-numbered UAV's overlapping parts (each pair
  // of UAVs once).
  bool certified = true;
  for (const auto& u : parts)
    for (const Part& part : u) {
      const Piece& p = r.uavs[static_cast<size_t>(part.uav)][static_cast<size_t>(part.index)];
      problems::CertificateSpec cs;
      cs.limits = s.limits;
      if (p.prediction.t0() <= part.from && p.prediction.tf() >= part.to) {
        cs.target = p.prediction.restrict(part.from, part.to);
        cs.no_fly_radius = s.monitoring.no_fly_radius > 0.0
                               ? s.monitoring.no_fly_radius + p.prediction_error
                               : 0.0;
        if (p.kind == PieceKind::kMonitoring) cs.camera_half_angle = s.camera_half_angle;
      } else if (s.monitoring.no_fly_radius > 0.0 || p.kind == PieceKind::kMonitoring) {
        certified = false;
        failures += where(part) + ": its prediction does not cover the flown part\n";
      }
      for (size_t j = static_cast<size_t>(part.uav) + 1; j < parts.size(); ++j)
        for (const Part& q : parts[j]) {
          const double lo = std::max(q.from, part.from), hi = std::min(q.to, part.to);
          if (lo < hi) cs.others.push_back({q.uav, q.curve.restrict(lo, hi)});
        }
      PieceAudit pa;
      pa.uav = part.uav;
      pa.index = part.index;
      pa.certificate = problems::certify(part.curve, cs);
      for (const problems::Check& c : pa.certificate.checks) {
        switch (c.kind) {
          case problems::ConstraintKind::kSpeedMin:
            a.min_speed = std::min(a.min_speed, c.worst);
            break;
          case problems::ConstraintKind::kSpeedMax:
            a.max_speed = std::max(a.max_speed, c.worst);
            break;
          case problems::ConstraintKind::kTurnRate:
            a.max_turn_rate = std::max(a.max_turn_rate, c.worst);
            break;
          case problems::ConstraintKind::kSeparation:
            a.min_separation = std::min(a.min_separation, c.worst);
            break;
          default:
            break;
        }
      }
      if (!pa.certificate.holds) {
        certified = false;
        std::string why = pa.certificate.failures();
        while (!why.empty() && why.back() == '\n') why.pop_back();
        failures += where(part) + " (" + to_string(p.kind) + ", " + planner::to_string(p.status) +
                    "): " + why + "\n";
      }
      // Certified distance to the true target: to each polynomial stand-in of the truth, minus
      // the stand-in's certified error.
      for (const target::TargetMotion::Piece& tp : motion.polynomial_pieces(part.from, part.to)) {
        const bernstein::Distance d = bernstein::temporal_distance(part.curve, tp.curve);
        if (d.bounded())
          a.min_target_distance = std::min(a.min_target_distance, d.lower - tp.error_bound);
      }
      a.pieces.push_back(std::move(pa));
    }
  a.holds = certified && a.tiles && continuous;
  a.failures = std::move(failures);
  return a;
}

Metrics compute_metrics(const MissionResult& r, const target::TargetMotion& motion) {
  Metrics m;
  const Scenario& s = r.scenario;
  const double t1 = s.monitoring.first_start, T = s.duration;
  const Audit a = audit(r, motion);
  m.all_certified = a.holds;
  m.violations = static_cast<int>(std::count_if(
      a.pieces.begin(), a.pieces.end(), [](const PieceAudit& p) { return !p.certificate.holds; }));
  m.min_speed = a.min_speed;
  m.max_speed = a.max_speed;
  m.max_turn_rate = a.max_turn_rate;
  m.min_separation = a.min_separation;
  m.min_target_distance = a.min_target_distance;

  // Coverage: the union of the flown monitoring parts within [t1, T].
  std::vector<std::pair<double, double>> windows;
  for (const auto& u : r.uavs)
    for (const Piece& p : u)
      if (p.kind == PieceKind::kMonitoring) {
        const double lo = std::max(p.flown_from, t1), hi = std::min(p.flown_to, T);
        if (lo < hi) windows.emplace_back(lo, hi);
      }
  std::sort(windows.begin(), windows.end());
  double covered = 0.0, reach = t1;
  for (const auto& [lo, hi] : windows) {
    if (hi > reach) covered += hi - std::max(lo, reach);
    reach = std::max(reach, hi);
  }
  m.coverage = T > t1 ? covered / (T - t1) : 0.0;

  // View fraction and line-of-sight error: sampled at the midpoints of N equal steps.
  const int n = std::max(1, static_cast<int>(std::ceil((T - t1) / s.metrics_sample_period)));
  const double dt = (T - t1) / n;
  // The smallest angle over the monitoring UAVs at each sample (∞: nobody monitors), filled
  // piece by piece so that each piece's velocity curve is formed once.
  std::vector<double> best(static_cast<size_t>(n), kInf);
  for (const auto& u : r.uavs)
    for (const Piece& p : u) {
      if (p.kind != PieceKind::kMonitoring || !(p.flown_to > p.flown_from)) continue;
      const int k0 = std::max(0, static_cast<int>(std::ceil((p.flown_from - t1) / dt - 0.5)));
      const int k1 = std::min(n, static_cast<int>(std::ceil((p.flown_to - t1) / dt - 0.5)));
      const PowerForm f(p.trajectory);
      for (int k = k0; k < k1; ++k) {
        const double t = t1 + (k + 0.5) * dt;  // in [flown_from, flown_to)
        Eigen::Vector2d position, w;
        f.evaluate(t, position, w);
        const Eigen::Vector2d d = motion.at(t).position - position;
        const double angle = std::atan2(std::abs(w.x() * d.y() - w.y() * d.x()), w.dot(d));
        best[static_cast<size_t>(k)] = std::min(best[static_cast<size_t>(k)], angle);
      }
    }
  std::vector<double> errors;
  errors.reserve(static_cast<size_t>(n));
  int in_view = 0;
  for (double b : best) {
    if (!(b < kInf)) continue;
    errors.push_back(b);
    if (b <= s.camera_half_angle) ++in_view;
  }
  m.view_fraction = static_cast<double>(in_view) / n;
  if (!errors.empty()) {
    double sum = 0.0, sq = 0.0;
    for (double e : errors) {
      sum += e;
      sq += e * e;
    }
    m.los_error_mean = sum / errors.size();
    m.los_error_rms = std::sqrt(sq / errors.size());
    m.los_error_max = *std::max_element(errors.begin(), errors.end());
    auto k95 = errors.begin() + static_cast<long>(0.95 * (errors.size() - 1));
    std::nth_element(errors.begin(), k95, errors.end());
    m.los_error_p95 = *k95;
  }

  // Solver runs.
  m.solves = static_cast<int>(r.solves.size());
  if (!r.solves.empty()) {
    std::vector<double> w;
    w.reserve(r.solves.size());
    for (const SolveEntry& e : r.solves) w.push_back(e.wall_time);
    std::sort(w.begin(), w.end());
    const auto q = [&](double f) { return w[static_cast<size_t>(f * (w.size() - 1) + 0.5)]; };
    m.solve_time = {w.front(), q(0.5), q(0.9), w.back()};
  }
  return m;
}

}  // namespace vigil::mission
