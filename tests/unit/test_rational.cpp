// Tests of rational.hpp: rational Bernstein curves from points and weights (Eq. 25) against a
// direct evaluation of Eq. 25, zero and negative weights (exact homogeneous evaluation where
// W > 0, no hull bound), subdivision and restriction, and ratio() of two polynomials of different
// degrees on different intervals (Property A.5).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/random_curves.hpp"
#include "vigil/bernstein/rational.hpp"

namespace vb = vigil::bernstein;
using vb::Curve;
using vb::Dynamic;
using vb::RationalCurve;
using vigil::test::Rng;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// r = N/W with N and W each evaluated by convex combinations (≤ ~(n+1)u relative to max|w p|
// and max|w| respectively, n ≤ 20 here), so to first order
//   |δr| ≤ (|δN| + |r| |δW|) / |W| ≲ (n+1)u (max|w p| + |r| max|w|) / |W(t)|.
// The direct reference of Eq. 25 has an error of the same form. kRationalTol = 1e-12 multiplies
// (max|w p| + |r| max|w|) / |W(t)|, a margin of ~100 over both errors together.
constexpr double kRationalTol = 1e-12;

// Only compare where the denominator is not tiny compared with its coefficients: near a zero of
// W the value r itself is ill-conditioned (and undefined at the zero).
constexpr double kMinRelativeDenominator = 1e-6;

/// C(n, k) b-basis value b_{k,n}(s) = C(n,k) s^k (1−s)^{n−k}, directly (independent of de
/// Casteljau).
double basis(int n, int k, double s) {
  double c = 1.0;
  for (int i = 0; i < k; ++i) c = c * (n - i) / (i + 1);
  return c * std::pow(s, k) * std::pow(1.0 - s, n - k);
}

/// Eq. 25 evaluated directly: Σ w_k p_k b_k / Σ w_k b_k, returning also W(t).
template <int Dim>
std::pair<Eigen::Matrix<double, Dim, 1>, double> direct(
    const Eigen::Matrix<double, Dim, Eigen::Dynamic>& p, const Eigen::VectorXd& w, double t0,
    double tf, double t) {
  const int n = static_cast<int>(w.size()) - 1;
  const double s = (t - t0) / (tf - t0);
  Eigen::Matrix<double, Dim, 1> num = Eigen::Matrix<double, Dim, 1>::Zero();
  double den = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double b = basis(n, k, s);
    num += w[k] * p.col(k) * b;
    den += w[k] * b;
  }
  return {num / den, den};
}

/// The first-order error scale of N/W at t (see kRationalTol).
template <int Dim>
double rational_scale(const Eigen::Matrix<double, Dim, Eigen::Dynamic>& p, const Eigen::VectorXd& w,
                      const Eigen::Matrix<double, Dim, 1>& r, double W) {
  const double max_wp = (p * w.asDiagonal()).cwiseAbs().maxCoeff();
  return (max_wp + r.cwiseAbs().maxCoeff() * w.cwiseAbs().maxCoeff()) / std::abs(W);
}

template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "did not throw std::invalid_argument";
  return {};
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

struct RandomRational {
  Eigen::Matrix<double, 2, Eigen::Dynamic> points;
  Eigen::VectorXd weights;
  vigil::test::Interval interval;
};

/// Random 2-D control points and weights; `kind` 0: positive weights in [0.1, 10],
/// 1: positive with some interior weights exactly zero, 2: mixed signs.
RandomRational random_rational(Rng& rng, int kind, int max_degree = 20) {
  const int n = rng.integer(kind == 1 ? 2 : 0, max_degree);
  const double scale = vigil::test::random_scale(rng);
  RandomRational r{vigil::test::random_control_points<2, Dynamic>(rng, n, scale),
                   Eigen::VectorXd(n + 1), vigil::test::random_interval(rng)};
  for (int k = 0; k <= n; ++k) r.weights[k] = rng.magnitude(-4, 3);
  if (kind == 1) {
    // Zero weights only in the interior, so that W > 0 on the open interval.
    for (int k = 1; k < n; ++k)
      if (rng.chance(1, 3)) r.weights[k] = 0.0;
    r.weights[rng.integer(1, n - 1)] = 0.0;
  } else if (kind == 2) {
    for (int k = 0; k <= n; ++k)
      if (rng.chance(1, 3)) r.weights[k] = -r.weights[k];
    const int k = rng.integer(0, n);
    r.weights[k] = -std::abs(r.weights[k]);  // at least one negative weight
  }
  return r;
}

}  // namespace

// ---- construction ------------------------------------------------------------------------------
TEST(RationalConstruction, FromPointsAndWeights) {
  Eigen::Matrix<double, 2, Eigen::Dynamic> p(2, 3);
  p << 1, 2, 3, 0, 4, 0;
  const Eigen::Vector3d w(1.0, 2.0, 0.5);
  const RationalCurve<2> r(p, w, 1e3, 1e3 + 2.0);
  EXPECT_EQ(r.degree(), 2);
  EXPECT_EQ(r.t0(), 1e3);
  EXPECT_EQ(r.tf(), 1e3 + 2.0);
  EXPECT_EQ(r.weights(), Eigen::VectorXd(w));
  EXPECT_TRUE(r.weights_positive());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.control_point(k), p.col(k).eval());
  // Homogeneous form: numerator control points w_k p_k, denominator control points w_k.
  EXPECT_EQ(r.numerator().control_point(1), Eigen::Vector2d(4, 8));
  EXPECT_EQ(r.denominator().control_points(), w.transpose());
  // Property A.1 for rational curves.
  EXPECT_EQ(r(r.t0()), p.col(0).eval());
  EXPECT_EQ(r(r.tf()), p.col(2).eval());
}

TEST(RationalConstruction, RejectsBadInput) {
  const Eigen::Matrix<double, 2, Eigen::Dynamic> p = Eigen::MatrixXd::Ones(2, 3);
  const std::string sizes =
      invalid_argument_message([&] { RationalCurve<2>(p, Eigen::VectorXd::Ones(4), 0.0, 1.0); });
  EXPECT_TRUE(contains(sizes, "3")) << sizes;
  EXPECT_TRUE(contains(sizes, "4")) << sizes;
  const std::string interval =
      invalid_argument_message([&] { RationalCurve<2>(p, Eigen::VectorXd::Ones(3), 5.5, 5.5); });
  EXPECT_TRUE(contains(interval, "5.5")) << interval;
  EXPECT_THROW(RationalCurve<2>(p, Eigen::VectorXd::Ones(3), 2.0, 1.0), std::invalid_argument);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(3);
  w[1] = kNaN;
  EXPECT_THROW(RationalCurve<2>(p, w, 0.0, 1.0), std::invalid_argument);
  Eigen::Matrix<double, 2, Eigen::Dynamic> bad = p;
  bad(0, 2) = kNaN;
  EXPECT_THROW(RationalCurve<2>(bad, Eigen::VectorXd::Ones(3), 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RationalCurve<2>(Eigen::Matrix<double, 2, Eigen::Dynamic>(2, 0), Eigen::VectorXd(0),
                                0.0, 1.0),
               std::invalid_argument);
}

// ---- evaluation (Eq. 25) -----------------------------------------------------------------------
TEST(RationalEvaluation, QuarterCircleIsExact) {
  // The classic rational quadratic: points (1,0), (1,1), (0,1), weights 1, 1/√2, 1 trace the unit
  // quarter circle, which no polynomial curve does.
  Eigen::Matrix<double, 2, Eigen::Dynamic> p(2, 3);
  p << 1, 1, 0, 0, 1, 1;
  const Eigen::Vector3d w(1.0, std::sqrt(0.5), 1.0);
  const RationalCurve<2> arc(p, w, -1e3, -1e3 + 3.0);
  for (int j = 0; j <= 20; ++j) {
    const double t = arc.t0() + 3.0 * j / 20.0;
    EXPECT_NEAR(arc(t).norm(), 1.0, 1e-14) << t;
  }
  EXPECT_NEAR(arc(arc.t0() + 1.5).x(), std::sqrt(0.5), 1e-14);
}

TEST(RationalEvaluation, MatchesEq25DirectlyForRandomCurves) {
  Rng rng(0x2A7'0001);
  for (int trial = 0; trial < 3000; ++trial) {
    const int kind = trial % 3;
    const RandomRational in = random_rational(rng, kind);
    const RationalCurve<2> r(in.points, in.weights, in.interval.t0, in.interval.tf);
    EXPECT_EQ(r.weights_positive(), kind == 0);
    const double max_w = in.weights.cwiseAbs().maxCoeff();
    for (int j = 0; j < 8; ++j) {
      const double t = in.interval.t0 + in.interval.duration() * rng.uniform(0.001, 0.999);
      const auto [exact, W] = direct<2>(in.points, in.weights, in.interval.t0, in.interval.tf, t);
      if (!(std::abs(W) > kMinRelativeDenominator * max_w)) continue;
      const Eigen::Vector2d got = r(t);
      ASSERT_LE((got - exact).cwiseAbs().maxCoeff(),
                kRationalTol * rational_scale<2>(in.points, in.weights, exact, W))
          << "trial " << trial << ", kind " << kind << ", t = " << t << "\n"
          << vigil::test::describe(r.numerator()) << "\nweights " << in.weights.transpose();
    }
  }
}

TEST(RationalEvaluation, EqualWeightsGiveThePolynomialAndScalingWeightsChangesNothing) {
  Rng rng(0x2A7'0002);
  for (int trial = 0; trial < 500; ++trial) {
    const auto c = vigil::test::random_curve<2, Dynamic>(rng, 0, 20);
    const double w = rng.magnitude(-5, 5);
    const Eigen::VectorXd ones = Eigen::VectorXd::Constant(c.degree() + 1, w);
    const RationalCurve<2> r(c.control_points(), ones, c.t0(), c.tf());
    const RationalCurve<2> scaled(c.control_points(), 3.0 * ones, c.t0(), c.tf());
    const double tol = 2.0 * kRationalTol * vigil::test::magnitude_of(c);
    for (int j = 0; j < 5; ++j) {
      const double t = vigil::test::random_time(rng, c);
      ASSERT_LE((r(t) - c(t)).cwiseAbs().maxCoeff(), tol) << trial;
      ASSERT_LE((scaled(t) - c(t)).cwiseAbs().maxCoeff(), tol) << trial;
    }
  }
}

// ---- zero and negative weights -----------------------------------------------------------------
TEST(RationalWeights, ZeroWeightIsExactWhereTheDenominatorIsPositive) {
  // Weights 1, 0, 2: p_1 does not contribute; W = (1−s)² + 2s² > 0.
  Eigen::Matrix<double, 2, Eigen::Dynamic> p(2, 3);
  p << 0, 100, 4, 0, -50, 2;
  const Eigen::Vector3d w(1.0, 0.0, 2.0);
  const RationalCurve<2> r(p, w, 1e3, 1e3 + 1.0);
  EXPECT_FALSE(r.weights_positive());
  EXPECT_FALSE(vb::hull_bounds(RationalCurve<1>(p.row(0), w, 1e3, 1e3 + 1.0)));
  // p_k = N_k / w_k is undefined (0/0) where the weight is zero.
  EXPECT_FALSE(std::isfinite(r.control_point(1).x()));
  EXPECT_TRUE(r.control_point(2).isApprox(Eigen::Vector2d(4, 2)));
  for (const double offset : {0.0, 0.2, 0.5, 0.9, 1.0}) {
    const double t = 1e3 + offset;
    const double s = t - 1e3;  // the parameter of the time actually represented (T = 1)
    const double W = (1 - s) * (1 - s) + 2 * s * s;
    const Eigen::Vector2d exact = 2 * s * s * Eigen::Vector2d(4, 2) / W;
    EXPECT_LE((r(t) - exact).cwiseAbs().maxCoeff(), 1e-14) << s;
  }
}

TEST(RationalWeights, HullBoundsOnlyForPositiveWeights) {
  Rng rng(0x2A7'0003);
  for (int trial = 0; trial < 3000; ++trial) {
    const int kind = trial % 3;
    const RandomRational in = random_rational(rng, kind);
    const RationalCurve<1> r(in.points.row(0), in.weights, in.interval.t0, in.interval.tf);
    const auto hull = vb::hull_bounds(r);
    if (kind != 0) {
      ASSERT_FALSE(r.weights_positive()) << trial;
      ASSERT_FALSE(hull.has_value()) << "no hull bound without positive weights, trial " << trial;
      continue;
    }
    ASSERT_TRUE(r.weights_positive());
    ASSERT_TRUE(hull.has_value());
    // p_k recovered as (w_k p_k)/w_k: two roundings.
    const double pmin = in.points.row(0).minCoeff(), pmax = in.points.row(0).maxCoeff();
    ASSERT_NEAR(hull->first, pmin, 2 * std::numeric_limits<double>::epsilon() * std::abs(pmin));
    ASSERT_NEAR(hull->second, pmax, 2 * std::numeric_limits<double>::epsilon() * std::abs(pmax));
    // With positive weights r is a convex combination of the p_k (to rounding).
    const double tol = kRationalTol * in.points.row(0).cwiseAbs().maxCoeff() *
                       (in.weights.maxCoeff() / in.weights.minCoeff());
    for (int j = 0; j < 8; ++j) {
      const double t = in.interval.t0 + in.interval.duration() * rng.unit();
      const double v = r(t)(0);
      ASSERT_GE(v, hull->first - tol) << trial;
      ASSERT_LE(v, hull->second + tol) << trial;
    }
  }
}

TEST(RationalWeights, PolynomialHullBounds) {
  const Curve<1, 3> f(Eigen::RowVector4d(2, -1, 5, 0), 10.0, 11.0);
  const auto [lo, hi] = vb::hull_bounds(f);
  EXPECT_EQ(lo, -1.0);
  EXPECT_EQ(hi, 5.0);
}

// ---- subdivision -------------------------------------------------------------------------------
TEST(RationalSubdivision, SplitAndRestrictReproduceValues) {
  Rng rng(0x2A7'0004);
  for (int trial = 0; trial < 3000; ++trial) {
    const int kind = trial % 3;
    const RandomRational in = random_rational(rng, kind);
    const RationalCurve<2> r(in.points, in.weights, in.interval.t0, in.interval.tf);
    const double T = in.interval.duration();
    const double ts = in.interval.t0 + T * rng.uniform(0.01, 0.99);
    const auto [left, right] = r.split(ts);
    ASSERT_EQ(left.t0(), r.t0());
    ASSERT_EQ(left.tf(), ts);
    ASSERT_EQ(right.t0(), ts);
    ASSERT_EQ(right.tf(), r.tf());
    ASSERT_EQ(left.degree(), r.degree());
    if (kind == 0) {
      // de Casteljau keeps positive weights positive (convex combinations).
      ASSERT_TRUE(left.weights_positive()) << trial;
      ASSERT_TRUE(right.weights_positive()) << trial;
    }
    double a = in.interval.t0 + T * rng.unit(), b = in.interval.t0 + T * rng.unit();
    if (a > b) std::swap(a, b);
    if (!(a < b)) continue;
    const RationalCurve<2> part = r.restrict(a, b);
    ASSERT_EQ(part.t0(), a);
    ASSERT_EQ(part.tf(), b);
    const double max_w = in.weights.cwiseAbs().maxCoeff();
    for (int j = 0; j < 6; ++j) {
      const double s = rng.unit();
      const double tl = left.t0() + (left.tf() - left.t0()) * s;
      const double tr = right.t0() + (right.tf() - right.t0()) * s;
      const double tp = a + (b - a) * s;
      for (const auto& [piece, t] : {std::pair{&left, tl}, {&right, tr}, {&part, tp}}) {
        const auto [exact, W] = direct<2>(in.points, in.weights, in.interval.t0, in.interval.tf, t);
        if (!(std::abs(W) > kMinRelativeDenominator * max_w)) continue;
        ASSERT_LE(((*piece)(t)-exact).cwiseAbs().maxCoeff(),
                  2.0 * kRationalTol * rational_scale<2>(in.points, in.weights, exact, W))
            << "trial " << trial << ", kind " << kind << ", t = " << t;
      }
    }
  }
}

TEST(RationalSubdivision, RejectsBadTimes) {
  const RationalCurve<1> r(Eigen::RowVector3d(1, 2, 3), Eigen::Vector3d(1, 1, 1), 1000.0, 1002.0);
  EXPECT_THROW(r.split(1000.0), std::invalid_argument);
  EXPECT_THROW(r.split(1002.0), std::invalid_argument);
  EXPECT_THROW(r.split(kNaN), std::invalid_argument);
  EXPECT_THROW(r.restrict(999.0, 1001.0), std::invalid_argument);
  EXPECT_THROW(r.restrict(1001.0, 1001.0), std::invalid_argument);
  EXPECT_THROW(r.restrict(1001.5, 1000.5), std::invalid_argument);
  EXPECT_TRUE(contains(invalid_argument_message([&] { r.split(1003.5); }), "1003.5"));
}

// ---- Property A.5: ratio -----------------------------------------------------------------------
TEST(RationalRatio, OfDifferentDegreesOnDifferentIntervals) {
  Rng rng(0x2A7'0005);
  for (int trial = 0; trial < 3000; ++trial) {
    const auto f = vigil::test::random_curve<2, Dynamic>(rng, 0, 20);
    // A positive denominator (coefficients in [0.5, 2]) of another degree on another interval.
    const vigil::test::Interval gi =
        vigil::test::random_overlapping_interval(rng, {f.t0(), f.tf()});
    int n = rng.integer(0, 19);
    if (n >= f.degree()) ++n;
    Eigen::RowVectorXd gc(n + 1);
    for (int k = 0; k <= n; ++k) gc[k] = rng.uniform(0.5, 2.0);
    const Curve<1> g(gc, gi.t0, gi.tf);
    const RationalCurve<2> r = RationalCurve<2>::ratio(f, g);
    const double lo = std::max(f.t0(), g.t0()), hi = std::min(f.tf(), g.tf());
    ASSERT_EQ(r.t0(), lo);
    ASSERT_EQ(r.tf(), hi);
    ASSERT_EQ(r.degree(), std::max(f.degree(), g.degree()));
    // Weights are g's (elevated, restricted) control points: positive, as g's are.
    ASSERT_TRUE(r.weights_positive()) << trial;
    const double mf = vigil::test::magnitude_of(f), mg = vigil::test::magnitude_of(g);
    for (int j = 0; j < 8; ++j) {
      const double t = lo + (hi - lo) * rng.unit();
      const double gt = g(t)(0);
      const Eigen::Vector2d exact = f(t) / gt;
      const double scale = (mf + exact.cwiseAbs().maxCoeff() * mg) / std::abs(gt);
      ASSERT_LE((r(t) - exact).cwiseAbs().maxCoeff(), kRationalTol * scale)
          << "trial " << trial << ", t = " << t << "\n"
          << vigil::test::describe(f) << "\n"
          << vigil::test::describe(g);
    }
  }
}

TEST(RationalRatio, FixedDegreesAndEqualIntervals) {
  // f = t, g = t² on [1, 3] (degrees 1 and 2): r = 1/t, weights g_k, points f_k/g_k.
  const Curve<1, 1> f(Eigen::RowVector2d(1, 3), 1.0, 3.0);
  const Curve<1, 2> g(Eigen::RowVector3d(1, 1 + 2, 9), 1.0, 3.0);
  const RationalCurve<1> r = RationalCurve<1>::ratio(f, g);
  EXPECT_EQ(r.degree(), 2);
  EXPECT_EQ(r.weights(), Eigen::Vector3d(1, 3, 9));
  EXPECT_NEAR(r.control_point(1)(0), 2.0 / 3.0, 1e-15);  // f elevated: 1, 2, 3
  for (const double t : {1.0, 1.5, 2.0, 2.75, 3.0}) EXPECT_NEAR(r(t)(0), 1.0 / t, 1e-15) << t;
  const auto hull = vb::hull_bounds(r);
  ASSERT_TRUE(hull);
  EXPECT_NEAR(hull->first, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(hull->second, 1.0, 1e-15);
}

TEST(RationalRatio, ZeroDenominatorCoefficientGivesNoHull) {
  // g = s² on [0, 2] (control points 0, 0, 1) has W = 0 at t0: weights not all positive.
  const Curve<1, 1> f(Eigen::RowVector2d(1, 2), 0.0, 2.0);
  const Curve<1, 2> g(Eigen::RowVector3d(0, 0, 1), 0.0, 2.0);
  const RationalCurve<1> r = RationalCurve<1>::ratio(f, g);
  EXPECT_FALSE(r.weights_positive());
  EXPECT_FALSE(vb::hull_bounds(r));
  // Still exact where W > 0: f/g at s = 1/2 is 1.5 / 0.25.
  EXPECT_NEAR(r(1.0)(0), 6.0, 1e-13);
}

TEST(RationalRatio, DisjointIntervalsThrow) {
  const Curve<2, 1> f(Eigen::Matrix2d::Ones(), 0.0, 1.0);
  const Curve<1, 1> touching(Eigen::RowVector2d(1, 1), 1.0, 2.0);
  const Curve<1, 1> after(Eigen::RowVector2d(1, 1), 5.0, 6.0);
  EXPECT_THROW(RationalCurve<2>::ratio(f, touching), std::invalid_argument);
  const std::string why = invalid_argument_message([&] { RationalCurve<2>::ratio(f, after); });
  EXPECT_TRUE(contains(why, "[0, 1]")) << why;
  EXPECT_TRUE(contains(why, "[5, 6]")) << why;
}
