// Whole missions (mission::run_mission): the paper's three scenarios and harder ones. For each:
// every flown piece re-certified by the audit, coverage 1.0, continuity at every hand-over, no
// separation, speed, turn-rate or no-fly violation, and (independently of the certificates) a
// dense sampling of the flown trajectories that finds no violation either.
#include <gtest/gtest.h>

#include <cmath>

#include "support/mission_sampling.hpp"
#include "vigil/mission/mission.hpp"

namespace vm = vigil::mission;
namespace vt = vigil::target;

namespace {

/// Runs `s` and checks everything the mission promises.
vm::MissionResult run_and_check(const vm::Scenario& s, double min_view_fraction) {
  const vm::MissionResult r = vm::run_mission(s);
  const vt::TargetMotion motion(s.target, s.duration, s.seed);
  const vm::Audit a = vm::audit(r, motion);
  EXPECT_TRUE(a.holds) << s.name << ":\n" << a.failures;
  EXPECT_TRUE(a.tiles) << s.name;
  EXPECT_TRUE(r.metrics.all_certified) << s.name;
  EXPECT_EQ(r.metrics.violations, 0) << s.name;
  EXPECT_GE(r.metrics.coverage, 1.0 - 1e-12) << s.name;
  EXPECT_GE(r.metrics.view_fraction, min_view_fraction) << s.name;
  EXPECT_LE(a.max_position_jump, 1e-6) << s.name;
  EXPECT_LE(a.max_velocity_jump, 1e-6) << s.name;
  EXPECT_LE(a.max_acceleration_jump, 1e-5) << s.name;
  // Certified extremes within the limits...
  EXPECT_GE(a.min_speed, s.limits.speed_min) << s.name;
  EXPECT_LE(a.max_speed, s.limits.speed_max) << s.name;
  EXPECT_LE(a.max_turn_rate, s.limits.turn_rate_max) << s.name;
  EXPECT_GE(a.min_separation, s.limits.separation_min) << s.name;
  // ...and consistent with dense sampling: a certified lower bound is below every sample.
  const vigil::testing::Sampled d = vigil::testing::sample(r, motion);
  EXPECT_LE(a.min_speed, d.min_speed + 1e-9) << s.name;
  EXPECT_GE(a.max_speed, d.max_speed - 1e-9) << s.name;
  EXPECT_GE(a.max_turn_rate, d.max_turn_rate - 1e-9) << s.name;
  EXPECT_LE(a.min_separation, d.min_separation + 1e-9) << s.name;
  EXPECT_LE(a.min_target_distance, d.min_true_distance + 1e-9) << s.name;
  EXPECT_GE(d.min_speed, s.limits.speed_min * (1 - 1e-9)) << s.name;
  EXPECT_LE(d.max_speed, s.limits.speed_max * (1 + 1e-9)) << s.name;
  EXPECT_LE(d.max_turn_rate, s.limits.turn_rate_max * (1 + 1e-9)) << s.name;
  EXPECT_GE(d.min_separation, s.limits.separation_min) << s.name;
  // A replan continues the piece it replaces from the replanning time, with the same end time and
  // purpose (Sect. 3.1).
  for (const auto& u : r.uavs)
    for (size_t k = 1; k < u.size(); ++k) {
      if (!u[k].replan) continue;
      EXPECT_EQ(u[k - 1].flown_to, u[k].t0) << s.name;
      EXPECT_EQ(u[k - 1].tf, u[k].tf) << s.name;
      EXPECT_EQ(u[k - 1].intended, u[k].intended) << s.name;
      EXPECT_EQ(u[k - 1].slot, u[k].slot) << s.name;
    }
  // Every UAV planned and flew each of its windows in [t_1, T].
  const vm::Schedule schedule(static_cast<int>(s.uavs.size()), s.monitoring.first_start,
                              s.monitoring.window, s.duration);
  for (int k = 0; k < schedule.slots(); ++k) {
    const auto& pieces = r.uavs[schedule.owner(k)];
    const bool flown = std::any_of(pieces.begin(), pieces.end(), [&](const vm::Piece& p) {
      return p.kind == vm::PieceKind::kMonitoring && p.slot == k;
    });
    EXPECT_TRUE(flown) << s.name << ": slot " << k;
  }
  return r;
}

}  // namespace

TEST(MissionScenarios, PaperScenario1StaticTarget) {
  const auto r = run_and_check(vm::paper_scenario(1), 0.99);
  EXPECT_EQ(r.metrics.replans, 0);  // a static target never moves its prediction
  EXPECT_GE(r.metrics.min_target_distance, 5.0);
}

TEST(MissionScenarios, PaperScenario2MovingTargetTriggersReplanning) {
  const auto r = run_and_check(vm::paper_scenario(2), 0.99);
  // The paper replans the flights at t = 2 s, when its measurement first shows the motion; here the
  // measurement taken at t = 1 s already does (the command applies at t = 1 s), so every UAV's
  // flight is replanned then, with its hand-off time unchanged.
  EXPECT_GE(r.metrics.replans, 3);
  for (const auto& u : r.uavs) {
    ASSERT_GE(u.size(), 2u);
    EXPECT_TRUE(u[1].replan);
    EXPECT_EQ(u[1].t0, 1.0);
    EXPECT_EQ(u[1].tf, u[0].tf);
    EXPECT_EQ(u[0].flown_to, 1.0);
  }
  EXPECT_GE(r.metrics.min_target_distance, 5.0);
}

TEST(MissionScenarios, PaperScenario3TurningTarget) {
  const auto r = run_and_check(vm::paper_scenario(3), 0.99);
  EXPECT_GE(r.metrics.replans, 1);
  EXPECT_GE(r.metrics.min_target_distance, 5.0);
}

TEST(MissionScenarios, TheSameSeedGivesTheSameMissionAndAnotherSeedAnother) {
  vm::Scenario s = vm::paper_scenario(2);
  const auto a = vm::run_mission(s), b = vm::run_mission(s);
  ASSERT_EQ(a.uavs.size(), b.uavs.size());
  for (size_t i = 0; i < a.uavs.size(); ++i) {
    ASSERT_EQ(a.uavs[i].size(), b.uavs[i].size());
    for (size_t k = 0; k < a.uavs[i].size(); ++k) {
      EXPECT_EQ(a.uavs[i][k].entry_angle, b.uavs[i][k].entry_angle);
      EXPECT_TRUE(a.uavs[i][k].trajectory.control_points() ==
                  b.uavs[i][k].trajectory.control_points());
    }
  }
  s.seed = 2;
  const auto c = vm::run_mission(s);
  EXPECT_NE(a.uavs[0][0].entry_angle, c.uavs[0][0].entry_angle);
}

TEST(MissionScenarios, FourUavsAndTwoUavs) {
  vm::Scenario s = vm::paper_scenario(2);
  s.name = "four";
  s.uavs.push_back({Eigen::Vector2d(0.0, 75.0), 0.0, 3.0, 0.0});
  run_and_check(s, 0.99);
  s = vm::paper_scenario(1);
  s.name = "two";
  s.uavs.resize(2);
  s.monitoring.window = 15.0;  // 15 s to get back out to the circle
  run_and_check(s, 0.99);
}

TEST(MissionScenarios, TargetThatTurnsStopsAndGoesOn) {
  vm::Scenario s = vm::paper_scenario(2);
  s.name = "turn-stop-go";
  vt::Command turn;
  turn.time = 35.0;
  turn.turn_rate = 0.08;
  vt::Command stop;
  stop.time = 62.0;
  stop.speed = 0.0;
  stop.turn_rate = 0.0;
  vt::Command go;
  go.time = 81.0;
  go.speed = 2.0;
  go.heading = -1.5;
  s.target.commands.insert(s.target.commands.end(), {turn, stop, go});
  const auto r = run_and_check(s, 0.97);
  // The stop at 62 s and the new heading at 81 s fall inside monitoring windows: those monitoring
  // pieces are replanned too, not only the flights.
  int monitoring_replans = 0;
  for (const auto& u : r.uavs)
    for (const auto& p : u)
      monitoring_replans += p.replan && p.intended == vm::PieceKind::kMonitoring;
  EXPECT_GE(monitoring_replans, 2);
}

TEST(MissionScenarios, TargetFasterThanTheMonitoringSpeed) {
  vm::Scenario s = vm::paper_scenario(2);
  s.name = "fast-target";
  s.target.commands[0].speed = 5.0;  // the UAVs monitor at 3 m/s nominally
  run_and_check(s, 0.97);
}

TEST(MissionScenarios, NoisyDelayedMeasurementsWithAGaussianPrediction) {
  vm::Scenario s = vm::paper_scenario(3);
  s.name = "noisy";
  s.measurement.position_noise = 0.5;
  s.measurement.heading_noise = 0.02;
  s.measurement.speed_noise = 0.1;
  s.measurement.latency = 0.3;
  s.prediction.speed = {vt::Spread::Kind::kGaussian, 0.3};
  s.prediction.heading = {vt::Spread::Kind::kGaussian, 0.05};
  run_and_check(s, 0.95);
}

TEST(MissionScenarios, RandomManoeuvres) {
  for (std::uint64_t seed : {11u, 12u}) {
    vm::Scenario s = vm::paper_scenario(2);
    s.name = "random-" + std::to_string(seed);
    s.seed = seed;
    s.target.random.enabled = true;
    s.target.random.start = 2.0;
    s.target.random.mean_interval = 15.0;
    s.target.random.speed_max = 3.0;
    s.target.random.turn_rate_max = 0.1;
    s.target.random.stop_probability = 0.2;
    run_and_check(s, 0.95);
  }
}
