// The mission layer's parts (mission/mission.hpp, mission/scenario.hpp): the schedule tiles time
// without gaps, the fleet board is exact after replacements, and scenario validation names the
// key, the value and the allowed range.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vigil/mission/mission.hpp"

namespace vm = vigil::mission;
namespace vb = vigil::bernstein;

namespace {

vb::Curve2d line(double t0, double tf, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  vb::Curve2d::ControlPoints c(2, 2);
  c.col(0) = a;
  c.col(1) = b;
  return vb::Curve2d(c, t0, tf);
}

void expect_message(const vm::Scenario& s, const std::string& key, const std::string& value) {
  const auto why = s.validate();
  ASSERT_TRUE(why.has_value()) << "expected an error naming " << key;
  EXPECT_NE(why->find(key), std::string::npos) << *why;
  EXPECT_NE(why->find(value), std::string::npos) << *why;
}

}  // namespace

TEST(MissionSchedule, WindowsTileTimeWithoutGapsAndCycleThroughTheFleet) {
  for (int m : {2, 3, 5}) {
    const vm::Schedule s(m, 30.0, 10.0, 200.0);
    EXPECT_EQ(s.slots(), 17);
    for (int k = 0; k + 1 < s.slots(); ++k) {
      EXPECT_EQ(s.slot_end(k), s.slot_start(k + 1));  // no gap, no overlap
      EXPECT_EQ(s.owner(k), k % m);
    }
    EXPECT_EQ(s.slot_start(0), 30.0);
    EXPECT_GE(s.slot_end(s.slots() - 1), 200.0);
    EXPECT_LT(s.slot_start(s.slots() - 1), 200.0);
    for (int uav = 0; uav < m; ++uav) {
      // UAV i's windows start at t_1 + (i + j m) T_Δ (the paper's I^[i]).
      int k = s.next_slot(uav, 0);
      EXPECT_EQ(k, uav);
      for (int j = 0; j < 4; ++j) {
        EXPECT_EQ(s.owner(k), uav);
        EXPECT_DOUBLE_EQ(s.slot_start(k), 30.0 + (uav + j * m) * 10.0);
        const int next = s.next_slot(uav, k + 1);
        EXPECT_EQ(next - k, m);
        k = next;
      }
    }
  }
}

TEST(MissionFleetBoard, APublishedPieceReplacesTheOldOneFromItsStartOn) {
  vm::FleetBoard board(3);
  board.publish(0, line(0.0, 30.0, {0, 0}, {30, 0}));
  board.publish(1, line(0.0, 40.0, {0, 10}, {40, 10}));
  // UAV 0 replans at t = 12: the old piece is cut at 12, the new one covers [12, 30].
  board.publish(0, line(12.0, 30.0, {12, 0}, {12, 50}));
  const auto seen = board.others(2, 0.0, 50.0);
  ASSERT_EQ(seen.size(), 3u);
  double covered0 = 0.0;
  for (const auto& b : seen) {
    EXPECT_GE(b.trajectory.t0(), 0.0);
    EXPECT_LE(b.trajectory.tf(), 50.0);
    if (b.uav == 0) covered0 += b.trajectory.duration();
  }
  EXPECT_DOUBLE_EQ(covered0, 30.0);  // [0, 12] old + [12, 30] new, no overlap
  // At t = 20 UAV 0 is on the new piece, not the old one.
  for (const auto& b : board.others(2, 20.0, 21.0)) {
    if (b.uav == 0) {
      EXPECT_NEAR(b.trajectory(20.0).y(), 50.0 * 8.0 / 18.0, 1e-12);
    }
  }
  // A UAV never sees itself, and the pieces are restricted to the asked interval.
  for (const auto& b : board.others(1, 5.0, 8.0)) {
    EXPECT_NE(b.uav, 1);
    EXPECT_DOUBLE_EQ(b.trajectory.t0(), 5.0);
    EXPECT_DOUBLE_EQ(b.trajectory.tf(), 8.0);
  }
}

TEST(MissionFleetBoard, ThePredictedContinuationIsTheTaylorPolynomialOfTheLastPiecesEnd) {
  // UAV 0's last piece: a cubic ending at t = 10 with a nonzero velocity and acceleration.
  vb::Curve2d::ControlPoints c(2, 4);
  c << 0, 4, 9, 10, 0, 1, 5, 12;
  const vb::Curve2d last(c, 4.0, 10.0);
  vm::FleetBoard board(2);
  board.publish(0, last);
  const Eigen::Vector2d p = last(10.0), v = last.derivative()(10.0),
                        a = last.derivative().derivative()(10.0);
  // Without a continuation nothing is seen after t = 10.
  EXPECT_TRUE(board.others(1, 10.0, 20.0).empty());
  // With H = 1.5 s: one extra piece on [10, 11.5], p + v τ + a τ²/2 exactly, continuous in
  // position, velocity and acceleration with the broadcast piece.
  const auto seen = board.others(1, 8.0, 20.0, 1.5);
  ASSERT_EQ(seen.size(), 2u);
  const vb::Curve2d& q = seen[1].trajectory;
  EXPECT_EQ(seen[1].uav, 0);
  EXPECT_DOUBLE_EQ(q.t0(), 10.0);
  EXPECT_DOUBLE_EQ(q.tf(), 11.5);
  for (double tau = 0.0; tau <= 1.5; tau += 0.25) {
    const Eigen::Vector2d want = p + v * tau + 0.5 * a * tau * tau;
    EXPECT_NEAR((q(10.0 + tau) - want).norm(), 0.0, 1e-11) << tau;
  }
  EXPECT_NEAR((q.derivative()(10.0) - v).norm(), 0.0, 1e-11);
  EXPECT_NEAR((q.derivative().derivative()(10.0) - a).norm(), 0.0, 1e-10);
  // Restricted to the asked interval; none when the interval ends before the piece does, or
  // starts after the continuation.
  const auto part = board.others(1, 10.5, 11.0, 1.5);
  ASSERT_EQ(part.size(), 1u);
  EXPECT_DOUBLE_EQ(part[0].trajectory.t0(), 10.5);
  EXPECT_DOUBLE_EQ(part[0].trajectory.tf(), 11.0);
  EXPECT_NEAR((part[0].trajectory(10.75) - q(10.75)).norm(), 0.0, 1e-11);
  EXPECT_EQ(board.others(1, 5.0, 9.0, 1.5).size(), 1u);
  EXPECT_TRUE(board.others(1, 12.0, 20.0, 1.5).empty());
  // Only the last piece is continued: a replan that cuts it moves the continuation with it.
  board.publish(0, line(6.0, 8.0, last(6.0), {0, 30}));
  const auto cut = board.others(1, 0.0, 20.0, 1.0);
  ASSERT_EQ(cut.size(), 3u);
  EXPECT_DOUBLE_EQ(cut[2].trajectory.t0(), 8.0);
  EXPECT_DOUBLE_EQ(cut[2].trajectory.tf(), 9.0);
  EXPECT_NEAR((cut[2].trajectory(8.0) - Eigen::Vector2d(0, 30)).norm(), 0.0, 1e-12);
}

TEST(MissionScenario, ThePaperScenariosAreValid) {
  for (int n : {1, 2, 3}) {
    const vm::Scenario s = vm::paper_scenario(n);
    EXPECT_FALSE(s.validate().has_value()) << *s.validate();
    EXPECT_EQ(s.uavs.size(), 3u);
  }
}

TEST(MissionScenario, ValidationNamesTheKeyTheValueAndTheRange) {
  vm::Scenario s = vm::paper_scenario(2);
  s.limits.speed_min = 12.0;
  expect_message(s, "uav.limits.speed_max", "10");
  s = vm::paper_scenario(2);
  s.monitoring.no_fly_radius = -1.0;
  expect_message(s, "monitoring.no_fly_radius", "-1");
  s = vm::paper_scenario(2);
  s.monitoring.window = std::nan("");
  expect_message(s, "monitoring.window", "nan");
  s = vm::paper_scenario(2);
  s.uavs.resize(1);
  expect_message(s, "uav.initial", "1");
  s = vm::paper_scenario(2);
  s.uavs[1].speed = 20.0;
  expect_message(s, "uav.initial[1].speed", "20");
  s = vm::paper_scenario(2);
  s.uavs[2].position = s.uavs[1].position;
  expect_message(s, "uav.initial[2].position", "0");
  s = vm::paper_scenario(2);
  s.camera_half_angle = 2.0;
  expect_message(s, "uav.camera.half_angle", "2");
  s = vm::paper_scenario(2);
  s.planner.formulation.degree = 2;  // the scenario file's planner.degree
  expect_message(s, "planner.degree", "2");
  s = vm::paper_scenario(2);
  s.target.commands[0].time = -1.0;  // the scenario file's key is t
  expect_message(s, "target.commands[0].t", "-1");
  s = vm::paper_scenario(2);
  s.monitoring.continuation_horizon = -0.5;
  expect_message(s, "monitoring.continuation_horizon", "-0.5");
  s.monitoring.continuation_horizon = std::numeric_limits<double>::infinity();
  expect_message(s, "monitoring.continuation_horizon", "inf");
}

TEST(MissionScenario, AnUnreachableScheduleIsRejectedWithTheReason) {
  vm::Scenario s = vm::paper_scenario(1);
  s.uavs[2].position = {-2000.0, 0.0};  // 2 km away, 50 s to its first window at 10 m/s
  auto why = vm::check_schedule(s);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("uav.initial[2]"), std::string::npos) << *why;
  EXPECT_NE(why->find("unreachable"), std::string::npos) << *why;
  EXPECT_EQ(s.validate(), why);

  s = vm::paper_scenario(2);
  s.target.commands[0].speed = 11.0;  // faster than v_max
  why = vm::check_schedule(s);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("speed_max"), std::string::npos) << *why;

  s = vm::paper_scenario(1);
  s.uavs.resize(2);
  s.monitoring.window = 5.0;  // 5 s between windows cannot bring a UAV back out 70 m
  why = vm::check_schedule(s);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("monitoring.window"), std::string::npos) << *why;
}
