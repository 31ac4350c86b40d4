#pragma once
/// \file
/// Rational Bernstein curves (paper Eq. 25):
///
///   r(t) = Σ w_k p_k b_{k,n}(t) / Σ w_k b_{k,n}(t).
///
/// Stored in homogeneous form as a numerator curve N(t) = Σ (w_k p_k) b_{k,n}(t) and a 1-D
/// denominator W(t) = Σ w_k b_{k,n}(t), both ordinary Bernstein polynomials on [t0, tf]. This form
/// is exact even where a weight is zero (where p_k = N_k / w_k is undefined). The convex-hull
/// property (r(t) in the hull of the p_k) holds only when every weight is positive; the kernel
/// never reports a hull bound otherwise (see hull_bounds()).

#include <optional>

#include "vigil/bernstein/curve.hpp"

namespace vigil::bernstein {

template <int Dim>
class RationalCurve {
 public:
  using Point = Eigen::Matrix<double, Dim, 1>;

  /// From control points p_k (columns) and weights w_k (Eq. 25). Throws std::invalid_argument when
  /// the sizes differ or a value is not finite.
  RationalCurve(const Eigen::Matrix<double, Dim, Eigen::Dynamic>& points,
                const Eigen::VectorXd& weights, double t0, double tf)
      : num_(homogeneous(points, weights), t0, tf), den_(weights.transpose(), t0, tf) {}

  /// Property A.5: the ratio f/g of two polynomials, time-aligned on their common interval and
  /// elevated to a common degree; control points f_k/g_k with weights g_k. Throws when the
  /// intervals do not overlap.
  template <int D1, int D2>
  static RationalCurve ratio(const Curve<Dim, D1>& numerator, const Curve<1, D2>& denominator) {
    // Aligned by hand: time_aligned() needs one dimension for both curves, and Dim may be > 1.
    const double lo = std::max(numerator.t0(), denominator.t0());
    const double hi = std::min(numerator.tf(), denominator.tf());
    if (!(lo < hi))
      detail::throw_invalid("RationalCurve::ratio: numerator interval [" +
                            detail::format_number(numerator.t0()) + ", " +
                            detail::format_number(numerator.tf()) + "] and denominator interval [" +
                            detail::format_number(denominator.t0()) + ", " +
                            detail::format_number(denominator.tf()) + "] do not overlap");
    const Curve<Dim, Dynamic> f = Curve<Dim, Dynamic>(numerator).restrict(lo, hi);
    const Curve<1, Dynamic> g = Curve<1, Dynamic>(denominator).restrict(lo, hi);
    const int m = std::max(f.degree(), g.degree());
    return RationalCurve(f.elevate_to(m), g.elevate_to(m));
  }

  int degree() const { return num_.degree(); }
  double t0() const { return num_.t0(); }
  double tf() const { return num_.tf(); }
  /// Weights w_k (the denominator's control points).
  Eigen::VectorXd weights() const { return den_.control_points().transpose(); }
  /// Control point p_k = N_k / w_k (infinite or NaN where w_k = 0; see weights_positive()).
  Point control_point(int k) const { return num_.control_point(k) / den_.control_points()(0, k); }
  const Curve<Dim>& numerator() const { return num_; }
  const Curve<1>& denominator() const { return den_; }

  /// True when every weight is > 0: then W(t) > 0 on [t0, tf] and r(t) lies in the convex hull of
  /// the control points.
  bool weights_positive() const { return (den_.control_points().array() > 0.0).all(); }

  /// r(t) = N(t)/W(t), both by de Casteljau.
  Point operator()(double t) const { return num_(t) / den_(t)(0); }

  /// Subdivision at t ∈ (t0, tf) (both homogeneous parts split by de Casteljau).
  std::pair<RationalCurve, RationalCurve> split(double t) const {
    auto [n0, n1] = num_.split(t);
    auto [d0, d1] = den_.split(t);
    return {RationalCurve(std::move(n0), std::move(d0)),
            RationalCurve(std::move(n1), std::move(d1))};
  }

  RationalCurve restrict(double a, double b) const {
    return RationalCurve(num_.restrict(a, b), den_.restrict(a, b));
  }

 private:
  RationalCurve(Curve<Dim> num, Curve<1> den) : num_(std::move(num)), den_(std::move(den)) {}

  static Eigen::Matrix<double, Dim, Eigen::Dynamic> homogeneous(
      const Eigen::Matrix<double, Dim, Eigen::Dynamic>& points, const Eigen::VectorXd& weights) {
    if (points.cols() != weights.size()) {
      detail::throw_invalid("RationalCurve: " + std::to_string(points.cols()) +
                            " control points but " + std::to_string(weights.size()) + " weights");
    }
    return points * weights.asDiagonal();
  }

  Curve<Dim> num_;
  Curve<1> den_;
};

using RationalCurve1d = RationalCurve<1>;
using RationalCurve2d = RationalCurve<2>;

/// Convex-hull bounds [min_k p_k, max_k p_k] of a 1-D rational curve; nullopt when any weight is
/// ≤ 0, because the hull property then fails.
inline std::optional<std::pair<double, double>> hull_bounds(const RationalCurve<1>& r) {
  if (!r.weights_positive()) return std::nullopt;
  const Eigen::ArrayXd p = r.numerator().control_points().transpose().array() /
                           r.denominator().control_points().transpose().array();
  return std::pair{p.minCoeff(), p.maxCoeff()};
}

/// Convex-hull bounds of a 1-D polynomial: min and max control point.
template <int D>
std::pair<double, double> hull_bounds(const Curve<1, D>& f) {
  return {f.control_points().minCoeff(), f.control_points().maxCoeff()};
}

}  // namespace vigil::bernstein
