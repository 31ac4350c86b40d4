// Derivatives of the solver test problems against central finite differences at random points.
#include <gtest/gtest.h>

#include <random>

#include "unit/test_solver_problems.hpp"

namespace vigil::solver::testing {
namespace {

/// ∇f, J_c, J_h and σ∇²f + Σ w_c ∇²c + Σ w_h ∇²h against central differences (step 1e-6·scale).
void check_derivatives(Problem& pb, const Vector& x, std::mt19937_64& rng,
                       const std::string& name) {
  const int n = pb.num_variables(), m = pb.num_constraints(), p = pb.num_equalities();
  std::normal_distribution<double> N(0.0, 1.0);
  Vector g(n), c(m), h(p), wc(m), wh(p), gp(n), gm(n), cp(m), cm(m), hp(p), hm(p);
  Matrix J(m, n), A(p, n), H(n, n), Jp(m, n), Jm(m, n), Ap(p, n), Am(p, n);
  for (int i = 0; i < m; ++i) wc[i] = N(rng);
  for (int j = 0; j < p; ++j) wh[j] = N(rng);
  const double sigma = 0.7;
  const double f = pb.objective_gradient(x, g);
  EXPECT_NEAR(f, pb.objective(x), 1e-12 * (1 + std::abs(f))) << name;
  if (m > 0) pb.constraints_jacobian(x, c, J);
  if (p > 0) pb.equalities_jacobian(x, h, A);
  ASSERT_TRUE(pb.lagrangian_hessian(x, sigma, wc, wh, H)) << name;
  EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1 + H.cwiseAbs().maxCoeff()))
      << name << ": Hessian not symmetric";
  // Gradient of the weighted Lagrangian σ f + wcᵀ c + whᵀ h, for the Hessian check.
  auto lagrangian_gradient = [&](const Vector& xx, Vector& out) {
    Vector gg(n), cc(m), hh(p);
    Matrix JJ(m, n), AA(p, n);
    pb.objective_gradient(xx, gg);
    out = sigma * gg;
    if (m > 0) pb.constraints_jacobian(xx, cc, JJ), out += JJ.transpose() * wc;
    if (p > 0) pb.equalities_jacobian(xx, hh, AA), out += AA.transpose() * wh;
  };
  for (int k = 0; k < n; ++k) {
    const double step = 1e-6 * std::max(1.0, std::abs(x[k]));
    Vector xp = x, xm = x;
    xp[k] += step, xm[k] -= step;
    const double fd = (pb.objective(xp) - pb.objective(xm)) / (2 * step);
    EXPECT_NEAR(g[k], fd, 1e-6 * (1 + std::abs(fd))) << name << " ∂f/∂x" << k;
    if (m > 0) {
      pb.constraints(xp, cp), pb.constraints(xm, cm);
      const Vector col = (cp - cm) / (2 * step);
      EXPECT_LE((J.col(k) - col).cwiseAbs().maxCoeff(), 1e-6 * (1 + col.cwiseAbs().maxCoeff()))
          << name << " ∂c/∂x" << k;
      // Value callback agrees with the value+Jacobian callback.
      pb.constraints(x, cp);
      EXPECT_LE((cp - c).cwiseAbs().maxCoeff(), 1e-12 * (1 + c.cwiseAbs().maxCoeff())) << name;
    }
    if (p > 0) {
      pb.equalities(xp, hp), pb.equalities(xm, hm);
      const Vector col = (hp - hm) / (2 * step);
      EXPECT_LE((A.col(k) - col).cwiseAbs().maxCoeff(), 1e-6 * (1 + col.cwiseAbs().maxCoeff()))
          << name << " ∂h/∂x" << k;
    }
    lagrangian_gradient(xp, gp), lagrangian_gradient(xm, gm);
    const Vector hcol = (gp - gm) / (2 * step);
    EXPECT_LE((H.col(k) - hcol).cwiseAbs().maxCoeff(), 1e-5 * (1 + hcol.cwiseAbs().maxCoeff()))
        << name << " Hessian column " << k;
  }
}

TEST(SolverTestProblems, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (KnownProblem& kp : known_problems()) {
    for (int trial = 0; trial < 3; ++trial) {
      Vector x = kp.x0;
      for (int k = 0; k < x.size(); ++k) x[k] += 0.3 * U(rng) * (1 + std::abs(x[k]));
      check_derivatives(*kp.problem, x, rng, kp.name);
    }
  }
  for (int trial = 0; trial < 5; ++trial) {
    auto q = random_convex_qcqp(rng, 6, 10);
    Vector x(6);
    for (int k = 0; k < 6; ++k) x[k] = U(rng);
    check_derivatives(*q, x, rng, "random QCQP");
  }
  Vector x0;
  auto fl = flight_like(rng, &x0);
  check_derivatives(*fl, x0, rng, "flight-like");
  auto dd = disjoint_discs();
  check_derivatives(*dd, vec({0.4, -0.2}), rng, "disjoint discs");
}

}  // namespace
}  // namespace vigil::solver::testing
