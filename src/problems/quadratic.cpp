#include "vigil/problems/quadratic.hpp"

#include <stdexcept>
#include <string>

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

QuadraticFamily QuadraticFamily::product(const AffinePolynomial& f, const AffinePolynomial& g) {
  if (f.nx() != g.nx() || f.t0() != g.t0() || f.tf() != g.tf())
    throw std::invalid_argument("QuadraticFamily::product: factors differ in nx or interval");
  const int m = f.degree(), n = g.degree();
  Product p;
  p.f = f.alpha();
  p.g = g.alpha();
  p.df = f.alpha().topRows(f.nx()).transpose();
  p.dg = g.alpha().topRows(g.nx()).transpose();
  p.square = p.f.rows() == p.g.rows() && p.f.cols() == p.g.cols() && p.f == p.g;
  p.w.resize(m + 1, n + 1);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i)
      p.w(j, i) = bz::binomial(m, j) * bz::binomial(n, i) / bz::binomial(m + n, i + j);
  QuadraticFamily out(f.nx());
  const int len = p.length();
  out.products_.push_back(std::move(p));
  out.stacked_ = len;
  out.rows_.resize(len);
  for (int k = 0; k < len; ++k) out.rows_[k].push_back({k, 1.0});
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
      return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
    };
    if ((same(q.f, p.f) && same(q.g, p.g)) || (same(q.f, p.g) && same(q.g, p.f)))
      return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> QuadraticFamily::merge_products(const QuadraticFamily& o) {
  if (nx_ != o.nx_) throw std::invalid_argument("QuadraticFamily: families differ in nx");
  std::vector<int> map(static_cast<size_t>(o.stacked_), -1);
  for (const Product& p : o.products_) {
    int at = find_product(p);
    bool swapped = false;
    if (at < 0) {
      Product q = p;
      q.offset = stacked_;
      stacked_ += q.length();
      products_.push_back(std::move(q));
      at = static_cast<int>(products_.size()) - 1;
    } else {
      swapped = !(products_[at].f == p.f);
    }
    // Coefficient k of f·g equals coefficient k of g·f: the stacked layout is the same.
    (void)swapped;
    for (int k = 0; k < p.length(); ++k) map[p.offset + k] = products_[at].offset + k;
  }
  prepared_ = false;
  return map;
}

QuadraticFamily& QuadraticFamily::add_constant(double c) {
  constant_.array() += c;
  return *this;
}

QuadraticFamily& QuadraticFamily::operator+=(const QuadraticFamily& o) {
  if (o.size() != size()) throw std::invalid_argument("QuadraticFamily::operator+=: sizes differ");
  const std::vector<int> map = merge_products(o);
  for (int r = 0; r < size(); ++r)
    for (const Entry& e : o.rows_[r]) {
      const int idx = map[e.index];
      bool merged = false;
      for (Entry& mine : rows_[r])
        if (mine.index == idx) {
          mine.c += e.c;
          merged = true;
        }
      if (!merged) rows_[r].push_back({idx, e.c});
    }
  constant_ += o.constant_;
  return *this;
}

QuadraticFamily& QuadraticFamily::operator*=(double k) {
  for (auto& row : rows_)
    for (auto& e : row) e.c *= k;
  constant_ *= k;
  return *this;
}

QuadraticFamily QuadraticFamily::select(const std::vector<int>& rows) const {
  QuadraticFamily out(nx_);
  out.products_ = products_;
  out.stacked_ = stacked_;
  out.constant_.resize(static_cast<Eigen::Index>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] < 0 || rows[i] >= size() || (i > 0 && rows[i] <= rows[i - 1]))
      throw std::invalid_argument(
          "QuadraticFamily::select: rows must be increasing indices below " +
          std::to_string(size()));
    out.rows_.push_back(rows_[rows[i]]);
    out.constant_[static_cast<Eigen::Index>(i)] = constant_[rows[i]];
  }
  return out;
}

void QuadraticFamily::append(const QuadraticFamily& o) {
  if (o.size() == 0) return;
  if (size() == 0 && products_.empty()) nx_ = o.nx_;
  const std::vector<int> map = merge_products(o);
  for (const auto& row : o.rows_) {
    std::vector<Entry> r;
    for (const Entry& e : row) r.push_back({map[e.index], e.c});
    rows_.push_back(std::move(r));
  }
  Vector c(constant_.size() + o.constant_.size());
  c << constant_, o.constant_;
  constant_ = std::move(c);
}

Matrix QuadraticFamily::dense_block(int k) const {
  if (k < 0 || k >= size())
    throw std::invalid_argument("QuadraticFamily::dense_block: index " + std::to_string(k) +
                                " out of range");
  Matrix q = Matrix::Zero(nx_ + 1, nx_ + 1);
  for (const Entry& e : rows_[k]) {
    for (const Product& p : products_) {
      const int row = e.index - p.offset;
      if (row < 0 || row >= p.length()) continue;
      for (int j = 0; j < p.f.cols(); ++j) {
        const int i = row - j;
        if (i < 0 || i >= p.g.cols()) continue;
        const double w = 0.5 * e.c * p.w(j, i);
        q.noalias() += w * (p.f.col(j) * p.g.col(i).transpose());
        q.noalias() += w * (p.g.col(i) * p.f.col(j).transpose());
      }
    }
  }
  q(nx_, nx_) += constant_[k];
  return q;
}

bool QuadraticFamily::is_constant(int k) const {
  const Matrix q = dense_block(k);
  return q.topLeftCorner(nx_, nx_).cwiseAbs().maxCoeff() == 0.0 &&
         q.col(nx_).head(nx_).cwiseAbs().maxCoeff() == 0.0;
}

void QuadraticFamily::prepare() const {
  int kmax = 1, dmax = 1;
  for (const auto& p : products_) {
    kmax = std::max(kmax, p.length());
    dmax = std::max(dmax, static_cast<int>(std::max(p.f.cols(), p.g.cols())));
  }
  fv_.resize(dmax);
  gv_.resize(dmax);
  pv_.resize(std::max(stacked_, 1));
  lam_.resize(std::max(stacked_, 1));
  pjac_.resize(std::max(stacked_, 1), nx_);
  m_.resize(dmax, dmax);
  am_.resize(nx_, dmax);
  prepared_ = true;
}

// The evaluation loops below are written on raw pointers: the sizes are small (nx ≈ 10–20,
// degrees ≈ 10) and known only at run time, where Eigen's per-expression overhead dominates.

void QuadraticFamily::evaluate_products(const Eigen::Ref<const Vector>& x, bool jacobian) const {
  if (!prepared_) prepare();
  const int nx = nx_;
  const double* xp = x.data();
  for (const Product& p : products_) {
    const int m = static_cast<int>(p.f.cols()) - 1, n = static_cast<int>(p.g.cols()) - 1;
    double* fv = fv_.data();
    double* gv = gv_.data();
    // Factor coefficient values f_j = ∇f_j·x + f_j(0).
    for (int j = 0; j <= m; ++j) {
      const double* d = p.df.data() + static_cast<size_t>(j) * nx;
      double v = p.f(nx, j);
      for (int c = 0; c < nx; ++c) v += d[c] * xp[c];
      fv[j] = v;
    }
    for (int i = 0; i <= n; ++i) {
      const double* d = p.dg.data() + static_cast<size_t>(i) * nx;
      double v = p.g(nx, i);
      for (int c = 0; c < nx; ++c) v += d[c] * xp[c];
      gv[i] = v;
    }
    double* pv = pv_.data() + p.offset;
    for (int k = 0; k <= m + n; ++k) pv[k] = 0.0;
    const double* w = p.w.data();  // column-major (m+1) × (n+1)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= m; ++j) pv[i + j] += w[i * (m + 1) + j] * fv[j] * gv[i];
    if (!jacobian) continue;
    // ∂(f·g)_k = Σ_{i+j=k} w_{j,i} (f_j ∇g_i + g_i ∇f_j), accumulated on contiguous rows.
    double* jac = pjac_.data() + static_cast<size_t>(p.offset) * nx;
    for (int k = 0; k < (m + n + 1) * nx; ++k) jac[k] = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double* dgi = p.dg.data() + static_cast<size_t>(i) * nx;
      for (int j = 0; j <= m; ++j) {
        const double wij = w[i * (m + 1) + j];
        double* row = jac + static_cast<size_t>(i + j) * nx;
        if (p.square) {
          const double a = 2.0 * wij * fv[j];
          for (int c = 0; c < nx; ++c) row[c] += a * dgi[c];
        } else {
          const double a = wij * fv[j], b = wij * gv[i];
          const double* dfj = p.df.data() + static_cast<size_t>(j) * nx;
          for (int c = 0; c < nx; ++c) row[c] += a * dgi[c] + b * dfj[c];
        }
      }
    }
  }
}

void QuadraticFamily::values(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> values) const {
  evaluate_products(x, false);
  const double* pv = pv_.data();
  for (int r = 0; r < size(); ++r) {
    double v = constant_[r];
    for (const Entry& e : rows_[r]) v += e.c * pv[e.index];
    values[r] = v;
  }
}

void QuadraticFamily::values_jacobian(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> values,
                                      Eigen::Ref<Matrix> jacobian) const {
  evaluate_products(x, true);
  const int nx = nx_;
  const double* pv = pv_.data();
  const double* pj = pjac_.data();
  double* out = jacobian.data();
  const Eigen::Index stride =
      jacobian.outerStride();  // column-major: element (r, c) at r + c·stride
  double* acc = fv_.data();    // nx ≤ fv_.size() is not guaranteed: use am_ as row scratch
  acc = am_.data();
  for (int r = 0; r < size(); ++r) {
    double v = constant_[r];
    for (int c = 0; c < nx; ++c) acc[c] = 0.0;
    for (const Entry& e : rows_[r]) {
      v += e.c * pv[e.index];
      const double* src = pj + static_cast<size_t>(e.index) * nx;
      for (int c = 0; c < nx; ++c) acc[c] += e.c * src[c];
    }
    values[r] = v;
    for (int c = 0; c < nx; ++c) out[r + c * stride] = acc[c];
  }
}

void QuadraticFamily::add_weighted_hessian(const Eigen::Ref<const Vector>& w,
                                           Eigen::Ref<Matrix> hessian) const {
  if (!prepared_) prepare();
  lam_.setZero();
  for (int r = 0; r < size(); ++r)
    if (w[r] != 0.0)
      for (const Entry& e : rows_[r]) lam_[e.index] += w[r] * e.c;
  for (const Product& p : products_) {
    const int m = static_cast<int>(p.f.cols()) - 1, n = static_cast<int>(p.g.cols()) - 1;
    auto M = m_.topLeftCorner(m + 1, n + 1);
    bool any = false;
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i <= n; ++i) {
        M(j, i) = p.w(j, i) * lam_[p.offset + i + j];
        any = any || M(j, i) != 0.0;
      }
    if (!any) continue;
    // Σ_k λ_k ∇²(f·g)_k = A M Bᵀ + B Mᵀ Aᵀ, A = ∇f (nx × m+1), B = ∇g (nx × n+1).
    auto am = am_.leftCols(n + 1);
    am.noalias() = p.f.topRows(nx_) * M;
    hessian.noalias() += am * p.g.topRows(nx_).transpose();
    hessian.noalias() += p.g.topRows(nx_) * am.transpose();
  }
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
