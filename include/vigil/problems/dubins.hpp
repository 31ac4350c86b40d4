#pragma once
/// \file
/// Shortest paths of bounded curvature between two oriented points (Dubins 1957): the six words
/// LSL, RSR, LSR, RSL, RLR, LRL of arcs of radius r (L: left, R: right) and straight segments.
/// Used to seed the flight problem with a path that already turns the right way: a cubic start
/// guess is infeasible whenever the UAV has to turn around.

#include <Eigen/Core>
#include <array>
#include <optional>

namespace vigil::problems {

struct DubinsPath {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double start_heading = 0.0;  ///< rad
  double radius = 1.0;         ///< m, > 0
  /// Segment kinds: +1 left arc, −1 right arc, 0 straight.
  std::array<int, 3> kinds{0, 0, 0};
  /// Segment lengths, m (arc length for arcs).
  std::array<double, 3> lengths{0.0, 0.0, 0.0};

  double length() const { return lengths[0] + lengths[1] + lengths[2]; }
  /// Position and heading (x, y, ψ) at arc length s ∈ [0, length()] (clamped).
  Eigen::Vector3d at(double s) const;
};

/// The shortest of the six Dubins words from (p0, ψ0) to (p1, ψ1) with turning radius r > 0;
/// nullopt only for non-finite input.
std::optional<DubinsPath> shortest_dubins(const Eigen::Vector2d& p0, double psi0,
                                          const Eigen::Vector2d& p1, double psi1, double radius);

}  // namespace vigil::problems
