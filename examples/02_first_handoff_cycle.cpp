// The first hand-off cycle of the paper's Scenario 2 (Section 4): three UAVs at (0, 0), (0, 25),
// (0, 50) m, heading 0 at 3 m/s, a target at (25, 25) m moving east at 3 m/s. Each UAV plans its
// flight to the 75 m circle (hand-off times 30, 40, 50 s, random entry angles) from what the
// UAVs before it have broadcast, then its 10 s monitoring piece; every plan is certified for
// every instant. Prints one line per plan and exits non-zero if any plan is not a certified
// success.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "vigil/planner/planner.hpp"

namespace vp = vigil::problems;
namespace vl = vigil::planner;
using vigil::bernstein::Curve2d;

namespace {

void report(const char* what, int uav, const vl::PlanResult& r) {
  const vp::Check* t = r.certificate.tightest();
  std::printf(
      "UAV %d %-10s %-17s %6.2f ms, %3d iterations; tightest: %s %.4g (limit %.4g) at t = "
      "%.2f s\n",
      uav, what, vl::to_string(r.status), r.wall_time * 1e3, r.iterations,
      t ? vp::to_string(t->kind) : "-", t ? t->worst : 0.0, t ? t->limit : 0.0, t ? t->time : 0.0);
}

}  // namespace

int main() {
  const double pi = 3.141592653589793;
  Curve2d::ControlPoints c(2, 2);
  c.col(0) = Eigen::Vector2d(25.0, 25.0);
  c.col(1) = Eigen::Vector2d(25.0 + 3.0 * 200.0, 25.0);
  const Curve2d target(c, 0.0, 200.0);  // E[p_T(t)], m, over [0, 200] s

  vl::Planner planner;
  std::mt19937_64 rng(2);  // the entry angles α_r
  std::vector<vp::Broadcast> board;
  std::vector<vl::PlanResult> flights;
  bool all = true;
  for (int i = 0; i < 3; ++i) {
    vp::FlightSpec f;
    f.start = vp::UavState::from_heading(0.0, Eigen::Vector2d(0.0, 25.0 * i), 0.0, 3.0, 0.0);
    f.tf = 30.0 + 10.0 * i;
    f.target = target;
    f.entry_angle = 2.0 * pi * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
    f.others = board;
    flights.push_back(planner.plan_flight(f));
    report("flight", i, flights.back());
    all = all && flights.back().status == vl::PlanStatus::kSuccess;
    board.push_back({i, flights.back().trajectory});
  }
  for (int i = 0; i < 3; ++i) {
    vp::MonitoringSpec m;
    m.start = vp::UavState::on(flights[i].trajectory, flights[i].trajectory.tf());
    m.tf = m.start.time + 10.0;
    m.target = target;
    for (const auto& b : board)
      if (b.uav != i) m.others.push_back(b);
    const vl::PlanResult r = planner.plan_monitoring(m);
    report("monitoring", i, r);
    all = all && r.status == vl::PlanStatus::kSuccess;
    board.push_back({i, r.trajectory});
  }
  std::printf(all ? "every plan certified for every instant\n" : "some plan is not a success\n");
  return all ? 0 : 1;
}
