#pragma once
/// \file
/// Test (and benchmark) problems of the solver layer, with hand-written first and second
/// derivatives (checked against finite differences in test_solver_derivatives.cpp).
/// Hock–Schittkowski problems follow Hock & Schittkowski, "Test Examples for Nonlinear Programming
/// Codes", LNEMS 187 (1981), with their published start points and optima.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "vigil/solver/nlp.hpp"

namespace vigil::solver::testing {

/// q(x) = ½ xᵀ P x + bᵀ x + r (P symmetric).
struct QuadraticForm {
  Matrix P;
  Vector b;
  double r = 0.0;

  static QuadraticForm zero(int n) { return {Matrix::Zero(n, n), Vector::Zero(n), 0.0}; }
  static QuadraticForm linear(const Vector& b, double r) {
    return {Matrix::Zero(b.size(), b.size()), b, r};
  }
};

/// minimise q_0(x) s.t. q_i(x) ≥ 0, e_j(x) = 0, bounds: every function quadratic, so every
/// Hessian is constant (like the trajectory problems' control-point constraints).
class QcqpProblem : public Problem {
 public:
  QcqpProblem(int n, QuadraticForm objective) : n_(n), f_(std::move(objective)) {
    lower_.setConstant(n, -kInfinity);
    upper_.setConstant(n, kInfinity);
    scratch_.setZero(n);
  }
  void add_inequality(QuadraticForm q) { ineq_.push_back(std::move(q)); }
  void add_equality(QuadraticForm q) { eq_.push_back(std::move(q)); }
  void set_bounds(const Vector& lo, const Vector& up) { lower_ = lo, upper_ = up; }
  QuadraticForm& objective_form() { return f_; }
  std::vector<QuadraticForm>& inequality_forms() { return ineq_; }

  int num_variables() const override { return n_; }
  int num_constraints() const override { return static_cast<int>(ineq_.size()); }
  int num_equalities() const override { return static_cast<int>(eq_.size()); }
  void variable_bounds(VectorRef lo, VectorRef up) const override { lo = lower_, up = upper_; }

  double objective(const ConstVectorRef& x) override { return value(f_, x); }
  double objective_gradient(const ConstVectorRef& x, VectorRef g) override {
    g.noalias() = f_.P * x;
    const double v = 0.5 * x.dot(g) + f_.b.dot(x) + f_.r;
    g += f_.b;
    return v;
  }
  void constraints(const ConstVectorRef& x, VectorRef c) override {
    for (int i = 0; i < num_constraints(); ++i) c[i] = value(ineq_[i], x);
  }
  void constraints_jacobian(const ConstVectorRef& x, VectorRef c, MatrixRef J) override {
    for (int i = 0; i < num_constraints(); ++i) c[i] = value_gradient(ineq_[i], x, J, i);
  }
  void equalities(const ConstVectorRef& x, VectorRef h) override {
    for (int j = 0; j < num_equalities(); ++j) h[j] = value(eq_[j], x);
  }
  void equalities_jacobian(const ConstVectorRef& x, VectorRef h, MatrixRef A) override {
    for (int j = 0; j < num_equalities(); ++j) h[j] = value_gradient(eq_[j], x, A, j);
  }
  bool lagrangian_hessian(const ConstVectorRef&, double sigma, const ConstVectorRef& wc,
                          const ConstVectorRef& wh, MatrixRef H) override {
    H = sigma * f_.P;
    for (int i = 0; i < num_constraints(); ++i) H += wc[i] * ineq_[i].P;
    for (int j = 0; j < num_equalities(); ++j) H += wh[j] * eq_[j].P;
    return true;
  }

 private:
  double value(const QuadraticForm& q, const ConstVectorRef& x) {
    scratch_.noalias() = q.P * x;
    return 0.5 * x.dot(scratch_) + q.b.dot(x) + q.r;
  }
  double value_gradient(const QuadraticForm& q, const ConstVectorRef& x, MatrixRef J, int row) {
    scratch_.noalias() = q.P * x;
    const double v = 0.5 * x.dot(scratch_) + q.b.dot(x) + q.r;
    J.row(row) = (scratch_ + q.b).transpose();
    return v;
  }

  int n_;
  QuadraticForm f_;
  std::vector<QuadraticForm> ineq_, eq_;
  Vector lower_, upper_, scratch_;
};

/// A problem with its published start point and optimum.
struct KnownProblem {
  std::string name;
  std::shared_ptr<Problem> problem;
  Vector x0;
  Vector x_star;  // empty when only f* is known
  double f_star = 0.0;
};

inline Vector vec(std::initializer_list<double> v) {
  Vector r(static_cast<int>(v.size()));
  int i = 0;
  for (double d : v) r[i++] = d;
  return r;
}

/// HS 21: min 0.01 x1² + x2² − 100, 10 x1 − x2 − 10 ≥ 0, 2 ≤ x1 ≤ 50, −50 ≤ x2 ≤ 50.
/// Infeasible start (−1, −1); x* = (2, 0), f* = −99.96.
inline KnownProblem hs21() {
  QuadraticForm f = QuadraticForm::zero(2);
  f.P.diagonal() = vec({0.02, 2.0});
  f.r = -100.0;
  auto q = std::make_shared<QcqpProblem>(2, f);
  q->add_inequality(QuadraticForm::linear(vec({10.0, -1.0}), -10.0));
  q->set_bounds(vec({2.0, -50.0}), vec({50.0, 50.0}));
  return {"HS21", q, vec({-1.0, -1.0}), vec({2.0, 0.0}), -99.96};
}

/// HS 35 (Beale): x* = (4/3, 7/9, 4/9), f* = 1/9.
inline KnownProblem hs35() {
  QuadraticForm f = QuadraticForm::zero(3);
  f.P << 4, 2, 2, 2, 4, 0, 2, 0, 2;
  f.b = vec({-8.0, -6.0, -4.0});
  f.r = 9.0;
  auto q = std::make_shared<QcqpProblem>(3, f);
  q->add_inequality(QuadraticForm::linear(vec({-1.0, -1.0, -2.0}), 3.0));
  q->set_bounds(Vector::Zero(3), Vector::Constant(3, kInfinity));
  return {"HS35", q, vec({0.5, 0.5, 0.5}), vec({4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0}), 1.0 / 9.0};
}

/// HS 76: x3 = 0 is active at the optimum with a bound; f* = −4.681818181.
inline KnownProblem hs76() {
  QuadraticForm f = QuadraticForm::zero(4);
  f.P << 2, 0, -1, 0, 0, 1, 0, 0, -1, 0, 2, 1, 0, 0, 1, 1;
  f.b = vec({-1.0, -3.0, 1.0, -1.0});
  auto q = std::make_shared<QcqpProblem>(4, f);
  q->add_inequality(QuadraticForm::linear(vec({-1.0, -2.0, -1.0, -1.0}), 5.0));
  q->add_inequality(QuadraticForm::linear(vec({-3.0, -1.0, -2.0, 1.0}), 4.0));
  q->add_inequality(QuadraticForm::linear(vec({0.0, 1.0, 4.0, 0.0}), -1.5));
  q->set_bounds(Vector::Zero(4), Vector::Constant(4, kInfinity));
  return {"HS76", q, vec({0.5, 0.5, 0.5, 0.5}),
          vec({0.2727272727, 2.0909090909, 0.0, 0.5454545455}), -4.681818181};
}

/// Convex QP (Nocedal & Wright Example 16.4): x* = (1.4, 1.7), f* = 0.8 (one active constraint).
inline KnownProblem convex_qp() {
  QuadraticForm f = QuadraticForm::zero(2);
  f.P.diagonal() = vec({2.0, 2.0});
  f.b = vec({-2.0, -5.0});
  f.r = 1.0 + 6.25;
  auto q = std::make_shared<QcqpProblem>(2, f);
  q->add_inequality(QuadraticForm::linear(vec({1.0, -2.0}), 2.0));
  q->add_inequality(QuadraticForm::linear(vec({-1.0, -2.0}), 6.0));
  q->add_inequality(QuadraticForm::linear(vec({-1.0, 2.0}), 2.0));
  q->set_bounds(Vector::Zero(2), Vector::Constant(2, kInfinity));
  return {"ConvexQP", q, vec({2.0, 0.0}), vec({1.4, 1.7}), 0.8};
}

/// Degenerate: min x1² + x2² with x1 ≥ 0 weakly active (λ* = 0) and the active constraint
/// x1 + x2 ≥ 1 given three times (LICQ fails): x* = (0.5, 0.5), f* = 0.5.
inline KnownProblem degenerate() {
  QuadraticForm f = QuadraticForm::zero(2);
  f.P.diagonal() = vec({2.0, 2.0});
  auto q = std::make_shared<QcqpProblem>(2, f);
  q->add_inequality(QuadraticForm::linear(vec({1.0, 1.0}), -1.0));
  q->add_inequality(QuadraticForm::linear(vec({1.0, 1.0}), -1.0));
  q->add_inequality(QuadraticForm::linear(vec({2.0, 2.0}), -2.0));
  q->add_inequality(QuadraticForm::linear(vec({1.0, -1.0}), 0.0));  // x1 ≥ x2: weakly active
  return {"Degenerate", q, vec({3.0, -1.0}), vec({0.5, 0.5}), 0.5};
}

/// Nonconvex exclusion zone, start inside it (like a start in the no-fly zone):
/// min (x1 − 3)² + x2² s.t. x1² + x2² ≥ 4 ... and the objective pulls to (3, 0.0) outside; add
/// the constraint x2 ≥ 0.5 − x1/6 so the optimum is on the circle: solved reference f* below.
inline KnownProblem exclusion_zone() {
  QuadraticForm f = QuadraticForm::zero(2);
  f.P.diagonal() = vec({2.0, 2.0});
  f.b = vec({-2.0, 0.0});
  f.r = 1.0;  // (x1 − 1)² + x2²: the unconstrained optimum (1, 0) is inside the disc
  auto q = std::make_shared<QcqpProblem>(2, f);
  QuadraticForm disc = QuadraticForm::zero(2);
  disc.P.diagonal() = vec({2.0, 2.0});
  disc.r = -4.0;  // x1² + x2² − 4 ≥ 0
  q->add_inequality(disc);
  // x* = (2, 0), f* = 1 (the nearest point of the circle).
  return {"ExclusionZone", q, vec({0.3, 0.1}), vec({2.0, 0.0}), 1.0};
}

/// QP with a linear equality: min ‖x‖² s.t. x1 + x2 + x3 = 1: x* = (1/3, 1/3, 1/3), f* = 1/3.
inline KnownProblem equality_qp() {
  QuadraticForm f = QuadraticForm::zero(3);
  f.P.diagonal().setConstant(2.0);
  auto q = std::make_shared<QcqpProblem>(3, f);
  q->add_equality(QuadraticForm::linear(vec({1.0, 1.0, 1.0}), -1.0));
  q->add_inequality(QuadraticForm::linear(vec({0.0, 1.0, 0.0}), 1.0));  // inactive
  return {"EqualityQP", q, vec({2.0, -1.0, 0.5}), Vector::Constant(3, 1.0 / 3.0), 1.0 / 3.0};
}

/// Locally infeasible: two disjoint discs, x ∈ D((0,0), 1) ∩ D((3,0), 1) = ∅.
inline std::shared_ptr<QcqpProblem> disjoint_discs() {
  QuadraticForm f = QuadraticForm::zero(2);
  f.P.diagonal() = vec({2.0, 2.0});
  auto q = std::make_shared<QcqpProblem>(2, f);
  QuadraticForm d1 = QuadraticForm::zero(2);
  d1.P.diagonal() = vec({-2.0, -2.0});
  d1.r = 1.0;  // 1 − ‖x‖² ≥ 0
  QuadraticForm d2 = d1;
  d2.b = vec({6.0, 0.0});
  d2.r = 1.0 - 9.0;  // 1 − ‖x − (3,0)‖² = −x1² + 6x1 − 9 − x2² + 1
  q->add_inequality(d1);
  q->add_inequality(d2);
  return q;
}

/// HS 71: min x1 x4 (x1 + x2 + x3) + x3, x1 x2 x3 x4 ≥ 25, Σ x² = 40, 1 ≤ x ≤ 5.
class Hs71 : public Problem {
 public:
  int num_variables() const override { return 4; }
  int num_constraints() const override { return 1; }
  int num_equalities() const override { return 1; }
  void variable_bounds(VectorRef lo, VectorRef up) const override {
    lo.setConstant(1.0);
    up.setConstant(5.0);
  }
  double objective(const ConstVectorRef& x) override {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  double objective_gradient(const ConstVectorRef& x, VectorRef g) override {
    const double s = x[0] + x[1] + x[2];
    g[0] = x[3] * s + x[0] * x[3];
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1.0;
    g[3] = x[0] * s;
    return objective(x);
  }
  void constraints(const ConstVectorRef& x, VectorRef c) override { c[0] = x.prod() - 25.0; }
  void constraints_jacobian(const ConstVectorRef& x, VectorRef c, MatrixRef J) override {
    c[0] = x.prod() - 25.0;
    J(0, 0) = x[1] * x[2] * x[3];
    J(0, 1) = x[0] * x[2] * x[3];
    J(0, 2) = x[0] * x[1] * x[3];
    J(0, 3) = x[0] * x[1] * x[2];
  }
  void equalities(const ConstVectorRef& x, VectorRef h) override { h[0] = x.squaredNorm() - 40.0; }
  void equalities_jacobian(const ConstVectorRef& x, VectorRef h, MatrixRef A) override {
    h[0] = x.squaredNorm() - 40.0;
    A.row(0) = 2.0 * x.transpose();
  }
  bool lagrangian_hessian(const ConstVectorRef& x, double sigma, const ConstVectorRef& wc,
                          const ConstVectorRef& wh, MatrixRef H) override {
    H.setZero();
    // Objective.
    H(0, 0) = sigma * 2.0 * x[3];
    H(0, 1) = H(1, 0) = sigma * x[3];
    H(0, 2) = H(2, 0) = sigma * x[3];
    H(0, 3) = H(3, 0) = sigma * (2.0 * x[0] + x[1] + x[2]);
    H(1, 3) = H(3, 1) = sigma * x[0];
    H(2, 3) = H(3, 2) = sigma * x[0];
    // Product constraint: ∂²/∂xi∂xj = product of the other two.
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (i != j) {
          double prod = 1.0;
          for (int k = 0; k < 4; ++k)
            if (k != i && k != j) prod *= x[k];
          H(i, j) += wc[0] * prod;
        }
    H.diagonal().array() += 2.0 * wh[0];
    return true;
  }
};

inline KnownProblem hs71() {
  return {"HS71", std::make_shared<Hs71>(), vec({1.0, 5.0, 5.0, 1.0}),
          vec({1.0, 4.7429994, 3.8211503, 1.3794082}), 17.0140173};
}

/// HS 100: 7 variables, 4 nonlinear inequalities, f* = 680.6300573.
class Hs100 : public Problem {
 public:
  int num_variables() const override { return 7; }
  int num_constraints() const override { return 4; }
  double objective(const ConstVectorRef& x) override {
    return std::pow(x[0] - 10, 2) + 5 * std::pow(x[1] - 12, 2) + std::pow(x[2], 4) +
           3 * std::pow(x[3] - 11, 2) + 10 * std::pow(x[4], 6) + 7 * x[5] * x[5] +
           std::pow(x[6], 4) - 4 * x[5] * x[6] - 10 * x[5] - 8 * x[6];
  }
  double objective_gradient(const ConstVectorRef& x, VectorRef g) override {
    g[0] = 2 * (x[0] - 10);
    g[1] = 10 * (x[1] - 12);
    g[2] = 4 * std::pow(x[2], 3);
    g[3] = 6 * (x[3] - 11);
    g[4] = 60 * std::pow(x[4], 5);
    g[5] = 14 * x[5] - 4 * x[6] - 10;
    g[6] = 4 * std::pow(x[6], 3) - 4 * x[5] - 8;
    return objective(x);
  }
  void constraints(const ConstVectorRef& x, VectorRef c) override {
    c[0] = 127 - 2 * x[0] * x[0] - 3 * std::pow(x[1], 4) - x[2] - 4 * x[3] * x[3] - 5 * x[4];
    c[1] = 282 - 7 * x[0] - 3 * x[1] - 10 * x[2] * x[2] - x[3] + x[4];
    c[2] = 196 - 23 * x[0] - x[1] * x[1] - 6 * x[5] * x[5] + 8 * x[6];
    c[3] =
        -4 * x[0] * x[0] - x[1] * x[1] + 3 * x[0] * x[1] - 2 * x[2] * x[2] - 5 * x[5] + 11 * x[6];
  }
  void constraints_jacobian(const ConstVectorRef& x, VectorRef c, MatrixRef J) override {
    constraints(x, c);
    J.setZero();
    J(0, 0) = -4 * x[0], J(0, 1) = -12 * std::pow(x[1], 3), J(0, 2) = -1, J(0, 3) = -8 * x[3],
         J(0, 4) = -5;
    J(1, 0) = -7, J(1, 1) = -3, J(1, 2) = -20 * x[2], J(1, 3) = -1, J(1, 4) = 1;
    J(2, 0) = -23, J(2, 1) = -2 * x[1], J(2, 5) = -12 * x[5], J(2, 6) = 8;
    J(3, 0) = -8 * x[0] + 3 * x[1], J(3, 1) = -2 * x[1] + 3 * x[0], J(3, 2) = -4 * x[2],
         J(3, 5) = -5, J(3, 6) = 11;
  }
  bool lagrangian_hessian(const ConstVectorRef& x, double s, const ConstVectorRef& w,
                          const ConstVectorRef&, MatrixRef H) override {
    H.setZero();
    H(0, 0) = 2 * s - 4 * w[0] - 8 * w[3];
    H(1, 1) = 10 * s - 36 * x[1] * x[1] * w[0] - 2 * w[2] - 2 * w[3];
    H(0, 1) = H(1, 0) = 3 * w[3];
    H(2, 2) = 12 * x[2] * x[2] * s - 20 * w[1] - 4 * w[3];
    H(3, 3) = 6 * s - 8 * w[0];
    H(4, 4) = 300 * std::pow(x[4], 4) * s;
    H(5, 5) = 14 * s - 12 * w[2];
    H(6, 6) = 12 * x[6] * x[6] * s;
    H(5, 6) = H(6, 5) = -4 * s;
    return true;
  }
};

inline KnownProblem hs100() {
  return {"HS100", std::make_shared<Hs100>(), vec({1, 2, 0, 4, 0, 1, 1}),
          vec({2.330499, 1.951372, -0.4775414, 4.365726, -0.6244870, 1.038131, 1.594227}),
          680.6300573};
}

inline std::vector<KnownProblem> known_problems() {
  return {hs21(),      hs35(),       hs71(),           hs76(),       hs100(),
          convex_qp(), degenerate(), exclusion_zone(), equality_qp()};
}

/// Random convex QCQP: strictly convex quadratic objective, m convex quadratic constraints
/// r_i − ½ xᵀ P_i x − b_iᵀ x ≥ 0 with P_i ⪰ 0 and r_i > 0 (so x = 0 is strictly feasible: Slater
/// holds and the KKT conditions characterise the unique optimum).
inline std::shared_ptr<QcqpProblem> random_convex_qcqp(std::mt19937_64& rng, int n, int m) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto randn = [&](int r, int c) {
    Matrix a(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) a(i, j) = N(rng);
    return a;
  };
  QuadraticForm f = QuadraticForm::zero(n);
  const Matrix a = randn(n, n);
  f.P = a * a.transpose() / n + 0.1 * Matrix::Identity(n, n);
  f.b = 5.0 * randn(n, 1);
  auto q = std::make_shared<QcqpProblem>(n, f);
  for (int i = 0; i < m; ++i) {
    QuadraticForm c = QuadraticForm::zero(n);
    if (U(rng) < 0.7) {  // quadratic (rank ≤ 3), else linear
      const Matrix l = randn(n, 1 + static_cast<int>(3 * U(rng)));
      c.P = -(l * l.transpose()) / n;
    }
    c.b = -randn(n, 1);
    c.r = 0.5 + 2.0 * U(rng);
    q->add_inequality(c);
  }
  return q;
}

/// A flight-like problem: a planar path of 8 free points (16 variables) between fixed ends
/// (0, 0) and (70, 0); cost: squared second differences plus a pull to a reference line;
/// constraints, all quadratic with constant Hessians: on each of the 9 segments, 11 samples
/// (1 − t) p_k + t p_{k+1} stay ≥ R_j from 3 circular obstacles (297 nonconvex constraints) and
/// each segment length is in [l_min, l_max] (18 constraints): 315 in all.
inline std::shared_ptr<QcqpProblem> flight_like(std::mt19937_64& rng, Vector* x0_out = nullptr) {
  constexpr int kFree = 8, n = 2 * kFree, kSeg = kFree + 1, kSamples = 11;
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Eigen::Vector2d start(0.0, 0.0), end(70.0, 0.0);
  // Selector of point k (0 = start, kFree + 1 = end) as an affine map x ↦ S x + o.
  auto point = [&](int k, Eigen::Matrix<double, 2, n>& S, Eigen::Vector2d& o) {
    S.setZero();
    o.setZero();
    if (k == 0)
      o = start;
    else if (k == kFree + 1)
      o = end;
    else
      S.block<2, 2>(0, 2 * (k - 1)).setIdentity();
  };
  Eigen::Matrix<double, 2, n> S0, S1, S2;
  Eigen::Vector2d o0, o1, o2;
  QuadraticForm f = QuadraticForm::zero(n);
  for (int k = 1; k <= kFree; ++k) {  // Σ ‖p_{k−1} − 2 p_k + p_{k+1}‖²
    point(k - 1, S0, o0), point(k, S1, o1), point(k + 1, S2, o2);
    const Eigen::Matrix<double, 2, n> D = S0 - 2 * S1 + S2;
    const Eigen::Vector2d d = o0 - 2 * o1 + o2;
    f.P += 2.0 * D.transpose() * D;
    f.b += 2.0 * D.transpose() * d;
    f.r += d.squaredNorm();
  }
  for (int k = 1; k <= kFree; ++k) {  // 0.01 ‖p_k − (x_ref, 0)‖²
    const double xr = 70.0 * k / (kFree + 1);
    f.P(2 * (k - 1), 2 * (k - 1)) += 0.02, f.P(2 * k - 1, 2 * k - 1) += 0.02;
    f.b[2 * (k - 1)] -= 0.02 * xr;
    f.r += 0.01 * xr * xr;
  }
  auto q = std::make_shared<QcqpProblem>(n, f);
  // Obstacles near the straight line, so that several constraints are active.
  const Eigen::Vector2d obstacles[3] = {{20.0 + 3 * U(rng), 1.5 * U(rng)},
                                        {38.0 + 3 * U(rng), 1.5 * U(rng)},
                                        {55.0 + 3 * U(rng), 1.5 * U(rng)}};
  const double radius[3] = {4.0 + U(rng), 3.0 + U(rng), 4.5 + U(rng)};
  for (int k = 0; k < kSeg; ++k) {
    point(k, S0, o0), point(k + 1, S1, o1);
    for (int j = 0; j < kSamples; ++j) {
      const double t = static_cast<double>(j) / (kSamples - 1);
      const Eigen::Matrix<double, 2, n> M = (1 - t) * S0 + t * S1;
      const Eigen::Vector2d mo = (1 - t) * o0 + t * o1;
      for (int o = 0; o < 3; ++o) {  // ‖M x + mo − c‖² − R² ≥ 0
        const Eigen::Vector2d d = mo - obstacles[o];
        QuadraticForm c{2.0 * M.transpose() * M, 2.0 * M.transpose() * d,
                        d.squaredNorm() - radius[o] * radius[o]};
        q->add_inequality(c);
      }
    }
    const Eigen::Matrix<double, 2, n> D = S1 - S0;
    const Eigen::Vector2d d = o1 - o0;
    const double lmin = 3.0, lmax = 14.0;
    q->add_inequality(
        {2.0 * D.transpose() * D, 2.0 * D.transpose() * d, d.squaredNorm() - lmin * lmin});
    q->add_inequality(
        {-2.0 * D.transpose() * D, -2.0 * D.transpose() * d, lmax * lmax - d.squaredNorm()});
  }
  if (x0_out != nullptr) {
    // A perturbed straight-line guess that may cut through the obstacles (infeasible start).
    x0_out->resize(n);
    for (int k = 1; k <= kFree; ++k) {
      (*x0_out)[2 * (k - 1)] = 70.0 * k / (kFree + 1) + U(rng);
      (*x0_out)[2 * k - 1] = 3.0 + 2.0 * U(rng);
    }
  }
  return q;
}

}  // namespace vigil::solver::testing
