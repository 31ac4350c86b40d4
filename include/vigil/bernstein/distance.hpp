#pragma once
/// \file
/// Certified minimum distance and collision detection for Bernstein curves (the "Minimum
/// Distance" and "Collision Detection" algorithms of the paper's reference [19], BeBOT), used to
/// enforce the inter-vehicle separation of Eq. 22, ‖p_i(t) − p_j(t)‖ ≥ D_s, and the no-fly zone of
/// Eq. 23, ‖p_i(t) − E_pT(t0, t)‖ ≥ R_T.
///
/// Two notions of distance:
///  - temporal: min over t of ‖a(t) − b(t)‖ on the common time interval (the same instant: two
///    vehicles flying their trajectories, Eq. 22, or a vehicle and a moving target, Eq. 23);
///  - spatial: min over (s, t) of ‖a(s) − b(t)‖ (the paths as sets, whatever the timing).
/// Distances to a point, a disc (ball in 3-D) and a convex polygon (polytope in 3-D) are temporal
/// in nature: min over t of the distance from c(t) to the set.
///
/// Certificates. Every result is an interval [lower, upper] that contains the exact minimum for the
/// curves whose control points were given, floating-point rounding included (`rounding` is the
/// allowance, in m, added on each side). `upper` is realised: it is the distance, evaluated and
/// rounded up, at the curve parameters of the reported times (a time is a double: at |t| ≈ 1e5 s
/// its rounding moves a fast curve by speed × ulp(t), which can exceed `rounding`). A check's
/// verdict is derived only from these certified numbers: kSatisfied is never returned when the
/// exact distance falls below the threshold somewhere, and kViolated only with a witness whose
/// exact distance is below it.
///
/// Tolerance. `DistanceOptions::tolerance` is the requested width of [lower, upper] in m, absolute:
/// with status kConverged, upper − lower ≤ tolerance + 2·rounding (`rounding` is ~1e-13 × the
/// coordinate extent in the spatial searches). The temporal and point distances come from the
/// squared-distance polynomial, whose rounding near distance 0 is only ≈ 1e-7 × the largest
/// separation of the curves (a square root of ε); when that is wider than the tolerance, the
/// difference curve itself is searched with GJK bounds (linear rounding) and the two certified
/// intervals are intersected (Dim = 2, 3).
///
/// Failure modes: invalid options, a non-finite or negative threshold or radius, a coordinate that
/// is not finite or beyond 1e150 m (squared distances would overflow), no common time interval,
/// or a dimension without GJK support give status kInvalidInput with a message (verdict
/// kUndecided); the iteration limit gives kToleranceNotReached with a valid but wider interval.
/// Nothing throws. Computation is allocation-free once the per-thread workspace is warm.
///
/// Dimensions: temporal and point/disc functions work for any Dim ≥ 1; spatial distance and the
/// polygon/polytope functions need Dim = 2 or 3 (GJK). Fixed- and dynamic-degree curves are
/// accepted (control points are read in place).

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>

#include "vigil/bernstein/bounds.hpp"
#include "vigil/bernstein/curve.hpp"

namespace vigil::bernstein {

/// Options of the distance searches and checks.
struct DistanceOptions {
  /// Requested width of the certified distance interval, m (absolute), finite and > 0.
  double tolerance = 1e-6;
  /// Maximum number of subdivisions (spatial / polygon branch-and-bound, counted per split node)
  /// or sub-intervals (temporal / point, passed to the 1-D search of bounds.hpp), ≥ 1.
  int max_iterations = 100000;

  /// Empty when valid, otherwise a message naming the field, its value and the allowed range.
  std::optional<std::string> validate() const;
};

/// A certified minimum distance: the exact minimum lies in [lower, upper] (m).
struct Distance {
  BoundStatus status = BoundStatus::kInvalidInput;
  double lower = 0.0;                                      ///< m; ≥ 0.
  double upper = std::numeric_limits<double>::infinity();  ///< m; realised at (time_a, time_b).
  double time_a = 0.0;    ///< s; on a, where the closest approach found is.
  double time_b = 0.0;    ///< s; on b (equal to time_a for temporal, point, disc, polygon).
  double rounding = 0.0;  ///< m; floating-point allowance included on each side.
  int iterations = 0;     ///< sub-intervals (temporal) or split nodes (spatial) examined.
  std::string message;    ///< empty on success, else why.

  /// True when [lower, upper] is valid (converged or merely wider than requested).
  bool bounded() const {
    return status == BoundStatus::kConverged || status == BoundStatus::kToleranceNotReached;
  }
  double width() const { return upper - lower; }
};

/// Answer of a separation / clearance check "distance ≥ d everywhere".
struct SeparationCheck {
  /// kSatisfied: certified ≥ d for every t (every pair (s, t) for spatial).
  /// kViolated: at (time_a, time_b) the exact distance is < d (a certified witness).
  /// kUndecided: the minimum is within tolerance (or rounding) of d, the iteration limit was hit,
  /// or the input was invalid (see bounds.status / bounds.message).
  Verdict verdict = Verdict::kUndecided;
  double time_a = 0.0;    ///< s; the witness of a violation, else the closest approach found.
  double time_b = 0.0;    ///< s; likewise on b (equal to time_a except for spatial checks).
  double distance = 0.0;  ///< m; the distance evaluated at the witness (same notion as the check).
  /// m; certified lower bound of (minimum distance − d): ≥ 0 when satisfied, −∞ when unknown.
  double margin = -std::numeric_limits<double>::infinity();
  /// The certified distance interval as far as it was refined: a check stops as soon as its
  /// verdict is certain, so the interval may be wider than the tolerance (status kConverged
  /// then means "stopped because decided").
  Distance bounds;
};

/// A closed disc (Dim = 2) or ball (Dim = 3) of the given centre (m) and radius (m, ≥ 0).
template <int Dim>
struct Disc {
  Eigen::Matrix<double, Dim, 1> center = Eigen::Matrix<double, Dim, 1>::Zero();
  double radius = 0.0;
};

/// The convex hull of the columns of `vertices` (m): a convex polygon in 2-D, a polytope in 3-D.
/// Vertex order does not matter; repeated or interior points are allowed.
template <int Dim>
struct Polytope {
  Eigen::Matrix<double, Dim, Eigen::Dynamic> vertices;
};
using Polygon = Polytope<2>;

/// A point argument (m). Not deduced, so Eigen expressions such as Vector2d::Zero() convert.
template <int Dim>
using PointArg = std::type_identity_t<Eigen::Matrix<double, Dim, 1>>;

namespace detail {

/// Control points read in place: point k at cp + k·dim, degree n, on [t0, tf].
struct CurveView {
  const double* cp;
  int degree;
  double t0;
  double tf;
};

template <int Dim, int D>
CurveView view(const Curve<Dim, D>& c) {
  return {c.control_points().data(), c.degree(), c.t0(), c.tf()};
}

Distance temporal_distance(int dim, CurveView a, CurveView b, const DistanceOptions& options);
SeparationCheck temporal_separation(int dim, CurveView a, CurveView b, double d,
                                    const DistanceOptions& options);
Distance point_distance(int dim, CurveView c, const double* point, double radius,
                        const DistanceOptions& options);
SeparationCheck point_clearance(int dim, CurveView c, const double* point, double radius, double d,
                                const DistanceOptions& options);
Distance spatial_distance(int dim, CurveView a, CurveView b, const DistanceOptions& options);
SeparationCheck spatial_separation(int dim, CurveView a, CurveView b, double d,
                                   const DistanceOptions& options);
Distance hull_distance(int dim, CurveView c, const double* vertices, int count,
                       const DistanceOptions& options);
SeparationCheck hull_clearance(int dim, CurveView c, const double* vertices, int count, double d,
                               const DistanceOptions& options);

}  // namespace detail

// ---- distances --------------------------------------------------------------------------------

/// Temporal minimum distance min_{t ∈ [t0, tf]} ‖a(t) − b(t)‖ (m) on the common interval
/// [max(a.t0, b.t0), min(a.tf, b.tf)] (the quantity constrained by Eq. 22).
///
/// Method: the difference a − b on the common interval (Property A.4/A.5), its squared norm as a
/// degree-2n polynomial, and the certified 1-D `minimum` of bounds.hpp with a squared tolerance
/// chosen so that the square-root interval is at most `tolerance` wide (the tolerance on f = ‖·‖²
/// is tol·(tol + 2·L) with L a lower bound of the distance, which also handles distance 0).
/// time_a = time_b = the time of the closest approach found.
/// Intervals sharing a single instant give the distance at that instant. Disjoint intervals give
/// kInvalidInput.
template <int Dim, int D1, int D2>
Distance temporal_distance(const Curve<Dim, D1>& a, const Curve<Dim, D2>& b,
                           const DistanceOptions& options = {}) {
  return detail::temporal_distance(Dim, detail::view(a), detail::view(b), options);
}

/// Spatial minimum distance min_{s ∈ [a.t0, a.tf], t ∈ [b.t0, b.tf]} ‖a(s) − b(t)‖ (m), Dim ∈
/// {2,3}: the distance between the two paths as point sets, regardless of timing.
///
/// Method: best-first branch-and-bound over pairs of sub-curves made by de Casteljau subdivision
/// at parameter midpoints (the larger control polygon is split). Lower bound of a pair: the GJK
/// distance of the convex hulls of their control points (convex-hull property), computed lazily
/// and warm-started from the parent's direction. Upper bounds: distances of actual curve points —
/// sub-curve end points (Property A.1) and the points at the parameters given by GJK's
/// closest-point weights, polished by a projected Newton iteration on ‖a(s) − b(t)‖². Stops when
/// upper − lower ≤ tolerance. time_a, time_b: the closest pair found.
/// Cost: typically 5–30 subdivisions (≈ 5–30 µs for two degree-10 curves in 2-D); a nearly
/// degenerate minimum (paths locally parallel along a stretch) needs O(1/√tolerance) of them,
/// since the hull bounds converge quadratically in the sub-curve length. max_iterations caps it
/// (status kToleranceNotReached, interval still valid).
template <int Dim, int D1, int D2>
Distance spatial_distance(const Curve<Dim, D1>& a, const Curve<Dim, D2>& b,
                          const DistanceOptions& options = {}) {
  static_assert(Dim == 2 || Dim == 3, "spatial_distance needs Dim = 2 or 3 (GJK)");
  return detail::spatial_distance(Dim, detail::view(a), detail::view(b), options);
}

/// min_t ‖c(t) − point‖ (m) over [c.t0, c.tf], by the certified 1-D minimum of the squared
/// distance polynomial (as temporal_distance with a constant curve).
template <int Dim, int D>
Distance distance_to_point(const Curve<Dim, D>& c, const PointArg<Dim>& point,
                           const DistanceOptions& options = {}) {
  return detail::point_distance(Dim, detail::view(c), point.data(), 0.0, options);
}

/// Distance (m) from the curve to the closed disc (ball in 3-D) of the given centre and radius:
/// min_t max(0, ‖c(t) − center‖ − radius), i.e. the set distance, 0 when the curve touches or
/// enters the disc. Radius must be finite and ≥ 0. To know how deep the curve enters, use
/// distance_to_point (this function clips at 0).
template <int Dim, int D>
Distance distance_to_disc(const Curve<Dim, D>& c, const PointArg<Dim>& center, double radius,
                          const DistanceOptions& options = {}) {
  return detail::point_distance(Dim, detail::view(c), center.data(), radius, options);
}

/// Distance (m) from the curve to a convex polygon (Dim = 2) or polytope (Dim = 3) given by its
/// vertices (columns; the convex hull is used, order does not matter): min_t dist(c(t), P), 0 when
/// the curve touches or enters P. Method: branch-and-bound over sub-curves with GJK lower bounds
/// (hull of the sub-curve's control points against P) and GJK point-to-P upper bounds at curve
/// points. time_a = time_b = the time of the closest approach found. At least one vertex needed.
template <int Dim, int D>
Distance distance_to_polygon(const Curve<Dim, D>& c,
                             const Eigen::Matrix<double, Dim, Eigen::Dynamic>& vertices,
                             const DistanceOptions& options = {}) {
  static_assert(Dim == 2 || Dim == 3, "distance_to_polygon needs Dim = 2 or 3 (GJK)");
  return detail::hull_distance(Dim, detail::view(c), vertices.data(),
                               static_cast<int>(vertices.cols()), options);
}

// ---- collision detection ------------------------------------------------------------------------

/// Eq. 22 as a check: is ‖a(t) − b(t)‖ ≥ d for every t of the common interval? d (m) finite, ≥ 0.
/// Uses the predicate `certify_at_least` of bounds.hpp on the squared-distance polynomial with the
/// threshold raised by the rounding allowance, so it stops as soon as the verdict is certain; a
/// violation is confirmed by evaluating the distance at the witness time. Touching exactly at d
/// (minimum = d) gives kUndecided (or kSatisfied when rounding allows), never kViolated. For the
/// no-fly zone of Eq. 23 with a moving target, pass the target's expected-position curve as b and
/// R_T as d.
template <int Dim, int D1, int D2>
SeparationCheck check_temporal_separation(const Curve<Dim, D1>& a, const Curve<Dim, D2>& b,
                                          double d, const DistanceOptions& options = {}) {
  return detail::temporal_separation(Dim, detail::view(a), detail::view(b), d, options);
}

/// Are the paths at least d apart, ‖a(s) − b(t)‖ ≥ d for all (s, t)? d (m) finite, ≥ 0, Dim ∈
/// {2,3}. The spatial branch-and-bound stopped as soon as a certified lower bound ≥ d or a realised
/// pair closer than d is found. time_a, time_b: the witness pair (violated) or closest pair found.
template <int Dim, int D1, int D2>
SeparationCheck check_spatial_separation(const Curve<Dim, D1>& a, const Curve<Dim, D2>& b, double d,
                                         const DistanceOptions& options = {}) {
  static_assert(Dim == 2 || Dim == 3, "check_spatial_separation needs Dim = 2 or 3 (GJK)");
  return detail::spatial_separation(Dim, detail::view(a), detail::view(b), d, options);
}

/// Is ‖c(t) − point‖ ≥ d for every t? d (m) finite, ≥ 0.
template <int Dim, int D>
SeparationCheck check_clearance(const Curve<Dim, D>& c, const PointArg<Dim>& point, double d,
                                const DistanceOptions& options = {}) {
  return detail::point_clearance(Dim, detail::view(c), point.data(), 0.0, d, options);
}

/// Not a point: wrap polygon vertices in Polytope<Dim>{vertices} (this overload only exists to
/// stop a vertex matrix from converting to a point).
template <int Dim, int D>
SeparationCheck check_clearance(const Curve<Dim, D>& c,
                                const Eigen::Matrix<double, Dim, Eigen::Dynamic>& vertices,
                                double d, const DistanceOptions& options = {}) = delete;

/// Static no-fly zone (Eq. 23 with a fixed centre): is ‖c(t) − center‖ − radius ≥ d for every t?
/// d (m) finite, ≥ 0. With d = 0 this is "never inside the open disc" (touching the boundary is
/// allowed), which is the meaning of Eq. 23; distance and margin are reported as
/// ‖c − center‖ − radius (negative inside), not clipped as in distance_to_disc.
template <int Dim, int D>
SeparationCheck check_clearance(const Curve<Dim, D>& c, const Disc<Dim>& disc, double d,
                                const DistanceOptions& options = {}) {
  return detail::point_clearance(Dim, detail::view(c), disc.center.data(), disc.radius, d, options);
}

/// Is dist(c(t), P) ≥ d for every t, P the convex hull of the polygon's (polytope's) vertices?
/// d (m) finite, ≥ 0, Dim ∈ {2, 3}. The distance to P is 0 on and inside P, so d = 0 is always
/// satisfied: to keep a curve out of a polygonal no-fly zone require a positive gap d.
template <int Dim, int D>
SeparationCheck check_clearance(const Curve<Dim, D>& c, const Polytope<Dim>& polygon, double d,
                                const DistanceOptions& options = {}) {
  static_assert(Dim == 2 || Dim == 3, "polygon clearance needs Dim = 2 or 3 (GJK)");
  return detail::hull_clearance(Dim, detail::view(c), polygon.vertices.data(),
                                static_cast<int>(polygon.vertices.cols()), d, options);
}

}  // namespace vigil::bernstein
