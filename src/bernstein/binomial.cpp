#include "vigil/bernstein/binomial.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vigil::bernstein {
namespace {

constexpr int kRows = kBinomialTableDegree + 1;

// Pascal's triangle rows 0..kBinomialTableDegree packed (row n starts at n(n+1)/2), and beside it
// the reciprocals 1/C(n, k), so that the hot loops below multiply instead of divide. Built once
// (thread-safe static); the hot routines fetch the pointer once per call, not per coefficient.
struct Table {
  std::vector<double> c;    // C(n, k)
  std::vector<double> inv;  // 1 / C(n, k), correctly rounded
  Table() : c(static_cast<size_t>(kRows) * (kRows + 1) / 2), inv(c.size()) {
    for (int n = 0; n < kRows; ++n) {
      double* row = c.data() + offset(n);
      const double* prev = n > 0 ? c.data() + offset(n - 1) : nullptr;
      row[0] = row[n] = 1.0;
      for (int k = 1; k < n; ++k) row[k] = prev[k - 1] + prev[k];
    }
    for (size_t i = 0; i < c.size(); ++i) inv[i] = 1.0 / c[i];
  }
  static size_t offset(int n) { return static_cast<size_t>(n) * (n + 1) / 2; }
  const double* row(int n) const { return c.data() + offset(n); }
  const double* inv_row(int n) const { return inv.data() + offset(n); }
};

const Table& table() {
  static const Table t;
  return t;
}

void check_degree(const char* what, int n) {
  if (n < 0)
    throw std::invalid_argument(std::string(what) + ": degree " + std::to_string(n) +
                                " must be >= 0");
}

}  // namespace

double binomial(int n, int k) {
  if (k < 0 || k > n || n < 0) return 0.0;
  if (n <= kBinomialTableDegree) return table().row(n)[k];
  return std::round(
      std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0)));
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
    throw std::invalid_argument("derivative_matrix: duration " + std::to_string(duration) +
                                " must be finite and > 0");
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
  check_degree("derivative_matrix_same_degree", n);
  if (n == 0) return Eigen::MatrixXd::Zero(1, 1);
  return elevation_matrix(n - 1, n) * derivative_matrix(n, duration);
}

namespace {

// Reference loops, used outside the table (degree > kBinomialTableDegree, where binomial() falls
// back on lgamma) and for unusual arguments (m < n, negative degrees).
void elevate_generic(const double* in, int in_stride, int n, int m, int dim, double* out,
                     int out_stride) {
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

void product_generic(const double* a, int m, const double* b, int n, double* out) {
  for (int k = 0; k <= m + n; ++k) {
    const int lo = k - n > 0 ? k - n : 0;
    const int hi = k < m ? k : m;
    double s = 0.0;
    for (int j = lo; j <= hi; ++j) s += binomial(m, j) * binomial(n, k - j) * a[j] * b[k - j];
    out[k] = s / binomial(m + n, k);
  }
}

// Table versions. They scatter: for each input i, out_{i+j} += w_ij · in_i over j = 0..r. Every
// out_k still receives its terms in increasing i, starting from 0.0, with each term rounded as in
// the reference loops (same association), so the results are bit-for-bit those of the reference;
// but the inner loop now runs over independent accumulators (no serial add chain) and vectorises.
template <int D>
void elevate_table(const double* in, int in_stride, int n, int m, double* out, int out_stride) {
  const Table& t = table();
  const int r = m - n;
  const double* cn = t.row(n);
  const double* cr = t.row(r);
  const double* inv = t.inv_row(m);
  std::array<double, kRows * D> acc;
  for (int k = 0; k < (m + 1) * D; ++k) acc[k] = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double ci = cn[i];
    double x[D];
    for (int d = 0; d < D; ++d) x[d] = in[i * in_stride + d];
    double* a = acc.data() + i * D;
    const double* inv_i = inv + i;
    for (int j = 0; j <= r; ++j) {
      const double w = ci * cr[j] * inv_i[j];
      for (int d = 0; d < D; ++d) a[j * D + d] += w * x[d];
    }
  }
  for (int k = 0; k <= m; ++k)
    for (int d = 0; d < D; ++d) out[k * out_stride + d] = acc[k * D + d];
}

// Any dimension: the reference order with the table rows hoisted out of the loops.
void elevate_table_any(const double* in, int in_stride, int n, int m, int dim, double* out,
                       int out_stride) {
  const Table& t = table();
  const int r = m - n;
  const double* cn = t.row(n);
  const double* cr = t.row(r);
  const double* inv = t.inv_row(m);
  for (int k = 0; k <= m; ++k) {
    const int lo = k - r > 0 ? k - r : 0;
    const int hi = k < n ? k : n;
    double* o = out + k * out_stride;
    for (int d = 0; d < dim; ++d) o[d] = 0.0;
    for (int i = lo; i <= hi; ++i) {
      const double w = cn[i] * cr[k - i] * inv[k];
      for (int d = 0; d < dim; ++d) o[d] += w * in[i * in_stride + d];
    }
  }
}

}  // namespace

void elevate_raw(const double* in, int in_stride, int n, int m, int dim, double* out,
                 int out_stride) {
  if (n < 0 || m < n || m > kBinomialTableDegree || dim < 1) {
    elevate_generic(in, in_stride, n, m, dim, out, out_stride);
    return;
  }
  switch (dim) {
    case 1:
      elevate_table<1>(in, in_stride, n, m, out, out_stride);
      return;
    case 2:
      elevate_table<2>(in, in_stride, n, m, out, out_stride);
      return;
    case 3:
      elevate_table<3>(in, in_stride, n, m, out, out_stride);
      return;
    default:
      elevate_table_any(in, in_stride, n, m, dim, out, out_stride);
      return;
  }
}

void product_raw(const double* a, int m, const double* b, int n, double* out) {
  // Eq. 27 of the paper, written so that it is correct for m != n:
  // out_k = Σ_j C(m, j) C(n, k−j) a_j b_{k−j} / C(m+n, k).
  if (m < 0 || n < 0 || m + n > kBinomialTableDegree) {
    product_generic(a, m, b, n, out);
    return;
  }
  const Table& t = table();
  const double* cm = t.row(m);
  const double* cn = t.row(n);
  const double* cmn = t.row(m + n);
  // Scatter as in elevate_table (same terms, same order per output: bit-for-bit the reference).
  std::array<double, kRows> acc;
  for (int k = 0; k <= m + n; ++k) acc[k] = 0.0;
  for (int j = 0; j <= m; ++j) {
    const double cj = cm[j];
    const double aj = a[j];
    double* s = acc.data() + j;
    for (int l = 0; l <= n; ++l) s[l] += cj * cn[l] * aj * b[l];
  }
  for (int k = 0; k <= m + n; ++k) out[k] = acc[k] / cmn[k];
}

}  // namespace vigil::bernstein
