#pragma once
// Dense sampling (1 ms steps) of a flown mission, independent of the kernel's certified bounds:
// the worst speed, turn rate, separation and distance to the true target actually flown.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vigil/mission/mission.hpp"

namespace vigil::testing {

/// The worst sampled values of the flown mission (1 ms steps), independent of the kernel.
struct Sampled {
  double min_speed = 1e300, max_speed = 0.0, max_turn_rate = 0.0, min_separation = 1e300;
  double min_true_distance = 1e300;
};

inline Sampled sample(const mission::MissionResult& r, const target::TargetMotion& motion,
                      double dt = 1e-3) {
  Sampled s;
  const double T = r.scenario.duration;
  const int n = static_cast<int>(T / dt);
  std::vector<size_t> cursor(r.uavs.size(), 0);
  std::vector<Eigen::Vector2d> pos(r.uavs.size());
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(T, k * dt);
    const Eigen::Vector2d target = motion.at(t).position;
    for (size_t i = 0; i < r.uavs.size(); ++i) {
      const auto& u = r.uavs[i];
      size_t& c = cursor[i];
      while (c + 1 < u.size() && !(u[c].flown_to > t && u[c].flown_to > u[c].flown_from)) ++c;
      const auto& p = u[c].trajectory;
      const Eigen::Vector2d v = p.derivative_at(t, 1), a = p.derivative_at(t, 2);
      pos[i] = p(t);
      s.min_speed = std::min(s.min_speed, v.norm());
      s.max_speed = std::max(s.max_speed, v.norm());
      s.max_turn_rate =
          std::max(s.max_turn_rate, std::abs(v.x() * a.y() - v.y() * a.x()) / v.squaredNorm());
      s.min_true_distance = std::min(s.min_true_distance, (pos[i] - target).norm());
    }
    for (size_t i = 0; i < pos.size(); ++i)
      for (size_t j = i + 1; j < pos.size(); ++j)
        s.min_separation = std::min(s.min_separation, (pos[i] - pos[j]).norm());
  }
  return s;
}

}  // namespace vigil::testing
