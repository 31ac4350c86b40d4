#pragma once
/// \file
/// Seeded random curves for the kernel's tests, identical on every platform.
///
/// std::mt19937_64 is specified bit-for-bit by the standard, but the standard distributions
/// (uniform_real_distribution, uniform_int_distribution, …) are not: libstdc++, libc++ and MSVC
/// turn the same engine output into different numbers. Everything here therefore maps the raw
/// 64-bit draws to numbers itself, with exact operations only (shifts, one multiplication by a
/// power of two, std::ldexp), so a seed names the same curves everywhere.
///
/// Test files pick a fixed seed per property; when a case fails, describe() prints everything
/// needed to rebuild it.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

#include "vigil/bernstein/curve.hpp"

namespace vigil::test {

/// The random source of every kernel test.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on [0, 1): the top 53 bits of one draw, scaled exactly.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }

  /// Uniform integer in [lo, hi] (lo ≤ hi), without modulo bias (rejection of the top partial
  /// block of the 2^64 draws).
  int integer(int lo, int hi) {
    const std::uint64_t range = static_cast<std::uint64_t>(hi - lo) + 1;
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % range;
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return lo + static_cast<int>(x % range);
  }

  /// True with probability numerator/denominator.
  bool chance(int numerator, int denominator) { return integer(0, denominator - 1) < numerator; }

  /// A positive magnitude spread over binary orders of magnitude: m · 2^e with m uniform on
  /// [1, 2) and e uniform in [min_exponent, max_exponent] (roughly log-uniform, and exact).
  double magnitude(int min_exponent, int max_exponent) {
    return std::ldexp(1.0 + unit(), integer(min_exponent, max_exponent));
  }

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

/// An absolute time interval [t0, tf] in seconds.
struct Interval {
  double t0;
  double tf;
  double duration() const { return tf - t0; }
};

/// A random interval, never [0, 1]: durations from 2^-6 s to 2^7 s, starting near 0 (either
/// sign), exactly at 0, or far from 0 (t0 ≈ ±1e3 and ≈ 1e5, where t − t0 loses digits if the
/// kernel normalises carelessly).
inline Interval random_interval(Rng& rng) {
  const double duration = rng.magnitude(-6, 6);
  double t0 = 0.0;
  switch (rng.integer(0, 4)) {
    case 0:
      t0 = rng.uniform(-10.0, 10.0);
      break;
    case 1:
      t0 = 1e3 + rng.uniform(0.0, 10.0);
      break;
    case 2:
      t0 = -1e3 - rng.uniform(0.0, 10.0);
      break;
    case 3:
      t0 = 1e5 + rng.uniform(0.0, 100.0);
      break;
    default:
      t0 = 0.0;
      break;
  }
  const double tf = t0 + duration;
  if (t0 == 0.0 && tf == 1.0) return {0.0, 1.5};
  return {t0, tf};
}

/// A random interval overlapping `base` on a set of positive length, partly or wholly, with
/// a different start or end in most cases (for the time-aligned binary operations).
inline Interval random_overlapping_interval(Rng& rng, const Interval& base) {
  const double T = base.duration();
  const double a = base.t0 + T * rng.uniform(-0.5, 0.8);
  const double lo_b = std::max(a, base.t0) + 0.05 * T;  // overlap at least 5 % of `base`
  const double b = lo_b + T * rng.uniform(0.0, 1.0);
  return {a, b};
}

/// Coefficient scale of random control points: from 2^-10 to 2^10 (≈ 1e-3 … 1e3 m).
inline double random_scale(Rng& rng) {
  return rng.magnitude(-10, 9);
}

/// Random control points: entries uniform on [−scale, scale), plus (in a quarter of the cases)
/// a common offset of up to 10·scale, so curves far from the origin are covered too.
template <int Dim, int Degree>
typename bernstein::Curve<Dim, Degree>::ControlPoints random_control_points(Rng& rng, int degree,
                                                                            double scale) {
  using Points = typename bernstein::Curve<Dim, Degree>::ControlPoints;
  Points cp(Dim, degree + 1);
  Eigen::Matrix<double, Dim, 1> offset = Eigen::Matrix<double, Dim, 1>::Zero();
  if (rng.chance(1, 4))
    for (int d = 0; d < Dim; ++d) offset(d) = rng.uniform(-10.0, 10.0) * scale;
  for (int k = 0; k <= degree; ++k)
    for (int d = 0; d < Dim; ++d) cp(d, k) = offset(d) + rng.uniform(-scale, scale);
  return cp;
}

/// Highest degree the random generators produce for dynamic-degree curves.
inline constexpr int kMaxRandomDegree = 25;

/// A random degree: Degree itself when fixed, uniform in [min_degree, max_degree] when Dynamic.
template <int Degree>
int random_degree(Rng& rng, int min_degree = 0, int max_degree = kMaxRandomDegree) {
  if constexpr (Degree != bernstein::Dynamic) {
    return Degree;
  } else {
    return rng.integer(min_degree, max_degree);
  }
}

/// A random curve of the given (or, for Dynamic, random) degree on the given interval.
template <int Dim, int Degree>
bernstein::Curve<Dim, Degree> random_curve_on(Rng& rng, const Interval& interval, int degree) {
  return bernstein::Curve<Dim, Degree>(
      random_control_points<Dim, Degree>(rng, degree, random_scale(rng)), interval.t0, interval.tf);
}

/// A random curve: random degree (Dynamic) in [min_degree, max_degree], random interval, random
/// control points.
template <int Dim, int Degree>
bernstein::Curve<Dim, Degree> random_curve(Rng& rng, int min_degree = 0,
                                           int max_degree = kMaxRandomDegree) {
  const int degree = random_degree<Degree>(rng, min_degree, max_degree);
  const Interval interval = random_interval(rng);
  return random_curve_on<Dim, Degree>(rng, interval, degree);
}

/// Calls f.template operator()<D>() with the dimension D drawn uniformly from {1, 2, 3}: a run-time
/// draw of a compile-time parameter, for tests that cover all dimensions in one loop.
template <class F>
void with_random_dimension(Rng& rng, F&& f) {
  switch (rng.integer(1, 3)) {
    case 1:
      f.template operator()<1>();
      break;
    case 2:
      f.template operator()<2>();
      break;
    default:
      f.template operator()<3>();
      break;
  }
}

/// A time uniformly placed in the interval's interior fraction [lo, hi] ⊂ [0, 1].
template <class C>
double random_time(Rng& rng, const C& c, double lo = 0.0, double hi = 1.0) {
  return c.t0() + c.duration() * rng.uniform(lo, hi);
}

/// Largest absolute control-point coordinate (the "coefficient magnitude" that the tests'
/// relative tolerances refer to).
template <class C>
double magnitude_of(const C& c) {
  return c.control_points().cwiseAbs().maxCoeff();
}

/// Degree, interval and control points at 17 digits (type-erased, so that the printing code is
/// compiled once rather than once per curve type).
inline std::string describe_points(int degree, double t0, double tf,
                                   const Eigen::MatrixXd& control_points) {
  std::ostringstream os;
  os.precision(17);
  os << "degree " << degree << " on [" << t0 << ", " << tf << "], control points\n"
     << control_points;
  return os.str();
}

/// Full description of a curve, for failure messages.
template <class C>
std::string describe(const C& c) {
  return describe_points(c.degree(), c.t0(), c.tf(), c.control_points());
}

}  // namespace vigil::test
