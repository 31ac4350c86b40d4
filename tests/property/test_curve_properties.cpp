// Randomised invariants of curve.hpp from fixed seeds: every property runs over 12 000 random
// curves (3 000 of dynamic degree 0–25 in each of 1, 2 and 3 dimensions, and 600 of each fixed
// instantiation Curve<1,0>, Curve<1,1>, Curve<2,5>, Curve<3,10>, Curve<2,25>) on random
// intervals other than [0, 1], with t0 near 0, at 0, or far from it (≈ ±1e3, ≈ 1e5).
//
// References are independent of the code under test: pointwise values of the original curves
// (de Casteljau), central finite differences, and Gauss–Legendre quadrature whose nodes are
// computed here by Newton's method on the Legendre polynomial.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "support/random_curves.hpp"
#include "vigil/bernstein/curve.hpp"

namespace vb = vigil::bernstein;
using vb::Curve;
using vb::Dynamic;
using vigil::test::describe;
using vigil::test::Interval;
using vigil::test::magnitude_of;
using vigil::test::Rng;

namespace {

// ---- tolerances --------------------------------------------------------------------------------
constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2u, u = 2^-53 ≈ 1.1e-16

// Pointwise agreement of two representations of one polynomial (elevation, subdivision,
// restriction, Eq. 27 products, sums, dot/cross/‖·‖²), relative to the coefficient magnitude
// max|c| (for products: the product of the factors' magnitudes). Every algorithm involved forms
// convex combinations (de Casteljau, the elevation matrix whose rows sum to 1, the Eq. 27 weights
// that sum to 1 by Vandermonde's identity), so each value carries at most ~(n+1)u·max|c| of
// rounding per stage with n ≤ 50 here, i.e. ~1e-14 for a couple of stages. 1e-12 leaves a margin
// of ~100, while a wrong formula (e.g. Eq. 27 for m ≠ n as published) errs by O(1)·max|c|.
constexpr double kRoundoffTol = 1e-12;

// Finite differences, relative to the derivative bound M_k = n!/(n−k)! · 2^k max|c| / T^k
// (|Δ^k c| ≤ 2^k max|c|). The 6th-order central difference with step h = 2^⌊log2(1e-3 T)⌋
// (so h/T ∈ (5e-4, 1e-3]) has truncation error h^6/140 · |f^(7)| ≤ (1e-3)^6/140 · n^6 · 2^6 ·
// M_k ≈ 1e-10 M_k for n ≤ 26, and rounding error ≈ 1.8 δ/h with δ ≈ 30u·M_{k−1}, i.e.
// ≤ 1.8 · 30u · T/(2h) · M_k ≈ 3e-12 M_k. 1e-8 leaves a margin of ~100 over the truncation bound
// (a wrong factor n or T is off by O(1)·M_k).
constexpr double kFiniteDifferenceTol = 1e-8;

// Quadrature against the closed-form integral, relative to T·max|c|: the 26-point Gauss–
// Legendre rule is exact for degree ≤ 51 and its weights sum to 2, so the only error is rounding,
// ~30u·T·max|c|; 1e-12 leaves a margin of ~300. A separate term accounts for the time
// resolution: a quadrature node t_i can only be represented to δt = eps·max(|t0|, |tf|), which
// moves the sampled value by up to |ṗ|·δt ≤ 2n·max|c|/T · δt and the integral by 2n·max|c|·δt
// (≈ 1e-8 T max|c| for t0 = 1e5, T = 1/64, n = 25); kTimeResolutionSafety = 4 covers the
// roundings in forming the node.
constexpr double kQuadratureTol = 1e-12;
constexpr double kTimeResolutionSafety = 4.0;

// Evaluation points per case: the two end points and this many random interior times.
constexpr int kInteriorSamples = 6;

// ---- the instantiations under test -------------------------------------------------------------
template <int D, int N>
struct Kind {
  static constexpr int kDim = D;
  static constexpr int kDegree = N;
  static constexpr int kCases = N == Dynamic ? 3000 : 600;
};

using Kinds = ::testing::Types<Kind<1, Dynamic>, Kind<2, Dynamic>, Kind<3, Dynamic>, Kind<1, 0>,
                               Kind<1, 1>, Kind<2, 5>, Kind<3, 10>, Kind<2, 25>>;

/// A fixed seed per (property, instantiation), so each property sees its own curves and any
/// failure can be replayed by running one test.
std::uint64_t seed_for(int property, int dim, int degree) {
  return 0x76'69'67'69'6C'00'00'00ull + static_cast<std::uint64_t>(property) * 1'000'003ull +
         static_cast<std::uint64_t>(dim) * 1'009ull + static_cast<std::uint64_t>(degree + 1);
}

// ---- helpers -----------------------------------------------------------------------------------
template <class A, class B>
double max_abs_diff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// Both ends and kInteriorSamples random times of [lo, hi].
std::vector<double> sample_times(Rng& rng, double lo, double hi) {
  std::vector<double> times{lo, hi};
  for (int j = 0; j < kInteriorSamples; ++j) times.push_back(lo + (hi - lo) * rng.unit());
  for (double& t : times) t = std::min(std::max(t, lo), hi);
  return times;
}
template <class C>
std::vector<double> sample_times(Rng& rng, const C& c) {
  return sample_times(rng, c.t0(), c.tf());
}

/// A random degree in [0, kMaxRandomDegree] other than n.
int other_degree(Rng& rng, int n) {
  int m = rng.integer(0, vigil::test::kMaxRandomDegree - 1);
  if (m >= n) ++m;
  return m;
}

double falling_factorial(int n, int k) {
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= n - i;
  return f;
}

/// Bound M_k on |p^(k)| over [t0, tf]: n!/(n−k)! · 2^k · max|c| / T^k (0 when k > n).
double derivative_bound(int n, int k, double magnitude, double duration) {
  if (k > n) return 0.0;
  return falling_factorial(n, k) * std::ldexp(magnitude, k) / std::pow(duration, k);
}

/// Largest power of two ≤ x (x > 0): a step that is exact on a grid of its multiples.
double power_of_two_below(double x) {
  int e = 0;
  std::frexp(x, &e);
  return std::ldexp(1.0, e - 1);
}

/// A finite-difference step for a curve of duration T and a time near `t` on its grid, so that
/// t ± j h are exact doubles (the step must not be blurred by rounding t + h when t0 ≈ 1e5).
std::pair<double, double> difference_grid(Rng& rng, double t0, double duration) {
  const double h = power_of_two_below(1e-3 * duration);
  const double t = std::round((t0 + duration * rng.uniform(0.01, 0.99)) / h) * h;
  return {t, h};
}

/// 6th-order central difference f'(t) ≈ [45(f₁ − f₋₁) − 9(f₂ − f₋₂) + (f₃ − f₋₃)] / (60h),
/// error −h^6 f^(7)/140.
template <class F>
auto central_difference(const F& f, double t, double h) {
  return ((45.0 * (f(t + h) - f(t - h)) - 9.0 * (f(t + 2 * h) - f(t - 2 * h)) +
           (f(t + 3 * h) - f(t - 3 * h))) /
          (60.0 * h))
      .eval();
}

/// Gauss–Legendre nodes and weights on [−1, 1] by Newton's method on P_n (three-term recurrence
/// k P_k = (2k−1) x P_{k−1} − (k−1) P_{k−2}), from Tricomi's initial guesses.
struct Quadrature {
  std::vector<double> nodes;
  std::vector<double> weights;
};

Quadrature gauss_legendre(int n) {
  constexpr double kPi = 3.14159265358979323846;
  Quadrature q;
  for (int i = 1; i <= n; ++i) {
    double x = std::cos(kPi * (i - 0.25) / (n + 0.5));
    double dp = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-17) break;
    }
    // Recompute P_n' at the converged node for the weight.
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1.0);
    q.nodes.push_back(x);
    q.weights.push_back(2.0 / ((1.0 - x * x) * dp * dp));
  }
  return q;
}

/// 26 points: exact for polynomials of degree ≤ 51, which covers products of two degree-25 curves.
constexpr int kQuadraturePoints = 26;
const Quadrature& quadrature() {
  static const Quadrature q = gauss_legendre(kQuadraturePoints);
  return q;
}

/// ∫_a^b f(t) dt by the Gauss–Legendre rule.
template <class F>
auto integrate(const F& f, double a, double b) {
  const Quadrature& q = quadrature();
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  auto sum = (q.weights[0] * f(mid + half * q.nodes[0])).eval();
  for (size_t i = 1; i < q.nodes.size(); ++i) sum += q.weights[i] * f(mid + half * q.nodes[i]);
  return (half * sum).eval();
}

/// Tolerance of a quadrature reference for a degree-n integrand with coefficient magnitude
/// `magnitude` over [a, b] (see kQuadratureTol), plus `extra` absolute.
double quadrature_tolerance(int n, double magnitude, double a, double b, double extra = 0.0) {
  const double dt = kEps * std::max(std::abs(a), std::abs(b));
  return kQuadratureTol * (b - a) * magnitude + kTimeResolutionSafety * 2.0 * n * magnitude * dt +
         extra;
}

template <class T>
class CurveProperty : public ::testing::Test {};
TYPED_TEST_SUITE(CurveProperty, Kinds);

/// Checks elevate<R>() of one curve: type, degree, agreement with elevate(R), values.
template <int R, class C>
void check_compile_time_elevation(const C& c, const std::vector<double>& times, double tol) {
  constexpr int D = C::kDim;
  const auto e = c.template elevate<R>();
  static_assert(std::is_same_v<std::remove_const_t<decltype(e)>,
                               Curve<D, (C::kDegree == Dynamic ? Dynamic : C::kDegree + R)>>);
  ASSERT_EQ(e.degree(), c.degree() + R);
  ASSERT_EQ(e.t0(), c.t0());
  ASSERT_EQ(e.tf(), c.tf());
  ASSERT_LE(max_abs_diff(e.control_points(), c.elevate(R).control_points()), tol)
      << "elevate<" << R << "> vs elevate(" << R << ") for\n"
      << describe(c);
  for (const double t : times)
    ASSERT_LE(max_abs_diff(e(t), c(t)), tol) << "elevate<" << R << "> at t = " << t << " for\n"
                                             << describe(c);
}

}  // namespace

// ---- the quadrature reference itself -----------------------------------------------------------
TEST(CurvePropertyQuadrature, GaussLegendreIsExactForDegreeUpTo51) {
  const Quadrature& q = quadrature();
  ASSERT_EQ(static_cast<int>(q.nodes.size()), kQuadraturePoints);
  for (int k = 0; k <= 2 * kQuadraturePoints - 1; ++k) {
    double sum = 0.0;
    for (int i = 0; i < kQuadraturePoints; ++i) sum += q.weights[i] * std::pow(q.nodes[i], k);
    const double exact = k % 2 == 0 ? 2.0 / (k + 1) : 0.0;
    EXPECT_NEAR(sum, exact, 1e-14) << "x^" << k;
  }
  double total = 0.0;
  for (const double w : q.weights) {
    EXPECT_GT(w, 0.0);
    total += w;
  }
  EXPECT_NEAR(total, 2.0, 1e-14);
  for (const double x : q.nodes) EXPECT_LT(std::abs(x), 1.0);
}

// ---- Property A.4: elevation -------------------------------------------------------------------
TYPED_TEST(CurveProperty, ElevationByRandomOrderKeepsThePolynomial) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(1, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    const int n = c.degree(), r = rng.integer(0, 12);
    const Curve<D> e = c.elevate(r);
    ASSERT_EQ(e.degree(), n + r);
    ASSERT_EQ(e.t0(), c.t0());
    ASSERT_EQ(e.tf(), c.tf());
    ASSERT_EQ(c.elevate_to(n + r).control_points(), e.control_points());
    const double tol = kRoundoffTol * magnitude_of(c);
    // Elevated control points stay in the hull of the originals (rows of E are convex weights).
    ASSERT_LE(e.control_points().maxCoeff(), c.control_points().maxCoeff() + tol);
    ASSERT_GE(e.control_points().minCoeff(), c.control_points().minCoeff() - tol);
    for (const double t : sample_times(rng, c))
      ASSERT_LE(max_abs_diff(e(t), c(t)), tol)
          << "case " << i << ", r = " << r << ", t = " << t << "\n"
          << describe(c);
  }
}

TYPED_TEST(CurveProperty, CompileTimeElevationKeepsThePolynomial) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(2, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    const std::vector<double> times = sample_times(rng, c);
    const double tol = kRoundoffTol * magnitude_of(c);
    ASSERT_NO_FATAL_FAILURE(check_compile_time_elevation<0>(c, times, tol));
    ASSERT_NO_FATAL_FAILURE(check_compile_time_elevation<1>(c, times, tol));
    ASSERT_NO_FATAL_FAILURE(check_compile_time_elevation<4>(c, times, tol));
    ASSERT_NO_FATAL_FAILURE(check_compile_time_elevation<9>(c, times, tol));
  }
}

// ---- subdivision -------------------------------------------------------------------------------
TYPED_TEST(CurveProperty, SplitPiecesReproduceTheCurve) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(3, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    const double ts = vigil::test::random_time(rng, c, 0.001, 0.999);
    const auto [left, right] = c.split(ts);
    static_assert(std::is_same_v<std::remove_const_t<decltype(left)>, Curve<D, N>>);
    ASSERT_EQ(left.t0(), c.t0());
    ASSERT_EQ(left.tf(), ts);
    ASSERT_EQ(right.t0(), ts);
    ASSERT_EQ(right.tf(), c.tf());
    ASSERT_EQ(left.degree(), c.degree());
    // Property A.1 on both pieces; the pieces share the split point exactly.
    ASSERT_EQ(left.start(), c.start());
    ASSERT_EQ(right.end(), c.end());
    ASSERT_EQ(left.end(), right.start());
    const double tol = kRoundoffTol * magnitude_of(c);
    for (const double t : sample_times(rng, left))
      ASSERT_LE(max_abs_diff(left(t), c(t)), tol)
          << "case " << i << ", left of " << ts << ", t = " << t << "\n"
          << describe(c);
    for (const double t : sample_times(rng, right))
      ASSERT_LE(max_abs_diff(right(t), c(t)), tol)
          << "case " << i << ", right of " << ts << ", t = " << t << "\n"
          << describe(c);
  }
}

TYPED_TEST(CurveProperty, RestrictReproducesTheCurveOnTheSubInterval) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(4, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    double a = vigil::test::random_time(rng, c), b = vigil::test::random_time(rng, c);
    if (a > b) std::swap(a, b);
    if (rng.chance(1, 8)) a = c.t0();  // one end, or both, on the boundary
    if (rng.chance(1, 8)) b = c.tf();
    if (!(a < b)) continue;
    const Curve<D, N> q = c.restrict(a, b);
    ASSERT_EQ(q.t0(), a);
    ASSERT_EQ(q.tf(), b);
    ASSERT_EQ(q.degree(), c.degree());
    const double tol = kRoundoffTol * magnitude_of(c);
    for (const double t : sample_times(rng, q))
      ASSERT_LE(max_abs_diff(q(t), c(t)), tol)
          << "case " << i << ", [" << a << ", " << b << "], t = " << t << "\n"
          << describe(c);
  }
}

// ---- Eq. 27 and the other products -------------------------------------------------------------
TYPED_TEST(CurveProperty, ProductOfDifferentDegreesIsThePointwiseProduct) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(5, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    const Curve<1, N> a = c.coordinate(rng.integer(0, D - 1));
    const int n = a.degree(), m = other_degree(rng, n);
    const Interval overlap = vigil::test::random_overlapping_interval(rng, {a.t0(), a.tf()});
    const auto b = vigil::test::random_curve_on<1, Dynamic>(rng, overlap, m);
    const double lo = std::max(a.t0(), b.t0()), hi = std::min(a.tf(), b.tf());
    const double tol = kRoundoffTol * magnitude_of(a) * magnitude_of(b);
    const auto ab = vb::product(a, b);
    const auto ba = vb::product(b, a);
    ASSERT_TRUE(ab && ba);
    ASSERT_EQ(ab->degree(), m + n);
    ASSERT_EQ(ab->t0(), lo);
    ASSERT_EQ(ab->tf(), hi);
    for (const double t : sample_times(rng, lo, hi)) {
      const double exact = a(t)(0) * b(t)(0);
      ASSERT_NEAR((*ab)(t)(0), exact, tol)
          << "case " << i << ", degrees " << n << " × " << m << ", t = " << t << "\n"
          << describe(a) << "\n"
          << describe(b);
      ASSERT_NEAR((*ba)(t)(0), exact, tol) << "case " << i << " (reversed)";
    }
    // A fixed-degree factor keeps the product's degree fixed at compile time (3 ≠ every N here).
    const auto b3 = vigil::test::random_curve_on<1, 3>(rng, overlap, 3);
    const auto ab3 = vb::product(a, b3);
    static_assert(std::is_same_v<std::remove_const_t<decltype(ab3)>,
                                 std::optional<Curve<1, (N == Dynamic ? Dynamic : N + 3)>>>);
    ASSERT_TRUE(ab3);
    const double tol3 = kRoundoffTol * magnitude_of(a) * magnitude_of(b3);
    for (const double t : sample_times(rng, lo, hi))
      ASSERT_NEAR((*ab3)(t)(0), a(t)(0) * b3(t)(0), tol3) << "case " << i << ", t = " << t;
  }
}

TYPED_TEST(CurveProperty, DotCrossAndSquaredNormArePointwise) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(6, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto a = vigil::test::random_curve<D, N>(rng);
    const Interval overlap = vigil::test::random_overlapping_interval(rng, {a.t0(), a.tf()});
    const auto b = vigil::test::random_curve_on<D, Dynamic>(
        rng, overlap, vigil::test::random_degree<Dynamic>(rng));
    const double lo = std::max(a.t0(), b.t0()), hi = std::min(a.tf(), b.tf());
    const double ma = magnitude_of(a), mb = magnitude_of(b);
    const auto d = vb::dot(a, b);
    ASSERT_TRUE(d);
    ASSERT_EQ(d->degree(), a.degree() + b.degree());
    ASSERT_EQ(d->t0(), lo);
    ASSERT_EQ(d->tf(), hi);
    // ‖p‖² is p·p of one curve: degree 2n on its own interval (in 1-D: p², not 2p²).
    const Curve<1, (N == Dynamic ? Dynamic : 2 * N)> sq = vb::squared_norm(a);
    ASSERT_EQ(sq.degree(), 2 * a.degree());
    ASSERT_EQ(sq.t0(), a.t0());
    ASSERT_EQ(sq.tf(), a.tf());
    for (const double t : sample_times(rng, lo, hi))
      ASSERT_NEAR((*d)(t)(0), a(t).dot(b(t)), kRoundoffTol * D * ma * mb)
          << "case " << i << ", t = " << t << "\n"
          << describe(a) << "\n"
          << describe(b);
    for (const double t : sample_times(rng, a))
      ASSERT_NEAR(sq(t)(0), a(t).squaredNorm(), kRoundoffTol * D * ma * ma)
          << "case " << i << ", t = " << t << "\n"
          << describe(a);
    if constexpr (D == 2) {
      const auto x = vb::cross(a, b);
      ASSERT_TRUE(x);
      ASSERT_EQ(x->degree(), a.degree() + b.degree());
      ASSERT_EQ(x->t0(), lo);
      ASSERT_EQ(x->tf(), hi);
      for (const double t : sample_times(rng, lo, hi)) {
        const Eigen::Vector2d pa = a(t), pb = b(t);
        ASSERT_NEAR((*x)(t)(0), pa.x() * pb.y() - pa.y() * pb.x(), kRoundoffTol * 2 * ma * mb)
            << "case " << i << ", t = " << t << "\n"
            << describe(a) << "\n"
            << describe(b);
      }
    }
  }
}

// ---- Property A.5: sums with time alignment ----------------------------------------------------
TYPED_TEST(CurveProperty, SumAndDifferenceArePointwiseOnTheCommonInterval) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(7, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto a = vigil::test::random_curve<D, N>(rng);
    const Interval overlap = vigil::test::random_overlapping_interval(rng, {a.t0(), a.tf()});
    const auto b = vigil::test::random_curve_on<D, Dynamic>(
        rng, overlap, vigil::test::random_degree<Dynamic>(rng));
    const auto same_kind = vigil::test::random_curve_on<D, N>(
        rng, vigil::test::random_overlapping_interval(rng, {a.t0(), a.tf()}),
        vigil::test::random_degree<N>(rng));
    const double lo = std::max(a.t0(), b.t0()), hi = std::min(a.tf(), b.tf());
    const double tol = kRoundoffTol * (magnitude_of(a) + magnitude_of(b));
    const auto s = vb::sum(a, b), s2 = vb::sum(b, a);
    const auto d = vb::difference(a, b), d2 = vb::difference(b, a);
    ASSERT_TRUE(s && s2 && d && d2);
    for (const auto* r : {&*s, &*s2, &*d, &*d2}) {
      ASSERT_EQ(r->degree(), std::max(a.degree(), b.degree()));
      ASSERT_EQ(r->t0(), lo);
      ASSERT_EQ(r->tf(), hi);
    }
    for (const double t : sample_times(rng, lo, hi)) {
      const auto pa = a(t), pb = b(t);
      ASSERT_LE(max_abs_diff((*s)(t), pa + pb), tol) << "case " << i << ", t = " << t << "\n"
                                                     << describe(a) << "\n"
                                                     << describe(b);
      ASSERT_LE(max_abs_diff((*s2)(t), pa + pb), tol) << "case " << i << ", t = " << t;
      ASSERT_LE(max_abs_diff((*d)(t), pa - pb), tol) << "case " << i << ", t = " << t;
      ASSERT_LE(max_abs_diff((*d2)(t), pb - pa), tol) << "case " << i << ", t = " << t;
    }
    // Same instantiation on both sides: the result keeps the fixed degree.
    const auto ss = vb::sum(a, same_kind);
    static_assert(std::is_same_v<std::remove_const_t<decltype(ss)>, std::optional<Curve<D, N>>>);
    ASSERT_TRUE(ss);
    const double lo2 = std::max(a.t0(), same_kind.t0()), hi2 = std::min(a.tf(), same_kind.tf());
    const double tol2 = kRoundoffTol * (magnitude_of(a) + magnitude_of(same_kind));
    for (const double t : sample_times(rng, lo2, hi2))
      ASSERT_LE(max_abs_diff((*ss)(t), a(t) + same_kind(t)), tol2) << "case " << i;
  }
}

TYPED_TEST(CurveProperty, DisjointOrTouchingIntervalsGiveNullopt) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  Rng rng(seed_for(8, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto a = vigil::test::random_curve<D, N>(rng);
    // After a (touching at tf or with a gap), or before it (touching at t0 or with a gap).
    const double gap = rng.chance(1, 2) ? 0.0 : a.duration() * rng.uniform(0.001, 2.0);
    const double length = vigil::test::random_interval(rng).duration();
    const Interval other = rng.chance(1, 2) ? Interval{a.tf() + gap, a.tf() + gap + length}
                                            : Interval{a.t0() - gap - length, a.t0() - gap};
    const auto b = vigil::test::random_curve_on<D, Dynamic>(
        rng, other, vigil::test::random_degree<Dynamic>(rng));
    ASSERT_FALSE(vb::time_aligned(a, b)) << "case " << i;
    ASSERT_FALSE(vb::sum(a, b)) << "case " << i;
    ASSERT_FALSE(vb::difference(b, a)) << "case " << i;
    ASSERT_FALSE(vb::dot(a, b)) << "case " << i;
    ASSERT_FALSE(vb::product(a.coordinate(0), b.coordinate(D - 1))) << "case " << i;
    if constexpr (D == 2) {
      ASSERT_FALSE(vb::cross(b, a)) << "case " << i;
    }
  }
}

// ---- Property A.3, Eq. 14: derivatives ---------------------------------------------------------
TYPED_TEST(CurveProperty, DerivativesMatchCentralFiniteDifferences) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  using Point = Eigen::Matrix<double, D, 1>;
  Rng rng(seed_for(9, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    const int n = c.degree();
    const double T = c.duration(), mag = magnitude_of(c);
    // ṗ as a curve (Property A.3) and at the same degree (Eq. 14).
    const auto d1 = c.derivative();
    ASSERT_EQ(d1.degree(), std::max(n - 1, 0));
    ASSERT_EQ(d1.t0(), c.t0());
    ASSERT_EQ(d1.tf(), c.tf());
    const Curve<D, N> same = c.derivative_same_degree();
    ASSERT_EQ(same.degree(), n);
    ASSERT_EQ(same.t0(), c.t0());
    ASSERT_EQ(same.tf(), c.tf());
    for (int k = 1; k <= 4; ++k) {
      const auto [t, h] = difference_grid(rng, c.t0(), T);
      const Point exact = c.derivative_at(t, k);
      const Curve<D> dk = c.derivative(k);
      ASSERT_EQ(dk.degree(), std::max(n - k, 0));
      if (k > n) {
        ASSERT_TRUE(exact.isZero(0.0)) << "order " << k << " > degree, case " << i;
        ASSERT_TRUE(dk.control_points().isZero(0.0)) << "order " << k << " > degree, case " << i;
        continue;
      }
      const double bound = derivative_bound(n, k, mag, T);
      const Point fd =
          central_difference([&](double x) -> Point { return c.derivative_at(x, k - 1); }, t, h);
      ASSERT_LE(max_abs_diff(fd, exact), kFiniteDifferenceTol * bound)
          << "case " << i << ", order " << k << ", t = " << t << ", h = " << h << "\n"
          << describe(c);
      ASSERT_LE(max_abs_diff(dk(t), exact), kRoundoffTol * bound)
          << "derivative(" << k << "), case " << i << ", t = " << t << "\n"
          << describe(c);
      if (k == 1) {
        ASSERT_LE(max_abs_diff(d1(t), exact), kRoundoffTol * bound)
            << "derivative(), case " << i << ", t = " << t << "\n"
            << describe(c);
        ASSERT_LE(max_abs_diff(same(t), exact), kRoundoffTol * bound)
            << "derivative_same_degree(), case " << i << ", t = " << t << "\n"
            << describe(c);
        ASSERT_LE(max_abs_diff(same(t), fd), kFiniteDifferenceTol * bound)
            << "derivative_same_degree() vs finite difference, case " << i;
      }
      if (k == 2) {
        // The second derivative as the derivative of the derivative curve.
        ASSERT_LE(max_abs_diff(d1.derivative()(t), exact), kRoundoffTol * bound)
            << "derivative().derivative(), case " << i << ", t = " << t;
      }
    }
  }
}

// ---- antiderivative and Property A.2 -----------------------------------------------------------
TYPED_TEST(CurveProperty, AntiderivativeDifferentiatesBackAndIntegrates) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  using Point = Eigen::Matrix<double, D, 1>;
  Rng rng(seed_for(10, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    const int n = c.degree();
    const double T = c.duration(), mag = magnitude_of(c);
    Point v0;
    for (int dd = 0; dd < D; ++dd) v0(dd) = rng.uniform(-1.0, 1.0) * T * mag;
    const auto P = c.antiderivative(v0);
    static_assert(std::is_same_v<std::remove_const_t<decltype(P)>,
                                 Curve<D, (N == Dynamic ? Dynamic : N + 1)>>);
    ASSERT_EQ(P.degree(), n + 1);
    ASSERT_EQ(P.t0(), c.t0());
    ASSERT_EQ(P.tf(), c.tf());
    ASSERT_EQ(P.start(), v0);
    // Magnitude of P's control points: |C_k| ≤ |v0| + T·max|c|.
    const double magP = v0.cwiseAbs().maxCoeff() + T * mag;
    // Ṗ = p: differences of the C_k (each rounded to u·magP) scaled by (n+1)/T.
    ASSERT_LE(max_abs_diff(P.derivative().control_points(), c.control_points()),
              kRoundoffTol * (n + 1) * magP / T)
        << "case " << i << "\n"
        << describe(c);
    const auto [t, h] = difference_grid(rng, c.t0(), T);
    const Point fd = central_difference([&](double x) -> Point { return P(x); }, t, h);
    ASSERT_LE(max_abs_diff(fd, c(t)), kFiniteDifferenceTol * derivative_bound(n + 1, 1, magP, T))
        << "case " << i << ", t = " << t << "\n"
        << describe(c);
    // P(t) − P(t0) = ∫_{t0}^{t} p.
    const double tq = vigil::test::random_time(rng, c);
    const Point area = integrate([&](double x) -> Point { return c(x); }, c.t0(), tq);
    ASSERT_LE(max_abs_diff(P(tq) - v0, area),
              quadrature_tolerance(n, mag, c.t0(), c.tf(), kRoundoffTol * magP))
        << "case " << i << ", t = " << tq << "\n"
        << describe(c);
  }
}

TYPED_TEST(CurveProperty, IntegralMatchesGaussLegendreQuadrature) {
  constexpr int D = TypeParam::kDim, N = TypeParam::kDegree;
  using Point = Eigen::Matrix<double, D, 1>;
  Rng rng(seed_for(11, D, N));
  for (int i = 0; i < TypeParam::kCases; ++i) {
    const auto c = vigil::test::random_curve<D, N>(rng);
    const int n = c.degree();
    const double mag = magnitude_of(c);
    // Property A.2 (Eq. 26) with the interval length, for t0 ≠ 0.
    const Point reference = integrate([&](double x) -> Point { return c(x); }, c.t0(), c.tf());
    ASSERT_LE(max_abs_diff(c.integral(), reference), quadrature_tolerance(n, mag, c.t0(), c.tf()))
        << "case " << i << "\n"
        << describe(c);
    // The antiderivative's end value is the integral.
    ASSERT_LE(max_abs_diff(c.antiderivative()(c.tf()), c.integral()),
              kRoundoffTol * c.duration() * mag)
        << "case " << i << "\n"
        << describe(c);
    // Integral of an Eq. 27 product (degree up to 50) on a common interval.
    const Curve<1, N> a = c.coordinate(0);
    const Interval overlap = vigil::test::random_overlapping_interval(rng, {c.t0(), c.tf()});
    const auto b =
        vigil::test::random_curve_on<1, Dynamic>(rng, overlap, other_degree(rng, a.degree()));
    const auto ab = vb::product(a, b);
    ASSERT_TRUE(ab);
    const double mab = magnitude_of(a) * magnitude_of(b);
    const double area =
        integrate([&](double x) { return Eigen::Matrix<double, 1, 1>(a(x)(0) * b(x)(0)); },
                  ab->t0(), ab->tf())(0);
    ASSERT_NEAR(ab->integral()(0), area,
                quadrature_tolerance(ab->degree(), mab, ab->t0(), ab->tf()))
        << "case " << i << "\n"
        << describe(a) << "\n"
        << describe(b);
  }
}
