// GJK hull distance (gjk.hpp) against independent references: brute-force exact polygon distance
// in 2-D, feature-pair distances (exact point–triangle, golden-section segment–segment) in 3-D.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/random_curves.hpp"
#include "vigil/bernstein/gjk.hpp"

namespace vb = vigil::bernstein;
using vigil::test::Rng;

namespace {

constexpr int kRandomCases2d = 3000;
constexpr int kRandomCases3d = 800;
constexpr int kMaxPoints = 8;
/// The references use plain floating point; they agree with the exact distance to a few ε of
/// the coordinate scale.
constexpr double kReferenceSlack = 1e-12;
/// Width of the GJK interval at the default tolerances, relative to the coordinate scale.
constexpr double kWidth = 1e-9;
constexpr int kGoldenIterations = 200;

using P2 = Eigen::Vector2d;
using P3 = Eigen::Vector3d;

template <int Dim>
using Points = std::vector<Eigen::Matrix<double, Dim, 1>>;

template <int Dim>
const double* raw(const Points<Dim>& p) {
  return p.front().data();
}

// ---- 2-D reference ---------------------------------------------------------------------------

template <class P>
double point_segment(const P& p, const P& a, const P& b) {
  const P ab = b - a;
  const double den = ab.squaredNorm();
  const double t = den > 0.0 ? std::clamp((p - a).dot(ab) / den, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double orient(const P2& a, const P2& b, const P2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool segments_cross(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
               o4 = orient(c, d, b);
  return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

bool in_triangle(const P2& p, const P2& a, const P2& b, const P2& c) {
  const double area = orient(a, b, c);
  if (area == 0.0) return false;  // degenerate: covered by the point–segment distances
  const double s = area > 0 ? 1.0 : -1.0;
  return s * orient(a, b, p) >= 0 && s * orient(b, c, p) >= 0 && s * orient(c, a, p) >= 0;
}

bool in_hull(const P2& p, const Points<2>& h) {
  const int n = static_cast<int>(h.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k)
        if (in_triangle(p, h[i], h[j], h[k])) return true;
  return false;
}

/// Exact distance of two convex polygons given by point sets (any order): 0 when a point of one
/// lies in the other or two segments cross, else the smallest point–segment distance over all
/// segments between input points (the hull edges are among them).
double brute_force_2d(const Points<2>& a, const Points<2>& b) {
  for (const P2& p : a)
    if (in_hull(p, b)) return 0.0;
  for (const P2& p : b)
    if (in_hull(p, a)) return 0.0;
  double best = INFINITY;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = i; j < a.size(); ++j)
      for (size_t k = 0; k < b.size(); ++k)
        for (size_t l = k; l < b.size(); ++l)
          if (segments_cross(a[i], a[j], b[k], b[l])) return 0.0;
  for (const P2& p : a)
    for (size_t k = 0; k < b.size(); ++k)
      for (size_t l = k; l < b.size(); ++l) best = std::min(best, point_segment(p, b[k], b[l]));
  for (const P2& p : b)
    for (size_t i = 0; i < a.size(); ++i)
      for (size_t j = i; j < a.size(); ++j) best = std::min(best, point_segment(p, a[i], a[j]));
  return best;
}

// ---- 3-D reference (disjoint hulls) -----------------------------------------------------------

double point_triangle(const P3& p, const P3& a, const P3& b, const P3& c) {
  const P3 u = b - a, v = c - a, w = p - a;
  const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v), wu = w.dot(u), wv = w.dot(v);
  const double det = uu * vv - uv * uv;
  double best = std::min({point_segment(p, a, b), point_segment(p, a, c), point_segment(p, b, c)});
  if (det > 1e-14 * uu * vv) {
    const double s = (vv * wu - uv * wv) / det, t = (uu * wv - uv * wu) / det;
    if (s >= 0 && t >= 0 && s + t <= 1) best = std::min(best, (a + s * u + t * v - p).norm());
  }
  return best;
}

/// Segment–segment distance by golden-section search on the convex s ↦ dist(p(s), [c, d]).
double segment_segment(const P3& a, const P3& b, const P3& c, const P3& d) {
  auto phi = [&](double s) { return point_segment<P3>(a + s * (b - a), c, d); };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = phi(x1), f2 = phi(x2);
  for (int it = 0; it < kGoldenIterations; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = phi(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = phi(x2);
    }
  }
  return std::min({f1, f2, phi(0.0), phi(1.0)});
}

/// Distance of disjoint 3-D hulls: the smallest vertex–triangle and segment–segment distance.
double feature_pairs_3d(const Points<3>& a, const Points<3>& b) {
  double best = INFINITY;
  auto vertex_face = [&](const Points<3>& x, const Points<3>& y) {
    const size_t n = y.size();
    for (const P3& p : x)
      for (size_t i = 0; i < n; ++i)
        for (size_t j = i; j < n; ++j)
          for (size_t k = j; k < n; ++k) best = std::min(best, point_triangle(p, y[i], y[j], y[k]));
  };
  vertex_face(a, b);
  vertex_face(b, a);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = i + 1; j < a.size(); ++j)
      for (size_t k = 0; k < b.size(); ++k)
        for (size_t l = k + 1; l < b.size(); ++l)
          best = std::min(best, segment_segment(a[i], a[j], b[k], b[l]));
  return best;
}

// ---- generators -------------------------------------------------------------------------------

/// Random points; in some cases degenerate: all on a line, repeated points, or on a coarse grid
/// (exact coordinates, so touching hulls occur).
template <int Dim>
Points<Dim> random_points(Rng& rng, int n, double scale) {
  using P = Eigen::Matrix<double, Dim, 1>;
  Points<Dim> pts(n);
  const int kind = rng.integer(0, 5);
  P origin, dir;
  for (int d = 0; d < Dim; ++d) {
    origin(d) = rng.uniform(-scale, scale);
    dir(d) = rng.uniform(-scale, scale);
  }
  for (int k = 0; k < n; ++k) {
    for (int d = 0; d < Dim; ++d) pts[k](d) = rng.uniform(-scale, scale);
    if (kind == 0) pts[k] = origin + rng.uniform(-1.0, 1.0) * dir;                    // collinear
    if (kind == 1 && k > 0 && rng.chance(1, 2)) pts[k] = pts[rng.integer(0, k - 1)];  // repeats
    if (kind == 2)
      for (int d = 0; d < Dim; ++d) pts[k](d) = 0.25 * scale * rng.integer(-4, 4);  // grid
  }
  return pts;
}

template <int Dim>
Eigen::Matrix<double, Dim, 1> combination(const vb::GjkResult<Dim>& r, const Points<Dim>& a,
                                          bool first) {
  Eigen::Matrix<double, Dim, 1> p = Eigen::Matrix<double, Dim, 1>::Zero();
  for (int k = 0; k < r.simplex_size; ++k)
    p += r.weight[k] * a[first ? r.index_a[k] : r.index_b[k]];
  return p;
}

/// Invariants of every result: weights form a convex combination reproducing the closest points,
/// and the upper bound is realised by them.
template <int Dim>
void expect_consistent(const vb::GjkResult<Dim>& r, const Points<Dim>& a, const Points<Dim>& b,
                       double scale) {
  ASSERT_TRUE(r.bounded());
  ASSERT_GE(r.simplex_size, 1);
  ASSERT_LE(r.simplex_size, Dim + 1);
  double sum = 0.0;
  for (int k = 0; k < r.simplex_size; ++k) {
    EXPECT_GE(r.weight[k], 0.0);
    EXPECT_GE(r.index_a[k], 0);
    EXPECT_LT(r.index_a[k], static_cast<int>(a.size()));
    EXPECT_GE(r.index_b[k], 0);
    EXPECT_LT(r.index_b[k], static_cast<int>(b.size()));
    sum += r.weight[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_LE((combination(r, a, true) - r.point_a).norm(), kReferenceSlack * scale);
  EXPECT_LE((combination(r, b, false) - r.point_b).norm(), kReferenceSlack * scale);
  EXPECT_LE((r.point_a - r.point_b).norm(), r.upper);
  EXPECT_LE(r.lower, r.upper);
  EXPECT_GE(r.lower, 0.0);
  EXPECT_TRUE(std::isfinite(r.lower) && std::isfinite(r.upper));
}

/// lower ≤ exact ≤ upper (to `slack`) and the interval no wider than the default tolerances
/// plus the rounding allowance.
template <int Dim>
void expect_bracket(const vb::GjkResult<Dim>& r, double exact, double slack = 1e-14) {
  EXPECT_LE(r.lower, exact + slack);
  EXPECT_GE(r.upper, exact - slack);
  EXPECT_LE(r.upper - r.lower, 2 * r.rounding + 1e-12 * std::max(1.0, exact));
}

}  // namespace

TEST(GjkTest, MatchesBruteForcePolygonDistance2d) {
  Rng rng(0x6a6b2d01);
  int overlapping = 0, separated = 0;
  for (int c = 0; c < kRandomCases2d; ++c) {
    const double scale = rng.magnitude(-6, 6);
    Points<2> a = random_points<2>(rng, rng.integer(1, kMaxPoints), scale);
    Points<2> b = random_points<2>(rng, rng.integer(1, kMaxPoints), scale);
    const P2 shift(rng.uniform(-2.0, 2.0) * scale, rng.uniform(-2.0, 2.0) * scale);
    for (auto& p : b) p += shift;
    const double exact = brute_force_2d(a, b);
    const auto r = vb::gjk_distance<2>(raw<2>(a), static_cast<int>(a.size()), raw<2>(b),
                                       static_cast<int>(b.size()));
    SCOPED_TRACE("case " + std::to_string(c) + " exact " + std::to_string(exact));
    expect_consistent(r, a, b, 4 * scale);
    EXPECT_LE(r.lower, exact + kReferenceSlack * scale);
    EXPECT_GE(r.upper, exact - kReferenceSlack * scale);
    EXPECT_LE(r.upper - r.lower, kWidth * scale) << vb::to_string(r.status);
    if (exact == 0.0) {
      ++overlapping;
      EXPECT_TRUE(r.overlap);
    } else {
      ++separated;
    }
  }
  EXPECT_GT(overlapping, kRandomCases2d / 10);
  EXPECT_GT(separated, kRandomCases2d / 10);
}

TEST(GjkTest, MatchesFeaturePairReference3d) {
  Rng rng(0x6a6b3d02);
  for (int c = 0; c < kRandomCases3d; ++c) {
    const double scale = rng.magnitude(-4, 4);
    Points<3> a = random_points<3>(rng, rng.integer(1, 6), scale);
    Points<3> b = random_points<3>(rng, rng.integer(1, 6), scale);
    // Separated by a plane x = const, at a gap from ~1e-6·scale to 2·scale.
    double max_a = -INFINITY, min_b = INFINITY;
    for (const P3& p : a) max_a = std::max(max_a, p.x());
    for (const P3& p : b) min_b = std::min(min_b, p.x());
    const P3 shift(max_a - min_b + scale * rng.magnitude(-20, 0), rng.uniform(-2.0, 2.0) * scale,
                   rng.uniform(-2.0, 2.0) * scale);
    for (auto& p : b) p += shift;
    const double exact = feature_pairs_3d(a, b);
    const auto r = vb::gjk_distance<3>(raw<3>(a), static_cast<int>(a.size()), raw<3>(b),
                                       static_cast<int>(b.size()));
    SCOPED_TRACE("case " + std::to_string(c) + " exact " + std::to_string(exact));
    expect_consistent(r, a, b, 4 * scale);
    EXPECT_LE(r.lower, exact + kReferenceSlack * scale);
    EXPECT_GE(r.upper, exact - kReferenceSlack * scale);
    EXPECT_LE(r.upper - r.lower, kWidth * scale) << vb::to_string(r.status);
    EXPECT_FALSE(r.overlap && exact > kWidth * scale);
  }
}

TEST(GjkTest, OverlappingHulls3d) {
  Rng rng(0x6a6b3d03);
  for (int c = 0; c < 500; ++c) {
    const double scale = rng.magnitude(-4, 4);
    Points<3> a = random_points<3>(rng, rng.integer(1, 6), scale);
    // b contains a convex combination of a's points, so the hulls intersect.
    Points<3> b = random_points<3>(rng, rng.integer(0, 5) + 1, scale);
    P3 inside = P3::Zero();
    double total = 0.0;
    for (const P3& p : a) {
      const double w = rng.unit() + 1e-3;
      inside += w * p;
      total += w;
    }
    b[0] = inside / total;
    const auto r = vb::gjk_distance<3>(raw<3>(a), static_cast<int>(a.size()), raw<3>(b),
                                       static_cast<int>(b.size()));
    SCOPED_TRACE("case " + std::to_string(c));
    expect_consistent(r, a, b, 4 * scale);
    EXPECT_EQ(r.lower, 0.0);
    EXPECT_LE(r.upper, kWidth * scale);
  }
}

TEST(GjkTest, DegenerateInputs) {
  // Single points.
  {
    const Points<2> a{P2(1, 2)}, b{P2(4, 6)};
    const auto r = vb::gjk_distance<2>(raw<2>(a), 1, raw<2>(b), 1);
    expect_bracket(r, 5.0);
    EXPECT_FALSE(r.overlap);
  }
  // Identical sets: distance 0, overlap.
  {
    const Points<3> a{P3(0, 0, 0), P3(1, 0, 0), P3(0, 1, 0), P3(0, 0, 1)};
    const auto r = vb::gjk_distance<3>(raw<3>(a), 4, raw<3>(a), 4);
    EXPECT_TRUE(r.overlap);
    EXPECT_EQ(r.lower, 0.0);
    EXPECT_LE(r.upper, 2 * r.rounding + 1e-15);
  }
  // Same single point.
  {
    const Points<2> a{P2(0.3, -0.7)};
    const auto r = vb::gjk_distance<2>(raw<2>(a), 1, raw<2>(a), 1);
    EXPECT_TRUE(r.overlap);
    EXPECT_EQ(r.lower, 0.0);
    EXPECT_LE(r.upper, 2 * r.rounding + 1e-15);
  }
  // All duplicates of one point against a segment.
  {
    const Points<2> a(6, P2(0.5, 2.0));
    const Points<2> b{P2(0, 0), P2(1, 0), P2(1, 0), P2(0, 0)};
    const auto r = vb::gjk_distance<2>(raw<2>(a), 6, raw<2>(b), 4);
    expect_bracket(r, 2.0);
  }
  // Parallel collinear segments (the closest pair is not unique).
  {
    const Points<2> a{P2(0, 0), P2(3, 0), P2(1, 0)};
    const Points<2> b{P2(-1, 0.5), P2(2, 0.5)};
    const auto r = vb::gjk_distance<2>(raw<2>(a), 3, raw<2>(b), 2);
    expect_bracket(r, 0.5);
  }
  // Collinear overlapping segments on the same line.
  {
    const Points<3> a{P3(0, 0, 0), P3(2, 2, 2)};
    const Points<3> b{P3(1, 1, 1), P3(3, 3, 3)};
    const auto r = vb::gjk_distance<3>(raw<3>(a), 2, raw<3>(b), 2);
    EXPECT_TRUE(r.overlap);
    EXPECT_LE(r.upper, 1e-12);
  }
  // Touching squares (shared edge) and touching at a corner.
  {
    const Points<2> a{P2(0, 0), P2(1, 0), P2(1, 1), P2(0, 1)};
    const Points<2> b{P2(1, 0), P2(2, 0), P2(2, 1), P2(1, 1)};
    const Points<2> c{P2(1, 1), P2(2, 1), P2(2, 2), P2(1, 2)};
    for (const auto* other : {&b, &c}) {
      const auto r = vb::gjk_distance<2>(raw<2>(a), 4, raw<2>(*other), 4);
      EXPECT_EQ(r.lower, 0.0);
      EXPECT_LE(r.upper, 1e-12);
    }
  }
  // Coplanar triangles in 3-D, disjoint within their plane.
  {
    const Points<3> a{P3(0, 0, 1), P3(1, 0, 1), P3(0, 1, 1)};
    const Points<3> b{P3(2, 2, 1), P3(3, 2, 1), P3(2, 3, 1)};
    const auto r = vb::gjk_distance<3>(raw<3>(a), 3, raw<3>(b), 3);
    const double exact = std::sqrt(2.0) * 1.5;  // from (0.5, 0.5) to (2, 2)
    expect_bracket(r, exact);
  }
  // Coplanar with the origin of A − B: a flat tetrahedron that must not be taken as a volume.
  {
    const Points<3> a{P3(0, 0, 0), P3(1, 0, 0), P3(0, 1, 0), P3(1, 1, 0)};
    const Points<3> b{P3(0.5, 0.5, 0.0)};
    const auto r = vb::gjk_distance<3>(raw<3>(a), 4, raw<3>(b), 1);
    EXPECT_TRUE(r.overlap);
    EXPECT_LE(r.upper, 2 * r.rounding + 1e-15);
  }
  // Far from the origin: rounding allowance relative to the coordinates.
  {
    const P3 off(1e6, -2e6, 5e5);
    const Points<3> a{off + P3(0, 0, 0), off + P3(1, 0, 0), off + P3(0, 1, 0)};
    const Points<3> b{off + P3(0, 0, 2), off + P3(1, 1, 3)};
    const auto r = vb::gjk_distance<3>(raw<3>(a), 3, raw<3>(b), 2);
    EXPECT_LE(r.lower, 2.0);
    EXPECT_GE(r.upper, 2.0);
    EXPECT_LE(r.upper - r.lower, 1e-8);
    EXPECT_GT(r.rounding, 0.0);
  }
}

TEST(GjkTest, InvalidInputAndLimits) {
  const Points<2> a{P2(0, 0), P2(1, 0)};
  const Points<2> b{P2(0, 3), P2(1, 4)};
  EXPECT_EQ(vb::gjk_distance<2>(raw<2>(a), 0, raw<2>(b), 2).status, vb::GjkStatus::kInvalidInput);
  EXPECT_EQ(vb::gjk_distance<2>(nullptr, 2, raw<2>(b), 2).status, vb::GjkStatus::kInvalidInput);
  Points<2> bad = b;
  bad[1](0) = NAN;
  const auto r_nan = vb::gjk_distance<2>(raw<2>(a), 2, raw<2>(bad), 2);
  EXPECT_EQ(r_nan.status, vb::GjkStatus::kInvalidInput);
  EXPECT_FALSE(r_nan.bounded());

  vb::GjkOptions o;
  o.max_iterations = 0;
  ASSERT_TRUE(o.validate().has_value());
  EXPECT_NE(o.validate()->find("max_iterations"), std::string::npos);
  EXPECT_EQ(vb::gjk_distance<2>(raw<2>(a), 2, raw<2>(b), 2, o).status,
            vb::GjkStatus::kInvalidInput);
  o = {};
  o.abs_tolerance = -1;
  EXPECT_NE(o.validate()->find("abs_tolerance"), std::string::npos);
  EXPECT_FALSE(vb::GjkOptions{}.validate().has_value());

  // One iteration: still a valid (wider) interval.
  o = {};
  o.max_iterations = 1;
  const auto r1 = vb::gjk_distance<2>(raw<2>(a), 2, raw<2>(b), 2, o);
  EXPECT_TRUE(r1.bounded());
  EXPECT_LE(r1.lower, 3.0 + 1e-14);
  EXPECT_GE(r1.upper, 3.0 - 1e-14);

  // stop_above: separation by 1 is certified at once, the exact value is not needed.
  o = {};
  o.stop_above = 1.0;
  const auto r2 = vb::gjk_distance<2>(raw<2>(a), 2, raw<2>(b), 2, o);
  EXPECT_EQ(r2.status, vb::GjkStatus::kStoppedAbove);
  EXPECT_GE(r2.lower, 1.0);
  EXPECT_GE(r2.upper, 3.0 - 1e-14);
}

TEST(GjkTest, WarmStartGivesTheSameDistance) {
  Rng rng(0x6a6b0004);
  for (int c = 0; c < 300; ++c) {
    Points<2> a = random_points<2>(rng, rng.integer(1, kMaxPoints), 1.0);
    Points<2> b = random_points<2>(rng, rng.integer(1, kMaxPoints), 1.0);
    for (auto& p : b) p += P2(2.5, 0.0);
    const auto cold = vb::gjk_distance<2>(raw<2>(a), static_cast<int>(a.size()), raw<2>(b),
                                          static_cast<int>(b.size()));
    const P2 guess(rng.uniform(-1, 1), rng.uniform(-1, 1));
    const auto warm = vb::gjk_distance<2>(raw<2>(a), static_cast<int>(a.size()), raw<2>(b),
                                          static_cast<int>(b.size()), {}, guess.data());
    EXPECT_NEAR(cold.upper, warm.upper, kWidth);
    EXPECT_NEAR(cold.lower, warm.lower, kWidth);
    const auto again = vb::gjk_distance<2>(raw<2>(a), static_cast<int>(a.size()), raw<2>(b),
                                           static_cast<int>(b.size()), {}, cold.direction.data());
    EXPECT_NEAR(cold.upper, again.upper, kWidth);
    EXPECT_LE(again.iterations, cold.iterations + 2);
  }
}

TEST(GjkTest, DenseWeightsAndMeanIndex) {
  const Points<2> a{P2(0, 0), P2(1, 0), P2(2, 0)};
  const Points<2> b{P2(1, 1), P2(1, 2)};
  const auto r = vb::gjk_distance<2>(raw<2>(a), 3, raw<2>(b), 2);
  expect_bracket(r, 1.0);
  double wa[3], wb[2];
  r.weights_a(wa, 3);
  r.weights_b(wb, 2);
  EXPECT_NEAR(wa[0] * 0 + wa[1] * 1 + wa[2] * 2, 1.0, 1e-14);  // x of point_a
  EXPECT_NEAR(wb[0], 1.0, 1e-14);
  EXPECT_NEAR(r.mean_index_a(), 1.0, 1e-14);  // point (1, 0): mean index 1 of 0..2
  EXPECT_NEAR(r.mean_index_b(), 0.0, 1e-14);
}
