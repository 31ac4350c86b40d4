#include "detail.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "vigil/bernstein/curve.hpp"

namespace vigil::target::detail {

namespace {

constexpr double kPi = 3.141592653589793;

/// P_n(x) and P_n'(x) by the three-term recurrence (k+1) P_{k+1} = (2k+1) x P_k − k P_{k−1},
/// with P_n' = n (x P_n − P_{n−1}) / (x² − 1) (|x| < 1).
std::pair<double, double> legendre(int n, double x) {
  double p0 = 1.0, p1 = x;
  for (int k = 1; k < n; ++k) {
    const double p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
    p0 = p1;
    p1 = p2;
  }
  return {p1, n * (x * p1 - p0) / (x * x - 1.0)};
}

GaussLegendre compute_gauss_legendre(int n) {
  GaussLegendre rule;
  rule.nodes.assign(n, 0.0);
  rule.weights.assign(n, 0.0);
  // The roots are symmetric: compute the non-negative half by Newton from Tricomi's estimate.
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    for (int iter = 0; iter < 100; ++iter) {
      const auto [p, dp] = legendre(n, x);
      const double dx = p / dp;
      x -= dx;
      if (std::abs(dx) <= 1e-16) break;
    }
    // The derivative at the converged root, for the weight.
    const double dp = legendre(n, x).second;
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    rule.nodes[i] = -x;
    rule.nodes[n - 1 - i] = x;
    rule.weights[i] = w;
    rule.weights[n - 1 - i] = w;
  }
  if (n % 2 == 1) rule.nodes[n / 2] = 0.0;
  return rule;
}

using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

/// Chebyshev nodes on [0, 1] and the inverse of the Bernstein collocation matrix at them for one
/// degree, in long double: the inverse has entries of size ~2^d, so the product with the values
/// is formed in extended precision (the control points lose ~2^d·u_ld instead of ~2^d·u; measured
/// ~1000 times less rounding at d = 30 on x86-64).
struct FitEntry {
  std::vector<double> nodes;
  MatrixXld inverse;
};

FitEntry compute_fit_entry(int d) {
  FitEntry e;
  e.nodes.resize(d + 1);
  for (int i = 0; i <= d; ++i) {
    const double a = std::sin((2.0 * i + 1.0) * kPi / (4.0 * (d + 1)));
    e.nodes[i] = a * a;  // (1 − cos((2i+1)π/(2(d+1))))/2 without cancellation near 0
  }
  MatrixXld b(d + 1, d + 1);
  for (int i = 0; i <= d; ++i) {
    const long double s = e.nodes[i], u = 1.0L - s;
    // b_{k,d}(s) = C(d,k) s^k u^{d−k} by products (no pow).
    std::vector<long double> sp(d + 1, 1.0L), up(d + 1, 1.0L);
    for (int k = 1; k <= d; ++k) sp[k] = sp[k - 1] * s, up[k] = up[k - 1] * u;
    long double binom = 1.0L;
    for (int k = 0; k <= d; ++k) {
      b(i, k) = binom * sp[k] * up[d - k];
      binom = binom * (d - k) / (k + 1);
    }
  }
  e.inverse = Eigen::FullPivLU<MatrixXld>(b).inverse();
  return e;
}

/// The entry of degree d, computed on first use (thread-safe).
const FitEntry& fit_entry(int d) {
  static std::array<std::once_flag, kMaxFitDegree + 1> once;
  static std::array<FitEntry, kMaxFitDegree + 1> entries;
  std::call_once(once[d], [d] { entries[d] = compute_fit_entry(d); });
  return entries[d];
}

}  // namespace

double sinc(double z) {
  if (std::abs(z) < 1e-4) return 1.0 - z * z / 6.0;
  return std::sin(z) / z;
}

Eigen::Vector2d arc_factor(double z) {
  const double h = 0.5 * z;
  return {sinc(z), std::sin(h) * sinc(h)};
}

Eigen::Vector2d arc_displacement(double v, double psi, double omega, double tau) {
  const Eigen::Vector2d u(std::cos(psi), std::sin(psi));
  return (v * tau) * cmul(u, arc_factor(omega * tau));
}

const GaussLegendre& gauss_legendre(int n) {
  if (n < 1)
    throw std::invalid_argument("gauss_legendre: n = " + std::to_string(n) + " must be >= 1");
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<GaussLegendre>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<GaussLegendre>(compute_gauss_legendre(n));
  return *slot;
}

double chebyshev_bound(double amplitude, double omega, double h, int degree) {
  // 2 (h/4)^{d+1} / (d+1)! · |ω|^d = (h/2) · Π_{k=1}^{d} (|ω| h / 4) / (k + 1).
  double b = std::abs(amplitude) * h / 2.0;
  const double q = std::abs(omega) * h / 4.0;
  for (int k = 1; k <= degree; ++k) b *= q / (k + 1.0);
  return b;
}

BernsteinFit chebyshev_fit(const std::function<Eigen::Vector2d(double)>& f, int degree) {
  if (degree < 0 || degree > kMaxFitDegree) {
    throw std::invalid_argument("chebyshev_fit: degree " + std::to_string(degree) +
                                " must lie in [0, " + std::to_string(kMaxFitDegree) + "]");
  }
  const FitEntry& entry = fit_entry(degree);
  const std::vector<double>& s = entry.nodes;
  const int m = degree + 1;
  Eigen::Matrix<double, Eigen::Dynamic, 2> values(m, 2);
  for (int i = 0; i < m; ++i) values.row(i) = f(s[i]).transpose();
  BernsteinFit fit;
  const Eigen::Matrix<long double, Eigen::Dynamic, 2> cp =
      entry.inverse * values.cast<long double>();
  fit.control_points = cp.transpose().cast<double>();
  // p̃ − p is a degree-d polynomial whose values at the nodes are the residuals r_i, so
  // ‖p̃ − p‖ ≤ Λ_d max ‖r_i‖ with the Lebesgue constant Λ_d ≤ (2/π) ln(d+1) + 1 of the Chebyshev
  // nodes (Rivlin). The residual's own evaluation error is below ~(d+1) u (max|c| + max|f|).
  const bernstein::Curve2d p(fit.control_points, 0.0, 1.0);
  double residual = 0.0, scale = 0.0;
  for (int i = 0; i < m; ++i) {
    residual = std::max(residual, (p(s[i]) - values.row(i).transpose()).norm());
    scale = std::max(scale, values.row(i).norm());
  }
  scale += fit.control_points.colwise().norm().maxCoeff();
  const double lebesgue = 2.0 / kPi * std::log(degree + 1.0) + 1.0;
  const double u = std::numeric_limits<double>::epsilon();
  fit.rounding_bound = lebesgue * (residual + 4.0 * m * u * scale);
  return fit;
}

double translation_rounding(const Eigen::Matrix2Xd& control_points) {
  return std::numeric_limits<double>::epsilon() * control_points.colwise().norm().maxCoeff();
}

CertifiedFit certified_fit(const std::function<Eigen::Vector2d(double)>& f,
                           const std::function<double(int)>& analytic, int first, int last,
                           double tolerance) {
  CertifiedFit best;
  best.bound = std::numeric_limits<double>::infinity();
  for (int d = first; d <= last; ++d) {
    BernsteinFit fit = chebyshev_fit(f, d);
    const double bound = analytic(d) + fit.rounding_bound;
    if (bound < best.bound) {
      best.control_points = std::move(fit.control_points);
      best.bound = bound;
    }
    if (best.bound <= tolerance || fit.rounding_bound >= best.bound) break;
  }
  return best;
}

}  // namespace vigil::target::detail
