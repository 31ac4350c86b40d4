#include "vigil/bernstein/binomial.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vigil::bernstein {
namespace {

// Pascal's triangle in doubles, rows 0..kBinomialTableDegree, built once (thread-safe static).
const std::vector<double>& table() {
  static const std::vector<double> t = [] {
    constexpr int N = kBinomialTableDegree + 1;
    std::vector<double> v(static_cast<size_t>(N) * N, 0.0);
    for (int n = 0; n < N; ++n) {
      v[n * N] = 1.0;
      for (int k = 1; k <= n; ++k) v[n * N + k] = v[(n - 1) * N + k - 1] + v[(n - 1) * N + k];
    }
    return v;
  }();
  return t;
}

void check_degree(const char* what, int n) {
  if (n < 0) throw std::invalid_argument(std::string(what) + ": degree " + std::to_string(n) + " must be >= 0");
}

}  // namespace

double binomial(int n, int k) {
  if (k < 0 || k > n || n < 0) return 0.0;
  if (n <= kBinomialTableDegree) return table()[n * (kBinomialTableDegree + 1) + k];
  return std::round(std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0)));
}

Eigen::MatrixXd elevation_matrix(int n, int m) {
  check_degree("elevation_matrix", n);
  if (m < n) {
    throw std::invalid_argument("elevation_matrix: target degree " + std::to_string(m) +
                                " must be >= source degree " + std::to_string(n));
  }
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(m + 1, n + 1);
  const int r = m - n;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= r; ++j) e(i + j, i) = binomial(r, j) * binomial(n, i) / binomial(m, i + j);
  return e;
}

Eigen::MatrixXd derivative_matrix(int n, double duration) {
  check_degree("derivative_matrix", n);
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw std::invalid_argument("derivative_matrix: duration " + std::to_string(duration) + " must be finite and > 0");
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n + 1);
  const double s = n / duration;
  for (int k = 0; k < n; ++k) {
    d(k, k) = -s;
    d(k, k + 1) = s;
  }
  return d;
}

Eigen::MatrixXd derivative_matrix_same_degree(int n, double duration) {
  if (n == 0) {
    check_degree("derivative_matrix_same_degree", n);
    return Eigen::MatrixXd::Zero(1, 1);
  }
  return elevation_matrix(n - 1, n) * derivative_matrix(n, duration);
}

void elevate_raw(const double* in, int in_stride, int n, int m, int dim, double* out, int out_stride) {
  const int r = m - n;
  // out_k = Σ_{i = max(0, k−r)}^{min(n, k)} C(n, i) C(r, k−i) / C(m, k) · in_i
  for (int k = 0; k <= m; ++k) {
    const int lo = k - r > 0 ? k - r : 0;
    const int hi = k < n ? k : n;
    const double inv = 1.0 / binomial(m, k);
    for (int d = 0; d < dim; ++d) out[k * out_stride + d] = 0.0;
    for (int i = lo; i <= hi; ++i) {
      const double w = binomial(n, i) * binomial(r, k - i) * inv;
      for (int d = 0; d < dim; ++d) out[k * out_stride + d] += w * in[i * in_stride + d];
    }
  }
}

void product_raw(const double* a, int m, const double* b, int n, double* out) {
  // Eq. 27 of the paper, written so that it is correct for m != n.
  for (int k = 0; k <= m + n; ++k) {
    const int lo = k - n > 0 ? k - n : 0;
    const int hi = k < m ? k : m;
    double s = 0.0;
    for (int j = lo; j <= hi; ++j) s += binomial(m, j) * binomial(n, k - j) * a[j] * b[k - j];
    out[k] = s / binomial(m + n, k);
  }
}

}  // namespace vigil::bernstein
