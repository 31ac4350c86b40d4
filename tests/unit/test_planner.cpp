// The planner (planner/planner.hpp) on the paper's scenarios: every flight and monitoring piece of
// the first hand-off cycle is a certified success, planned sequentially from what the fleet has
// broadcast; and the fallback chain never returns an uncertified plan as flyable.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vigil/planner/planner.hpp"
#include "vigil/solver/nlopt_slsqp.hpp"

namespace vp = vigil::problems;
namespace vb = vigil::bernstein;
namespace vl = vigil::planner;

namespace {

constexpr double kPi = 3.141592653589793;

/// E[p_T] for a target moving with constant velocity from `p` at t = 0 (the paper's scenarios as
/// seen by a planner that knows the target's speed and heading).
vb::Curve2d target_line(const Eigen::Vector2d& p, double speed, double heading) {
  vb::Curve2d::ControlPoints c(2, 2);
  c.col(0) = p;
  c.col(1) = p + 200.0 * speed * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  return vb::Curve2d(c, 0.0, 200.0);
}

vp::UavState end_state(const vb::Curve2d& p) {
  return vp::UavState::on(p, p.tf());
}

/// A flight from `at` (t = 0, heading 0, 3 m/s, straight) to the circle around `target` at tf.
vp::FlightSpec flight_from(const Eigen::Vector2d& at, double tf, const vb::Curve2d& target,
                           double entry_angle) {
  vp::FlightSpec f;
  f.start = vp::UavState::from_heading(0.0, at, 0.0, 3.0, 0.0);
  f.tf = tf;
  f.target = target;
  f.entry_angle = entry_angle;
  return f;
}

/// One hand-off cycle of the paper's Section 4 with three UAVs; returns the plans in order.
std::vector<vl::PlanResult> first_cycle(const vb::Curve2d& target, std::uint64_t seed,
                                        vl::Planner& planner) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2 * kPi);
  std::vector<vp::Broadcast> board;
  std::vector<vl::PlanResult> plans;
  std::vector<vb::Curve2d> flights;
  for (int i = 0; i < 3; ++i) {
    vp::FlightSpec f;
    f.start = vp::UavState::from_heading(0.0, Eigen::Vector2d(0.0, 25.0 * i), 0.0, 3.0, 0.0);
    f.tf = 30.0 + 10.0 * i;
    f.target = target;
    f.entry_angle = angle(rng);
    f.others = board;
    plans.push_back(planner.plan_flight(f));
    board.push_back({i, plans.back().trajectory});
    flights.push_back(plans.back().trajectory);
  }
  for (int i = 0; i < 3; ++i) {
    vp::MonitoringSpec m;
    m.start = end_state(flights[i]);
    m.tf = m.start.time + 10.0;
    m.target = target;
    m.camera_half_angle = 0.1745;
    for (const auto& b : board)
      if (b.uav != i) m.others.push_back(b);
    plans.push_back(planner.plan_monitoring(m));
    board.push_back({i, plans.back().trajectory});
  }
  return plans;
}

void expect_certified_cycle(const std::vector<vl::PlanResult>& plans) {
  ASSERT_EQ(plans.size(), 6u);
  for (size_t k = 0; k < plans.size(); ++k) {
    const auto& p = plans[k];
    EXPECT_EQ(p.status, vl::PlanStatus::kSuccess) << "plan " << k << ": " << p.message;
    EXPECT_TRUE(p.certificate.holds) << "plan " << k << ": " << p.certificate.failures();
    EXPECT_FALSE(p.solves.empty());
  }
  // Hand-overs are C²: each monitoring piece starts in the state its flight ended in.
  for (int i = 0; i < 3; ++i) {
    const auto& f = plans[i].trajectory;
    const auto& m = plans[3 + i].trajectory;
    EXPECT_DOUBLE_EQ(f.tf(), m.t0());
    EXPECT_LE((f(f.tf()) - m(m.t0())).norm(), 1e-9);
    EXPECT_LE((f.derivative_at(f.tf(), 1) - m.derivative_at(m.t0(), 1)).norm(), 1e-8);
    EXPECT_LE((f.derivative_at(f.tf(), 2) - m.derivative_at(m.t0(), 2)).norm(), 1e-7);
  }
}

}  // namespace

TEST(Planner, PaperScenario1FirstCycleIsCertified) {
  vl::Planner planner;
  for (std::uint64_t seed : {1u, 2u, 3u})
    expect_certified_cycle(first_cycle(target_line({25, 25}, 0.0, 0.0), seed, planner));
}

TEST(Planner, PaperScenario2FirstCycleIsCertified) {
  vl::Planner planner;
  for (std::uint64_t seed : {4u, 5u, 6u})
    expect_certified_cycle(first_cycle(target_line({25, 25}, 3.0, 0.0), seed, planner));
}

TEST(Planner, PaperScenario3FirstCycleIsCertified) {
  vl::Planner planner;
  for (std::uint64_t seed : {7u, 8u, 9u})
    expect_certified_cycle(first_cycle(target_line({25, 25}, 3.0, kPi / 4), seed, planner));
}

TEST(Planner, ImpossibleFlightEndsInACertifiedFallbackOrNothingFlyable) {
  // 5 s to reach a circle 100+ m away at ≤ 10 m/s: no flight exists; the fallback is a safe piece.
  vl::Planner planner;
  const vp::FlightSpec f = flight_from({0.0, 0.0}, 5.0, target_line({200, 0}, 0.0, 0.0), kPi);
  const auto r = planner.plan_flight(f);
  EXPECT_NE(r.status, vl::PlanStatus::kSuccess);
  if (r.flyable()) {
    EXPECT_TRUE(r.certificate.holds) << r.certificate.failures();
  }
  EXPECT_EQ(r.status, vl::PlanStatus::kFallbackSafe) << r.message;
  EXPECT_GE(r.solves.size(), 2u);
  // What blocked the flight is reported: the constraints its best candidate did not certify.
  EXPECT_FALSE(r.start_violated);
  EXPECT_FALSE(r.blocked_by.empty()) << r.message;
  EXPECT_NE(r.message.find("not certified: "), std::string::npos) << r.message;
  // A previous certified plan is preferred to the safe piece.
  const auto keep = planner.plan_flight(f, std::nullopt, r.trajectory);
  EXPECT_EQ(keep.status, vl::PlanStatus::kFallbackPrevious) << keep.message;
  EXPECT_TRUE(keep.certificate.holds);
}

TEST(Planner, TheBackupBackEndRunsOnceAfterEveryAttemptOfTheMainOne) {
  // Every solver run of the requested piece fails (fault injection): the main back end runs from
  // each of its max_attempts starts, then the backup back end (when built) once from the first
  // start, then the fallback chain's safe piece.
  for (const bool flight : {true, false}) {
    vl::Planner planner;
    planner.inject_failure(vigil::solver::Status::kNumericalFailure);
    const vb::Curve2d target = target_line({25, 25}, 3.0, 0.0);
    vl::PlanResult r;
    if (flight) {
      r = planner.plan_flight(flight_from({0.0, 25.0}, 40.0, target, 2.0));
    } else {
      vp::MonitoringSpec m;
      m.start = vp::UavState::from_heading(0.0, Eigen::Vector2d(-50.0, 25.0), 0.0, 3.0, 0.0);
      m.tf = 10.0;
      m.target = target;
      r = planner.plan_monitoring(m);
    }
    SCOPED_TRACE(flight ? "flight" : "monitoring");
    EXPECT_NE(r.status, vl::PlanStatus::kSuccess) << r.message;
    std::vector<vl::SolveRecord> requested;
    for (const auto& s : r.solves)
      if (!s.fallback) requested.push_back(s);
    const bool backup = vigil::solver::NloptSlsqp::available();
    ASSERT_EQ(static_cast<int>(requested.size()),
              planner.options().max_attempts + (backup ? 1 : 0));
    for (int k = 0; k < planner.options().max_attempts; ++k) {
      EXPECT_EQ(requested[k].backend, vl::Backend::kDenseInteriorPoint) << k;
      EXPECT_EQ(requested[k].attempt, k);
      EXPECT_FALSE(requested[k].certified);
    }
    if (backup) {
      EXPECT_EQ(requested.back().backend, vl::Backend::kNloptSlsqp);
      EXPECT_EQ(requested.back().attempt, 0);
    }
    // The fallbacks come after all of them.
    ASSERT_FALSE(r.solves.empty());
    EXPECT_TRUE(r.solves.back().fallback);
  }
}

TEST(Planner, AStartInsideTheNoFlyZoneIsReportedAsTheBlockingConstraint) {
  vl::Planner planner;
  vp::FlightSpec f = flight_from({197.0, 0.0}, 60.0, target_line({200, 0}, 0.0, 0.0), kPi);
  const auto r = planner.plan_flight(f);
  EXPECT_NE(r.status, vl::PlanStatus::kSuccess);
  EXPECT_TRUE(r.start_violated);
  ASSERT_EQ(r.blocked_by.size(), 1u) << r.message;
  EXPECT_EQ(r.blocked_by.front(), vp::ConstraintKind::kNoFly);
  EXPECT_EQ(r.message.rfind("start state violates no_fly", 0), 0u) << r.message;
  // A successful plan reports nothing.
  const auto ok =
      planner.plan_flight(flight_from({0.0, 0.0}, 60.0, target_line({200, 0}, 0.0, 0.0), kPi));
  EXPECT_EQ(ok.status, vl::PlanStatus::kSuccess) << ok.message;
  EXPECT_TRUE(ok.blocked_by.empty());
  EXPECT_FALSE(ok.start_violated);
}

TEST(Planner, InvalidInputIsReportedNotThrown) {
  vl::Planner planner;
  vp::FlightSpec f;
  f.start = vp::UavState::from_heading(0.0, Eigen::Vector2d(0.0, 0.0), 0.0, 3.0, 0.0);
  f.tf = 30.0;
  f.target = target_line({25, 25}, 0.0, 0.0);
  f.limits.turn_rate_max = -1.0;
  const auto r = planner.plan_flight(f);
  EXPECT_EQ(r.status, vl::PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("turn_rate_max"), std::string::npos) << r.message;
  EXPECT_FALSE(r.flyable());
}

TEST(Planner, ReplanningFromTheFlownPlanIsWarmStarted) {
  // Replanning the same flight from its own plan starts at (nearly) the optimum: the first solve
  // needs fewer iterations than the cold one and the result is again a certified success.
  vl::Planner planner;
  const vp::FlightSpec f = flight_from({0.0, 25.0}, 40.0, target_line({25, 25}, 3.0, 0.0), 2.0);
  const auto cold = planner.plan_flight(f);
  ASSERT_EQ(cold.status, vl::PlanStatus::kSuccess) << cold.message;
  const auto warm = planner.plan_flight(f, cold.trajectory);
  ASSERT_EQ(warm.status, vl::PlanStatus::kSuccess) << warm.message;
  ASSERT_FALSE(warm.solves.empty());
  EXPECT_LT(warm.solves.front().iterations, cold.solves.front().iterations);
  EXPECT_TRUE(warm.certificate.holds);
}
