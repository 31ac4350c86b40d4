#include "vigil/problems/quadratic.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "vigil/bernstein/binomial.hpp"
#include "vigil/bernstein/curve.hpp"

namespace vigil::problems {

namespace bz = vigil::bernstein;

AffinePolynomial::AffinePolynomial(Matrix alpha, double t0, double tf)
    : alpha_(std::move(alpha)), t0_(t0), tf_(tf) {
  bz::detail::check_interval(t0, tf, "AffinePolynomial");
  if (alpha_.rows() < 1 || alpha_.cols() < 1)
    throw std::invalid_argument("AffinePolynomial: coefficient matrix must be non-empty");
}

AffinePolynomial AffinePolynomial::constant(const Eigen::RowVectorXd& coeffs, int nx, double t0,
                                            double tf) {
  Matrix a = Matrix::Zero(nx + 1, coeffs.size());
  a.row(nx) = coeffs;
  return AffinePolynomial(std::move(a), t0, tf);
}

Vector AffinePolynomial::coefficients(const Eigen::Ref<const Vector>& x) const {
  return alpha_.topRows(nx()).transpose() * x + alpha_.row(nx()).transpose();
}

AffinePolynomial AffinePolynomial::derivative() const {
  const int d = degree();
  if (d == 0) return AffinePolynomial(Matrix::Zero(alpha_.rows(), 1), t0_, tf_);
  Matrix out(alpha_.rows(), d);
  const double s = d / (tf_ - t0_);
  for (int k = 0; k < d; ++k) out.col(k) = s * (alpha_.col(k + 1) - alpha_.col(k));
  return AffinePolynomial(std::move(out), t0_, tf_);
}

AffinePolynomial AffinePolynomial::elevate_to(int m) const {
  const int d = degree();
  if (m < d)
    throw std::invalid_argument("AffinePolynomial::elevate_to: degree " + std::to_string(m) +
                                " < " + std::to_string(d));
  if (m == d) return *this;
  const int dim = static_cast<int>(alpha_.rows());
  Matrix out(dim, m + 1);
  bz::elevate_raw(alpha_.data(), dim, d, m, dim, out.data(), dim);
  return AffinePolynomial(std::move(out), t0_, tf_);
}

AffinePolynomial AffinePolynomial::restrict(double a, double b) const {
  if (!(a >= t0_ && b <= tf_ && a < b))
    throw std::invalid_argument("AffinePolynomial::restrict: [" + std::to_string(a) + ", " +
                                std::to_string(b) + "] is not a sub-interval of [" +
                                std::to_string(t0_) + ", " + std::to_string(tf_) + "]");
  if (a == t0_ && b == tf_) return *this;
  const int dim = static_cast<int>(alpha_.rows());
  const int d = degree();
  Matrix tmp = alpha_, out(dim, d + 1);
  std::vector<double> work(static_cast<size_t>(dim) * (d + 1));
  const double sa = (a - t0_) / (tf_ - t0_), sb = (b - t0_) / (tf_ - t0_);
  if (a > t0_)
    bz::detail::de_casteljau_split(alpha_.data(), d, dim, sa, work.data(), nullptr, tmp.data());
  if (b < tf_) {
    bz::detail::de_casteljau_split(tmp.data(), d, dim, (sb - sa) / (1.0 - sa), work.data(),
                                   out.data(), nullptr);
  } else {
    out = tmp;
  }
  return AffinePolynomial(std::move(out), a, b);
}

AffinePolynomial AffinePolynomial::operator+(const AffinePolynomial& o) const {
  const int m = std::max(degree(), o.degree());
  if (nx() != o.nx() || t0_ != o.t0_ || tf_ != o.tf_)
    throw std::invalid_argument("AffinePolynomial::operator+: operands differ in nx or interval");
  return AffinePolynomial(elevate_to(m).alpha_ + o.elevate_to(m).alpha_, t0_, tf_);
}

AffinePolynomial AffinePolynomial::operator-(const AffinePolynomial& o) const {
  return *this + o * -1.0;
}

AffinePolynomial AffinePolynomial::operator*(double k) const {
  return AffinePolynomial(alpha_ * k, t0_, tf_);
}

// ---- QuadraticFamily ---------------------------------------------------------------------------

namespace {

/// Eq. 27's weights C(m, j) C(n, i) / C(m + n, i + j) of the product of degrees m and n, computed
/// once per thread and (m, n): problems are built many times with the same few degrees.
const Eigen::MatrixXd& product_weights(int m, int n) {
  struct Cached {
    int m, n;
    Eigen::MatrixXd w;
  };
  thread_local std::deque<Cached> cache;  // a deque: references stay valid as it grows
  for (const Cached& c : cache)
    if (c.m == m && c.n == n) return c.w;
  Eigen::MatrixXd w(m + 1, n + 1);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i)
      w(j, i) = bz::binomial(m, j) * bz::binomial(n, i) / bz::binomial(m + n, i + j);
  cache.push_back({m, n, std::move(w)});
  return cache.back().w;
}

/// A cheap fingerprint of a factor's alpha matrix (its shape and its last row, the constant
/// parts, which tell most factors apart): equal matrices have equal fingerprints.
std::size_t content_hash(const Matrix& a) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 0xff51afd7ed558ccdull; };
  mix(static_cast<std::uint64_t>(a.rows()));
  mix(static_cast<std::uint64_t>(a.cols()));
  if (a.rows() > 0)
    for (Eigen::Index k = 0; k < a.cols(); ++k) {
      const double v = a(a.rows() - 1, k) == 0.0 ? 0.0 : a(a.rows() - 1, k);  // −0 == +0
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      mix(bits);
    }
  return static_cast<std::size_t>(h ^ (h >> 32));
}

}  // namespace

QuadraticFamily QuadraticFamily::product(const AffinePolynomial& f, const AffinePolynomial& g) {
  if (f.nx() != g.nx() || f.t0() != g.t0() || f.tf() != g.tf())
    throw std::invalid_argument("QuadraticFamily::product: factors differ in nx or interval");
  const int m = f.degree(), n = g.degree();
  auto fac = std::make_shared<Factors>();
  Factors& p = *fac;
  p.f = f.alpha();
  p.g = g.alpha();
  p.df = f.alpha().topRows(f.nx()).transpose();
  p.dg = g.alpha().topRows(g.nx()).transpose();
  p.square = p.f.rows() == p.g.rows() && p.f.cols() == p.g.cols() && p.f == p.g;
  auto range = [nx = f.nx()](const Matrix& a, int& lo, int& hi) {
    lo = nx;
    hi = 0;
    for (int c = 0; c < nx; ++c)
      if (a.row(c).cwiseAbs().maxCoeff() != 0.0) {
        lo = std::min(lo, c);
        hi = c + 1;
      }
    if (hi == 0) lo = 0;
  };
  p.f0 = p.f.row(f.nx()).transpose();
  p.g0 = p.g.row(g.nx()).transpose();
  range(p.f, p.f_lo, p.f_hi);
  range(p.g, p.g_lo, p.g_hi);
  p.f_hash = content_hash(p.f);
  p.g_hash = content_hash(p.g);
  p.w = product_weights(m, n);
  QuadraticFamily out(f.nx());
  Product prod;
  prod.d = std::move(fac);
  const int len = prod.length();
  out.products_.push_back(std::move(prod));
  out.stacked_ = len;
  out.start_.resize(len + 1);
  out.entries_.resize(len);
  for (int k = 0; k <= len; ++k) out.start_[k] = k;
  for (int k = 0; k < len; ++k) out.entries_[k] = {k, 1.0};
  out.constant_ = Vector::Zero(len);
  return out;
}

QuadraticFamily QuadraticFamily::sum_of_products(
    const std::vector<std::pair<AffinePolynomial, AffinePolynomial>>& terms) {
  if (terms.empty()) throw std::invalid_argument("QuadraticFamily::sum_of_products: no terms");
  QuadraticFamily out = product(terms[0].first, terms[0].second);
  for (size_t i = 1; i < terms.size(); ++i) out += product(terms[i].first, terms[i].second);
  return out;
}

int QuadraticFamily::find_product(const Product& p) const {
  for (size_t i = 0; i < products_.size(); ++i) {
    const Product& q = products_[i];
    auto same = [](const Matrix& a, const Matrix& b) {
      // std::equal stops at the first difference (usually the constant row's first entries).
      return a.rows() == b.rows() && a.cols() == b.cols() &&
             std::equal(a.data(), a.data() + a.size(), b.data());
    };
    if (q.d == p.d) return static_cast<int>(i);  // shared factors: the same product
    const Factors &a = *q.d, &b = *p.d;
    if (a.f_hash == b.f_hash && a.g_hash == b.g_hash && same(a.f, b.f) && same(a.g, b.g))
      return static_cast<int>(i);
    if (a.f_hash == b.g_hash && a.g_hash == b.f_hash && same(a.f, b.g) && same(a.g, b.f))
      return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> QuadraticFamily::merge_products(const QuadraticFamily& o) {
  if (nx_ != o.nx_) throw std::invalid_argument("QuadraticFamily: families differ in nx");
  std::vector<int> map(static_cast<size_t>(o.stacked_), -1);
  for (const Product& p : o.products_) {
    int at = find_product(p);
    if (at < 0) {
      Product q = p;
      q.offset = stacked_;
      stacked_ += q.length();
      products_.push_back(std::move(q));
      at = static_cast<int>(products_.size()) - 1;
    }
    // Coefficient k of f·g equals coefficient k of g·f: the stacked layout is the same.
    for (int k = 0; k < p.length(); ++k) map[p.offset + k] = products_[at].offset + k;
  }
  prepared_ = false;
  return map;
}

QuadraticFamily& QuadraticFamily::add_constant(double c) {
  constant_.array() += c;
  prepared_ = false;
  return *this;
}

QuadraticFamily& QuadraticFamily::operator+=(const QuadraticFamily& o) {
  if (o.size() != size()) throw std::invalid_argument("QuadraticFamily::operator+=: sizes differ");
  const std::vector<int> map = merge_products(o);
  std::vector<int> start(static_cast<size_t>(size()) + 1);
  std::vector<Entry> entries;
  entries.reserve(entries_.size() + o.entries_.size());
  for (int r = 0; r < size(); ++r) {
    start[r] = static_cast<int>(entries.size());
    const size_t first = entries.size();
    for (int e = start_[r]; e < start_[r + 1]; ++e) entries.push_back(entries_[e]);
    for (int e = o.start_[r]; e < o.start_[r + 1]; ++e) {
      const int idx = map[o.entries_[e].index];
      bool merged = false;
      for (size_t k = first; k < entries.size(); ++k)
        if (entries[k].index == idx) {
          entries[k].c += o.entries_[e].c;
          merged = true;
        }
      if (!merged) entries.push_back({idx, o.entries_[e].c});
    }
  }
  start[size()] = static_cast<int>(entries.size());
  start_ = std::move(start);
  entries_ = std::move(entries);
  constant_ += o.constant_;
  return *this;
}

QuadraticFamily& QuadraticFamily::operator*=(double k) {
  prepared_ = false;  // the CSR copy of the coefficients is rebuilt
  for (auto& e : entries_) e.c *= k;
  constant_ *= k;
  return *this;
}

QuadraticFamily QuadraticFamily::select(const std::vector<int>& rows) const {
  QuadraticFamily out(nx_);
  out.products_ = products_;
  out.stacked_ = stacked_;
  out.constant_.resize(static_cast<Eigen::Index>(rows.size()));
  out.start_.assign(1, 0);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] < 0 || rows[i] >= size() || (i > 0 && rows[i] <= rows[i - 1]))
      throw std::invalid_argument(
          "QuadraticFamily::select: rows must be increasing indices below " +
          std::to_string(size()));
    for (int e = start_[rows[i]]; e < start_[rows[i] + 1]; ++e) out.entries_.push_back(entries_[e]);
    out.start_.push_back(static_cast<int>(out.entries_.size()));
    out.constant_[static_cast<Eigen::Index>(i)] = constant_[rows[i]];
  }
  return out;
}

void QuadraticFamily::append(const QuadraticFamily& o) {
  if (o.size() == 0) return;
  if (size() == 0 && products_.empty()) nx_ = o.nx_;
  const std::vector<int> map = merge_products(o);
  if (start_.empty()) start_.push_back(0);
  const int base = static_cast<int>(entries_.size());
  for (const Entry& e : o.entries_) entries_.push_back({map[e.index], e.c});
  for (int r = 1; r <= o.size(); ++r) start_.push_back(base + o.start_[r]);
  Vector c(constant_.size() + o.constant_.size());
  c << constant_, o.constant_;
  constant_ = std::move(c);
}

Matrix QuadraticFamily::dense_block(int k) const {
  if (k < 0 || k >= size())
    throw std::invalid_argument("QuadraticFamily::dense_block: index " + std::to_string(k) +
                                " out of range");
  Matrix q = Matrix::Zero(nx_ + 1, nx_ + 1);
  for (int ei = start_[k]; ei < start_[k + 1]; ++ei) {
    const Entry& e = entries_[ei];
    for (const Product& p : products_) {
      const int row = e.index - p.offset;
      if (row < 0 || row >= p.length()) continue;
      for (int j = 0; j < p.d->f.cols(); ++j) {
        const int i = row - j;
        if (i < 0 || i >= p.d->g.cols()) continue;
        const double w = 0.5 * e.c * p.d->w(j, i);
        q.noalias() += w * (p.d->f.col(j) * p.d->g.col(i).transpose());
        q.noalias() += w * (p.d->g.col(i) * p.d->f.col(j).transpose());
      }
    }
  }
  q(nx_, nx_) += constant_[k];
  return q;
}

bool QuadraticFamily::is_constant(int k) const {
  if (k < 0 || k >= size())
    throw std::invalid_argument("QuadraticFamily::is_constant: index " + std::to_string(k) +
                                " out of range");
  // Structural test (no expansion): every term w·f_j·g_i of the function must have two factor
  // coefficients independent of x, or one that is identically zero. Cancellation between terms
  // is not detected (such a function is reported as depending on x, which is harmless).
  auto depends = [](const RowMatrix& grad, int j) { return !grad.row(j).isZero(0.0); };
  for (int ei = start_[k]; ei < start_[k + 1]; ++ei) {
    const Entry& e = entries_[ei];
    if (e.c == 0.0) continue;
    for (const Product& p : products_) {
      const int row = e.index - p.offset;
      if (row < 0 || row >= p.length()) continue;
      for (int j = 0; j < p.d->f.cols(); ++j) {
        const int i = row - j;
        if (i < 0 || i >= p.d->g.cols() || p.d->w(j, i) == 0.0) continue;
        const bool fj = depends(p.d->df, j), gi = depends(p.d->dg, i);
        if (!fj && !gi) continue;
        if ((!fj && p.d->f(nx_, j) == 0.0) || (!gi && p.d->g(nx_, i) == 0.0)) continue;
        return false;
      }
    }
  }
  return true;
}

void QuadraticFamily::prepare() const {
  int kmax = 1, dmax = 1;
  for (const auto& p : products_) {
    kmax = std::max(kmax, p.length());
    dmax = std::max(dmax, static_cast<int>(std::max(p.d->f.cols(), p.d->g.cols())));
  }
  fv_.resize(dmax);
  gv_.resize(dmax);
  pv_.resize(std::max(stacked_, 1));
  lam_.resize(std::max(stacked_, 1));
  pjac_.resize(std::max(stacked_, 1), nx_);
  // Kernel width and the widened ranges (gradient columns outside a factor's own range are zero,
  // so widening changes no value).
  int widest = 0;
  for (const auto& p : products_)
    widest = std::max({widest, p.d->f_hi - p.d->f_lo, p.d->g_hi - p.d->g_lo});
  width_ = 0;
  for (int w : {4, 6, 8, 12, 16})
    if (widest <= w && w <= nx_) {
      width_ = w;
      break;
    }
  for (const auto& p : products_) {
    if (width_ > 0) {
      p.fw = p.gw = width_;
      p.pf_lo = std::min(p.d->f_lo, nx_ - width_);
      p.pg_lo = std::min(p.d->g_lo, nx_ - width_);
    } else {
      p.pf_lo = p.d->f_lo;
      p.pg_lo = p.d->g_lo;
      p.fw = p.d->f_hi - p.d->f_lo;
      p.gw = p.d->g_hi - p.d->g_lo;
    }
    p.lo = std::min(p.fw > 0 ? p.pf_lo : nx_, p.gw > 0 ? p.pg_lo : nx_);
    p.hi = std::max(p.pf_lo + p.fw, p.pg_lo + p.gw);
    if (p.hi <= p.lo) p.lo = p.hi = 0;
  }
  range_lo_.setZero(std::max(stacked_, 1));
  range_hi_.setZero(std::max(stacked_, 1));
  for (const auto& p : products_)
    for (int k = 0; k < p.length(); ++k) {
      range_lo_[p.offset + k] = p.lo;
      range_hi_[p.offset + k] = p.hi;
    }
  // Raw views of the products and the rows in CSR form, for the kernels.
  // The views point into the shared, immutable Factors, so they stay valid in copies.
  views_.resize(products_.size());
  offsets_.resize(static_cast<Eigen::Index>(products_.size()));
  for (size_t t = 0; t < products_.size(); ++t) {
    const Product& p = products_[t];
    offsets_[static_cast<Eigen::Index>(t)] = p.offset;
    views_[t] = {static_cast<int>(p.d->f.cols()) - 1,
                 static_cast<int>(p.d->g.cols()) - 1,
                 nx_,
                 p.pf_lo,
                 p.pg_lo,
                 p.fw,
                 p.gw,
                 p.lo,
                 p.hi,
                 p.d->square,
                 p.d->df.data(),
                 p.d->dg.data(),
                 p.d->f0.data(),
                 p.d->g0.data(),
                 p.d->w.data()};
  }
  const int entries = static_cast<int>(entries_.size());
  entry_index_.resize(std::max(entries, 1));
  entry_coef_.resize(std::max(entries, 1));
  for (int e = 0; e < entries; ++e) {
    entry_index_[e] = entries_[e].index;
    entry_coef_[e] = entries_[e].c;
  }
  hacc_.resize(nx_, nx_);
  jt_.resize(nx_, size());
  m_.resize(std::max(nx_, 1), dmax);  // the (A M) block of the Hessian kernel
  prepared_ = true;
}

// The evaluation loops below are written on raw pointers: the sizes are small (nx ≈ 10–20,
// degrees ≈ 10) and known only at run time, where Eigen's per-expression overhead dominates.

// ---- evaluation kernels ------------------------------------------------------------------------
//
// Raw loops over small blocks whose width W is a compile-time constant (the columns a factor
// depends on, widened to 4, 6, 8, 12 or 16), or run-time (W = 0). On x86-64 with GCC each kernel is
// compiled twice (baseline SSE2 and x86-64-v3, i.e. AVX2/FMA) and the loader picks the version
// for the CPU (function multi-versioning): a portable binary that uses the wider vectors where
// they exist. The results differ between the two only by rounding.

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(VIGIL_NO_MULTIVERSIONING)
#define VIGIL_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define VIGIL_KERNEL
#endif

namespace {

using detail::ProductView;

template <int W>
inline int width_of(int runtime) {
  if constexpr (W > 0) {
    (void)runtime;
    return W;
  } else {
    return runtime;
  }
}

/// Values of the degree-d factor's coefficients at x: out[j] = c0[j] + ∇_j · x over the
/// `width` columns from `lo` (inlined into the kernels, so compiled for their targets).
inline void factor_values(const double* grad, const double* c0, int d, int nx, int lo, int width,
                          const double* __restrict x, double* __restrict out) {
  for (int j = 0; j <= d; ++j) {
    const double* g = grad + static_cast<size_t>(j) * nx + lo;
    double v = 0.0;
    for (int c = 0; c < width; ++c) v += g[c] * x[lo + c];
    out[j] = c0[j] + v;
  }
}

/// Coefficients of f·g into pv (length m+n+1) and, when jac is not null, their gradients into
/// the rows of jac (stride nx) over the columns [lo, hi). fv, gv: scratch of length m+1, n+1.
template <int W>
VIGIL_KERNEL void product_kernel(const ProductView& p, const double* __restrict x,
                                 double* __restrict fv, double* __restrict gv,
                                 double* __restrict pv, double* __restrict jac) {
  const int m = p.m, n = p.n, nx = p.nx;
  const int fw = width_of<W>(p.fw), gw = width_of<W>(p.gw);
  factor_values(p.df, p.f0, m, nx, p.pf_lo, fw, x, fv);
  if (p.square) {
    for (int i = 0; i <= n; ++i) gv[i] = fv[i];
  } else {
    factor_values(p.dg, p.g0, n, nx, p.pg_lo, gw, x, gv);
  }
  for (int k = 0; k <= m + n; ++k) pv[k] = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double gi = gv[i];
    const double* wi = p.w + static_cast<size_t>(i) * (m + 1);
    for (int j = 0; j <= m; ++j) pv[i + j] += wi[j] * fv[j] * gi;
  }
  if (jac == nullptr) return;
  // ∂(f·g)_k = Σ_{i+j=k} w_{j,i} (f_j ∇g_i + g_i ∇f_j), row by row. The two partial sums are
  // kept in local arrays (registers when W > 0) rather than accumulated in memory: a chain of
  // loads and stores to the same row would serialise the loop.
  constexpr int kLocal = W > 0 ? W : 1;
  for (int k = 0; k <= m + n; ++k) {
    double* row = jac + static_cast<size_t>(k) * nx;
    for (int c = p.lo; c < p.hi; ++c) row[c] = 0.0;
    double lg[kLocal] = {}, lf[kLocal] = {};
    double* ag = W > 0 ? lg : row + p.pg_lo;
    double* af = W > 0 ? lf : row + p.pf_lo;
    const int j0 = k > n ? k - n : 0, j1 = k < m ? k : m;
    for (int j = j0; j <= j1; ++j) {
      const int i = k - j;
      const double wji = p.w[static_cast<size_t>(i) * (m + 1) + j];
      const double* dgi = p.dg + static_cast<size_t>(i) * nx + p.pg_lo;
      const double a = (p.square ? 2.0 : 1.0) * wji * fv[j];
      for (int c = 0; c < gw; ++c) ag[c] += a * dgi[c];
      if (!p.square) {
        const double b = wji * gv[i];
        const double* dfj = p.df + static_cast<size_t>(j) * nx + p.pf_lo;
        for (int c = 0; c < fw; ++c) af[c] += b * dfj[c];
      }
    }
    if constexpr (W > 0) {
      for (int c = 0; c < W; ++c) row[p.pg_lo + c] += lg[c];
      if (!p.square)
        for (int c = 0; c < W; ++c) row[p.pf_lo + c] += lf[c];
    }
  }
}

/// h (row-major nx × nx) += A M Bᵀ for one product, M_ji = w_ji λ_{i+j}; t: scratch of
/// fw·(n+1).
template <int W>
VIGIL_KERNEL void hessian_kernel(const ProductView& p, const double* __restrict lam,
                                 double* __restrict t, double* __restrict h) {
  const int m = p.m, n = p.n, nx = p.nx;
  const int fw = width_of<W>(p.fw), gw = width_of<W>(p.gw);
  for (int i = 0; i <= n; ++i) {
    double* ti = t + static_cast<size_t>(i) * fw;
    for (int c = 0; c < fw; ++c) ti[c] = 0.0;
    const double* wi = p.w + static_cast<size_t>(i) * (m + 1);
    for (int j = 0; j <= m; ++j) {
      const double a = wi[j] * lam[i + j];
      const double* dfj = p.df + static_cast<size_t>(j) * nx + p.pf_lo;
      for (int c = 0; c < fw; ++c) ti[c] += a * dfj[c];
    }
  }
  for (int c = 0; c < fw; ++c) {
    double* hr = h + static_cast<size_t>(p.pf_lo + c) * nx + p.pg_lo;
    for (int i = 0; i <= n; ++i) {
      const double a = t[static_cast<size_t>(i) * fw + c];
      const double* dgi = p.dg + static_cast<size_t>(i) * nx + p.pg_lo;
      for (int cp = 0; cp < gw; ++cp) hr[cp] += a * dgi[cp];
    }
  }
}

/// Rows r = Σ_e c_e P_e (+ constant) of the values and of the transposed Jacobian (column r at
/// out + r·ld, contiguous) from the stacked product coefficients pv and gradients pj (CSR
/// entries: start, index, coef; lo/hi the columns each coefficient's gradient can touch).
VIGIL_KERNEL void assemble_t_kernel(int rows, int nx, const int* __restrict start,
                                    const int* __restrict index, const double* __restrict coef,
                                    const int* __restrict lo, const int* __restrict hi,
                                    const double* __restrict constant, const double* __restrict pv,
                                    const double* __restrict pj, double* __restrict values,
                                    double* __restrict out, Eigen::Index ld) {
  for (int r = 0; r < rows; ++r) {
    double v = constant[r];
    double* col = out + static_cast<size_t>(r) * ld;
    for (int c = 0; c < nx; ++c) col[c] = 0.0;
    for (int e = start[r]; e < start[r + 1]; ++e) {
      const int k = index[e];
      const double ce = coef[e];
      v += ce * pv[k];
      const double* src = pj + static_cast<size_t>(k) * nx;
      for (int c = lo[k]; c < hi[k]; ++c) col[c] += ce * src[c];
    }
    values[r] = v;
  }
}

template <int W>
void run_products(const std::vector<ProductView>& views, const int* offsets, const double* x,
                  double* fv, double* gv, double* pv, double* pj, bool jacobian) {
  for (size_t t = 0; t < views.size(); ++t) {
    const ProductView& p = views[t];
    product_kernel<W>(p, x, fv, gv, pv + offsets[t],
                      jacobian ? pj + static_cast<size_t>(offsets[t]) * p.nx : nullptr);
  }
}

template <int W>
void run_hessian(const std::vector<ProductView>& views, const int* offsets, const double* lam,
                 double* t, double* h) {
  for (size_t k = 0; k < views.size(); ++k) {
    const ProductView& p = views[k];
    if (p.fw <= 0 || p.gw <= 0) continue;
    const double* l = lam + offsets[k];
    bool any = false;
    for (int i = 0; i <= p.m + p.n && !any; ++i) any = l[i] != 0.0;
    if (any) hessian_kernel<W>(p, l, t, h);
  }
}

/// Calls f(std::integral_constant<int, W>) for the family's kernel width (0: run time).
template <class F>
void with_width(int width, F&& f) {
  switch (width) {
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 6:
      return f(std::integral_constant<int, 6>{});
    case 8:
      return f(std::integral_constant<int, 8>{});
    case 12:
      return f(std::integral_constant<int, 12>{});
    case 16:
      return f(std::integral_constant<int, 16>{});
    default:
      return f(std::integral_constant<int, 0>{});
  }
}

}  // namespace

void QuadraticFamily::evaluate_products(const Eigen::Ref<const Vector>& x, bool jacobian) const {
  if (!prepared_) prepare();
  const auto* views = &views_;
  const int* off = offsets_.data();
  double *fv = fv_.data(), *gv = gv_.data(), *pv = pv_.data(), *pj = pjac_.data();
  with_width(width_, [&](auto width) {
    run_products<decltype(width)::value>(*views, off, x.data(), fv, gv, pv, pj, jacobian);
  });
}

void QuadraticFamily::values(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> values) const {
  evaluate_products(x, false);
  const double* pv = pv_.data();
  for (int r = 0; r < size(); ++r) {
    double v = constant_[r];
    for (int e = start_[r]; e < start_[r + 1]; ++e) v += entry_coef_[e] * pv[entry_index_[e]];
    values[r] = v;
  }
}

void QuadraticFamily::values_jacobian(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> values,
                                      Eigen::Ref<Matrix> jacobian) const {
  if (!prepared_) prepare();
  values_jacobian_t(x, values, jt_);
  jacobian = jt_.transpose();
}

void QuadraticFamily::values_jacobian_t(const Eigen::Ref<const Vector>& x,
                                        Eigen::Ref<Vector> values,
                                        Eigen::Ref<Matrix> jacobian_t) const {
  evaluate_products(x, true);
  assemble_t_kernel(size(), nx_, start_.data(), entry_index_.data(), entry_coef_.data(),
                    range_lo_.data(), range_hi_.data(), constant_.data(), pv_.data(), pjac_.data(),
                    values.data(), jacobian_t.data(), jacobian_t.outerStride());
}

void QuadraticFamily::add_weighted_hessian(const Eigen::Ref<const Vector>& w,
                                           Eigen::Ref<Matrix> hessian) const {
  if (!prepared_) prepare();
  const int nx = nx_;
  lam_.setZero();
  for (int r = 0; r < size(); ++r)
    if (w[r] != 0.0)
      for (int e = start_[r]; e < start_[r + 1]; ++e)
        lam_[entry_index_[e]] += w[r] * entry_coef_[e];
  // Σ_k λ_k ∇²(f·g)_k = Σ_products A M Bᵀ + B Mᵀ Aᵀ: the halves A M Bᵀ go into hacc_
  // (row-major), symmetrised once at the end.
  hacc_.setZero();
  const auto* views = &views_;
  const int* off = offsets_.data();
  double *t = m_.data(), *h = hacc_.data();
  with_width(width_, [&](auto width) {
    run_hessian<decltype(width)::value>(*views, off, lam_.data(), t, h);
  });
  for (int c = 0; c < nx; ++c)
    for (int r = 0; r < nx; ++r) hessian(r, c) += h[r * nx + c] + h[c * nx + r];
}

Matrix gram_matrix(int n, double duration) {
  Matrix g(n + 1, n + 1);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      g(i, j) = duration * bz::binomial(n, i) * bz::binomial(n, j) /
                ((2.0 * n + 1.0) * bz::binomial(2 * n, i + j));
  return g;
}

}  // namespace vigil::problems
