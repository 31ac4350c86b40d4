// AffinePolynomial / QuadraticFamily (problems/quadratic.hpp): values, Jacobians and Hessians
// against the dense homogeneous form, the kernel's own product, and finite differences.
#include <gtest/gtest.h>

#include <random>

#include "vigil/bernstein/curve.hpp"
#include "vigil/problems/quadratic.hpp"

namespace vp = vigil::problems;
namespace vb = vigil::bernstein;

namespace {

constexpr double kExact = 1e-10;      // relative: same arithmetic in another order
constexpr double kFiniteDiff = 1e-6;  // relative: central differences with step 1e-5 on O(1..100)

vp::AffinePolynomial random_affine(std::mt19937_64& rng, int nx, int degree, double t0, double tf) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  vp::Matrix a(nx + 1, degree + 1);
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) a(i, j) = u(rng);
  return vp::AffinePolynomial(a, t0, tf);
}

vp::Vector random_x(std::mt19937_64& rng, int nx) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  vp::Vector x(nx);
  for (int i = 0; i < nx; ++i) x[i] = u(rng);
  return x;
}

/// The 1-D curve of an affine polynomial at x.
vb::Curve1d at(const vp::AffinePolynomial& f, const vp::Vector& x) {
  return vb::Curve1d(f.coefficients(x).transpose(), f.t0(), f.tf());
}

}  // namespace

TEST(ProblemsQuadratic, ProductMatchesKernelProductAndDenseForm) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int nx = 1 + static_cast<int>(rng() % 12);
    const int m = static_cast<int>(rng() % 9), n = static_cast<int>(rng() % 9);
    const auto f = random_affine(rng, nx, m, 3.0, 8.5), g = random_affine(rng, nx, n, 3.0, 8.5);
    vp::QuadraticFamily q = vp::QuadraticFamily::product(f, g);
    q.add_constant(0.75);
    q *= -1.5;
    ASSERT_EQ(q.size(), m + n + 1);
    const vp::Vector x = random_x(rng, nx);
    const auto ref = *vb::product(at(f, x), at(g, x));
    vp::Vector v(q.size());
    q.values(x, v);
    vp::Vector xt(nx + 1);
    xt << x, 1.0;
    for (int k = 0; k < q.size(); ++k) {
      const double expect = -1.5 * (ref.control_points()(0, k) + 0.75);
      EXPECT_NEAR(v[k], expect, kExact * (1 + std::abs(expect)));
      EXPECT_NEAR(xt.dot(q.dense_block(k) * xt), expect, kExact * (1 + std::abs(expect)));
    }
  }
}

TEST(ProblemsQuadratic, JacobianAndHessianMatchFiniteDifferences) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const int nx = 1 + static_cast<int>(rng() % 10);
    const int d = 1 + static_cast<int>(rng() % 8);
    const auto f = random_affine(rng, nx, d, -4.0, 6.0), g = random_affine(rng, nx, d, -4.0, 6.0);
    const auto h = random_affine(rng, nx, d, -4.0, 6.0);
    // f·g + h·h − 2 f·h + a constant, then a subset of rows stacked after the full family.
    vp::QuadraticFamily q = vp::QuadraticFamily::sum_of_products({{f, g}, {h, h}});
    vp::QuadraticFamily fh = vp::QuadraticFamily::product(f, h);
    fh *= -2.0;
    q += fh;
    q.add_constant(3.0);
    vp::QuadraticFamily all = q;
    all.append(q.select({0, q.size() - 1}));
    ASSERT_EQ(all.size(), q.size() + 2);
    EXPECT_LE(all.num_products(), 3);  // shared, not duplicated

    const vp::Vector x = random_x(rng, nx);
    vp::Vector v(all.size());
    vp::Matrix jac(all.size(), nx);
    all.values_jacobian(x, v, jac);
    const double step = 1e-5;
    for (int c = 0; c < nx; ++c) {
      vp::Vector xp = x, xm = x, vp_(all.size()), vm(all.size());
      xp[c] += step;
      xm[c] -= step;
      all.values(xp, vp_);
      all.values(xm, vm);
      for (int k = 0; k < all.size(); ++k) {
        const double fd = (vp_[k] - vm[k]) / (2 * step);
        EXPECT_NEAR(jac(k, c), fd, kFiniteDiff * (1 + std::abs(fd))) << "row " << k << " var " << c;
      }
    }
    // Σ w_k ∇²q_k against differences of the weighted gradient.
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    vp::Vector w(all.size());
    for (int k = 0; k < w.size(); ++k) w[k] = u(rng);
    vp::Matrix hess = vp::Matrix::Zero(nx, nx);
    all.add_weighted_hessian(w, hess);
    EXPECT_LE((hess - hess.transpose()).cwiseAbs().maxCoeff(),
              1e-12 * (1 + hess.cwiseAbs().maxCoeff()));
    for (int c = 0; c < nx; ++c) {
      vp::Vector xp = x, xm = x, vv(all.size());
      vp::Matrix jp(all.size(), nx), jm(all.size(), nx);
      xp[c] += step;
      xm[c] -= step;
      all.values_jacobian(xp, vv, jp);
      all.values_jacobian(xm, vv, jm);
      const vp::Vector fd = (jp - jm).transpose() * w / (2 * step);
      for (int r = 0; r < nx; ++r)
        EXPECT_NEAR(hess(r, c), fd[r], kFiniteDiff * (1 + std::abs(fd[r])));
    }
  }
}

TEST(ProblemsQuadratic, AffineOperationsMatchTheKernel) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const int nx = 1 + static_cast<int>(rng() % 6);
    const int d = static_cast<int>(rng() % 12);
    const auto f = random_affine(rng, nx, d, 10.0, 40.0);
    const vp::Vector x = random_x(rng, nx);
    const vb::Curve1d c = at(f, x);
    const double a = 10.0 + 30.0 * std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    const double b = a + (40.0 - a) * std::uniform_real_distribution<double>(0.1, 1.0)(rng);
    const auto r = at(f.restrict(a, b), x), rr = c.restrict(a, b);
    EXPECT_LE((r.control_points() - rr.control_points()).cwiseAbs().maxCoeff(),
              1e-11 * (1 + c.control_points().cwiseAbs().maxCoeff()));
    const auto e = at(f.elevate_to(d + 3), x), ee = c.elevate(3);
    EXPECT_LE((e.control_points() - ee.control_points()).cwiseAbs().maxCoeff(),
              1e-12 * (1 + c.control_points().cwiseAbs().maxCoeff()));
    const auto dv = at(f.derivative(), x), dd = c.derivative();
    EXPECT_LE((dv.control_points() - dd.control_points()).cwiseAbs().maxCoeff(),
              1e-12 * (1 + dd.control_points().cwiseAbs().maxCoeff()));
    const auto s = at(f - f * 0.5, x);
    EXPECT_LE((s.control_points() - 0.5 * c.control_points()).cwiseAbs().maxCoeff(),
              1e-12 * (1 + c.control_points().cwiseAbs().maxCoeff()));
  }
}

TEST(ProblemsQuadratic, GramMatrixIntegratesProducts) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n <= 15; ++n) {
    vb::Curve1d::ControlPoints a(1, n + 1), b(1, n + 1);
    for (int k = 0; k <= n; ++k) {
      a(0, k) = u(rng);
      b(0, k) = u(rng);
    }
    const vb::Curve1d fa(a, 2.0, 7.0), fb(b, 2.0, 7.0);
    const double direct = vb::product(fa, fb)->integral()(0);
    const double gram = a.row(0).dot(vp::gram_matrix(n, 5.0) * b.row(0).transpose());
    EXPECT_NEAR(direct, gram, 1e-12 * (1 + std::abs(direct)));
  }
}

TEST(ProblemsQuadratic, ConstantRowsAreRecognised) {
  // A factor that does not depend on x makes only the products with x-dependent coefficients vary.
  vp::Matrix a = vp::Matrix::Zero(3, 3);  // nx = 2, degree 2
  a(2, 0) = 1.0;                          // coefficient 0 constant
  a(0, 1) = 1.0;                          // coefficient 1 = x0
  a(1, 2) = 1.0;                          // coefficient 2 = x1
  const vp::AffinePolynomial f(a, 0.0, 1.0);
  const vp::QuadraticFamily sq = vp::QuadraticFamily::product(f, f);
  EXPECT_TRUE(sq.is_constant(0));   // f0²
  EXPECT_FALSE(sq.is_constant(1));  // f0 f1
  EXPECT_FALSE(sq.is_constant(4));  // f2²
  EXPECT_THROW(sq.select({2, 1}), std::invalid_argument);
  EXPECT_THROW(sq.dense_block(5), std::invalid_argument);
}

TEST(ProblemsQuadratic, FactorsOnSubRangesOfTheVariablesEvaluateLikeTheDenseForm) {
  // Trajectory factors depend on a contiguous range of x (one coordinate); the kernels then run
  // over that range only, widened to a compile-time width (4, 6, 8, 12, 16) or at run time. Every
  // width, both layouts of the Jacobian and the Hessian must agree with the dense form.
  std::mt19937_64 rng(0x5ba1);
  for (int nx : {2, 3, 5, 7, 11, 13, 16, 21, 40}) {
    auto ranged = [&](int lo, int hi, int degree) {
      vp::AffinePolynomial a = random_affine(rng, nx, degree, 0.0, 4.0);
      vp::Matrix m = a.alpha();
      for (int r = 0; r < nx; ++r)
        if (r < lo || r >= hi) m.row(r).setZero();
      return vp::AffinePolynomial(m, 0.0, 4.0);
    };
    const int half = std::max(1, nx / 2);
    const auto fx = ranged(0, half, 5), fy = ranged(half - 1 < 0 ? 0 : half - 1, nx, 5);
    vp::QuadraticFamily fam = vp::QuadraticFamily::sum_of_products({{fx, fx}, {fy, fy}});
    fam.append(vp::QuadraticFamily::product(fx, fy.elevate_to(7)));
    fam *= 0.7;
    fam.add_constant(-1.5);
    const vp::QuadraticFamily copy = [&] {
      vp::QuadraticFamily tmp = fam;  // a prepared family copied, the original destroyed
      tmp.prepare();
      return tmp;
    }();
    const vp::Vector x = random_x(rng, nx);
    vp::Vector xt(nx + 1);
    xt << x, 1.0;
    const int k = copy.size();
    vp::Vector v(k), vt(k), w(k);
    vp::Matrix jac(k, nx), jt(nx, k), hess = vp::Matrix::Zero(nx, nx), dense_h = hess;
    copy.values_jacobian(x, v, jac);
    copy.values_jacobian_t(x, vt, jt);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < k; ++i) w[i] = u(rng);
    copy.add_weighted_hessian(w, hess);
    for (int i = 0; i < k; ++i) {
      const vp::Matrix q = copy.dense_block(i);
      const double value = xt.dot(q * xt);
      const vp::Vector grad = 2.0 * (q * xt).head(nx);
      const double scale = 1.0 + q.cwiseAbs().maxCoeff() * (1.0 + xt.squaredNorm());
      EXPECT_NEAR(v[i], value, kExact * scale) << "nx " << nx << " function " << i;
      EXPECT_NEAR(vt[i], value, kExact * scale);
      EXPECT_LE((jac.row(i).transpose() - grad).cwiseAbs().maxCoeff(), kExact * scale);
      EXPECT_LE((jt.col(i) - grad).cwiseAbs().maxCoeff(), kExact * scale);
      dense_h += 2.0 * w[i] * q.topLeftCorner(nx, nx);
    }
    EXPECT_LE((hess - dense_h).cwiseAbs().maxCoeff(),
              kExact * (1.0 + dense_h.cwiseAbs().maxCoeff()))
        << "nx " << nx;
  }
}
