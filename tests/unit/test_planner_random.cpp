// The randomised planner test of issue 3: 2000 seeded problems (1000 flights, 1000 monitoring
// pieces; random start states, entry angles, target motions, 0–5 crossing UAVs; one flight in five
// with an arbitrary, often infeasible, duration). Every result reported as a success must pass an
// independent dense re-check (and its boundary conditions), every other result must be a
// certified, densely re-checked fallback, and the scheduled problems must succeed at the rate the
// issue asks for.
#include <gtest/gtest.h>

#include <cmath>

#include "support/dense_check.hpp"
#include "support/planning_cases.hpp"
#include "vigil/planner/planner.hpp"

namespace vp = vigil::problems;
namespace vt = vigil::testing;
using vigil::planner::PlanResult;
using vigil::planner::PlanStatus;

namespace {

constexpr int kFlights = 1000;
constexpr int kMonitoring = 1000;

/// Start continuity (C²) with the spec's start state.
void expect_starts_at(const vp::Curve2d& p, const vp::UavState& s, const std::string& what) {
  const double scale = 1.0 + s.position.norm();
  EXPECT_LT((p(s.time) - s.position).norm(), 1e-9 * scale) << what;
  EXPECT_LT((p.derivative_at(s.time, 1) - s.velocity).norm(), 1e-9 * scale) << what;
  EXPECT_LT((p.derivative_at(s.time, 2) - s.acceleration).norm(), 1e-8 * scale) << what;
}

/// The end of a monitoring piece leaves the next piece a feasible start: the speed extrapolated
/// with the end acceleration stays within the limits for FormulationOptions::end_speed_horizon
/// (sampled), and a piece planned from the end state has no fixed coefficient that breaks a speed
/// or turn-rate bound.
void expect_viable_end(const vp::Curve2d& p, const vp::Limits& limits, const std::string& what) {
  const double h = vp::FormulationOptions{}.end_speed_horizon;
  const Eigen::Vector2d v = p.derivative_at(p.tf(), 1), a = p.derivative_at(p.tf(), 2);
  for (int k = 0; k <= 100; ++k) {
    const double speed = (v + a * (h * k / 100.0)).norm();
    EXPECT_GE(speed, limits.speed_min * (1.0 - 1e-9)) << what << " tau " << h * k / 100.0;
    EXPECT_LE(speed, limits.speed_max * (1.0 + 1e-9)) << what << " tau " << h * k / 100.0;
  }
  vp::MonitoringSpec next;
  next.start = vp::UavState::on(p, p.tf());
  next.tf = p.tf() + 20.0;
  vp::Curve2d::ControlPoints far(2, 1);
  far.col(0) = p(p.tf()) + Eigen::Vector2d(1e4, 0.0);  // no clearance or camera in the way
  next.target = vp::Curve2d(far, next.start.time, next.tf);
  next.keep_in_view = false;
  next.limits = limits;
  const vp::TrajectoryProblem problem = vp::make_monitoring_problem(next);
  for (const auto& sv : problem.start_violations())
    ADD_FAILURE() << what << ": the next piece's start violates " << vp::to_string(sv.kind);
}

struct Tally {
  int success = 0, previous = 0, safe = 0, unsafe = 0;
};

void check(const PlanResult& r, const vp::Curve2d& target, const std::vector<vp::Broadcast>& others,
           const vp::Limits& limits, double no_fly_radius, std::optional<double> camera,
           const vp::UavState& start, const std::string& what, Tally& tally) {
  if (!r.flyable()) {
    ++tally.unsafe;
    ADD_FAILURE() << what << ": no safe plan: " << r.message;
    return;
  }
  EXPECT_TRUE(r.certificate.holds) << what << ": " << r.certificate.failures();
  expect_starts_at(r.trajectory, start, what);
  const vt::DenseCheck d = vt::dense_check(r.trajectory, target, others);
  // The safe fallback need not keep the target in view.
  const auto v =
      d.violation(limits, no_fly_radius, r.status == PlanStatus::kSuccess ? camera : std::nullopt);
  EXPECT_FALSE(v.has_value()) << what << " (" << vigil::planner::to_string(r.status)
                              << "): certified, but dense sampling finds " << *v;
  tally.success += r.status == PlanStatus::kSuccess;
  tally.previous += r.status == PlanStatus::kFallbackPrevious;
  tally.safe += r.status == PlanStatus::kFallbackSafe;
}

}  // namespace

TEST(PlannerRandom, SuccessesAreSafeAndEverythingElseFallsBackSafely) {
  std::mt19937_64 rng(0x3a11d0c5);
  vigil::planner::Planner planner;
  Tally scheduled, arbitrary, monitoring;
  int scheduled_count = 0;
  for (int i = 0; i < kFlights; ++i) {
    const bool arb = i % 5 == 4;
    const vp::FlightSpec f =
        vt::random_flight(rng, arb ? vt::Timing::kArbitrary : vt::Timing::kScheduled);
    scheduled_count += !arb;
    const PlanResult r = planner.plan_flight(f);
    const std::string what = "flight " + std::to_string(i);
    check(r, f.target, f.others, f.limits, f.no_fly_radius, std::nullopt, f.start, what,
          arb ? arbitrary : scheduled);
    if (r.status == PlanStatus::kSuccess) {
      // Hard end conditions: on the circle at the entry angle, facing the target at v_m.
      const Eigen::Vector2d u(std::cos(r.entry_angle), std::sin(r.entry_angle));
      const Eigen::Vector2d end = f.target(f.tf) - f.outer_radius * u;
      EXPECT_LT((r.trajectory(f.tf) - end).norm(), 1e-8 * (1 + end.norm())) << what;
      EXPECT_LT((r.trajectory.derivative_at(f.tf, 1) - f.monitoring_speed * u).norm(), 1e-8)
          << what;
      // ...without tangential acceleration, so the monitoring piece can start within the speed
      // limits (the turn at the line-of-sight rate is the acceleration's normal part).
      const Eigen::Vector2d v = r.trajectory.derivative_at(f.tf, 1);
      EXPECT_LT(std::abs(v.dot(r.trajectory.derivative_at(f.tf, 2))), 1e-7 * v.squaredNorm())
          << what;
    }
    if (r.flyable()) expect_viable_end(r.trajectory, f.limits, what);
  }
  for (int i = 0; i < kMonitoring; ++i) {
    const vp::MonitoringSpec m = vt::random_monitoring(rng);
    const PlanResult r = planner.plan_monitoring(m);
    const std::string what = "monitoring " + std::to_string(i);
    check(r, m.target, m.others, m.limits, m.no_fly_radius, m.camera_half_angle, m.start, what,
          monitoring);
    if (r.flyable()) expect_viable_end(r.trajectory, m.limits, what);
  }
  RecordProperty("scheduled_flight_successes", scheduled.success);
  RecordProperty("arbitrary_flight_successes", arbitrary.success);
  RecordProperty("monitoring_successes", monitoring.success);
  std::printf(
      "scheduled flights: %d/%d success, %d safe fallback; arbitrary flights: %d/%d success, %d "
      "safe fallback; monitoring: %d/%d success, %d safe fallback\n",
      scheduled.success, scheduled_count, scheduled.safe, arbitrary.success,
      kFlights - scheduled_count, arbitrary.safe, monitoring.success, kMonitoring, monitoring.safe);
  // Issue 3: certified success ≥ 99.5 % on problems a mission would pose.
  EXPECT_GE(scheduled.success, 0.995 * scheduled_count);
  EXPECT_GE(monitoring.success, 0.995 * kMonitoring);
  // The arbitrary durations do produce infeasible flights, and those fall back safely (checked
  // above); a test that never exercised the fallback would prove nothing.
  EXPECT_GT(arbitrary.safe + arbitrary.previous, 0);
  EXPECT_EQ(scheduled.unsafe + arbitrary.unsafe + monitoring.unsafe, 0);
}
