#pragma once
/// \file
/// Shared inputs of the kernel benchmarks: fixed-seed random smooth curves and random polynomials.
/// Every benchmark cycles through a small pool of inputs (and query times) so that a number is an
/// average over representative cases rather than one lucky one; the pools fit in L1.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vigil/bernstein/curve.hpp"

namespace vigil::bench {

/// The representative interval, s (absolute times, t0 ≠ 0 on purpose).
inline constexpr double kT0 = 12.5;
inline constexpr double kTf = 42.5;
/// The seed of every input generator (each benchmark reseeds, so inputs do not depend on order).
inline constexpr std::uint64_t kSeed = 0x5eed'2024'0611ULL;
/// Input pool sizes (powers of two: the index is masked).
inline constexpr int kCurvePool = 16;
inline constexpr int kTimePool = 64;

using Rng = std::mt19937_64;

inline double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Control points of a smooth random path in metres: a random start in [−100, 100]^Dim and a
/// velocity of ~10 m/s that drifts from one control point to the next, so that the curve looks like
/// a UAV trajectory over [t0, tf] whatever the degree.
template <int Dim>
Eigen::Matrix<double, Dim, Eigen::Dynamic> smooth_points(Rng& rng, int n, double t0 = kT0,
                                                         double tf = kTf) {
  Eigen::Matrix<double, Dim, Eigen::Dynamic> p(Dim, n + 1);
  Eigen::Matrix<double, Dim, 1> v;
  for (int d = 0; d < Dim; ++d) {
    p(d, 0) = uniform(rng, -100.0, 100.0);
    v(d) = uniform(rng, -10.0, 10.0);
  }
  const double dt = n > 0 ? (tf - t0) / n : 0.0;
  for (int k = 1; k <= n; ++k) {
    for (int d = 0; d < Dim; ++d) v(d) += uniform(rng, -3.0, 3.0);
    p.col(k) = p.col(k - 1) + v * dt;
  }
  return p;
}

/// A random smooth curve of degree n (fixed degree N or Dynamic) on [t0, tf].
template <int Dim, int Degree>
bernstein::Curve<Dim, Degree> smooth_curve(Rng& rng, int n, double t0 = kT0, double tf = kTf) {
  using C = bernstein::Curve<Dim, Degree>;
  typename C::ControlPoints cp = smooth_points<Dim>(rng, n, t0, tf);
  return C(std::move(cp), t0, tf);
}

template <int Dim, int Degree>
std::vector<bernstein::Curve<Dim, Degree>> curve_pool(int n, std::uint64_t seed = kSeed,
                                                      double t0 = kT0, double tf = kTf) {
  Rng rng(seed);
  std::vector<bernstein::Curve<Dim, Degree>> out;
  out.reserve(kCurvePool);
  for (int i = 0; i < kCurvePool; ++i) out.push_back(smooth_curve<Dim, Degree>(rng, n, t0, tf));
  return out;
}

/// kTimePool uniform times in [a, b].
inline std::vector<double> time_pool(double a, double b, std::uint64_t seed = kSeed + 1) {
  Rng rng(seed);
  std::vector<double> t(kTimePool);
  for (double& x : t) x = uniform(rng, a, b);
  return t;
}

/// kCurvePool random polynomials of degree n with Bernstein coefficients uniform in [−1, 1].
inline std::vector<std::vector<double>> polynomial_pool(int n, std::uint64_t seed = kSeed + 2) {
  Rng rng(seed);
  std::vector<std::vector<double>> out(kCurvePool, std::vector<double>(n + 1));
  for (auto& c : out)
    for (double& x : c) x = uniform(rng, -1.0, 1.0);
  return out;
}

/// "name/degree".
inline std::string label(const std::string& name, int degree) {
  return name + "/" + std::to_string(degree);
}

}  // namespace vigil::bench
