// Certified extrema and bound predicates (bounds.hpp) against dense sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vigil/bernstein/bounds.hpp"

namespace vb = vigil::bernstein;

namespace {

constexpr int kRandomPolynomials = 1500;
constexpr int kDenseSamples = 10000;
constexpr double kTolerance = 1e-9;
/// Newton polishing of the best dense sample makes the reference within ~1e-13 of a local minimum.
constexpr int kPolishSteps = 30;

struct Case {
  vb::Curve1d f;
  double scale;  // max |coefficient|
};

Case random_polynomial(std::mt19937_64& rng, int max_degree) {
  std::uniform_int_distribution<int> deg(0, max_degree);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> t0d(-500.0, 500.0);
  std::uniform_real_distribution<double> lend(0.01, 100.0);
  const int n = deg(rng);
  const double amplitude = std::pow(10.0, 3.0 * u(rng));  // 1e-3 … 1e3
  vb::Curve1d::ControlPoints c(1, n + 1);
  for (int k = 0; k <= n; ++k) c(0, k) = amplitude * u(rng);
  const double t0 = t0d(rng);
  return {vb::Curve1d(c, t0, t0 + lend(rng)), c.cwiseAbs().maxCoeff()};
}

/// Minimum of f over kDenseSamples uniform samples, polished by Newton steps on f'.
std::pair<double, double> dense_minimum(const vb::Curve1d& f) {
  double best = f(f.t0())(0), t_best = f.t0();
  for (int i = 0; i <= kDenseSamples; ++i) {
    const double t = f.t0() + f.duration() * i / kDenseSamples;
    const double v = f(t)(0);
    if (v < best) {
      best = v;
      t_best = t;
    }
  }
  double t = t_best;
  for (int it = 0; it < kPolishSteps; ++it) {
    const double d1 = f.derivative_at(t, 1)(0), d2 = f.derivative_at(t, 2)(0);
    if (!(d2 > 0)) break;
    const double next = std::clamp(t - d1 / d2, f.t0(), f.tf());
    const double v = f(next)(0);
    if (v < best) {
      best = v;
      t_best = next;
    }
    t = next;
  }
  return {best, t_best};
}

}  // namespace

TEST(Bounds, MinimumAndMaximumContainDenseSamplingOfRandomPolynomials) {
  std::mt19937_64 rng(20261213);
  int converged = 0;
  for (int i = 0; i < kRandomPolynomials; ++i) {
    const auto [f, scale] = random_polynomial(rng, 30);
    const vb::Extremum lo = vb::minimum(f, {.tolerance = kTolerance * std::max(scale, 1.0)});
    ASSERT_TRUE(lo.bounded()) << lo.message;
    converged += lo.status == vb::BoundStatus::kConverged;
    const auto [ref, t_ref] = dense_minimum(f);
    // Soundness: the true minimum is ≤ every sampled value, so lower ≤ ref.
    EXPECT_LE(lo.lower, ref) << "case " << i << " degree " << f.degree();
    // The reported minimiser attains a value inside the certified interval.
    EXPECT_NEAR(f(lo.time)(0), lo.value, 4 * lo.rounding + 1e-300);
    EXPECT_LE(lo.value, lo.upper);
    EXPECT_GE(lo.time, f.t0());
    EXPECT_LE(lo.time, f.tf());
    if (lo.status == vb::BoundStatus::kConverged) {
      EXPECT_LE(lo.width(), kTolerance * std::max(scale, 1.0) + 2 * lo.rounding);
    }
    // The search finds the global minimum, not a local one: within the width of the reference.
    EXPECT_LE(lo.upper, ref + lo.width() + 1e-12 * scale);

    const vb::Extremum hi = vb::maximum(f, {.tolerance = kTolerance * std::max(scale, 1.0)});
    ASSERT_TRUE(hi.bounded());
    const auto [neg_ref, t_neg] = dense_minimum(-f);
    EXPECT_GE(hi.upper, -neg_ref) << "case " << i;
    EXPECT_LE(hi.lower, hi.upper);
  }
  EXPECT_EQ(converged, kRandomPolynomials);
}

TEST(Bounds, PredicateNeverClaimsSatisfiedWhenSamplingShowsViolation) {
  std::mt19937_64 rng(77);
  const double offsets[] = {-1e-2, -1e-7, -1e-11, 0.0, 1e-11, 1e-7, 1e-2};
  int satisfied = 0, violated = 0, undecided = 0;
  for (int i = 0; i < 400; ++i) {
    const auto [f, scale] = random_polynomial(rng, 25);
    const auto [ref, t_ref] = dense_minimum(f);
    for (double off : offsets) {
      const double c = ref + off * scale;
      const vb::BoundCheck chk = vb::certify_at_least(f, c, {.tolerance = kTolerance * scale});
      switch (chk.verdict) {
        case vb::Verdict::kSatisfied:
          ++satisfied;
          EXPECT_GE(ref, c) << "satisfied but a sample is below c, case " << i;
          EXPECT_GE(chk.margin, 0.0);
          break;
        case vb::Verdict::kViolated:
          ++violated;
          // The witness is real: an independent evaluation is below c.
          EXPECT_LT(f(chk.time)(0), c) << "case " << i;
          break;
        case vb::Verdict::kUndecided:
          ++undecided;
          // Only when the true minimum is within tolerance + rounding of c.
          EXPECT_NEAR(ref, c, 2 * kTolerance * scale + 4 * chk.extremum.rounding + 1e-12 * scale);
          break;
      }
      // The "at most" predicate of −f is the mirror image.
      const vb::BoundCheck mirror = vb::certify_at_most(-f, -c, {.tolerance = kTolerance * scale});
      EXPECT_EQ(mirror.verdict, chk.verdict);
    }
  }
  EXPECT_GT(satisfied, 0);
  EXPECT_GT(violated, 0);
}

TEST(Bounds, ExactCasesAndEdgeCases) {
  // Degree 0: the constant itself, exactly.
  vb::Curve1d::ControlPoints c0(1, 1);
  c0 << 3.5;
  const auto m0 = vb::minimum(vb::Curve1d(c0, 2.0, 7.0));
  EXPECT_EQ(m0.status, vb::BoundStatus::kConverged);
  EXPECT_DOUBLE_EQ(m0.value, 3.5);
  EXPECT_LE(m0.lower, 3.5);
  EXPECT_GE(m0.upper, 3.5);

  // Degree 1: monotone, minimum at the smaller end.
  vb::Curve1d::ControlPoints c1(1, 2);
  c1 << 4.0, -2.0;
  const auto m1 = vb::minimum(vb::Curve1d(c1, 10.0, 12.0));
  EXPECT_DOUBLE_EQ(m1.value, -2.0);
  EXPECT_DOUBLE_EQ(m1.time, 12.0);

  // (t − 3)² on [1, 4]: Bernstein coefficients of a parabola touching 0 at t = 3.
  // p(s) with s = (t−1)/3: (3s − 2)² = 4 − 12 s + 9 s² → coefficients [4, −2, 1].
  vb::Curve1d::ControlPoints c2(1, 3);
  c2 << 4.0, -2.0, 1.0;
  const vb::Curve1d parabola(c2, 1.0, 4.0);
  const auto m2 = vb::minimum(parabola);
  EXPECT_NEAR(m2.time, 3.0, 1e-6);
  EXPECT_LE(m2.lower, 0.0);
  EXPECT_GE(m2.upper, 0.0);
  EXPECT_LE(m2.width(), kTolerance + 2 * m2.rounding);
  // Touching the bound exactly: never "violated"; "satisfied" only if it can be certified.
  const auto touch = vb::certify_at_least(parabola, 0.0);
  EXPECT_NE(touch.verdict, vb::Verdict::kViolated);
  // Clear answers either side of the bound.
  EXPECT_EQ(vb::certify_at_least(parabola, -1e-6).verdict, vb::Verdict::kSatisfied);
  const auto below = vb::certify_at_least(parabola, 1e-6);
  EXPECT_EQ(below.verdict, vb::Verdict::kViolated);
  EXPECT_LT(parabola(below.time)(0), 1e-6);
  EXPECT_EQ(vb::certify_at_most(parabola, 4.0).verdict, vb::Verdict::kUndecided);  // max 4 at t=1
  EXPECT_EQ(vb::certify_at_most(parabola, 4.0 + 1e-6).verdict, vb::Verdict::kSatisfied);

  // Invalid options and inputs give kInvalidInput with a message, never a bound.
  const auto bad = vb::minimum(parabola, {.tolerance = -1.0});
  EXPECT_EQ(bad.status, vb::BoundStatus::kInvalidInput);
  EXPECT_NE(bad.message.find("tolerance"), std::string::npos);
  const double nan_coeffs[] = {1.0, std::nan(""), 2.0};
  const auto bad2 = vb::minimum(nan_coeffs, 2, 0.0, 1.0);
  EXPECT_EQ(bad2.status, vb::BoundStatus::kInvalidInput);
  EXPECT_NE(bad2.message.find("coefficient 1"), std::string::npos);
  const auto bad3 = vb::minimum(c2.data(), 2, 1.0, 1.0);
  EXPECT_EQ(bad3.status, vb::BoundStatus::kInvalidInput);
  EXPECT_FALSE(bad3.bounded());
  EXPECT_EQ(vb::certify_at_least(parabola, std::nan("")).verdict, vb::Verdict::kUndecided);
}

TEST(Bounds, IterationLimitGivesValidButWideInterval) {
  // A wiggly degree-25 polynomial with a budget of 3 sub-intervals cannot converge to 1e-12.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  vb::Curve1d::ControlPoints c(1, 26);
  for (int k = 0; k <= 25; ++k) c(0, k) = u(rng);
  const vb::Curve1d f(c, 0.5, 2.5);
  const auto m = vb::minimum(f, {.tolerance = 1e-12, .max_iterations = 3});
  EXPECT_EQ(m.status, vb::BoundStatus::kToleranceNotReached);
  EXPECT_TRUE(m.bounded());
  EXPECT_FALSE(m.message.empty());
  EXPECT_LE(m.lower, dense_minimum(f).first);
}

TEST(Bounds, RationalMinimumContainsDenseSampling) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.05, 3.0);
  for (int i = 0; i < 300; ++i) {
    const int n = 1 + static_cast<int>(rng() % 12);
    Eigen::Matrix<double, 1, Eigen::Dynamic> p(1, n + 1);
    Eigen::VectorXd wt(n + 1);
    for (int k = 0; k <= n; ++k) {
      p(0, k) = 5.0 * u(rng);
      wt[k] = w(rng);
    }
    const vb::RationalCurve1d r(p, wt, 3.0, 13.0);
    const auto lo = vb::minimum(r), hi = vb::maximum(r);
    ASSERT_TRUE(lo.bounded()) << lo.message;
    ASSERT_TRUE(hi.bounded()) << hi.message;
    double smin = 1e300, smax = -1e300;
    for (int j = 0; j <= kDenseSamples; ++j) {
      const double v = r(3.0 + 10.0 * j / kDenseSamples)(0);
      smin = std::min(smin, v);
      smax = std::max(smax, v);
    }
    EXPECT_LE(lo.lower, smin) << "case " << i;
    EXPECT_GE(hi.upper, smax) << "case " << i;
    EXPECT_LE(lo.width(), kTolerance + 2 * lo.rounding);
    EXPECT_LE(lo.upper, smin + lo.width() + 1e-9);  // the global minimum was found
    // The hull bound is valid but looser (up to the rounding allowance, which the hull lacks).
    const auto hull = vb::hull_bounds(r);
    ASSERT_TRUE(hull.has_value());
    EXPECT_LE(hull->first, lo.lower + 2 * lo.rounding);
    EXPECT_GE(hull->second, hi.upper - 2 * hi.rounding);
  }
}

TEST(Bounds, RationalWithNonPositiveWeights) {
  Eigen::Matrix<double, 1, Eigen::Dynamic> num(1, 3);
  num << 1.0, 2.0, 3.0;
  // Weight −0.2, but W(s) = 1 − 2.4 s + 2.4 s² ≥ 0.4 > 0: the denominator is certified positive
  // and a bound is still correct.
  vb::Curve1d::ControlPoints w1(1, 3);
  w1 << 1.0, -0.2, 1.0;
  const auto r1 = vb::RationalCurve1d::ratio(vb::Curve1d(num, 0.0, 1.0), vb::Curve1d(w1, 0.0, 1.0));
  EXPECT_FALSE(r1.weights_positive());
  EXPECT_FALSE(vb::hull_bounds(r1).has_value());  // the control-point bound is never reported
  const auto m1 = vb::minimum(r1);
  ASSERT_TRUE(m1.bounded()) << m1.message;
  for (int j = 0; j <= 1000; ++j) EXPECT_GE(r1(j / 1000.0)(0), m1.lower);

  // Weight −2: W(1/2) = −0.5, the denominator changes sign: no bound at all.
  vb::Curve1d::ControlPoints w2(1, 3);
  w2 << 1.0, -2.0, 1.0;
  const auto r2 = vb::RationalCurve1d::ratio(vb::Curve1d(num, 0.0, 1.0), vb::Curve1d(w2, 0.0, 1.0));
  const auto m2 = vb::minimum(r2);
  EXPECT_EQ(m2.status, vb::BoundStatus::kNonPositiveWeight);
  EXPECT_FALSE(m2.bounded());
  EXPECT_NE(m2.message.find("not certified positive"), std::string::npos);
  EXPECT_EQ(vb::certify_at_least(r2, -100.0).verdict, vb::Verdict::kUndecided);
  EXPECT_EQ(vb::maximum(r2).status, vb::BoundStatus::kNonPositiveWeight);

  // A zero weight at an end point: W(0) = 0, r unbounded there: no bound.
  vb::Curve1d::ControlPoints w3(1, 3);
  w3 << 0.0, 1.0, 1.0;
  const auto r3 = vb::RationalCurve1d::ratio(vb::Curve1d(num, 0.0, 1.0), vb::Curve1d(w3, 0.0, 1.0));
  EXPECT_EQ(vb::minimum(r3).status, vb::BoundStatus::kNonPositiveWeight);
}

TEST(Bounds, TurnRateBoundOfACircularArcApproximation) {
  // ω = (ṗ × p̈)/‖ṗ‖² of a planar curve as a rational polynomial; certify |ω| ≤ ω_max both in the
  // rational form and in the quadratic form |ṗ × p̈| ≤ ω_max‖ṗ‖² used by the planner.
  vb::Curve2d::ControlPoints cp(2, 6);
  cp << 0, 10, 20, 28, 33, 35,  //
      0, 0, 2, 8, 16, 25;
  const vb::Curve2d p(cp, 5.0, 15.0);
  const auto v = p.derivative();
  const auto a = v.derivative();
  const auto num = *vb::cross(v, a);
  const auto den = vb::squared_norm(v);
  const auto omega = vb::RationalCurve1d::ratio(num, den);
  const auto wmax = vb::maximum(omega);
  ASSERT_TRUE(wmax.bounded());
  double sampled = -1e300;
  for (int j = 0; j <= kDenseSamples; ++j) {
    const double t = 5.0 + 10.0 * j / kDenseSamples;
    const auto d1 = p.derivative_at(t, 1), d2 = p.derivative_at(t, 2);
    sampled = std::max(sampled, (d1(0) * d2(1) - d1(1) * d2(0)) / d1.squaredNorm());
  }
  EXPECT_GE(wmax.upper, sampled);
  EXPECT_LE(wmax.lower, sampled + 1e-9);
  // Quadratic form at ω_max just above / below the certified maximum.
  const double above = wmax.upper + 1e-6, below = wmax.lower - 1e-6;
  const auto slack_ok = *vb::difference(above * den, num);
  const auto slack_bad = *vb::difference(below * den, num);
  EXPECT_EQ(vb::certify_at_least(slack_ok, 0.0).verdict, vb::Verdict::kSatisfied);
  EXPECT_EQ(vb::certify_at_least(slack_bad, 0.0).verdict, vb::Verdict::kViolated);
}
