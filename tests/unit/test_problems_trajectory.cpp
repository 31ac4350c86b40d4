// Flight and monitoring problems (problems/trajectory_problem.hpp): boundary conditions are exact,
// constraint values are the Bernstein coefficients of the exact constraint polynomials on each
// piece, and every derivative matches finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "vigil/bernstein/curve.hpp"
#include "vigil/problems/certificate.hpp"
#include "vigil/problems/dubins.hpp"
#include "vigil/problems/trajectory_problem.hpp"
#include "vigil/solver/dense_interior_point.hpp"

namespace vp = vigil::problems;
namespace vb = vigil::bernstein;

namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kBoundary = 1e-9;    // m, m/s, m/s², rad/s: fixed control points are exact
constexpr double kFiniteDiff = 1e-5;  // relative

vb::Curve2d moving_target(double t0, double tf, Eigen::Vector2d p0, Eigen::Vector2d v) {
  vb::Curve2d::ControlPoints c(2, 2);
  c.col(0) = p0 + v * t0;
  c.col(1) = p0 + v * tf;
  return vb::Curve2d(c, t0, tf);
}

vp::FlightSpec paper_flight(int uav, double alpha) {
  vp::FlightSpec f;
  f.start = vp::UavState::from_heading(0.0, Eigen::Vector2d(0.0, 25.0 * uav), 0.0, 3.0, 0.0);
  f.tf = 30.0 + 10.0 * uav;
  f.target = moving_target(-1.0, 200.0, {25.0, 25.0}, {3.0, 0.0});
  f.entry_angle = alpha;
  return f;
}

void check_derivatives(vp::TrajectoryProblem& p, const vp::Vector& x) {
  const int n = p.num_variables(), m = p.num_constraints();
  vp::Vector grad(n), c(m), cp(m), cm(m);
  vp::Matrix jac(m, n), hess(n, n), jp(m, n), jm(m, n);
  p.objective_gradient(x, grad);
  p.constraints_jacobian(x, c, jac);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  vp::Vector w(m), wh(0);
  for (int i = 0; i < m; ++i) w[i] = u(rng);
  const double sigma = 0.7;
  p.lagrangian_hessian(x, sigma, w, wh, hess);
  const double h = 1e-5;
  vp::Vector gp(n), gm(n);
  for (int k = 0; k < n; ++k) {
    vp::Vector xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const double fd = (p.objective(xp) - p.objective(xm)) / (2 * h);
    EXPECT_NEAR(grad[k], fd, kFiniteDiff * (1 + std::abs(fd))) << "objective, variable " << k;
    p.constraints(xp, cp);
    p.constraints(xm, cm);
    for (int i = 0; i < m; ++i) {
      const double fdc = (cp[i] - cm[i]) / (2 * h);
      ASSERT_NEAR(jac(i, k), fdc, kFiniteDiff * (1 + std::abs(fdc)))
          << "constraint " << i << " variable " << k;
    }
    // Hessian of the Lagrangian σ f + wᵀc from differences of its gradient.
    p.objective_gradient(xp, gp);
    p.objective_gradient(xm, gm);
    p.constraints_jacobian(xp, cp, jp);
    p.constraints_jacobian(xm, cm, jm);
    const vp::Vector fdh = (sigma * (gp - gm) + (jp - jm).transpose() * w) / (2 * h);
    for (int r = 0; r < n; ++r)
      EXPECT_NEAR(hess(r, k), fdh[r], kFiniteDiff * (1 + std::abs(fdh[r])))
          << "hessian " << r << "," << k;
  }
}

}  // namespace

TEST(ProblemsTrajectory, FlightBoundaryConditionsAreExact) {
  for (int uav = 0; uav < 3; ++uav) {
    for (double alpha : {0.0, 1.3, kPi, 4.4}) {
      vp::FlightSpec f = paper_flight(uav, alpha);
      f.start = vp::UavState::from_heading(0.0, Eigen::Vector2d(0.0, 25.0 * uav), 0.4, 3.5, 0.2);
      const vp::TrajectoryProblem p = vp::make_flight_problem(f);
      std::mt19937_64 rng(uav);
      std::normal_distribution<double> g(0.0, 30.0);
      vp::Vector x = p.initial_guess();
      for (int i = 0; i < x.size(); ++i) x[i] += g(rng);  // any x
      const vb::Curve2d tr = p.trajectory(x);
      // Start: position, velocity, acceleration (hence speed, heading, turn rate) of the state.
      EXPECT_LE((tr(0.0) - f.start.position).norm(), kBoundary);
      EXPECT_LE((tr.derivative_at(0.0, 1) - f.start.velocity).norm(), kBoundary);
      EXPECT_LE((tr.derivative_at(0.0, 2) - f.start.acceleration).norm(), 1e-9 * 100);
      // End: on the circle at α, facing the predicted target, at the monitoring speed, turning with
      // the line of sight.
      const Eigen::Vector2d u(std::cos(alpha), std::sin(alpha));
      const Eigen::Vector2d e = f.target(f.tf);
      EXPECT_LE((tr(f.tf) - (e - f.outer_radius * u)).norm(), 1e-9 * 100);
      EXPECT_LE((tr.derivative_at(f.tf, 1) - f.monitoring_speed * u).norm(), kBoundary * 10);
      const Eigen::Vector2d v = tr.derivative_at(f.tf, 1), a = tr.derivative_at(f.tf, 2);
      const double omega = (v.x() * a.y() - v.y() * a.x()) / v.squaredNorm();
      const Eigen::Vector2d edot = f.target.derivative_at(f.tf, 1);
      const double los_rate = (u.x() * edot.y() - u.y() * edot.x()) / f.outer_radius;
      EXPECT_NEAR(omega, los_rate, 1e-9);
    }
  }
}

TEST(ProblemsTrajectory, ConstraintValuesAreTheExactPolynomialCoefficients) {
  vp::FlightSpec f = paper_flight(1, 2.0);
  vp::Broadcast other;
  other.uav = 0;
  vb::Curve2d::ControlPoints oc(2, 4);
  oc << 0, 30, 60, 90, 0, 10, 40, 20;
  other.trajectory = vb::Curve2d(oc, 5.0, 35.0);
  f.others.push_back(other);
  vp::FormulationOptions opt;
  opt.pieces = 3;
  opt.backoff = 0.0;
  const vp::TrajectoryProblem p = vp::make_flight_problem(f, opt);
  vp::Vector x = p.initial_guess();
  x[0] += 3.0;
  const vb::Curve2d tr = p.trajectory(x);
  vp::Vector c(p.num_constraints());
  vp::TrajectoryProblem q = p;
  q.constraints(x, c);
  // Every value is a Bernstein coefficient of the corresponding exact polynomial on its piece.
  int checked = 0;
  for (const auto& b : p.blocks()) {
    std::vector<double> exact;
    auto pieces = [&](double lo, double hi) {
      std::vector<std::pair<double, double>> out;
      for (int i = 0; i < opt.pieces; ++i)
        out.emplace_back(lo + (hi - lo) * i / opt.pieces,
                         i + 1 == opt.pieces ? hi : lo + (hi - lo) * (i + 1) / opt.pieces);
      return out;
    };
    const auto& L = f.limits;
    if (b.kind == vp::ConstraintKind::kSpeedMin || b.kind == vp::ConstraintKind::kSpeedMax ||
        b.kind == vp::ConstraintKind::kTurnRate) {
      for (auto [a, e] : pieces(p.t0(), p.tf())) {
        const auto v = tr.restrict(a, e).derivative();
        const auto s = vb::squared_norm(v);
        const auto cr = vb::cross(v, v.derivative())->elevate_to(s.degree());
        for (int k = 0; k <= s.degree(); ++k) {
          const double sk = s.control_points()(0, k), xk = cr.control_points()(0, k);
          const double vmax2 = L.speed_max * L.speed_max;
          if (b.kind == vp::ConstraintKind::kSpeedMin)
            exact.push_back((sk - L.speed_min * L.speed_min) / vmax2);
          if (b.kind == vp::ConstraintKind::kSpeedMax) exact.push_back((vmax2 - sk) / vmax2);
          if (b.kind == vp::ConstraintKind::kTurnRate) {
            exact.push_back((L.turn_rate_max * sk - xk) / (L.turn_rate_max * vmax2));
            exact.push_back((L.turn_rate_max * sk + xk) / (L.turn_rate_max * vmax2));
          }
        }
      }
    }
    // Each reported value must be one of the exact coefficients of its kind (fixed ones are
    // dropped).
    if (exact.empty()) continue;
    for (int i = b.first; i < b.first + b.count; ++i) {
      double best = 1e300;
      for (double e : exact) best = std::min(best, std::abs(e - c[i]));
      EXPECT_LE(best, 1e-10) << vp::to_string(b.kind) << " row " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(ProblemsTrajectory, FlightDerivativesMatchFiniteDifferences) {
  vp::FlightSpec f = paper_flight(2, 5.0);
  vp::Broadcast other;
  vb::Curve2d::ControlPoints oc(2, 3);
  oc << 0, 20, 40, 50, 30, 10;
  other.trajectory = vb::Curve2d(oc, 0.0, 50.0);
  f.others.push_back(other);
  vp::TrajectoryProblem p = vp::make_flight_problem(f);
  check_derivatives(p, p.initial_guess());
}

TEST(ProblemsTrajectory, MonitoringDerivativesMatchFiniteDifferences) {
  vp::MonitoringSpec m;
  m.start = vp::UavState::from_heading(30.0, Eigen::Vector2d(-40.0, 10.0), 0.2, 3.0, 0.05);
  m.tf = 40.0;
  m.target = moving_target(0.0, 100.0, {25.0, 25.0}, {3.0, 0.0});
  vp::TrajectoryProblem p = vp::make_monitoring_problem(m);
  EXPECT_EQ(p.num_variables(), 2 * (vp::FormulationOptions{}.degree - 2));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 2.0);
  vp::Vector x = p.initial_guess();
  for (int i = 0; i < x.size(); ++i) x[i] += g(rng);
  check_derivatives(p, x);
  bool has_camera = false;
  for (const auto& b : p.blocks()) has_camera = has_camera || b.kind == vp::ConstraintKind::kCamera;
  EXPECT_TRUE(has_camera);
}

TEST(ProblemsTrajectory, InvalidSpecsAreRejectedWithTheField) {
  vp::FlightSpec f = paper_flight(0, 1.0);
  f.limits.speed_min = 12.0;
  try {
    (void)vp::make_flight_problem(f);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed_max"), std::string::npos) << e.what();
  }
  f = paper_flight(0, 1.0);
  f.tf = -1.0;
  EXPECT_THROW((void)vp::make_flight_problem(f), std::invalid_argument);
  f = paper_flight(0, 1.0);
  f.target = moving_target(5.0, 10.0, {0, 0}, {0, 0});  // does not cover [0, 30]
  EXPECT_THROW((void)vp::make_flight_problem(f), std::invalid_argument);
  vp::FormulationOptions o;
  o.degree = 5;  // a flight needs 6
  EXPECT_THROW((void)vp::make_flight_problem(paper_flight(0, 1.0), o), std::invalid_argument);
  vp::MonitoringSpec m;
  m.start =
      vp::UavState::from_heading(30.0, Eigen::Vector2d(-40.0, 10.0), 0.2, 0.0, 0.0);  // speed 0
  m.tf = 40.0;
  m.target = moving_target(0.0, 100.0, {25.0, 25.0}, {0.0, 0.0});
  try {
    (void)vp::make_monitoring_problem(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed"), std::string::npos);
  }
}

TEST(ProblemsTrajectory, StartStatesThatViolateAConstraintAreReported) {
  // Starting inside the no-fly zone: the fixed first coefficient is negative.
  vp::MonitoringSpec m;
  m.start = vp::UavState::from_heading(30.0, Eigen::Vector2d(24.0, 25.0), 0.0, 3.0, 0.0);
  m.tf = 40.0;
  m.target = moving_target(0.0, 100.0, {25.0, 25.0}, {0.0, 0.0});
  const vp::TrajectoryProblem p = vp::make_monitoring_problem(m);
  bool no_fly = false;
  for (const auto& v : p.start_violations())
    no_fly = no_fly || v.kind == vp::ConstraintKind::kNoFly;
  EXPECT_TRUE(no_fly);
}

TEST(ProblemsTrajectory, HullConservatismAtTheStartIsRefinedAway) {
  // 5.5 m from a no-fly circle of 5 m, flying straight away at 6 m/s: safe, but the first
  // piece's fixed hull coefficients of ‖p − E‖² − R_T² are negative; halving the piece removes
  // them, so no start violation is reported.
  vp::MonitoringSpec m;
  m.start = vp::UavState::from_heading(30.0, Eigen::Vector2d(30.5, 25.0), 0.0, 6.0, 0.0);
  m.tf = 40.0;
  m.target = moving_target(0.0, 100.0, {25.0, 25.0}, {-1.0, 0.0});
  m.keep_in_view = false;
  const vp::TrajectoryProblem p = vp::make_monitoring_problem(m);
  EXPECT_TRUE(p.start_violations().empty());
  // Refinement only splits pieces: the no-fly group is there (enabled or screened), and a start
  // that really is inside the zone is still reported
  // (StartStatesThatViolateAConstraintAreReported).
  vp::TrajectoryProblem q = p;
  q.enable_all();
  bool no_fly = false;
  for (const auto& b : q.blocks()) no_fly = no_fly || b.kind == vp::ConstraintKind::kNoFly;
  EXPECT_TRUE(no_fly);
}

TEST(ProblemsTrajectory, EndSpeedViolationIsTheExtrapolatedSpeedLeavingItsBounds) {
  // end_speed_violation against a dense sampling of ‖v‖² + τ v·a over [0, H], and a viable end
  // is a start from which a long next piece has no fixed speed coefficient out of bounds.
  std::mt19937_64 rng(0x5eed0e5d);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  vp::Limits limits;  // 1 to 10 m/s
  const double h = 0.5;
  int viable = 0, slow = 0, fast = 0;
  for (int i = 0; i < 3000; ++i) {
    vp::UavState s;
    s.time = 10.0;
    s.position = {50.0 * u(rng), 50.0 * u(rng)};
    const double speed = 5.5 + 5.0 * u(rng), heading = 3.2 * u(rng);
    s.velocity = speed * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    s.acceleration = {8.0 * u(rng), 8.0 * u(rng)};
    bool below = false, above = false;
    for (int k = 0; k <= 1000; ++k) {
      const double v2 = s.velocity.squaredNorm() + h * k / 1000.0 * s.velocity.dot(s.acceleration);
      below = below || v2 < limits.speed_min * limits.speed_min;
      above = above || v2 > limits.speed_max * limits.speed_max;
    }
    const auto got = vp::end_speed_violation(s, limits, h);
    if (below) {
      EXPECT_EQ(got, vp::ConstraintKind::kSpeedMin) << i;
      ++slow;
    } else if (above) {
      EXPECT_EQ(got, vp::ConstraintKind::kSpeedMax) << i;
      ++fast;
    } else {
      EXPECT_EQ(got, std::nullopt) << i;
      ++viable;
      // Keep clear of the bounds by more than the back-off, which the next piece's start adds.
      const double v2 = s.velocity.squaredNorm(), w2 = v2 + h * s.velocity.dot(s.acceleration);
      if (std::min(v2, w2) < 1.001 || std::max(v2, w2) > 99.9) continue;
      vp::MonitoringSpec next;
      next.start = s;
      next.tf = s.time + 20.0;
      next.target = moving_target(0.0, 100.0, {1e4, 1e4}, {0.0, 0.0});
      next.keep_in_view = false;
      next.limits = limits;
      const vp::TrajectoryProblem p = vp::make_monitoring_problem(next);
      for (const auto& sv : p.start_violations())
        EXPECT_NE(sv.kind, vp::ConstraintKind::kSpeedMin) << i;
      for (const auto& sv : p.start_violations())
        EXPECT_NE(sv.kind, vp::ConstraintKind::kSpeedMax) << i;
    }
  }
  EXPECT_GT(viable, 100);
  EXPECT_GT(slow, 100);
  EXPECT_GT(fast, 100);
}

TEST(ProblemsTrajectory, GradedEndsAddSubIntervalsWhoseCoefficientsStillBoundTheTurnRate) {
  // FormulationOptions::end_grading splits the first and last sub-intervals: more turn-rate
  // rows, each still a lower bound of the scaled ω_max‖ṗ‖² ∓ ṗ × p̈ on its sub-interval, so the
  // smallest one never exceeds the curve's true minimum (dense sampling).
  vp::FormulationOptions graded;
  graded.end_grading = 2;
  EXPECT_FALSE(graded.validate());
  vp::FormulationOptions bad;
  bad.end_grading = 9;
  ASSERT_TRUE(bad.validate());
  EXPECT_NE(bad.validate()->find("end_grading = 9 must lie in [0, 8]"), std::string::npos);
  const vp::FlightSpec f = paper_flight(1, 0.3);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 2.0);
  int rows[2] = {0, 0};
  for (int g = 0; g < 2; ++g) {
    vp::TrajectoryProblem p =
        vp::make_flight_problem(f, g == 0 ? vp::FormulationOptions{} : graded);
    p.enable_all();
    for (int trial = 0; trial < 20; ++trial) {
      vp::Vector x = p.initial_guess();
      for (int k = 0; k < x.size(); ++k) x[k] += n(rng);
      vp::Vector c(p.num_constraints());
      p.constraints(x, c);
      double row_min = std::numeric_limits<double>::infinity();
      int count = 0;
      for (const auto& b : p.blocks())
        if (b.kind == vp::ConstraintKind::kTurnRate) {
          row_min = std::min(row_min, c.segment(b.first, b.count).minCoeff());
          count += b.count;
        }
      rows[g] = count;
      const vb::Curve2d curve = p.trajectory(x);
      const double w = f.limits.turn_rate_max, v2max = f.limits.speed_max * f.limits.speed_max;
      const double b = vp::FormulationOptions{}.backoff;
      double true_min = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 4000; ++k) {
        const double t = curve.t0() + (curve.tf() - curve.t0()) * k / 4000.0;
        const Eigen::Vector2d v = curve.derivative_at(t, 1), a = curve.derivative_at(t, 2);
        const double cross = v.x() * a.y() - v.y() * a.x();
        for (double sign : {1.0, -1.0})
          true_min =
              std::min(true_min, (w * (1 - b) * v.squaredNorm() - sign * cross) / (w * v2max));
      }
      EXPECT_LE(row_min, true_min + 1e-12) << "grading " << (g == 0 ? 0 : 2) << " trial " << trial;
    }
  }
  EXPECT_GT(rows[1], rows[0]);
}

TEST(ProblemsTrajectory, AClearanceIsScreenedPieceByPiece) {
  // Another UAV passes the start guess head-on, 5 m to its side, at t = 4 s (on the first of the
  // clearance's four sub-intervals), at 10 m/s: near the guess there only. Only that
  // sub-interval's separation rows are in the problem; they are exactly rows of the unscreened
  // problem; a path that meets the other UAV later brings a later sub-interval back; and the
  // solved flight keeps D_s from the other UAV for every t (its certificate).
  vp::FlightSpec f = paper_flight(0, 0.3);
  const vp::TrajectoryProblem alone = vp::make_flight_problem(f);
  const vb::Curve2d guess = alone.trajectory(alone.initial_guess());
  const Eigen::Vector2d p4 = guess(4.0), u = guess.derivative_at(4.0, 1).normalized();
  const Eigen::Vector2d n(-u.y(), u.x());
  vb::Curve2d::ControlPoints c(2, 2);
  c.col(0) = p4 + 5.0 * n + 40.0 * u;                 // t = 0
  c.col(1) = p4 + 5.0 * n - 10.0 * (f.tf - 4.0) * u;  // t = tf
  f.others.push_back({4, vb::Curve2d(c, 0.0, f.tf)});
  vp::FormulationOptions all;
  all.screening_margin = std::numeric_limits<double>::infinity();
  vp::TrajectoryProblem screened = vp::make_flight_problem(f);
  vp::TrajectoryProblem full = vp::make_flight_problem(f, all);
  auto separation_rows = [](const vp::TrajectoryProblem& p) {
    std::vector<std::pair<int, int>> rows;  // (first, count)
    for (const auto& b : p.blocks())
      if (b.kind == vp::ConstraintKind::kSeparation) rows.push_back({b.first, b.count});
    return rows;
  };
  int n_screened = 0, n_full = 0;
  for (const auto& [first, count] : separation_rows(screened)) n_screened += count;
  for (const auto& [first, count] : separation_rows(full)) n_full += count;
  EXPECT_GT(n_screened, 0);
  EXPECT_LE(n_screened, n_full / 2) << "screened " << n_screened << " of " << n_full;
  EXPECT_GE(screened.screened_out(), 1);
  // Each screened-in row is a row of the unscreened problem: equal values at a random point.
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g(0.0, 5.0);
  vp::Vector x = screened.initial_guess();
  for (int k = 0; k < x.size(); ++k) x[k] += g(rng);
  vp::Vector cs(screened.num_constraints()), cf(full.num_constraints());
  screened.constraints(x, cs);
  full.constraints(x, cf);
  std::vector<double> full_values;
  for (const auto& [first, count] : separation_rows(full))
    for (int k = 0; k < count; ++k) full_values.push_back(cf[first + k]);
  for (const auto& [first, count] : separation_rows(screened))
    for (int k = 0; k < count; ++k)
      EXPECT_NE(std::find(full_values.begin(), full_values.end(), cs[first + k]), full_values.end())
          << "row " << first + k;
  // A path that sits on the other UAV's position at 60-80 % of the flight violates a deferred
  // sub-interval: it is built and enabled.
  Eigen::VectorXd times(20);
  Eigen::Matrix2Xd points(2, 20);
  for (int i = 0; i < 20; ++i) {
    times[i] = f.tf * (0.6 + 0.2 * i / 19.0);
    points.col(i) = f.others[0].trajectory(times[i]);
  }
  vp::TrajectoryProblem later = vp::make_flight_problem(f);
  const vp::Vector through = later.decision_fitting(times, points);
  EXPECT_GE(later.enable_violated(through), 1);
  int n_later = 0;
  for (const auto& [first, count] : separation_rows(later)) n_later += count;
  EXPECT_GT(n_later, n_screened);
  // Solved (solve() re-enables whatever the solution violates) and certified.
  vigil::solver::DenseInteriorPoint solver;
  vigil::solver::Result r;
  vp::solve(solver, screened, screened.initial_guess(), nullptr, r);
  ASSERT_TRUE(r.converged()) << r.brief_report();
  vp::CertificateSpec cspec;
  cspec.limits = f.limits;
  cspec.target = f.target;
  cspec.no_fly_radius = f.no_fly_radius;
  cspec.others = f.others;
  const vp::Certificate cert = vp::certify(screened.trajectory(r.x), cspec);
  EXPECT_TRUE(cert.holds) << cert.failures();
}

TEST(ProblemsTrajectory, ScreenedGroupsAreEnabledWhenTheSolutionNeedsThem) {
  // Another UAV 200 m away at the start guess: screened out. A decision vector whose path runs
  // through it violates the group, and enable_violated() brings it back.
  vp::FlightSpec f = paper_flight(0, 0.3);
  vb::Curve2d::ControlPoints c(2, 2);
  c.col(0) = Eigen::Vector2d(-200.0, -195.0);  // hovering (a slow, tiny circle would do too)
  c.col(1) = Eigen::Vector2d(-200.0, -195.0);
  f.others.push_back({7, vb::Curve2d(c, 0.0, f.tf)});
  vp::TrajectoryProblem p = vp::make_flight_problem(f);
  EXPECT_GE(p.screened_out(), 1);
  const int m0 = p.num_constraints();
  for (const auto& b : p.blocks()) EXPECT_NE(b.kind, vp::ConstraintKind::kSeparation);
  EXPECT_EQ(p.enable_violated(p.initial_guess()), 0);  // the guess satisfies every group
  // A decision vector whose path sits on the other UAV for the middle of the flight.
  Eigen::VectorXd times(40);
  Eigen::Matrix2Xd points(2, 40);
  for (int i = 0; i < 40; ++i) {
    times[i] = f.tf * (0.2 + 0.6 * i / 39.0);
    points.col(i) = Eigen::Vector2d(-200.0, -195.0);
  }
  const vp::Vector x = p.decision_fitting(times, points);
  EXPECT_GE(p.enable_violated(x), 1);
  EXPECT_GT(p.num_constraints(), m0);
  bool separation = false;
  for (const auto& b : p.blocks())
    separation = separation || b.kind == vp::ConstraintKind::kSeparation;
  EXPECT_TRUE(separation);
  // The transposed Jacobian is the transpose of the Jacobian, whatever the layout.
  vp::Vector v1(p.num_constraints()), v2(p.num_constraints());
  vp::Matrix j(p.num_constraints(), p.num_variables()), jt(p.num_variables(), p.num_constraints());
  p.constraints_jacobian(x, v1, j);
  p.constraints_jacobian_t(x, v2, jt);
  EXPECT_EQ((v1 - v2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LE((j.transpose() - jt).cwiseAbs().maxCoeff(), 1e-12 * (1 + j.cwiseAbs().maxCoeff()));
  // Flights offer two time-warped alternatives with the same fixed ends.
  ASSERT_EQ(p.alternative_guesses().size(), 2u);
  for (const auto& a : p.alternative_guesses()) {
    const vb::Curve2d t = p.trajectory(a), t0 = p.trajectory(p.initial_guess());
    EXPECT_LT((t(f.tf) - t0(f.tf)).norm(), kBoundary * 100);
    EXPECT_GT((t(0.5 * f.tf) - t0(0.5 * f.tf)).norm(), 1.0);  // a different timing
  }
}

TEST(Dubins, ShortestPathsReachTheGoalPose) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-100.0, 100.0), h(-kPi, kPi), r(1.0, 20.0);
  std::array<int, 6> used{};
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d p0(u(rng), u(rng)), p1(u(rng), u(rng));
    const double a0 = h(rng), a1 = h(rng), rad = r(rng);
    const auto path = vp::shortest_dubins(p0, a0, p1, a1, rad);
    ASSERT_TRUE(path.has_value());
    const Eigen::Vector3d end = path->at(path->length());
    EXPECT_LE((end.head<2>() - p1).norm(), 1e-5 * std::max(1.0, (p1 - p0).norm()));
    EXPECT_NEAR(std::remainder(end.z() - a1, 2 * kPi), 0.0, 1e-6);
    EXPECT_GE(path->length(), (p1 - p0).norm() - 1e-9);
    // Continuity along the path: no jump between close arc lengths.
    for (int s = 1; s <= 50; ++s) {
      const double s0 = path->length() * (s - 1) / 50, s1 = path->length() * s / 50;
      EXPECT_LE((path->at(s1).head<2>() - path->at(s0).head<2>()).norm(), s1 - s0 + 1e-9);
    }
    const int word = path->kinds[1] == 0 ? (path->kinds[0] > 0 ? (path->kinds[2] > 0 ? 0 : 2)
                                                               : (path->kinds[2] < 0 ? 1 : 3))
                                         : (path->kinds[0] < 0 ? 4 : 5);
    ++used[word];
  }
  // A straight line is its own shortest path.
  const auto line =
      vp::shortest_dubins({0, 0}, 0.3, {10 * std::cos(0.3), 10 * std::sin(0.3)}, 0.3, 2.0);
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR(line->length(), 10.0, 1e-9);
  for (int w = 0; w < 4; ++w) EXPECT_GT(used[w], 0) << "word " << w << " never chosen";
  EXPECT_FALSE(vp::shortest_dubins({0, 0}, std::nan(""), {1, 1}, 0.0, 1.0).has_value());
}
