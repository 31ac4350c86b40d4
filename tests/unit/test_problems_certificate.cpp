// The post-solve certificate (problems/certificate.hpp) against dense sampling: it is never
// "satisfied" where sampling shows a violation, its worst values bound the sampled ones, and its
// witnesses are real.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vigil/problems/certificate.hpp"

namespace vp = vigil::problems;
namespace vb = vigil::bernstein;
using vb::Verdict;

namespace {

constexpr int kCurves = 600;
constexpr int kSamples = 10000;
constexpr double kSlack = 1e-9;  // units of the checked quantity: rounding of the sampled values

vb::Curve2d random_curve(std::mt19937_64& rng, double t0, double tf, double spread) {
  std::uniform_int_distribution<int> deg(2, 11);
  std::uniform_real_distribution<double> u(-spread, spread);
  const int n = deg(rng);
  vb::Curve2d::ControlPoints c(2, n + 1);
  for (int k = 0; k <= n; ++k) c.col(k) = Eigen::Vector2d(u(rng) + 6.0 * k, u(rng));
  return vb::Curve2d(c, t0, tf);
}

struct Sampled {
  double vmin = 1e300, vmax = 0, wmax = 0, dmin_other = 1e300, dmin_target = 1e300, los_max = 0;
};

Sampled sample(const vb::Curve2d& p, const vb::Curve2d& other, const vb::Curve2d& target) {
  Sampled s;
  for (int i = 0; i <= kSamples; ++i) {
    const double t = p.t0() + p.duration() * i / kSamples;
    const Eigen::Vector2d v = p.derivative_at(t, 1), a = p.derivative_at(t, 2);
    s.vmin = std::min(s.vmin, v.norm());
    s.vmax = std::max(s.vmax, v.norm());
    s.wmax = std::max(s.wmax, std::abs(v.x() * a.y() - v.y() * a.x()) / v.squaredNorm());
    if (t >= other.t0() && t <= other.tf())
      s.dmin_other = std::min(s.dmin_other, (p(t) - other(t)).norm());
    const Eigen::Vector2d d = target(t) - p(t);
    s.dmin_target = std::min(s.dmin_target, d.norm());
    s.los_max = std::max(s.los_max, std::atan2(std::abs(d.x() * v.y() - d.y() * v.x()), d.dot(v)));
  }
  return s;
}

}  // namespace

TEST(ProblemsCertificate, SoundAgainstDenseSampling) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> lim(0.0, 1.0);
  int satisfied = 0, violated = 0;
  for (int i = 0; i < kCurves; ++i) {
    const vb::Curve2d p = random_curve(rng, 10.0, 20.0, 8.0);
    const vb::Curve2d other = random_curve(rng, 12.0, 25.0, 8.0);
    vb::Curve2d::ControlPoints tc(2, 2);
    tc << 80.0, 90.0, 2.0, -3.0;
    const vb::Curve2d target(tc, 0.0, 30.0);
    const Sampled s = sample(p, other, target);
    vp::CertificateSpec spec;
    // Limits near the sampled values so that every verdict occurs.
    spec.limits.speed_min = std::max(0.05, s.vmin * (0.9 + 0.2 * lim(rng)));
    spec.limits.speed_max = std::max(spec.limits.speed_min + 0.1, s.vmax * (0.9 + 0.2 * lim(rng)));
    spec.limits.turn_rate_max = std::max(1e-3, s.wmax * (0.9 + 0.2 * lim(rng)));
    spec.limits.separation_min = s.dmin_other * (0.9 + 0.2 * lim(rng));
    spec.target = target;
    spec.no_fly_radius = s.dmin_target * (0.9 + 0.2 * lim(rng));
    spec.camera_half_angle = std::min(1.5, s.los_max * (0.9 + 0.2 * lim(rng)));
    spec.others.push_back({1, other});
    const vp::Certificate cert = vp::certify(p, spec);
    bool all = true;
    for (const auto& c : cert.checks) {
      all = all && c.verdict == Verdict::kSatisfied;
      satisfied += c.verdict == Verdict::kSatisfied;
      violated += c.verdict == Verdict::kViolated;
      double sampled_worst = 0.0;
      bool min_kind = true;
      switch (c.kind) {
        case vp::ConstraintKind::kSpeedMin:
          sampled_worst = s.vmin;
          break;
        case vp::ConstraintKind::kSpeedMax:
          sampled_worst = s.vmax;
          min_kind = false;
          break;
        case vp::ConstraintKind::kTurnRate:
          sampled_worst = s.wmax;
          min_kind = false;
          break;
        case vp::ConstraintKind::kSeparation:
          sampled_worst = s.dmin_other;
          break;
        case vp::ConstraintKind::kNoFly:
          sampled_worst = s.dmin_target;
          break;
        case vp::ConstraintKind::kCamera:
          sampled_worst = s.los_max;
          min_kind = false;
          break;
        case vp::ConstraintKind::kEndClearance:
          ADD_FAILURE() << "the certificate has no end-clearance check";
          break;
      }
      if (c.margin == -std::numeric_limits<double>::infinity())
        continue;  // no bound (e.g. d·ṗ ≤ 0)
      // The certified worst value bounds every sample.
      if (min_kind) {
        EXPECT_LE(c.worst, sampled_worst + kSlack) << vp::to_string(c.kind) << " case " << i;
      } else {
        EXPECT_GE(c.worst, sampled_worst - kSlack) << vp::to_string(c.kind) << " case " << i;
      }
      // Never "satisfied" against a sampled violation.
      if (c.verdict == Verdict::kSatisfied) {
        if (min_kind) {
          EXPECT_GE(sampled_worst, c.limit - kSlack) << vp::to_string(c.kind) << " case " << i;
        } else {
          EXPECT_LE(sampled_worst, c.limit + kSlack) << vp::to_string(c.kind) << " case " << i;
        }
      }
    }
    EXPECT_EQ(cert.holds, all);
    if (!cert.holds) {
      EXPECT_FALSE(cert.failures().empty());
    }
  }
  EXPECT_GT(satisfied, 100);
  EXPECT_GT(violated, 100);
}

TEST(ProblemsCertificate, StraightLineAtConstantSpeed) {
  // p(t) = (2t, 0) on [0, 5]: speed 2, turn rate 0, the target ahead on the line: LOS angle 0.
  vb::Curve2d::ControlPoints c(2, 2);
  c << 0.0, 10.0, 0.0, 0.0;
  const vb::Curve2d p(c, 0.0, 5.0);
  vb::Curve2d::ControlPoints tc(2, 1);
  tc << 30.0, 0.0;
  vp::CertificateSpec spec;
  spec.limits = {1.0, 3.0, 0.5, 1.0};
  spec.target = vb::Curve2d(tc, 0.0, 5.0);
  spec.no_fly_radius = 5.0;
  spec.camera_half_angle = 0.1;
  const auto cert = vp::certify(p.elevate(4), spec);
  EXPECT_TRUE(cert.holds) << cert.failures();
  for (const auto& chk : cert.checks) {
    if (chk.kind == vp::ConstraintKind::kSpeedMin) {
      EXPECT_NEAR(chk.worst, 2.0, 1e-6);
    }
    if (chk.kind == vp::ConstraintKind::kSpeedMax) {
      EXPECT_NEAR(chk.worst, 2.0, 1e-6);
    }
    if (chk.kind == vp::ConstraintKind::kNoFly) {
      EXPECT_NEAR(chk.worst, 20.0, 1e-6);  // at t = 5
    }
    if (chk.kind == vp::ConstraintKind::kCamera) {
      EXPECT_NEAR(chk.worst, 0.0, 1e-6);
    }
  }
  // Facing away from the target: the camera check is violated, not undecided.
  spec.target = vb::Curve2d(-tc, 0.0, 5.0);
  const auto away = vp::certify(p, spec);
  EXPECT_FALSE(away.holds);
  bool camera_violated = false;
  for (const auto& chk : away.checks)
    camera_violated = camera_violated || (chk.kind == vp::ConstraintKind::kCamera &&
                                          chk.verdict == Verdict::kViolated);
  EXPECT_TRUE(camera_violated) << away.failures();
}
