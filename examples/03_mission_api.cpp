// A whole mission through the C++ API: the paper's Scenario 3 (the target turns to π/4 at 1 s),
// changed to four UAVs and a noisy measurement with a Gaussian prediction, run by
// mission::run_mission, then re-audited piece by piece. Prints the metrics and exits non-zero
// unless every flown piece certifies and the windows cover [t_1, T].
#include <cstdio>

#include "vigil/mission/mission.hpp"

namespace vm = vigil::mission;
namespace vt = vigil::target;

int main() {
  vm::Scenario s = vm::paper_scenario(3);
  s.name = "scenario3-four-uavs-noisy";
  s.uavs.push_back({Eigen::Vector2d(0.0, 75.0), 0.0, 3.0, 0.0});
  s.measurement.position_noise = 0.3;  // m, per axis
  s.measurement.heading_noise = 0.02;  // rad
  s.prediction.heading = {vt::Spread::Kind::kGaussian, 0.05};
  if (auto why = s.validate()) {
    std::fprintf(stderr, "invalid scenario: %s\n", why->c_str());
    return 2;
  }
  const vm::MissionResult r = vm::run_mission(s);
  const vm::Metrics& m = r.metrics;
  std::printf("%s: %d plans (%d replans, %d fallbacks), %d solves, %.1f ms\n", s.name.c_str(),
              m.plans, m.replans, m.fallbacks, m.solves, m.wall_time * 1e3);
  std::printf(
      "coverage %.4f, view fraction %.4f, line-of-sight error mean %.2f deg, max %.2f deg\n",
      m.coverage, m.view_fraction, m.los_error_mean * 57.29577951308232,
      m.los_error_max * 57.29577951308232);
  std::printf(
      "certified: speed in [%.3f, %.3f] m/s, |turn rate| <= %.3f rad/s, separation >= "
      "%.3f m, distance to the true target >= %.2f m\n",
      m.min_speed, m.max_speed, m.max_turn_rate, m.min_separation, m.min_target_distance);
  // The audit is what `vigil check` runs on a mission.json: every flown part re-certified.
  const vm::Audit a = vm::audit(r, vt::TargetMotion(s.target, s.duration, s.seed));
  for (size_t i = 0; i < r.uavs.size(); ++i)
    for (const vm::Piece& p : r.uavs[i])
      std::printf("  UAV %zu %-10s [%6.2f, %6.2f] s%s %s\n", i + 1, vm::to_string(p.kind),
                  p.flown_from, p.flown_to, p.replan ? " (replan)" : "         ",
                  vigil::planner::to_string(p.status));
  if (!a.holds) std::fprintf(stderr, "audit failed:\n%s", a.failures.c_str());
  return a.holds && m.coverage >= 1.0 - 1e-12 ? 0 : 1;
}
