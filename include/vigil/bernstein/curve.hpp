#pragma once
/// \file
/// Bernstein polynomials (Bézier curves) in N dimensions on an absolute time interval [t0, tf].
///
/// p(t) = Σ_{k=0}^{n} c_k b_{k,n}(t),  b_{k,n}(t) = C(n,k) (t − t0)^k (tf − t)^{n−k} / (tf − t0)^n
/// (paper Eq. 24). Control points are the columns of a Dim × (n+1) matrix. The degree is a
/// template parameter: a fixed degree gives fixed-size (stack) storage, `Dynamic` gives heap
/// storage sized at run time. Times are in seconds, positions in metres, but nothing here depends
/// on the units.
///
/// Failure modes: constructors and operations that take a time throw std::invalid_argument with a
/// message naming the offending value and the allowed range (zero-length or reversed interval,
/// non-finite control point, split time outside the open interval, negative elevation). Binary
/// operations on curves with different intervals are time-aligned on the common interval and give
/// std::nullopt when the intervals do not overlap on a set of positive length.

#include <Eigen/Core>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vigil/bernstein/binomial.hpp"

namespace vigil::bernstein {

inline constexpr int Dynamic = Eigen::Dynamic;

namespace detail {

constexpr int cols(int degree) {
  return degree == Dynamic ? Dynamic : degree + 1;
}
constexpr int lowered(int degree, int r) {
  return degree == Dynamic ? Dynamic : (degree > r ? degree - r : 0);
}
constexpr int raised(int a, int b) {
  return (a == Dynamic || b == Dynamic) ? Dynamic : a + b;
}
constexpr int common(int a, int b) {
  return (a == Dynamic || b == Dynamic) ? Dynamic : (a > b ? a : b);
}

[[noreturn]] void throw_invalid(const std::string& message);
void check_interval(double t0, double tf, const char* who);
void check_control_points(const double* data, int count, int dim, const char* who);

/// Shortest decimal text that reads back as exactly v, for messages: std::to_string's six fixed
/// decimals would print a time just outside an interval as its end point.
inline std::string format_number(double v) {
  std::array<char, 32> buf;
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

/// "[x, y]" with format_number, for messages (the YAML list syntax).
inline std::string format_point(double x, double y) {
  std::string s(1, '[');  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + str
  s += format_number(x);
  s += ", ";
  s += format_number(y);
  s += ']';
  return s;
}

/// Scratch storage: on the stack for small sizes, on the heap beyond.
class Scratch {
 public:
  explicit Scratch(int size) {
    if (size > kInline) {
      heap_.resize(size);
      ptr_ = heap_.data();
    } else {
      ptr_ = inline_.data();
    }
  }
  double* data() { return ptr_; }

 private:
  static constexpr int kInline = 512;
  std::array<double, kInline> inline_;
  std::vector<double> heap_;
  double* ptr_;
};

// GCC 12 cannot see that the scratch buffers below are filled before they are read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

/// de Casteljau evaluation at normalised parameter s of n+1 points of `dim` coordinates stored
/// contiguously (point k at cp + k·dim). `work` holds (n+1)·dim doubles. Result in out[0..dim).
inline void de_casteljau(const double* cp, int n, int dim, double s, double* work, double* out) {
  const int count = (n + 1) * dim;
  for (int i = 0; i < count; ++i) work[i] = cp[i];
  const double u = 1.0 - s;
  for (int r = n; r >= 1; --r) {
    const int len = r * dim;
    for (int i = 0; i < len; ++i) work[i] = u * work[i] + s * work[i + dim];
  }
  for (int d = 0; d < dim; ++d) out[d] = work[d];
}

/// de Casteljau subdivision at normalised s: left receives the control points of [0, s], right
/// those of [s, 1]; either may be null. `work` holds (n+1)·dim doubles.
inline void de_casteljau_split(const double* cp, int n, int dim, double s, double* work,
                               double* left, double* right) {
  const int count = (n + 1) * dim;
  for (int i = 0; i < count; ++i) work[i] = cp[i];
  const double u = 1.0 - s;
  for (int d = 0; d < dim; ++d) {
    if (left) left[d] = work[d];
    if (right) right[n * dim + d] = work[n * dim + d];
  }
  for (int r = 1; r <= n; ++r) {
    const int len = (n - r + 1) * dim;
    for (int i = 0; i < len; ++i) work[i] = u * work[i] + s * work[i + dim];
    for (int d = 0; d < dim; ++d) {
      if (left) left[r * dim + d] = work[d];
      if (right) right[(n - r) * dim + d] = work[(n - r) * dim + d];
    }
  }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace detail

template <int Dim, int Degree = Dynamic>
class Curve {
  static_assert(Dim >= 1, "a curve has at least one coordinate");
  static_assert(Degree == Dynamic || Degree >= 0, "degree must be >= 0 or Dynamic");

 public:
  static constexpr int kDim = Dim;
  static constexpr int kDegree = Degree;
  using ControlPoints = Eigen::Matrix<double, Dim, detail::cols(Degree)>;
  using Point = Eigen::Matrix<double, Dim, 1>;

  /// The zero curve of degree max(Degree, 0) on [0, 1].
  Curve() : cp_(ControlPoints::Zero(Dim, Degree == Dynamic ? 1 : Degree + 1)), t0_(0.0), tf_(1.0) {}

  /// Curve with the given control points (columns) on [t0, tf]. Throws std::invalid_argument if
  /// tf ≤ t0, a time is not finite, there is no control point, or a control point is not finite.
  Curve(ControlPoints control_points, double t0, double tf)
      : cp_(std::move(control_points)), t0_(t0), tf_(tf) {
    detail::check_interval(t0_, tf_, "Curve");
    if (cp_.cols() < 1) detail::throw_invalid("Curve: at least one control point is required");
    detail::check_control_points(cp_.data(), static_cast<int>(cp_.cols()), Dim, "Curve");
  }

  /// Conversion between fixed and dynamic degree (throws if the degrees differ).
  template <int OtherDegree>
  requires(OtherDegree != Degree) explicit Curve(const Curve<Dim, OtherDegree>& other)
      : t0_(other.t0()), tf_(other.tf()) {
    if (Degree != Dynamic && other.degree() != Degree) {
      detail::throw_invalid("Curve: cannot convert a degree-" + std::to_string(other.degree()) +
                            " curve to fixed degree " + std::to_string(Degree));
    }
    cp_ = other.control_points();
  }

  int degree() const { return static_cast<int>(cp_.cols()) - 1; }
  static constexpr int dim() { return Dim; }
  double t0() const { return t0_; }
  double tf() const { return tf_; }
  double duration() const { return tf_ - t0_; }
  const ControlPoints& control_points() const { return cp_; }
  Point control_point(int k) const { return cp_.col(k); }
  /// Property A.1: p(t0) = c_0 and p(tf) = c_n.
  Point start() const { return cp_.col(0); }
  Point end() const { return cp_.col(cp_.cols() - 1); }
  /// Normalised parameter s = (t − t0)/(tf − t0).
  double normalised(double t) const { return (t - t0_) / (tf_ - t0_); }

  /// p(t) by de Casteljau's algorithm (numerically stable; outside [t0, tf] it extrapolates).
  Point operator()(double t) const {
    Point out;
    const int n = degree();
    if constexpr (Degree != Dynamic) {
      std::array<double, Dim*(Degree + 1)> work;
      detail::de_casteljau(cp_.data(), n, Dim, normalised(t), work.data(), out.data());
    } else {
      detail::Scratch work((n + 1) * Dim);
      detail::de_casteljau(cp_.data(), n, Dim, normalised(t), work.data(), out.data());
    }
    return out;
  }

  /// p at each of the given times; column j is p(times[j]).
  Eigen::Matrix<double, Dim, Eigen::Dynamic> operator()(const Eigen::VectorXd& times) const {
    // One single-time evaluation per column: its local scratch stays in registers.
    Eigen::Matrix<double, Dim, Eigen::Dynamic> out(Dim, times.size());
    for (Eigen::Index j = 0; j < times.size(); ++j) out.col(j) = (*this)(times[j]);
    return out;
  }

  /// d^order p / dt^order at t (order ≥ 0; zero when order > degree).
  Point derivative_at(double t, int order = 1) const {
    if (order < 0)
      detail::throw_invalid("Curve::derivative_at: order " + std::to_string(order) +
                            " must be >= 0");
    const int n = degree();
    if (order > n) return Point::Zero();
    detail::Scratch diff((n + 1) * Dim);
    double* d = diff.data();
    for (int i = 0; i < (n + 1) * Dim; ++i) d[i] = cp_.data()[i];
    // order-th forward differences, scaled by n!/(n−order)! / T^order.
    double scale = 1.0;
    for (int r = 0; r < order; ++r) {
      for (int k = 0; k < (n - r) * Dim; ++k) d[k] = d[k + Dim] - d[k];
      scale *= (n - r) / duration();
    }
    Point out;
    detail::Scratch work((n - order + 1) * Dim);
    detail::de_casteljau(d, n - order, Dim, normalised(t), work.data(), out.data());
    return out * scale;
  }

  /// Property A.3: ṗ as a degree n−1 curve (a degree-0 curve has the zero curve as derivative).
  Curve<Dim, detail::lowered(Degree, 1)> derivative() const {
    using Out = Curve<Dim, detail::lowered(Degree, 1)>;
    const int n = degree();
    typename Out::ControlPoints d(Dim, n > 0 ? n : 1);
    if (n == 0) {
      d.setZero();
    } else {
      const double s = n / duration();
      for (int k = 0; k < n; ++k) d.col(k) = s * (cp_.col(k + 1) - cp_.col(k));
    }
    return Out(std::move(d), t0_, tf_);
  }

  /// Derivative of any order as a dynamic-degree curve of degree max(n − order, 0).
  Curve<Dim, Dynamic> derivative(int order) const {
    if (order < 0)
      detail::throw_invalid("Curve::derivative: order " + std::to_string(order) + " must be >= 0");
    Curve<Dim, Dynamic> c(*this);
    for (int r = 0; r < order; ++r) c = c.derivative();
    return c;
  }

  /// Eq. 14: ṗ written at the same degree n, D_n = E_{n−1}^n D_{n−1}.
  Curve<Dim, Degree> derivative_same_degree() const {
    const int n = degree();
    if (n == 0) return Curve(ControlPoints::Zero(Dim, 1), t0_, tf_);
    const auto d = derivative();
    ControlPoints out(Dim, n + 1);
    elevate_raw(d.control_points().data(), Dim, n - 1, n, Dim, out.data(), Dim);
    return Curve(std::move(out), t0_, tf_);
  }

  /// Antiderivative P with P(t0) = value_at_t0 and Ṗ = p (degree n+1): the integral of the
  /// Bernstein basis gives C_{k+1} = C_k + c_k (tf − t0)/(n+1).
  Curve<Dim, detail::raised(Degree, 1)> antiderivative(
      const Point& value_at_t0 = Point::Zero()) const {
    using Out = Curve<Dim, detail::raised(Degree, 1)>;
    const int n = degree();
    typename Out::ControlPoints a(Dim, n + 2);
    const double w = duration() / (n + 1);
    a.col(0) = value_at_t0;
    for (int k = 0; k <= n; ++k) a.col(k + 1) = a.col(k) + w * cp_.col(k);
    return Out(std::move(a), t0_, tf_);
  }

  /// Property A.2 (Eq. 26): ∫_{t0}^{tf} p dt = (tf − t0)/(n+1) Σ c_k — the factor is the interval
  /// length, not tf, so it is right for t0 ≠ 0.
  Point integral() const { return cp_.rowwise().sum() * (duration() / (degree() + 1)); }

  /// Property A.4: the same polynomial at degree n + R (compile-time R).
  template <int R>
  Curve<Dim, detail::raised(Degree, R)> elevate() const {
    static_assert(R >= 0, "elevation must be >= 0");
    using Out = Curve<Dim, detail::raised(Degree, R)>;
    const int n = degree();
    typename Out::ControlPoints out(Dim, n + R + 1);
    // The banded loop over the binomial table (no allocation; fixed degrees keep stack storage):
    // faster than a cached dense elevation matrix, whose product also multiplies the zeros.
    elevate_raw(cp_.data(), Dim, n, n + R, Dim, out.data(), Dim);
    return Out(std::move(out), t0_, tf_);
  }

  /// Property A.4 with a run-time elevation r ≥ 0: degree n + r.
  Curve<Dim, Dynamic> elevate(int r) const {
    if (r < 0)
      detail::throw_invalid("Curve::elevate: elevation " + std::to_string(r) + " must be >= 0");
    const int n = degree();
    typename Curve<Dim, Dynamic>::ControlPoints out(Dim, n + r + 1);
    elevate_raw(cp_.data(), Dim, n, n + r, Dim, out.data(), Dim);
    return Curve<Dim, Dynamic>(std::move(out), t0_, tf_);
  }

  /// Elevation to degree m ≥ n.
  Curve<Dim, Dynamic> elevate_to(int m) const {
    if (m < degree()) {
      detail::throw_invalid("Curve::elevate_to: target degree " + std::to_string(m) +
                            " is below the curve's degree " + std::to_string(degree()));
    }
    return elevate(m - degree());
  }

  /// de Casteljau subdivision at t ∈ (t0, tf): the pieces on [t0, t] and [t, tf], which together
  /// are the same polynomial.
  std::pair<Curve, Curve> split(double t) const {
    if (!(t > t0_ && t < tf_)) {
      detail::throw_invalid("Curve::split: time " + detail::format_number(t) +
                            " must lie strictly inside (" + detail::format_number(t0_) + ", " +
                            detail::format_number(tf_) + ")");
    }
    const int n = degree();
    ControlPoints left(Dim, n + 1), right(Dim, n + 1);
    detail::Scratch work((n + 1) * Dim);
    detail::de_casteljau_split(cp_.data(), n, Dim, normalised(t), work.data(), left.data(),
                               right.data());
    return {Curve(std::move(left), t0_, t), Curve(std::move(right), t, tf_)};
  }

  /// The same polynomial on the sub-interval [a, b] ⊆ [t0, tf], a < b (two subdivisions).
  Curve restrict(double a, double b) const {
    if (!(a >= t0_ && b <= tf_ && a < b)) {
      detail::throw_invalid("Curve::restrict: interval [" + detail::format_number(a) + ", " +
                            detail::format_number(b) + "] must be a non-empty sub-interval of [" +
                            detail::format_number(t0_) + ", " + detail::format_number(tf_) + "]");
    }
    if (a == t0_ && b == tf_) return *this;
    const int n = degree();
    ControlPoints tmp(Dim, n + 1), out(Dim, n + 1);
    detail::Scratch work((n + 1) * Dim);
    const double sa = normalised(a);
    const double sb = normalised(b);
    if (a > t0_) {
      detail::de_casteljau_split(cp_.data(), n, Dim, sa, work.data(), nullptr, tmp.data());
    } else {
      tmp = cp_;
    }
    if (b < tf_) {
      // b in the parameter of the right piece [a, tf].
      const double s = (sb - sa) / (1.0 - sa);
      detail::de_casteljau_split(tmp.data(), n, Dim, s, work.data(), out.data(), nullptr);
    } else {
      out = tmp;
    }
    return Curve(std::move(out), a, b);
  }

  /// The curve whose control points are this curve's one coordinate.
  Curve<1, Degree> coordinate(int i) const {
    if (i < 0 || i >= Dim)
      detail::throw_invalid("Curve::coordinate: index " + std::to_string(i) + " outside [0, " +
                            std::to_string(Dim - 1) + "]");
    return Curve<1, Degree>(cp_.row(i), t0_, tf_);
  }

  Curve operator-() const { return Curve(-cp_, t0_, tf_); }
  /// Scales in place; like k * c it throws (and leaves the curve unchanged) when a scaled control
  /// point is not finite.
  Curve& operator*=(double k) { return *this = k * *this; }
  friend Curve operator*(double k, const Curve& c) { return Curve(k * c.cp_, c.t0_, c.tf_); }
  friend Curve operator*(const Curve& c, double k) { return Curve(k * c.cp_, c.t0_, c.tf_); }

  /// A copy with every control point translated by `offset` (positions: metres).
  Curve translated(const Point& offset) const { return Curve(cp_.colwise() + offset, t0_, tf_); }

 private:
  ControlPoints cp_;
  double t0_;
  double tf_;
};

using Curve1d = Curve<1>;
using Curve2d = Curve<2>;
using Curve3d = Curve<3>;

/// Both curves restricted to their common interval, or nullopt when it has zero length.
template <int Dim, int D1, int D2>
std::optional<std::pair<Curve<Dim, D1>, Curve<Dim, D2>>> time_aligned(const Curve<Dim, D1>& a,
                                                                      const Curve<Dim, D2>& b) {
  const double lo = std::max(a.t0(), b.t0());
  const double hi = std::min(a.tf(), b.tf());
  if (!(lo < hi)) return std::nullopt;
  return std::pair{a.restrict(lo, hi), b.restrict(lo, hi)};
}

namespace detail {
/// Control points of `c` at degree m ≥ c.degree() (Property A.4), as a dynamic or fixed matrix.
template <int Dim, int Out, int D>
Eigen::Matrix<double, Dim, cols(Out)> elevated_points(const Curve<Dim, D>& c, int m) {
  Eigen::Matrix<double, Dim, cols(Out)> out(Dim, m + 1);
  elevate_raw(c.control_points().data(), Dim, c.degree(), m, Dim, out.data(), Dim);
  return out;
}
template <int Dim, int D1, int D2>
auto combine(const Curve<Dim, D1>& a, const Curve<Dim, D2>& b, double sign)
    -> std::optional<Curve<Dim, common(D1, D2)>> {
  using Out = Curve<Dim, common(D1, D2)>;
  const auto al = time_aligned(a, b);
  if (!al) return std::nullopt;
  const auto& [x, y] = *al;
  const int m = std::max(x.degree(), y.degree());
  typename Out::ControlPoints cp = elevated_points<Dim, common(D1, D2)>(x, m);
  cp += sign * elevated_points<Dim, common(D1, D2)>(y, m);
  return Out(std::move(cp), x.t0(), x.tf());
}
}  // namespace detail

/// a + b on the common interval, at degree max(deg a, deg b) (Property A.4 then A.5); nullopt when
/// the intervals do not overlap.
template <int Dim, int D1, int D2>
std::optional<Curve<Dim, detail::common(D1, D2)>> sum(const Curve<Dim, D1>& a,
                                                      const Curve<Dim, D2>& b) {
  return detail::combine(a, b, 1.0);
}

/// a − b on the common interval (see sum()).
template <int Dim, int D1, int D2>
std::optional<Curve<Dim, detail::common(D1, D2)>> difference(const Curve<Dim, D1>& a,
                                                             const Curve<Dim, D2>& b) {
  return detail::combine(a, b, -1.0);
}

/// Product of two 1-D polynomials of degrees m and n on their common interval: degree m + n,
/// Eq. 27 (correct for m ≠ n). nullopt when the intervals do not overlap.
template <int D1, int D2>
std::optional<Curve<1, detail::raised(D1, D2)>> product(const Curve<1, D1>& a,
                                                        const Curve<1, D2>& b) {
  using Out = Curve<1, detail::raised(D1, D2)>;
  const auto al = time_aligned(a, b);
  if (!al) return std::nullopt;
  const auto& [x, y] = *al;
  typename Out::ControlPoints cp(1, x.degree() + y.degree() + 1);
  product_raw(x.control_points().data(), x.degree(), y.control_points().data(), y.degree(),
              cp.data());
  return Out(std::move(cp), x.t0(), x.tf());
}

/// Scalar (dot) product a·b = Σ_i a_i b_i of two curves of the same dimension: degree m + n.
template <int Dim, int D1, int D2>
std::optional<Curve<1, detail::raised(D1, D2)>> dot(const Curve<Dim, D1>& a,
                                                    const Curve<Dim, D2>& b) {
  using Out = Curve<1, detail::raised(D1, D2)>;
  const auto al = time_aligned(a, b);
  if (!al) return std::nullopt;
  const auto& [x, y] = *al;
  const int m = x.degree(), n = y.degree();
  typename Out::ControlPoints cp = Out::ControlPoints::Zero(1, m + n + 1);
  detail::Scratch xs(m + 1), ys(n + 1), out(m + n + 1);
  for (int i = 0; i < Dim; ++i) {
    for (int k = 0; k <= m; ++k) xs.data()[k] = x.control_points()(i, k);
    for (int k = 0; k <= n; ++k) ys.data()[k] = y.control_points()(i, k);
    product_raw(xs.data(), m, ys.data(), n, out.data());
    for (int k = 0; k <= m + n; ++k) cp(0, k) += out.data()[k];
  }
  return Out(std::move(cp), x.t0(), x.tf());
}

/// 2-D cross product a × b = a_x b_y − a_y b_x: degree m + n.
template <int D1, int D2>
std::optional<Curve<1, detail::raised(D1, D2)>> cross(const Curve<2, D1>& a,
                                                      const Curve<2, D2>& b) {
  const auto p = product(a.coordinate(0), b.coordinate(1));
  if (!p) return std::nullopt;
  const auto q = product(a.coordinate(1), b.coordinate(0));
  return Curve<1, detail::raised(D1, D2)>(p->control_points() - q->control_points(), p->t0(),
                                          p->tf());
}

/// ‖p‖² = Σ_i p_i², degree 2n, in any dimension (BeBOT's 1-D version is off by a factor 2).
template <int Dim, int D>
Curve<1, detail::raised(D, D)> squared_norm(const Curve<Dim, D>& p) {
  return *dot(p, p);
}

}  // namespace vigil::bernstein
