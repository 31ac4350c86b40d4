// Numerical edge cases of whole missions: a clear error naming the key for what cannot be flown,
// a certified (or at least flyable and reported) result for what can, never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "vigil/mission/mission.hpp"

namespace vm = vigil::mission;
namespace vt = vigil::target;

namespace {

/// validate()'s message, or "" when the scenario is valid.
std::string why(const vm::Scenario& s) {
  const auto w = s.validate();
  return w ? *w : std::string();
}

void expect_rejected(const vm::Scenario& s, std::initializer_list<const char*> parts) {
  const std::string w = why(s);
  ASSERT_FALSE(w.empty()) << "accepted";
  for (const char* p : parts)
    EXPECT_NE(w.find(p), std::string::npos) << "'" << p << "' not in: " << w;
  EXPECT_THROW(vm::run_mission(s), std::invalid_argument);
}

bool finite(const vm::MissionResult& r) {
  for (const auto& u : r.uavs)
    for (const vm::Piece& p : u)
      if (!p.trajectory.control_points().allFinite()) return false;
  const auto& m = r.metrics;
  for (double v : {m.coverage, m.view_fraction, m.los_error_mean, m.los_error_max, m.min_speed,
                   m.max_speed, m.max_turn_rate, m.min_separation, m.min_target_distance})
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

TEST(EdgeCases, WhatCannotBeFlownIsAClearErrorNamingTheKey) {
  {
    vm::Scenario s = vm::paper_scenario(2);
    s.target.initial.position = s.uavs[0].position;  // the target on top of a UAV
    expect_rejected(s, {"uav.initial[0].position", "0 m from the target", "no_fly_radius"});
  }
  {
    vm::Scenario s = vm::paper_scenario(2);
    s.uavs[1].position = Eigen::Vector2d(0.0, 0.5);  // closer than D_s = 1 m
    expect_rejected(s, {"uav.initial[1].position", "0.5 m", "separation_min"});
  }
  {
    vm::Scenario s = vm::paper_scenario(2);
    s.monitoring.window = 0.0;
    expect_rejected(s, {"monitoring.window = 0", "> 0"});
  }
  {
    vm::Scenario s = vm::paper_scenario(2);  // speed 0 at the start needs speed_min = 0
    s.limits.speed_min = 0.0;
    s.uavs[0].speed = 0.0;
    expect_rejected(s, {"uav.limits.speed_min = 0", "> 0"});
  }
  {
    vm::Scenario s = vm::paper_scenario(2);
    s.monitoring.outer_radius = 5.01;  // the circle on the no-fly zone
    expect_rejected(s, {"monitoring.outer_radius = 5.01", "end clearance"});
  }
  {
    vm::Scenario s = vm::paper_scenario(2);
    s.limits.turn_rate_max = 0.05;  // a 60 m turn radius cannot turn away after a window
    expect_rejected(s, {"monitoring.outer_radius = 75", "turn_rate_max"});
  }
  {
    vm::Scenario s = vm::paper_scenario(2);
    s.limits.speed_max = 3.2;  // barely faster than the target and the monitoring speed
    expect_rejected(s, {"unreachable schedule", "monitoring.window"});
  }
  {
    vm::Scenario s = vm::paper_scenario(2);
    s.uavs[2].position = Eigen::Vector2d(1e6, 0.0);  // cannot reach its first window
    expect_rejected(s, {"unreachable schedule", "uav.initial[2]"});
  }
}

TEST(EdgeCases, HugeCoordinatesGiveTheSameMissionAsTheOrigin) {
  const vm::Scenario base = vm::paper_scenario(3);
  const vm::MissionResult r0 = vm::run_mission(base);
  for (const double offset : {1e6, 1e8}) {
    vm::Scenario s = base;
    const Eigen::Vector2d shift(offset, -offset);
    for (auto& u : s.uavs) u.position += shift;
    s.target.initial.position += shift;
    const vm::MissionResult r = vm::run_mission(s);
    ASSERT_TRUE(finite(r)) << offset;
    const vt::TargetMotion motion(s.target, s.duration, s.seed);
    const vm::Audit a = vm::audit(r, motion);
    EXPECT_TRUE(a.holds) << offset << ":\n" << a.failures;
    EXPECT_EQ(r.metrics.coverage, 1.0) << offset;
    // The geometry is translation invariant, but the missions are not the same to the
    // millimetre: rounding at 1e8 m (about 1e-8 m) changes the solver's iterates, a solve stops
    // anywhere within its tolerances, and the first flight of UAV 1 already ends 1 m from the
    // origin's (22 against 30 iterations); the later pieces start from there. So the nearest
    // pass of two UAVs (1.01 m at the origin) is not compared, only kept above D_s, which the
    // audit certifies; the metrics below did not move.
    EXPECT_GE(r.metrics.min_separation, s.limits.separation_min) << offset;
    EXPECT_NEAR(r.metrics.min_target_distance, r0.metrics.min_target_distance, 1e-3) << offset;
    EXPECT_NEAR(r.metrics.max_turn_rate, r0.metrics.max_turn_rate, 1e-4) << offset;
    EXPECT_NEAR(r.metrics.view_fraction, r0.metrics.view_fraction, 1e-3) << offset;
  }
}

TEST(EdgeCases, ANarrowCameraAndAShortMissionStayCertified) {
  vm::Scenario narrow = vm::paper_scenario(2);
  narrow.camera_half_angle = 1e-4;
  vm::Scenario brief = vm::paper_scenario(2);
  brief.duration = brief.monitoring.first_start + 1e-3;
  brief.metrics_sample_period = 1e-4;
  for (const vm::Scenario& s : {narrow, brief}) {
    const vm::MissionResult r = vm::run_mission(s);
    ASSERT_TRUE(finite(r));
    const vt::TargetMotion motion(s.target, s.duration, s.seed);
    const vm::Audit a = vm::audit(r, motion);
    EXPECT_TRUE(a.holds) << a.failures;
    EXPECT_TRUE(a.tiles);
    EXPECT_EQ(r.metrics.coverage, 1.0);
  }
}

TEST(EdgeCases, AnUnavoidableNoFlyEntryIsFlownWithinTheLimitsAndReported) {
  // UAV 0 starts 7 m from the target heading straight at it at 3 m/s: with a 5 m turn radius it
  // cannot keep R_T = 5 m. Nothing can be certified; the piece flown keeps the UAV's own speed
  // and turn-rate limits, is reported as no_safe_plan, and the mission goes on. (From 8 m the
  // planner finds a certified way round at its first replan, 1 s in, before the entry.)
  vm::Scenario s = vm::paper_scenario(2);
  s.target.initial.position = s.uavs[0].position + Eigen::Vector2d(7.0, 0.0);
  ASSERT_TRUE(why(s).empty()) << why(s);
  const vm::MissionResult r = vm::run_mission(s);
  ASSERT_TRUE(finite(r));
  const vm::Piece& first = r.uavs[0].front();
  EXPECT_EQ(first.status, vigil::planner::PlanStatus::kNoSafePlan);
  EXPECT_FALSE(first.certificate.holds);
  for (const auto& c : first.certificate.checks) {
    const bool dynamics = c.kind == vigil::problems::ConstraintKind::kSpeedMin ||
                          c.kind == vigil::problems::ConstraintKind::kSpeedMax ||
                          c.kind == vigil::problems::ConstraintKind::kTurnRate;
    if (dynamics) {
      EXPECT_EQ(c.verdict, vigil::bernstein::Verdict::kSatisfied)
          << vigil::problems::to_string(c.kind);
    }
  }
  EXPECT_FALSE(r.metrics.all_certified);
  EXPECT_GT(r.metrics.fallbacks, 0);
  // Once past the target, UAV 0 is back to certified plans, and every window is monitored.
  EXPECT_TRUE(std::any_of(r.uavs[0].begin() + 1, r.uavs[0].end(), [](const vm::Piece& p) {
    return p.status == vigil::planner::PlanStatus::kSuccess && p.flown_to > p.flown_from;
  }));
  EXPECT_EQ(r.metrics.coverage, 1.0);
}
