// Unit tests of curve.hpp: construction and validation (with the values named in the messages),
// fixed ↔ dynamic degree, hand-computed examples of every operation (Property A.1–A.5, Eq. 14,
// Eq. 27), degree 0 and 1, and the binary operations' time alignment. The randomised checks of
// the same operations are in tests/property/test_curve_properties.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "support/random_curves.hpp"
#include "vigil/bernstein/curve.hpp"

namespace vb = vigil::bernstein;
using vb::Curve;
using vb::Dynamic;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The hand-computed examples have coefficients of order 1e6 at most (t0 = 1e3 squared) and
// degrees ≤ 5; each operation rounds a few times per coefficient, so results are within
// ~10u ≈ 1e-15 relative of the exact values. 1e-13 relative leaves a margin of 100.
constexpr double kRelTol = 1e-13;

/// The message of the std::invalid_argument thrown by f (fails the test when f does not throw).
template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (...) {
    ADD_FAILURE() << "threw something other than std::invalid_argument";
    return {};
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

Curve<1, 2> t_squared_on(double a, double b) {
  // t² on [a, b]: t = a + sT gives a² + 2aTs + T²s²; with 1 = B0+B1+B2, s = B1/2 + B2 and
  // s² = B2, the control points are a², a² + aT, b².
  const double T = b - a;
  return Curve<1, 2>(Eigen::RowVector3d(a * a, a * a + a * T, b * b), a, b);
}

}  // namespace

// ---- construction and validation ---------------------------------------------------------------
TEST(CurveConstruction, DefaultIsTheZeroCurveOnTheUnitInterval) {
  const Curve<2, 3> fixed;
  EXPECT_EQ(fixed.degree(), 3);
  EXPECT_EQ(fixed.t0(), 0.0);
  EXPECT_EQ(fixed.tf(), 1.0);
  EXPECT_TRUE(fixed.control_points().isZero(0.0));
  const Curve<3> dynamic;
  EXPECT_EQ(dynamic.degree(), 0);
  EXPECT_TRUE(dynamic(0.3).isZero(0.0));
}

TEST(CurveConstruction, AccessorsAndEndPoints) {
  Eigen::Matrix<double, 2, 4> cp;
  cp << 1, 2, 3, 4, -1, -2, -3, -5;
  const Curve<2, 3> c(cp, 1e3, 1e3 + 4.0);
  EXPECT_EQ(c.degree(), 3);
  EXPECT_EQ(c.dim(), 2);
  EXPECT_EQ(c.duration(), 4.0);
  EXPECT_EQ(c.control_point(2), Eigen::Vector2d(3, -3));
  // Property A.1: the curve starts at c_0 and ends at c_n, also far from t = 0.
  EXPECT_EQ(c.start(), Eigen::Vector2d(1, -1));
  EXPECT_EQ(c.end(), Eigen::Vector2d(4, -5));
  EXPECT_EQ(c(c.t0()), c.start());
  EXPECT_EQ(c(c.tf()), c.end());
  EXPECT_EQ(c.normalised(1e3 + 1.0), 0.25);
}

TEST(CurveConstruction, RejectsZeroLengthAndReversedIntervalsNamingTheValues) {
  const Eigen::RowVector3d cp(1, 2, 3);
  std::string why = invalid_argument_message([&] { Curve<1, 2>(cp, 2.5, 2.5); });
  EXPECT_TRUE(contains(why, "2.5")) << why;
  why = invalid_argument_message([&] { Curve<1, 2>(cp, 1000.25, 999.5); });
  EXPECT_TRUE(contains(why, "1000.25")) << why;
  EXPECT_TRUE(contains(why, "999.5")) << why;
  why = invalid_argument_message([&] { Curve<1>(Eigen::RowVectorXd::Ones(4), 7.0, -3.0); });
  EXPECT_TRUE(contains(why, "7")) << why;
  EXPECT_TRUE(contains(why, "-3")) << why;
  EXPECT_THROW(Curve<1>(Eigen::RowVectorXd::Ones(2), kNaN, 1.0), std::invalid_argument);
  EXPECT_THROW(Curve<1>(Eigen::RowVectorXd::Ones(2), 0.0, kInf), std::invalid_argument);
  EXPECT_THROW(Curve<1>(Eigen::RowVectorXd::Ones(2), -kInf, 0.0), std::invalid_argument);
}

TEST(CurveConstruction, RejectsNonFiniteControlPointsNamingWhere) {
  Eigen::Matrix<double, 3, 3> cp = Eigen::Matrix<double, 3, 3>::Ones();
  cp(1, 2) = kNaN;
  const std::string why = invalid_argument_message([&] { Curve<3, 2>(cp, 0.0, 2.0); });
  EXPECT_TRUE(contains(why, "control point 2")) << why;
  EXPECT_TRUE(contains(why, "coordinate 1")) << why;
  EXPECT_TRUE(contains(why, "nan")) << why;
  cp(1, 2) = -kInf;
  EXPECT_THROW((Curve<3, 2>(cp, 0.0, 2.0)), std::invalid_argument);
  Eigen::MatrixXd dyn = Eigen::MatrixXd::Zero(3, 5);
  dyn(0, 0) = kNaN;
  EXPECT_THROW(Curve<3>(dyn, 0.0, 2.0), std::invalid_argument);
}

TEST(CurveConstruction, RejectsAnEmptyControlPolygon) {
  EXPECT_THROW(Curve<2>(Eigen::Matrix<double, 2, Eigen::Dynamic>(2, 0), 0.0, 1.0),
               std::invalid_argument);
}

TEST(CurveConstruction, ScalingAndTranslationKeepControlPointsFinite) {
  Curve<1, 1> c(Eigen::RowVector2d(1, 2), 0.0, 2.0);
  EXPECT_THROW(c * kNaN, std::invalid_argument);
  EXPECT_THROW(kInf * c, std::invalid_argument);
  EXPECT_THROW(c.translated(Eigen::Matrix<double, 1, 1>(kNaN)), std::invalid_argument);
  // In-place scaling obeys the same invariant, and leaves the curve unchanged when it throws.
  EXPECT_THROW(c *= kNaN, std::invalid_argument);
  EXPECT_EQ(c.control_points(), Eigen::RowVector2d(1, 2));
  EXPECT_THROW(c *= kInf, std::invalid_argument);
  EXPECT_THROW(c *= 1e308, std::invalid_argument);  // 2e308 overflows
  EXPECT_EQ(c.control_points(), Eigen::RowVector2d(1, 2));
  c *= -2.0;
  EXPECT_EQ(c.control_points(), Eigen::RowVector2d(-2, -4));
  EXPECT_EQ((-c).control_points(), Eigen::RowVector2d(2, 4));
  EXPECT_EQ((c * 0.5).control_points(), Eigen::RowVector2d(-1, -2));
  EXPECT_EQ((0.5 * c).control_points(), Eigen::RowVector2d(-1, -2));
  EXPECT_EQ(c.translated(Eigen::Matrix<double, 1, 1>(3.0)).control_points(),
            Eigen::RowVector2d(1, -1));
}

TEST(CurveConstruction, FixedAndDynamicDegreeConvert) {
  Eigen::Matrix<double, 2, 6> cp;
  cp << 1, 2, 3, 4, 5, 6, 0, -1, 4, 2, 8, 1;
  const Curve<2, 5> fixed(cp, 1e3, 1e3 + 2.0);
  const Curve<2> dynamic(fixed);
  EXPECT_EQ(dynamic.degree(), 5);
  EXPECT_EQ(dynamic.t0(), fixed.t0());
  EXPECT_EQ(dynamic.tf(), fixed.tf());
  EXPECT_EQ(dynamic.control_points(), fixed.control_points());
  const Curve<2, 5> back(dynamic);
  EXPECT_EQ(back.control_points(), fixed.control_points());
  EXPECT_EQ(back(1e3 + 0.7), fixed(1e3 + 0.7));
  // A dynamic curve of another degree does not fit a fixed degree; the message names both.
  const Curve<2> quartic(Eigen::MatrixXd::Ones(2, 5), 0.0, 1.0);
  const std::string why = invalid_argument_message([&] { Curve<2, 5>{quartic}; });
  EXPECT_TRUE(contains(why, "4")) << why;
  EXPECT_TRUE(contains(why, "5")) << why;
}

TEST(CurveConstruction, CoordinateExtractsOneRow) {
  Eigen::Matrix<double, 3, 3> cp;
  cp << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  const Curve<3, 2> c(cp, -1.0, 1.0);
  const Curve<1, 2> y = c.coordinate(1);
  EXPECT_EQ(y.control_points(), Eigen::RowVector3d(4, 5, 6));
  EXPECT_EQ(y.t0(), -1.0);
  EXPECT_EQ(y(0.25)(0), c(0.25)(1));
  EXPECT_THROW(c.coordinate(-1), std::invalid_argument);
  EXPECT_THROW(c.coordinate(3), std::invalid_argument);
}

// ---- evaluation --------------------------------------------------------------------------------
TEST(CurveEvaluation, ReproducesAPolynomialFarFromTheOrigin) {
  const double a = 1e3, b = 1e3 + 2.0;
  const auto c = t_squared_on(a, b);
  for (const double t : {a, a + 0.3, a + 1.0, a + 1.75, b})
    EXPECT_NEAR(c(t)(0), t * t, kRelTol * b * b);
}

TEST(CurveEvaluation, BatchEvaluationEqualsPointEvaluation) {
  vigil::test::Rng rng(0xC0'0001);
  const auto c = vigil::test::random_curve<3, Dynamic>(rng, 7, 7);
  Eigen::VectorXd times(5);
  for (int j = 0; j < 5; ++j) times[j] = c.t0() + c.duration() * j / 4.0;
  const Eigen::Matrix<double, 3, Eigen::Dynamic> values = c(times);
  ASSERT_EQ(values.cols(), 5);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(values.col(j), c(times[j]));
}

TEST(CurveEvaluation, DegreeZeroAndOne) {
  const Curve<2, 0> constant(Eigen::Vector2d(3, -4), 5.0, 6.0);
  EXPECT_EQ(constant(5.5), Eigen::Vector2d(3, -4));
  EXPECT_EQ(constant.start(), constant.end());
  const Curve<1, 1> line(Eigen::RowVector2d(-1, 3), 1e3, 1e3 + 4.0);
  EXPECT_NEAR(line(1e3 + 1.0)(0), 0.0, kRelTol);
  EXPECT_NEAR(line(1e3 + 2.0)(0), 1.0, kRelTol);
}

// ---- derivative, antiderivative, integral ------------------------------------------------------
TEST(CurveDerivative, OfTSquaredFarFromTheOrigin) {
  const double a = 1e3, b = 1e3 + 2.0;
  const auto c = t_squared_on(a, b);
  // Property A.3: d/dt t² = 2t, a degree-1 curve with control points 2a, 2b.
  const Curve<1, 1> d = c.derivative();
  EXPECT_NEAR(d.control_points()(0), 2 * a, kRelTol * 2 * b);
  EXPECT_NEAR(d.control_points()(1), 2 * b, kRelTol * 2 * b);
  EXPECT_NEAR(c.derivative_at(a + 0.5)(0), 2 * (a + 0.5), kRelTol * 2 * b);
  EXPECT_NEAR(c.derivative_at(a + 0.5, 2)(0), 2.0, kRelTol * b * b);
  EXPECT_EQ(c.derivative_at(a + 0.5, 3)(0), 0.0);
  EXPECT_EQ(c.derivative_at(a + 0.5, 0)(0), c(a + 0.5)(0));
  // Eq. 14: the same derivative at degree 2 (control points 2a, a + b, 2b).
  const Curve<1, 2> same = c.derivative_same_degree();
  EXPECT_NEAR(same.control_points()(1), a + b, kRelTol * 2 * b);
  EXPECT_NEAR(same(a + 1.5)(0), 2 * (a + 1.5), kRelTol * 2 * b);
  // Higher orders: d²/dt² = 2 (degree 0), then zero.
  const Curve<1> second = c.derivative(2);
  EXPECT_EQ(second.degree(), 0);
  EXPECT_NEAR(second(a)(0), 2.0, kRelTol * b * b);
  const Curve<1> third = c.derivative(3);
  EXPECT_EQ(third.degree(), 0);
  EXPECT_EQ(third(a)(0), 0.0);
  EXPECT_EQ(c.derivative(0).control_points(), c.control_points());
}

TEST(CurveDerivative, DegreeZeroHasTheZeroDerivative) {
  const Curve<2, 0> constant(Eigen::Vector2d(3, -4), 5.0, 6.0);
  const Curve<2, 0> d = constant.derivative();
  EXPECT_EQ(d.t0(), 5.0);
  EXPECT_EQ(d.tf(), 6.0);
  EXPECT_TRUE(d.control_points().isZero(0.0));
  EXPECT_TRUE(constant.derivative_same_degree().control_points().isZero(0.0));
  EXPECT_TRUE(constant.derivative_at(5.2).isZero(0.0));
  const Curve<2> dynamic_constant(constant);
  const Curve<2> dd = dynamic_constant.derivative();
  EXPECT_EQ(dd.degree(), 0);
  EXPECT_TRUE(dd.control_points().isZero(0.0));
  // Degree 1: a constant derivative (c1 − c0)/T.
  const Curve<1, 1> line(Eigen::RowVector2d(-1, 3), 1e3, 1e3 + 4.0);
  EXPECT_EQ(line.derivative().control_points()(0), 1.0);
  EXPECT_EQ(line.derivative_same_degree().control_points(), Eigen::RowVector2d(1, 1));
}

TEST(CurveDerivative, RejectsNegativeOrders) {
  const auto c = t_squared_on(0.0, 2.0);
  EXPECT_TRUE(contains(invalid_argument_message([&] { c.derivative(-1); }), "-1"));
  EXPECT_TRUE(contains(invalid_argument_message([&] { c.derivative_at(1.0, -2); }), "-2"));
}

TEST(CurveIntegral, UsesTheIntervalLengthFarFromTheOrigin) {
  // Property A.2: ∫_a^b t² dt = (b³ − a³)/3; the published code used tf instead of tf − t0.
  const double a = 1e3, b = 1e3 + 2.0;
  const double exact = (a * a + a * b + b * b) * (b - a) / 3.0;
  EXPECT_NEAR(t_squared_on(a, b).integral()(0), exact, kRelTol * exact);
  const double a2 = -3.0, b2 = -1.0;  // reversed-sign interval, t0 < 0
  EXPECT_NEAR(t_squared_on(a2, b2).integral()(0), 26.0 / 3.0, kRelTol * 9);
}

TEST(CurveIntegral, AntiderivativeOfTSquared) {
  const double a = 1e3, b = 1e3 + 2.0;
  const auto c = t_squared_on(a, b);
  const Curve<1, 3> P = c.antiderivative(Eigen::Matrix<double, 1, 1>(5.0));
  EXPECT_EQ(P.start()(0), 5.0);
  EXPECT_EQ(P.t0(), a);
  EXPECT_EQ(P.tf(), b);
  for (const double t : {a + 0.5, a + 1.25, b}) {
    const double exact = 5.0 + (t - a) * (t * t + t * a + a * a) / 3.0;  // 5 + (t³ − a³)/3
    EXPECT_NEAR(P(t)(0), exact, kRelTol * b * b * b) << t;
  }
  // Degree 0 → a line through value_at_t0 with slope c.
  const Curve<2, 0> constant(Eigen::Vector2d(3, -4), 5.0, 7.0);
  const Curve<2, 1> line = constant.antiderivative();
  EXPECT_EQ(line.start(), Eigen::Vector2d(0, 0));
  EXPECT_EQ(line.end(), Eigen::Vector2d(6, -8));
}

// ---- elevation ---------------------------------------------------------------------------------
TEST(CurveElevation, TypesFollowTheDegree) {
  static_assert(std::is_same_v<decltype(Curve<2, 5>().elevate<3>()), Curve<2, 8>>);
  static_assert(std::is_same_v<decltype(Curve<2, 0>().elevate<1>()), Curve<2, 1>>);
  static_assert(std::is_same_v<decltype(Curve<2>().elevate<3>()), Curve<2>>);
  static_assert(std::is_same_v<decltype(Curve<2, 5>().elevate(3)), Curve<2>>);
  static_assert(std::is_same_v<decltype(Curve<3, 10>().derivative()), Curve<3, 9>>);
  static_assert(std::is_same_v<decltype(Curve<3, 0>().derivative()), Curve<3, 0>>);
  static_assert(std::is_same_v<decltype(Curve<3, 10>().antiderivative()), Curve<3, 11>>);
  static_assert(std::is_same_v<decltype(Curve<1, 3>().derivative_same_degree()), Curve<1, 3>>);
  SUCCEED();
}

TEST(CurveElevation, OfALineByHand) {
  // The line −1 → 3 at degree 2 has control points −1, 1, 3 (Property A.4).
  const Curve<1, 1> line(Eigen::RowVector2d(-1, 3), 1e3, 1e3 + 4.0);
  const Curve<1, 2> quadratic = line.elevate<1>();
  EXPECT_NEAR(quadratic.control_points()(1), 1.0, kRelTol);
  EXPECT_EQ(quadratic.t0(), line.t0());
  EXPECT_EQ(quadratic.tf(), line.tf());
  const Curve<1> dyn = line.elevate(1);
  EXPECT_NEAR((dyn.control_points() - quadratic.control_points()).cwiseAbs().maxCoeff(), 0.0,
              kRelTol);
  EXPECT_EQ(line.elevate(0).control_points(), line.control_points());
  EXPECT_EQ(line.elevate_to(1).degree(), 1);
  // A constant stays a constant.
  const Curve<2, 0> constant(Eigen::Vector2d(3, -4), 5.0, 6.0);
  const Curve<2, 4> c4 = constant.elevate<4>();
  for (int k = 0; k <= 4; ++k)
    EXPECT_NEAR((c4.control_point(k) - constant.start()).norm(), 0.0, kRelTol * 5);
}

TEST(CurveElevation, RejectsNegativeElevationAndLowerTargets) {
  const Curve<1, 1> line(Eigen::RowVector2d(-1, 3), 0.0, 4.0);
  EXPECT_TRUE(contains(invalid_argument_message([&] { line.elevate(-1); }), "-1"));
  const std::string why = invalid_argument_message([&] { Curve<1>(line).elevate_to(0); });
  EXPECT_TRUE(contains(why, "0")) << why;
  EXPECT_TRUE(contains(why, "1")) << why;
}

// ---- split and restrict ------------------------------------------------------------------------
TEST(CurveSplit, PiecesMeetAndKeepTheCurve) {
  const double a = 1e3, b = 1e3 + 2.0;
  const auto c = t_squared_on(a, b);
  const auto [left, right] = c.split(a + 0.5);
  EXPECT_EQ(left.t0(), a);
  EXPECT_EQ(left.tf(), a + 0.5);
  EXPECT_EQ(right.t0(), a + 0.5);
  EXPECT_EQ(right.tf(), b);
  EXPECT_EQ(left.end(), right.start());
  EXPECT_NEAR(left(a + 0.25)(0), (a + 0.25) * (a + 0.25), kRelTol * b * b);
  EXPECT_NEAR(right(a + 1.5)(0), (a + 1.5) * (a + 1.5), kRelTol * b * b);
  // Degree 0 splits into two copies of the constant.
  const Curve<2, 0> constant(Eigen::Vector2d(3, -4), 5.0, 6.0);
  const auto [l0, r0] = constant.split(5.25);
  EXPECT_EQ(l0.start(), constant.start());
  EXPECT_EQ(r0.start(), constant.start());
}

TEST(CurveSplit, RejectsTimesAtOrOutsideTheEndsNamingThem) {
  const auto c = t_squared_on(1000.0, 1002.0);
  for (const double t : {1000.0, 1002.0, 999.5, 1002.75, -1.0, kNaN, kInf}) {
    const std::string why = invalid_argument_message([&] { c.split(t); });
    EXPECT_TRUE(contains(why, "1000")) << why;
    EXPECT_TRUE(contains(why, "1002")) << why;
  }
  EXPECT_TRUE(contains(invalid_argument_message([&] { c.split(1002.75); }), "1002.75"));
  EXPECT_TRUE(contains(invalid_argument_message([&] { c.split(999.5); }), "999.5"));
  // A time just beyond the end, which the old 6-digit formatting printed as the end itself.
  const double just_after = std::nextafter(1002.0, 2000.0);
  const std::string why = invalid_argument_message([&] { c.split(just_after); });
  EXPECT_TRUE(contains(why, "1002.0000000000001")) << why;
}

TEST(CurveRestrict, KeepsTheCurveOnTheSubInterval) {
  const double a = 1e3, b = 1e3 + 2.0;
  const auto c = t_squared_on(a, b);
  const auto inner = c.restrict(a + 0.5, a + 1.5);
  EXPECT_EQ(inner.t0(), a + 0.5);
  EXPECT_EQ(inner.tf(), a + 1.5);
  EXPECT_NEAR(inner.start()(0), (a + 0.5) * (a + 0.5), kRelTol * b * b);
  EXPECT_NEAR(inner.end()(0), (a + 1.5) * (a + 1.5), kRelTol * b * b);
  EXPECT_NEAR(inner(a + 1.0)(0), (a + 1.0) * (a + 1.0), kRelTol * b * b);
  // The whole interval gives the curve itself; one end at the boundary uses one subdivision.
  EXPECT_EQ(c.restrict(a, b).control_points(), c.control_points());
  EXPECT_NEAR(c.restrict(a, a + 1.0).end()(0), (a + 1.0) * (a + 1.0), kRelTol * b * b);
  EXPECT_NEAR(c.restrict(a + 1.0, b).start()(0), (a + 1.0) * (a + 1.0), kRelTol * b * b);
}

TEST(CurveRestrict, RejectsBadSubIntervalsNamingThem) {
  const auto c = t_squared_on(1000.0, 1002.0);
  const std::pair<double, double> bad[] = {{999.0, 1001.0},  {1000.5, 1002.5}, {1001.0, 1001.0},
                                           {1001.5, 1000.5}, {kNaN, 1001.0},   {1000.5, kNaN},
                                           {-kInf, kInf}};
  for (const auto& interval : bad) {  // (clang 14 cannot capture a structured binding)
    const std::string why =
        invalid_argument_message([&] { c.restrict(interval.first, interval.second); });
    EXPECT_TRUE(contains(why, "1000")) << why;
    EXPECT_TRUE(contains(why, "1002")) << why;
  }
  EXPECT_TRUE(contains(invalid_argument_message([&] { c.restrict(1001.5, 1000.25); }), "1000.25"));
}

// ---- arithmetic and time alignment (Property A.5, Eq. 27) --------------------------------------
TEST(CurveArithmetic, ResultTypesFollowTheDegrees) {
  using C25 = Curve<2, 5>;
  using C23 = Curve<2, 3>;
  using C2d = Curve<2>;
  static_assert(std::is_same_v<decltype(vb::sum(C25(), C23())), std::optional<C25>>);
  static_assert(std::is_same_v<decltype(vb::difference(C23(), C25())), std::optional<C25>>);
  static_assert(std::is_same_v<decltype(vb::sum(C25(), C2d())), std::optional<C2d>>);
  static_assert(std::is_same_v<decltype(vb::product(Curve<1, 3>(), Curve<1, 4>())),
                               std::optional<Curve<1, 7>>>);
  static_assert(std::is_same_v<decltype(vb::dot(C25(), C23())), std::optional<Curve<1, 8>>>);
  static_assert(std::is_same_v<decltype(vb::cross(C25(), C23())), std::optional<Curve<1, 8>>>);
  static_assert(std::is_same_v<decltype(vb::squared_norm(C25())), Curve<1, 10>>);
  static_assert(std::is_same_v<decltype(vb::squared_norm(C2d())), Curve<1>>);
  SUCCEED();
}

TEST(CurveArithmetic, ProductOfDifferentDegreesByHand) {
  // t on [1, 3] (degree 1) times t² (degree 2) is t³ (degree 3): m ≠ n.
  const Curve<1, 1> t(Eigen::RowVector2d(1, 3), 1.0, 3.0);
  const auto t2 = t_squared_on(1.0, 3.0);
  const auto t3 = vb::product(t, t2);
  ASSERT_TRUE(t3.has_value());
  EXPECT_EQ(t3->degree(), 3);
  for (const double x : {1.0, 1.3, 2.0, 2.9, 3.0})
    EXPECT_NEAR((*t3)(x)(0), x * x * x, kRelTol * 27);
  // In power form t³ = (1 + 2s)³: control points 1, 3, 9, 27 (endpoints and the blossom).
  EXPECT_NEAR(t3->control_points()(1), 3.0, kRelTol * 27);
  EXPECT_NEAR(t3->control_points()(2), 9.0, kRelTol * 27);
}

TEST(CurveArithmetic, SquaredNormInOneDimensionIsTheSquare) {
  // ‖p‖² of the constant 3 is 9, not 18 (the published 1-D version doubled it).
  const Curve<1, 0> three(Eigen::Matrix<double, 1, 1>(3.0), 0.0, 2.0);
  EXPECT_NEAR(vb::squared_norm(three)(1.0)(0), 9.0, kRelTol * 9);
  const Curve<2, 1> p(Eigen::Matrix2d{{3, 0}, {0, 4}}, 0.0, 1.0);  // (3(1−s), 4s)
  const Curve<1, 2> n2 = vb::squared_norm(p);
  EXPECT_NEAR(n2(0.0)(0), 9.0, kRelTol * 16);
  EXPECT_NEAR(n2(1.0)(0), 16.0, kRelTol * 16);
  EXPECT_NEAR(n2(0.5)(0), 1.5 * 1.5 + 2.0 * 2.0, kRelTol * 16);
}

TEST(CurveArithmetic, CrossAndDotByHand) {
  // a = (1, 0) constant, b(s) = (0, s) on [10, 12]: a × b = s, a · b = 0.
  const Curve<2, 0> a(Eigen::Vector2d(1, 0), 10.0, 12.0);
  const Curve<2, 1> b(Eigen::Matrix2d{{0, 0}, {0, 1}}, 10.0, 12.0);
  const auto x = vb::cross(a, b);
  const auto d = vb::dot(a, b);
  ASSERT_TRUE(x && d);
  EXPECT_NEAR((*x)(11.0)(0), 0.5, kRelTol);
  EXPECT_NEAR((*d)(11.0)(0), 0.0, kRelTol);
  const auto minus = vb::cross(b, a);
  EXPECT_NEAR((*minus)(11.5)(0), -0.75, kRelTol);
}

TEST(CurveArithmetic, SumOnTheCommonInterval) {
  // t² on [1000, 1004] plus the constant 1 on [1001, 1010]: defined on [1001, 1004].
  const auto a = t_squared_on(1000.0, 1004.0);
  const Curve<1, 0> one(Eigen::Matrix<double, 1, 1>(1.0), 1001.0, 1010.0);
  const auto s = vb::sum(a, one);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->t0(), 1001.0);
  EXPECT_EQ(s->tf(), 1004.0);
  EXPECT_EQ(s->degree(), 2);
  EXPECT_NEAR((*s)(1002.5)(0), 1002.5 * 1002.5 + 1.0, kRelTol * 1004 * 1004);
  const auto d = vb::difference(one, a);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR((*d)(1003.0)(0), 1.0 - 1003.0 * 1003.0, kRelTol * 1004 * 1004);
}

TEST(CurveArithmetic, DisjointOrTouchingIntervalsGiveNullopt) {
  const Curve<2, 2> a(Eigen::Matrix<double, 2, 3>::Ones(), 1e3, 1e3 + 1.0);
  const Curve<2> touching(Eigen::MatrixXd::Ones(2, 4), 1e3 + 1.0, 1e3 + 2.0);
  const Curve<2> before(Eigen::MatrixXd::Ones(2, 2), 0.0, 999.0);
  for (const Curve<2>& b : {touching, before}) {
    EXPECT_FALSE(vb::time_aligned(a, b));
    EXPECT_FALSE(vb::sum(a, b));
    EXPECT_FALSE(vb::sum(b, a));
    EXPECT_FALSE(vb::difference(a, b));
    EXPECT_FALSE(vb::dot(a, b));
    EXPECT_FALSE(vb::cross(a, b));
    EXPECT_FALSE(vb::product(a.coordinate(0), b.coordinate(1)));
  }
}

TEST(CurveArithmetic, CoincidentCurvesHaveTheZeroDifference) {
  vigil::test::Rng rng(0xC0'0002);
  for (int trial = 0; trial < 200; ++trial) {
    const auto c = vigil::test::random_curve<3, Dynamic>(rng);
    // The same representation: exactly the zero polynomial, at the same degree and interval.
    const auto same = vb::difference(c, c);
    ASSERT_TRUE(same.has_value());
    EXPECT_EQ(same->degree(), c.degree());
    EXPECT_EQ(same->t0(), c.t0());
    EXPECT_EQ(same->tf(), c.tf());
    EXPECT_TRUE(same->control_points().isZero(0.0)) << vigil::test::describe(c);
    // The same polynomial written differently (elevated, or restricted to a sub-interval): zero
    // to rounding (convex combinations: ~n u max|c|; see the property tests' kRoundoffTol).
    const double tol = 1e-12 * vigil::test::magnitude_of(c);
    const auto elevated = vb::difference(c, c.elevate(3));
    ASSERT_TRUE(elevated.has_value());
    EXPECT_LE(elevated->control_points().cwiseAbs().maxCoeff(), tol) << vigil::test::describe(c);
    const double a = c.t0() + 0.25 * c.duration(), b = c.t0() + 0.5 * c.duration();
    const auto part = vb::difference(c.restrict(a, b), c);
    ASSERT_TRUE(part.has_value());
    EXPECT_EQ(part->t0(), a);
    EXPECT_EQ(part->tf(), b);
    EXPECT_LE(part->control_points().cwiseAbs().maxCoeff(), tol) << vigil::test::describe(c);
  }
}

TEST(CurveArithmetic, TimeAlignedRestrictsBothToTheOverlap) {
  const auto a = t_squared_on(0.0, 4.0);
  const Curve<1, 1> b(Eigen::RowVector2d(0, 1), 1.0, 6.0);
  const auto al = vb::time_aligned(a, b);
  ASSERT_TRUE(al.has_value());
  EXPECT_EQ(al->first.t0(), 1.0);
  EXPECT_EQ(al->first.tf(), 4.0);
  EXPECT_EQ(al->second.t0(), 1.0);
  EXPECT_EQ(al->second.tf(), 4.0);
  EXPECT_NEAR(al->first(2.0)(0), 4.0, kRelTol * 16);
  EXPECT_NEAR(al->second(4.0)(0), 0.6, kRelTol);
}
