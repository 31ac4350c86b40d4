// Injected faults (Scenario::faults, target jumps): solver failures and timeouts, lost and late
// measurements, a UAV that does not hear another, a target that jumps. What is flown must stay
// certified (the audit re-certifies every flown part; dense sampling agrees), nothing may be NaN,
// and the mission must recover once the fault is over.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/mission_sampling.hpp"
#include "vigil/mission/mission.hpp"

namespace vm = vigil::mission;
namespace vt = vigil::target;
using Kind = vm::Fault::Kind;

namespace {

/// Whether every number of the flown mission is finite.
bool finite(const vm::MissionResult& r) {
  for (const auto& u : r.uavs)
    for (const vm::Piece& p : u)
      if (!p.trajectory.control_points().allFinite() || !std::isfinite(p.flown_from) ||
          !std::isfinite(p.flown_to))
        return false;
  const auto& m = r.metrics;
  return std::isfinite(m.coverage) && std::isfinite(m.view_fraction) &&
         std::isfinite(m.min_separation) && std::isfinite(m.min_target_distance) &&
         std::isfinite(m.max_turn_rate);
}

/// Runs the mission and checks what must hold whatever the fault: every flown part certified by
/// the audit, the certified extremes within the limits and below/above every dense sample.
vm::MissionResult run_safely(const vm::Scenario& s) {
  const vm::MissionResult r = vm::run_mission(s);
  const vt::TargetMotion motion(s.target, s.duration, s.seed);
  const vm::Audit a = vm::audit(r, motion);
  EXPECT_TRUE(finite(r)) << s.name;
  EXPECT_TRUE(a.holds) << s.name << ":\n" << a.failures;
  EXPECT_TRUE(a.tiles) << s.name;
  EXPECT_TRUE(r.metrics.all_certified) << s.name;
  const vigil::testing::Sampled d = vigil::testing::sample(r, motion);
  EXPECT_GE(d.min_speed, s.limits.speed_min * (1 - 1e-9)) << s.name;
  EXPECT_LE(d.max_speed, s.limits.speed_max * (1 + 1e-9)) << s.name;
  EXPECT_LE(d.max_turn_rate, s.limits.turn_rate_max * (1 + 1e-9)) << s.name;
  EXPECT_GE(d.min_separation, s.limits.separation_min) << s.name;
  EXPECT_LE(a.min_separation, d.min_separation + 1e-9) << s.name;
  return r;
}

/// Whether slot k was monitored: a monitoring piece (not a fallback) of its owner served it.
bool monitored(const vm::MissionResult& r, int k) {
  const auto& s = r.scenario;
  const vm::Schedule schedule(static_cast<int>(s.uavs.size()), s.monitoring.first_start,
                              s.monitoring.window, s.duration);
  const auto& pieces = r.uavs[schedule.owner(k)];
  return std::any_of(pieces.begin(), pieces.end(), [k](const vm::Piece& p) {
    return p.kind == vm::PieceKind::kMonitoring && p.slot == k && p.flown_to > p.flown_from;
  });
}

/// Fraction of [a, b] (sampled every 10 ms) with the true target inside the camera cone of the
/// UAV flying a monitoring piece.
double view_fraction(const vm::MissionResult& r, double a, double b) {
  const vt::TargetMotion motion(r.scenario.target, r.scenario.duration, r.scenario.seed);
  int n = 0, seen = 0;
  for (double t = a; t < b; t += 0.01, ++n) {
    const Eigen::Vector2d target = motion.at(t).position;
    for (const auto& u : r.uavs)
      for (const vm::Piece& p : u) {
        if (p.kind != vm::PieceKind::kMonitoring || !(t >= p.flown_from && t < p.flown_to))
          continue;
        const Eigen::Vector2d d = target - p.trajectory(t), v = p.trajectory.derivative_at(t);
        const double angle = std::atan2(std::abs(v.x() * d.y() - v.y() * d.x()), v.dot(d));
        if (angle <= r.scenario.camera_half_angle) {
          ++seen;
          goto next;
        }
      }
  next:;
  }
  return n > 0 ? static_cast<double>(seen) / n : 0.0;
}

}  // namespace

TEST(Faults, SolverFailureOfAMonitoringPlanFliesACertifiedFallbackAndTheMissionRecovers) {
  vm::Scenario s = vm::paper_scenario(2);
  s.name = "solver failure";
  s.faults.push_back(vm::Fault{
      .kind = Kind::kSolverFailure, .from = 40.0, .to = 40.5, .uav = 1});  // UAV 1's window 40–50 s
  const vm::MissionResult r = run_safely(s);
  // The piece UAV 1 planned at 40 s is the safe piece of the fallback chain, certified.
  const auto& u1 = r.uavs[1];
  const auto at40 = std::find_if(u1.begin(), u1.end(), [](const vm::Piece& p) {
    return p.planned_at == 40.0 && p.intended == vm::PieceKind::kMonitoring;
  });
  ASSERT_NE(at40, u1.end());
  EXPECT_EQ(at40->kind, vm::PieceKind::kFallback);
  EXPECT_EQ(at40->status, vigil::planner::PlanStatus::kFallbackSafe);
  EXPECT_TRUE(at40->certificate.holds);
  int failed = 0, fallback_certified = 0;
  for (const vm::SolveEntry& e : r.solves) {
    if (e.uav != 1 || e.time != 40.0) continue;
    if (e.fallback) {
      fallback_certified += e.certified;
    } else {
      ++failed;
      EXPECT_EQ(e.status, vigil::solver::Status::kNumericalFailure);
      EXPECT_FALSE(e.certified);
    }
  }
  EXPECT_EQ(failed, s.planner.max_attempts);
  EXPECT_GE(fallback_certified, 1);
  // Exactly that window is lost; every later one is monitored again.
  EXPECT_NEAR(r.metrics.coverage, 1.0 - 10.0 / 90.0, 1e-9);
  EXPECT_FALSE(monitored(r, 1));
  for (int k = 2; k < 9; ++k) EXPECT_TRUE(monitored(r, k)) << "slot " << k;
  EXPECT_GE(view_fraction(r, 50.0, 120.0), 0.99);
}

TEST(Faults, SolverTimeoutOfTheFirstFlightIsSurvivedAndLaterWindowsAreMonitored) {
  vm::Scenario s = vm::paper_scenario(1);  // static target: no replanning rescues the flight
  s.name = "solver timeout";
  s.faults.push_back(vm::Fault{.kind = Kind::kSolverTimeout, .from = 0.0, .to = 0.0, .uav = 2});
  const vm::MissionResult r = run_safely(s);
  ASSERT_FALSE(r.uavs[2].empty());
  EXPECT_EQ(r.uavs[2].front().kind, vm::PieceKind::kFallback);
  for (const vm::SolveEntry& e : r.solves) {
    if (e.uav == 2 && e.time == 0.0 && !e.fallback) {
      EXPECT_EQ(e.status, vigil::solver::Status::kTimeLimit);
    }
  }
  // UAV 2's first window (slot 2, 50–60 s) may be lost; its next ones are not.
  EXPECT_TRUE(monitored(r, 5));
  EXPECT_TRUE(monitored(r, 8));
  for (int k : {0, 1, 3, 4, 6, 7}) EXPECT_TRUE(monitored(r, k)) << "slot " << k;
}

TEST(Faults, LostAndLateMeasurementsDelayTheReplanButNothingUnsafeIsFlown) {
  vm::Scenario s = vm::paper_scenario(2);
  s.name = "lost and late measurements";
  vt::Command turn;  // the target turns north while nobody can see it
  turn.time = 62.0;
  turn.heading = 1.5707963267948966;
  s.target.commands.push_back(turn);
  s.faults.push_back(vm::Fault{.kind = Kind::kMeasurementLoss, .from = 60.0, .to = 75.0});
  s.faults.push_back(
      vm::Fault{.kind = Kind::kMeasurementDelay, .from = 80.0, .to = 90.0, .delay = 3.0});
  const vm::MissionResult r = run_safely(s);
  for (const vt::Measurement& m : r.measurements) {
    EXPECT_FALSE(m.state.time >= 60.0 && m.state.time <= 75.0) << m.state.time;
    const double late = m.state.time >= 80.0 && m.state.time <= 90.0 ? 3.0 : 0.0;
    EXPECT_DOUBLE_EQ(m.available, m.state.time + s.measurement.latency + late) << m.state.time;
  }
  // The first measurement after the loss shows the turn and triggers replanning at once.
  int after = 0;
  for (const auto& u : r.uavs)
    for (const vm::Piece& p : u) after += p.replan && p.planned_at > 75.0 && p.planned_at <= 76.5;
  EXPECT_GE(after, 1);
  // UAV 2's flight to slot 5 (80–90 s) learns of the turn at 76 s, with 4 s left to reach the
  // circle around a target 40 m from where it was predicted: it flies its safe piece instead.
  // Recovered: the windows after that see the target again.
  for (int k = 6; k < 9; ++k) EXPECT_TRUE(monitored(r, k)) << "slot " << k;
  EXPECT_GE(view_fraction(r, 90.0, 120.0), 0.99);
}

TEST(Faults, ATargetThatJumpsIsFollowedAfterTheNextMeasurement) {
  vm::Scenario s = vm::paper_scenario(2);
  s.name = "target jump";
  vt::Command jump;
  jump.time = 65.0;
  jump.jump = Eigen::Vector2d(15.0, 10.0);
  s.target.commands.push_back(jump);
  const vm::MissionResult r = run_safely(s);
  const vt::TargetMotion motion(s.target, s.duration, s.seed);
  const Eigen::Vector2d step = motion.at(65.0).position - motion.at(65.0 - 1e-9).position;
  EXPECT_NEAR(step.x(), 15.0, 1e-6);
  EXPECT_NEAR(step.y(), 10.0, 1e-6);
  int after = 0;
  for (const auto& u : r.uavs)
    for (const vm::Piece& p : u) after += p.replan && p.planned_at >= 65.0 && p.planned_at <= 66.5;
  EXPECT_GE(after, 1);
  for (int k = 5; k < 9; ++k) EXPECT_TRUE(monitored(r, k)) << "slot " << k;
  EXPECT_GE(view_fraction(r, 75.0, 120.0), 0.99);
}

TEST(Faults, UavsThatDoNotHearOthersStaySafeInThePaperScenarios) {
  for (int n = 1; n <= 3; ++n)
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      vm::Scenario s = vm::paper_scenario(n);
      s.seed = seed;
      s.name = "broadcast loss, scenario " + std::to_string(n) + " seed " + std::to_string(seed);
      s.faults.push_back(
          vm::Fault{.kind = Kind::kBroadcastLoss, .from = 0.0, .to = 120.0, .uav = 0, .sender = 1});
      s.faults.push_back(
          vm::Fault{.kind = Kind::kBroadcastLoss, .from = 0.0, .to = 120.0, .uav = 0, .sender = 2});
      s.faults.push_back(
          vm::Fault{.kind = Kind::kBroadcastLoss, .from = 20.0, .to = 90.0, .uav = 1, .sender = 2});
      const vm::MissionResult r = run_safely(s);
      EXPECT_GE(r.metrics.coverage, 1.0 - 1e-12) << s.name;
      EXPECT_EQ(r.metrics.unresolved_conflicts, 0) << s.name;
    }
}

TEST(Faults, ConflictsFromMissedBroadcastsAreResolvedByTheUavThatHeardOrReported) {
  // A wide separation (15 m) makes the plans of a UAV that misses the others' broadcasts conflict
  // with what they actually fly; the UAV that hears the conflicting piece must replan around it.
  int conflicts = 0, resolved_missions = 0;
  for (int n = 2; n <= 3; ++n)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      vm::Scenario s = vm::paper_scenario(n);
      s.seed = seed;
      s.name = "conflicts, scenario " + std::to_string(n) + " seed " + std::to_string(seed);
      s.limits.separation_min = 15.0;
      s.uavs[1].position.y() = 40.0;
      s.uavs[2].position.y() = 80.0;
      s.faults.push_back(
          vm::Fault{.kind = Kind::kBroadcastLoss, .from = 0.0, .to = 120.0, .uav = 0, .sender = 1});
      s.faults.push_back(
          vm::Fault{.kind = Kind::kBroadcastLoss, .from = 0.0, .to = 120.0, .uav = 0, .sender = 2});
      s.faults.push_back(
          vm::Fault{.kind = Kind::kBroadcastLoss, .from = 0.0, .to = 120.0, .uav = 1, .sender = 2});
      const vm::MissionResult r = vm::run_mission(s);
      const vt::TargetMotion motion(s.target, s.duration, s.seed);
      const vm::Audit a = vm::audit(r, motion);
      EXPECT_TRUE(finite(r)) << s.name;
      conflicts += r.metrics.conflicts;
      if (r.metrics.conflicts > 0 && a.holds) ++resolved_missions;
      // Never a silent failure: whatever the audit finds traces back to a plan that was known
      // not to certify when it was made (an unresolved conflict, or a piece flown as
      // kNoSafePlan because its start already broke a clearance), and a piece that certified
      // when planned can only fail on separation from such a piece.
      int uncertified = r.metrics.unresolved_conflicts;
      for (const auto& u : r.uavs)
        for (const vm::Piece& p : u)
          uncertified +=
              p.status == vigil::planner::PlanStatus::kNoSafePlan && p.flown_to > p.flown_from;
      if (!a.holds) {
        EXPECT_GT(uncertified, 0) << s.name << ":\n" << a.failures;
      }
      for (const vm::PieceAudit& pa : a.pieces) {
        const vm::Piece& p = r.uavs[pa.uav][pa.index];
        if (p.status == vigil::planner::PlanStatus::kNoSafePlan) continue;
        for (const auto& c : pa.certificate.checks) {
          if (c.verdict == vigil::bernstein::Verdict::kSatisfied) continue;
          EXPECT_EQ(c.kind, vigil::problems::ConstraintKind::kSeparation) << s.name;
        }
      }
    }
  EXPECT_GE(conflicts, 4);
  EXPECT_GE(resolved_missions, 1);
}
