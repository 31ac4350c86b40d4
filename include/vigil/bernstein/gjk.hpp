#pragma once
/// \file
/// Certified distance between the convex hulls of two finite point sets in 2-D and 3-D by the
/// Gilbert–Johnson–Keerthi (GJK) iteration on the Minkowski difference A − B.
///
/// Used by the curve distance and collision tests (distance.hpp): the convex hull of a Bernstein
/// curve's control points contains the curve (convex-hull property), so the hull distance of two
/// control polygons is a lower bound of the distance between the curves.
///
/// Certificates. Every iterate gives two bounds that hold whatever the numerical quality of the
/// simplex step:
///  - upper = ‖p_a − p_b‖, where p_a and p_b are convex combinations of the input points with the
///    reported weights (so the pair is realised by points of the hulls);
///  - lower = max(0, v·w / ‖v‖) for the current direction v and the support point w of A − B in
///    direction −v: every point x of the hull of A − B has x·v ≥ w·v (duality bound).
/// Both include a floating-point allowance `rounding` (a few Dim·ε·(max‖a − c‖ + max‖b − c‖),
/// coordinates being taken relative to c = the first point of A, so the allowance scales with the
/// extent of the sets, not their distance from the origin), so the exact hull distance of the
/// given points lies in [lower, upper].
///
/// Degenerate input (duplicate points, collinear or coplanar sets, a single point, touching or
/// identical hulls) is handled: degenerate simplices fall back to their best face, a step that does
/// not decrease ‖v‖ stops the iteration (kStalled), and the iteration count is bounded. No NaN is
/// produced for finite input.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>
#include <string>

namespace vigil::bernstein {

/// Options of gjk_distance().
struct GjkOptions {
  /// Stop when upper − lower ≤ max(abs_tolerance, rel_tolerance · upper). m (absolute), ≥ 0.
  double abs_tolerance = 1e-12;
  /// Relative part of the stopping test, ≥ 0.
  double rel_tolerance = 1e-12;
  /// Maximum number of support evaluations, ≥ 1 (GJK on polytopes usually needs fewer than 10).
  int max_iterations = 64;
  /// Stop as soon as the certified lower bound reaches this value (a separation by at least
  /// `stop_above` is then proven and the exact distance is not needed). m; +∞ disables it.
  double stop_above = std::numeric_limits<double>::infinity();
  /// Stop as soon as the certified upper bound is at most this value (the hulls are proven to
  /// come within `stop_below`; the exact distance is not needed). m; −∞ disables it.
  double stop_below = -std::numeric_limits<double>::infinity();

  /// Empty when valid, otherwise a message naming the field, its value and the allowed range.
  std::optional<std::string> validate() const;
};

enum class GjkStatus {
  kConverged,      ///< upper − lower within tolerance, or the hulls overlap (distance 0).
  kStalled,        ///< no further progress at floating-point resolution; bounds valid.
  kStoppedAbove,   ///< lower ≥ options.stop_above; bounds valid, upper may be loose.
  kStoppedBelow,   ///< upper ≤ options.stop_below; bounds valid, lower may be loose.
  kMaxIterations,  ///< iteration limit; bounds valid but wider than requested.
  kInvalidInput,   ///< no point, null pointer, non-finite coordinate or invalid options: no bound.
};

const char* to_string(GjkStatus s);

/// Result of gjk_distance(). The closest points are p_a = Σ_k weight[k] · a[index_a[k]] and
/// p_b = Σ_k weight[k] · b[index_b[k]], k < simplex_size (weights ≥ 0, summing to 1); an index may
/// repeat. Map weights to curve parameters by e.g. Σ_k weight[k] · index_a[k] / n.
template <int Dim>
struct GjkResult {
  using Point = Eigen::Matrix<double, Dim, 1>;

  GjkStatus status = GjkStatus::kInvalidInput;
  double lower = 0.0;  ///< m; certified lower bound of the hull distance.
  double upper = std::numeric_limits<double>::infinity();  ///< m; certified upper bound.
  double rounding = 0.0;  ///< m; floating-point allowance included in both bounds.
  /// The hulls intersect or are within abs_tolerance of each other (then lower is 0 or tiny).
  bool overlap = false;
  int iterations = 0;             ///< support evaluations made.
  Point point_a = Point::Zero();  ///< closest point found on hull(A).
  Point point_b = Point::Zero();  ///< closest point found on hull(B).
  /// point_a − point_b: the last GJK direction; pass it as `initial_direction` to warm-start a
  /// nearby query (e.g. a subdivided pair of control polygons).
  Point direction = Point::Zero();
  int simplex_size = 0;
  std::array<int, Dim + 1> index_a{};
  std::array<int, Dim + 1> index_b{};
  std::array<double, Dim + 1> weight{};

  bool bounded() const { return status != GjkStatus::kInvalidInput; }
  /// Dense barycentric weights of point_a over the na points of A (out has na entries).
  void weights_a(double* out, int na) const {
    for (int i = 0; i < na; ++i) out[i] = 0.0;
    for (int k = 0; k < simplex_size; ++k) out[index_a[k]] += weight[k];
  }
  /// Dense barycentric weights of point_b over the nb points of B.
  void weights_b(double* out, int nb) const {
    for (int i = 0; i < nb; ++i) out[i] = 0.0;
    for (int k = 0; k < simplex_size; ++k) out[index_b[k]] += weight[k];
  }
  /// Σ_k weight[k] · index_a[k]: the weighted mean index of point_a (divide by n for a curve
  /// parameter estimate in [0, 1]).
  double mean_index_a() const {
    double s = 0.0;
    for (int k = 0; k < simplex_size; ++k) s += weight[k] * index_a[k];
    return s;
  }
  double mean_index_b() const {
    double s = 0.0;
    for (int k = 0; k < simplex_size; ++k) s += weight[k] * index_b[k];
    return s;
  }
};

/// Certified distance between hull(A) and hull(B), Dim ∈ {2, 3}. Point k of A is
/// a[k·Dim .. k·Dim + Dim), na ≥ 1 points; likewise B. `initial_direction` (Dim values, may be
/// null or zero) is a guess of point_a − point_b: the first support point is taken in its opposite
/// direction, which with `stop_above` often proves separation in one step. Allocation-free.
/// Units: those of the coordinates (m). Failure: kInvalidInput with the bounds [0, ∞].
template <int Dim>
GjkResult<Dim> gjk_distance(const double* a, int na, const double* b, int nb,
                            const GjkOptions& options = {},
                            const double* initial_direction = nullptr);

extern template GjkResult<2> gjk_distance<2>(const double*, int, const double*, int,
                                             const GjkOptions&, const double*);
extern template GjkResult<3> gjk_distance<3>(const double*, int, const double*, int,
                                             const GjkOptions&, const double*);

}  // namespace vigil::bernstein
