// Certified curve distances and collision checks (distance.hpp) against dense sampling with an
// independent evaluator (explicit Bernstein sums, not de Casteljau), plus constructed cases whose
// minimum is known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "support/random_curves.hpp"
#include "vigil/bernstein/distance.hpp"

namespace vb = vigil::bernstein;
using vigil::test::Interval;
using vigil::test::Rng;

namespace {

constexpr double kTolerance = 1e-6;  // m; DistanceOptions default
constexpr int kMaxDegree = 12;
constexpr int kTemporalPairs = 2000;
constexpr int kSpatialPairs = 2000;
constexpr int kPointCases = 1000;
constexpr int kPolygonCases = 300;
constexpr int kDenseSamples = 10000;  // per curve, temporal and point references
constexpr int kGridSamples = 300;     // per curve, spatial reference grid
constexpr int kGoldenIterations = 80;
constexpr int kRefinementRounds = 12;
/// Reference evaluation error relative to the control-point magnitude.
constexpr double kEvalSlack = 1e-12;
/// Allowed floating-point allowance relative to the magnitude (sanity bound on `rounding`).
constexpr double kMaxRounding = 1e-9;

template <int Dim>
using Point = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using DynCurve = vb::Curve<Dim, vb::Dynamic>;

/// p(t) by the explicit Bernstein sum Σ C(n,k) s^k (1−s)^(n−k) c_k (independent of de Casteljau).
template <int Dim, int D>
Point<Dim> ref_eval(const vb::Curve<Dim, D>& c, double t) {
  const int n = c.degree();
  const double s = (t - c.t0()) / (c.tf() - c.t0()), u = 1.0 - s;
  double sp[32], up[32];
  sp[0] = up[0] = 1.0;
  for (int k = 1; k <= n; ++k) sp[k] = sp[k - 1] * s, up[k] = up[k - 1] * u;
  Point<Dim> p = Point<Dim>::Zero();
  double binom = 1.0;
  for (int k = 0; k <= n; ++k) {
    p += binom * sp[k] * up[n - k] * c.control_point(k);
    binom = binom * (n - k) / (k + 1);
  }
  return p;
}

/// Golden-section minimisation of a 1-D function on [lo, hi]; returns {argmin, min}.
template <class F>
std::pair<double, double> golden(F f, double lo, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < kGoldenIterations; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  return f1 < f2 ? std::pair{x1, f1} : std::pair{x2, f2};
}

struct Sampled {
  double min;  // smallest distance seen: sampled and refined, always a realised value
  double raw;  // smallest over the samples only
  double ta, tb;
};

/// min over kDenseSamples times of dist(t), refined by golden section around the best sample.
template <class F>
Sampled dense_1d(F dist, double lo, double hi) {
  Sampled r{INFINITY, INFINITY, lo, lo};
  int best = 0;
  for (int i = 0; i <= kDenseSamples; ++i) {
    const double t = lo + (hi - lo) * i / kDenseSamples;
    const double v = dist(t);
    if (v < r.raw) r.raw = v, best = i;
  }
  r.min = r.raw;
  r.ta = r.tb = lo + (hi - lo) * best / kDenseSamples;
  const double a = lo + (hi - lo) * std::max(best - 1, 0) / kDenseSamples;
  const double b = lo + (hi - lo) * std::min(best + 1, kDenseSamples) / kDenseSamples;
  const auto [t, v] = golden(dist, a, b);
  if (v < r.min) r.min = v, r.ta = r.tb = t;
  return r;
}

template <int Dim>
Sampled dense_temporal(const DynCurve<Dim>& a, const DynCurve<Dim>& b) {
  const double lo = std::max(a.t0(), b.t0()), hi = std::min(a.tf(), b.tf());
  return dense_1d([&](double t) { return (ref_eval(a, t) - ref_eval(b, t)).norm(); }, lo, hi);
}

/// 300 × 300 grid of (s, t), then alternating golden-section refinement around the best cell.
template <int Dim>
Sampled dense_spatial(const DynCurve<Dim>& a, const DynCurve<Dim>& b) {
  std::vector<Point<Dim>> pa(kGridSamples + 1), pb(kGridSamples + 1);
  auto ta = [&](int i) { return a.t0() + a.duration() * i / kGridSamples; };
  auto tb = [&](int j) { return b.t0() + b.duration() * j / kGridSamples; };
  for (int i = 0; i <= kGridSamples; ++i) pa[i] = ref_eval(a, ta(i)), pb[i] = ref_eval(b, tb(i));
  double best = INFINITY;
  int bi = 0, bj = 0;
  for (int i = 0; i <= kGridSamples; ++i)
    for (int j = 0; j <= kGridSamples; ++j) {
      const double v = (pa[i] - pb[j]).squaredNorm();
      if (v < best) best = v, bi = i, bj = j;
    }
  Sampled r{std::sqrt(best), std::sqrt(best), ta(bi), tb(bj)};
  double ha = a.duration() / kGridSamples, hb = b.duration() / kGridSamples;
  double s = r.ta, t = r.tb;
  for (int round = 0; round < kRefinementRounds; ++round) {
    const auto [s1, v1] = golden([&](double x) { return (ref_eval(a, x) - ref_eval(b, t)).norm(); },
                                 std::max(a.t0(), s - ha), std::min(a.tf(), s + ha));
    if (v1 < r.min) r.min = v1, s = s1, r.ta = s, r.tb = t;
    const auto [t1, v2] = golden([&](double x) { return (ref_eval(a, s) - ref_eval(b, x)).norm(); },
                                 std::max(b.t0(), t - hb), std::min(b.tf(), t + hb));
    if (v2 < r.min) r.min = v2, t = t1, r.ta = s, r.tb = t;
    ha *= 0.7, hb *= 0.7;
  }
  return r;
}

/// How far c moves when a time t is rounded to a double: a few ulp(t) times the speed bound
/// n·max‖Δc_k‖/duration (hodograph hull). Near t ≈ 1e5 s this is far from negligible for fast
/// curves, so "the upper bound is realised at the reported time" holds only up to it.
template <int Dim, int D>
double time_slack(const vb::Curve<Dim, D>& c, double t) {
  double step = 0.0;
  for (int k = 0; k < c.degree(); ++k)
    step = std::max(step, (c.control_point(k + 1) - c.control_point(k)).norm());
  return 4.0 * std::numeric_limits<double>::epsilon() * (std::abs(t) + c.duration()) * c.degree() *
         step / c.duration();
}

template <int Dim>
double magnitude(const DynCurve<Dim>& a, const DynCurve<Dim>& b) {
  return std::max({1.0, vigil::test::magnitude_of(a), vigil::test::magnitude_of(b)});
}

/// Certified interval [lower, upper] against a realised reference minimum `ref` (≥ true minimum)
/// and the sample-only minimum.
void expect_contains(const vb::Distance& d, const Sampled& ref, double mag) {
  ASSERT_TRUE(d.bounded()) << d.message;
  EXPECT_EQ(d.status, vb::BoundStatus::kConverged) << d.message;
  EXPECT_GE(d.lower, 0.0);
  EXPECT_LE(d.lower, ref.min + kEvalSlack * mag);
  EXPECT_LE(d.upper, ref.min + kTolerance + 2 * d.rounding + kEvalSlack * mag);
  EXPECT_LE(d.width(), kTolerance + 2 * d.rounding);
  EXPECT_LE(d.rounding, kMaxRounding * mag);
  EXPECT_TRUE(std::isfinite(d.lower) && std::isfinite(d.upper));
}

/// A random pair of curves with overlapping intervals, degrees 0–12, the same coordinate scale and
/// b shifted by up to 3 scales (so both crossing and separated pairs occur).
template <int Dim>
std::pair<DynCurve<Dim>, DynCurve<Dim>> random_pair(Rng& rng, bool overlap_intervals) {
  const double scale = vigil::test::random_scale(rng);
  const Interval ia = vigil::test::random_interval(rng);
  const Interval ib = overlap_intervals ? vigil::test::random_overlapping_interval(rng, ia)
                                        : vigil::test::random_interval(rng);
  auto pa =
      vigil::test::random_control_points<Dim, vb::Dynamic>(rng, rng.integer(0, kMaxDegree), scale);
  auto pb =
      vigil::test::random_control_points<Dim, vb::Dynamic>(rng, rng.integer(0, kMaxDegree), scale);
  Point<Dim> shift;
  for (int i = 0; i < Dim; ++i) shift(i) = rng.uniform(-3.0, 3.0) * scale;
  // Put b near a (random_control_points may add a far offset to either).
  const Point<Dim> move = pa.rowwise().mean() - pb.rowwise().mean() + shift;
  pb.colwise() += move;
  return {DynCurve<Dim>(pa, ia.t0, ia.tf), DynCurve<Dim>(pb, ib.t0, ib.tf)};
}

/// Soundness of a check against the reference: never satisfied when a sample violates d; a
/// violation's witness really is closer than d (by the independent evaluator).
/// `slack(ta, tb)`: evaluation and time-rounding allowance of a witness.
template <class Witness, class Slack>
void expect_sound(const vb::SeparationCheck& c, double d, const Sampled& ref, Witness witness,
                  Slack slack) {
  if (c.verdict == vb::Verdict::kSatisfied) {
    EXPECT_GE(ref.min, d - slack(ref.ta, ref.tb)) << "satisfied although a sample is closer than d";
    EXPECT_GE(c.margin, 0.0);
  }
  if (c.verdict == vb::Verdict::kViolated) {
    EXPECT_LT(witness(c.time_a, c.time_b), d + slack(c.time_a, c.time_b));
  }
}

template <int Dim>
void temporal_property(Rng& rng, int cases) {
  vb::DistanceOptions opts;
  int verdicts[3] = {0, 0, 0};  // satisfied, violated, undecided (Verdict order)
  for (int c = 0; c < cases; ++c) {
    const auto curves = random_pair<Dim>(rng, true);
    const auto& a = curves.first;
    const auto& b = curves.second;
    const double mag = magnitude(a, b);
    const Sampled ref = dense_temporal(a, b);
    const vb::Distance d = vb::temporal_distance(a, b, opts);
    SCOPED_TRACE("case " + std::to_string(c) + "\na: " + vigil::test::describe(a) +
                 "\nb: " + vigil::test::describe(b));
    expect_contains(d, ref, mag);
    EXPECT_DOUBLE_EQ(d.time_a, d.time_b);
    auto witness = [&](double t, double) { return (ref_eval(a, t) - ref_eval(b, t)).norm(); };
    auto slack = [&](double t, double) {
      return kEvalSlack * mag + time_slack(a, t) + time_slack(b, t);
    };
    // The upper bound is realised at the reported time (up to the time's rounding).
    EXPECT_LE(witness(d.time_a, d.time_b), d.upper + slack(d.time_a, d.time_b));
    // Clearly satisfied, clearly violated, and near the minimum.
    const double d_sat = std::max(0.0, d.lower - 3 * kTolerance);
    const double d_vio = d.upper + 3 * kTolerance;
    const double d_near = std::max(0.0, ref.min + rng.uniform(-2.0, 2.0) * kTolerance);
    for (double th : {d_sat, d_vio, d_near}) {
      const vb::SeparationCheck chk = vb::check_temporal_separation(a, b, th, opts);
      expect_sound(chk, th, ref, witness, slack);
      ++verdicts[static_cast<int>(chk.verdict)];
      if (th == d_sat) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kSatisfied);
      }
      if (th == d_vio) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kViolated);
      }
      if (ref.min < th - 2 * kTolerance) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kViolated);
      }
    }
  }
  // Both certain verdicts occur; near-threshold cases are decided too unless within rounding.
  EXPECT_GT(verdicts[0], cases / 2);
  EXPECT_GT(verdicts[1], cases / 2);
}

template <int Dim>
void spatial_property(Rng& rng, int cases) {
  vb::DistanceOptions opts;
  int verdicts[3] = {0, 0, 0};  // satisfied, violated, undecided (Verdict order)
  for (int c = 0; c < cases; ++c) {
    const auto curves = random_pair<Dim>(rng, false);
    const auto& a = curves.first;
    const auto& b = curves.second;
    const double mag = magnitude(a, b);
    const Sampled ref = dense_spatial(a, b);
    const vb::Distance d = vb::spatial_distance(a, b, opts);
    SCOPED_TRACE("case " + std::to_string(c) + "\na: " + vigil::test::describe(a) +
                 "\nb: " + vigil::test::describe(b));
    expect_contains(d, ref, mag);
    EXPECT_GE(d.time_a, a.t0());
    EXPECT_LE(d.time_a, a.tf());
    EXPECT_GE(d.time_b, b.t0());
    EXPECT_LE(d.time_b, b.tf());
    auto witness = [&](double s, double t) { return (ref_eval(a, s) - ref_eval(b, t)).norm(); };
    auto slack = [&](double s, double t) {
      return kEvalSlack * mag + time_slack(a, s) + time_slack(b, t);
    };
    EXPECT_LE(witness(d.time_a, d.time_b), d.upper + slack(d.time_a, d.time_b));
    const double d_sat = std::max(0.0, d.lower - 3 * kTolerance);
    const double d_vio = d.upper + 3 * kTolerance;
    const double d_near = std::max(0.0, ref.min + rng.uniform(-2.0, 2.0) * kTolerance);
    for (double th : {d_sat, d_vio, d_near}) {
      const vb::SeparationCheck chk = vb::check_spatial_separation(a, b, th, opts);
      expect_sound(chk, th, ref, witness, slack);
      ++verdicts[static_cast<int>(chk.verdict)];
      if (th == d_sat) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kSatisfied);
      }
      if (th == d_vio) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kViolated);
      }
      if (ref.min < th - 2 * kTolerance) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kViolated);
      }
    }
  }
  // Both certain verdicts occur; near-threshold cases are decided too unless within rounding.
  EXPECT_GT(verdicts[0], cases / 2);
  EXPECT_GT(verdicts[1], cases / 2);
}

template <int Dim>
void point_property(Rng& rng, int cases) {
  vb::DistanceOptions opts;
  for (int c = 0; c < cases; ++c) {
    const auto curves = random_pair<Dim>(rng, true);
    const auto& a = curves.first;
    const auto& b = curves.second;
    const Point<Dim> p = b.control_point(0);
    const double mag = magnitude(a, b);
    const Sampled ref =
        dense_1d([&](double t) { return (ref_eval(a, t) - p).norm(); }, a.t0(), a.tf());
    SCOPED_TRACE("case " + std::to_string(c) + "\na: " + vigil::test::describe(a));
    const vb::Distance d = vb::distance_to_point(a, p, opts);
    expect_contains(d, ref, mag);
    auto witness = [&](double t, double) { return (ref_eval(a, t) - p).norm(); };
    auto slack = [&](double t, double) { return kEvalSlack * mag + time_slack(a, t); };
    for (double th : {std::max(0.0, d.lower - 3 * kTolerance), d.upper + 3 * kTolerance,
                      std::max(0.0, ref.min + rng.uniform(-2.0, 2.0) * kTolerance)}) {
      const vb::SeparationCheck chk = vb::check_clearance(a, p, th, opts);
      expect_sound(chk, th, ref, witness, slack);
      if (ref.min < th - 2 * kTolerance) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kViolated);
      }
    }
    // Disc: distance clipped at 0; the clearance check is on ‖c − center‖ − radius ≥ d.
    const double radius = ref.min * rng.uniform(0.0, 2.0);
    const vb::Distance dd = vb::distance_to_disc(a, p, radius, opts);
    ASSERT_TRUE(dd.bounded());
    EXPECT_LE(dd.lower, std::max(0.0, ref.min - radius) + kEvalSlack * mag);
    EXPECT_LE(dd.upper,
              std::max(0.0, ref.min - radius) + kTolerance + 2 * dd.rounding + kEvalSlack * mag);
    const vb::SeparationCheck dc = vb::check_clearance(a, vb::Disc<Dim>{p, radius}, 0.0, opts);
    Sampled shifted = ref;
    shifted.min -= radius;
    expect_sound(
        dc, 0.0, shifted, [&](double t, double u) { return witness(t, u) - radius; }, slack);
    if (ref.min < radius - 2 * kTolerance) {
      EXPECT_EQ(dc.verdict, vb::Verdict::kViolated);
    }
  }
}

// ---- polygon reference --------------------------------------------------------------------------

double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double den = ab.squaredNorm();
  const double t = den > 0.0 ? std::clamp((p - a).dot(ab) / den, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

/// Exact distance from p to the hull of the columns of v (0 inside a triangle of them).
double point_polygon(const Eigen::Vector2d& p, const Eigen::Matrix2Xd& v) {
  const int n = static_cast<int>(v.cols());
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  double best = INFINITY;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) best = std::min(best, point_segment(p, v.col(i), v.col(j)));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const Eigen::Vector2d a = v.col(i), b = v.col(j), c = v.col(k);
        const double area = cross(b - a, c - a);
        if (area == 0.0) continue;
        const double s = area > 0 ? 1 : -1;
        if (s * cross(b - a, p - a) >= 0 && s * cross(c - b, p - b) >= 0 &&
            s * cross(a - c, p - c) >= 0)
          return 0.0;
      }
  return best;
}

}  // namespace

TEST(DistanceTest, TemporalContainsDenseMinimum2d) {
  Rng rng(0xd157a001);
  temporal_property<2>(rng, kTemporalPairs / 2);
}

TEST(DistanceTest, TemporalContainsDenseMinimum3d) {
  Rng rng(0xd157a002);
  temporal_property<3>(rng, kTemporalPairs / 2);
}

TEST(DistanceTest, SpatialContainsGridMinimum2d) {
  Rng rng(0xd157a003);
  spatial_property<2>(rng, kSpatialPairs / 2);
}

TEST(DistanceTest, SpatialContainsGridMinimum3d) {
  Rng rng(0xd157a004);
  spatial_property<3>(rng, kSpatialPairs / 2);
}

TEST(DistanceTest, PointAndDiscContainDenseMinimum) {
  Rng rng(0xd157a005);
  point_property<2>(rng, kPointCases / 2);
  point_property<3>(rng, kPointCases / 2);
}

TEST(DistanceTest, PolygonContainsDenseMinimum) {
  Rng rng(0xd157a006);
  vb::DistanceOptions opts;
  for (int c = 0; c < kPolygonCases; ++c) {
    const auto curves = random_pair<2>(rng, true);
    const auto& a = curves.first;
    const auto& b = curves.second;
    const double scale = std::max(
        1e-3,
        (b.control_points().rowwise().maxCoeff() - b.control_points().rowwise().minCoeff()).norm());
    Eigen::Matrix2Xd v(2, rng.integer(1, 7));
    for (int k = 0; k < v.cols(); ++k)
      v.col(k) =
          b.control_point(0) + scale * Eigen::Vector2d(rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double mag = std::max(magnitude(a, b), v.cwiseAbs().maxCoeff());
    const Sampled ref =
        dense_1d([&](double t) { return point_polygon(ref_eval(a, t), v); }, a.t0(), a.tf());
    SCOPED_TRACE("case " + std::to_string(c) + "\na: " + vigil::test::describe(a));
    const vb::Distance d = vb::distance_to_polygon(a, v, opts);
    expect_contains(d, ref, mag);
    auto witness = [&](double t, double) { return point_polygon(ref_eval(a, t), v); };
    auto slack = [&](double t, double) { return kEvalSlack * mag + time_slack(a, t); };
    EXPECT_LE(witness(d.time_a, 0.0), d.upper + slack(d.time_a, 0.0));
    for (double th : {std::max(0.0, d.lower - 3 * kTolerance), d.upper + 3 * kTolerance,
                      std::max(0.0, ref.min + rng.uniform(-2.0, 2.0) * kTolerance)}) {
      const vb::SeparationCheck chk = vb::check_clearance(a, vb::Polygon{v}, th, opts);
      expect_sound(chk, th, ref, witness, slack);
      if (ref.min < th - 2 * kTolerance) {
        EXPECT_EQ(chk.verdict, vb::Verdict::kViolated);
      }
    }
  }
}

TEST(DistanceTest, PolytopeDistance3d) {
  // Unit cube [−1, 1]³ (its 8 corners) against random lines and parabolas: exact point–box
  // distance ‖max(|p| − 1, 0)‖ as the reference.
  Rng rng(0xd157a007);
  Eigen::Matrix3Xd cube(3, 8);
  for (int k = 0; k < 8; ++k) cube.col(k) << (k & 1 ? 1 : -1), (k & 2 ? 1 : -1), (k & 4 ? 1 : -1);
  for (int c = 0; c < 100; ++c) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> cp(3, rng.integer(1, 3));
    for (int k = 0; k < cp.cols(); ++k)
      cp.col(k) << rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4);
    const DynCurve<3> a(cp, -1.0, 2.0);
    const Sampled ref = dense_1d(
        [&](double t) {
          return (ref_eval(a, t).cwiseAbs().array() - 1.0).max(0.0).matrix().norm();
        },
        a.t0(), a.tf());
    const vb::Distance d = vb::distance_to_polygon(a, cube);
    expect_contains(d, ref, 4.0);
  }
}

TEST(DistanceTest, CoincidentCurvesHaveDistanceZero) {
  Rng rng(0xd157a008);
  for (int c = 0; c < 50; ++c) {
    const auto a = vigil::test::random_curve<2, vb::Dynamic>(rng, 0, kMaxDegree);
    const vb::Distance t = vb::temporal_distance(a, a);
    EXPECT_EQ(t.lower, 0.0);
    EXPECT_LE(t.upper, kTolerance);
    const vb::Distance s = vb::spatial_distance(a, a);
    EXPECT_EQ(s.lower, 0.0);
    EXPECT_LE(s.upper, kTolerance);
    // The same path flown on another interval: spatially coincident, temporally not.
    const DynCurve<2> later(a.control_points(), a.t0() + 7.0, a.tf() + 9.0);
    const vb::Distance s2 = vb::spatial_distance(a, later);
    EXPECT_EQ(s2.lower, 0.0);
    EXPECT_LE(s2.upper, kTolerance);
    EXPECT_EQ(vb::check_temporal_separation(a, a, 1e-3).verdict, vb::Verdict::kViolated);
    EXPECT_EQ(vb::check_spatial_separation(a, later, 1e-3).verdict, vb::Verdict::kViolated);
  }
}

TEST(DistanceTest, TouchingExactlyAtThresholdIsNeverViolated) {
  // Parabola y = x² (control points exact on [−1, 1]) and the line y = −d: closest at x = 0 with
  // distance exactly d, temporally (same t) and spatially.
  const double d = 0.5;
  Eigen::Matrix<double, 2, 3> pp;
  pp << -1, 0, 1, 1, -1, 1;
  const vb::Curve<2, 2> parabola(pp, -1.0, 1.0);
  Eigen::Matrix<double, 2, 2> lp;
  lp << -1, 1, -d, -d;
  const vb::Curve<2, 1> line(lp, -1.0, 1.0);
  for (const auto& chk : {vb::check_temporal_separation(parabola, line, d),
                          vb::check_spatial_separation(parabola, line, d)}) {
    EXPECT_NE(chk.verdict, vb::Verdict::kViolated);
    EXPECT_LE(chk.bounds.lower, d);
  }
  EXPECT_EQ(vb::check_temporal_separation(parabola, line, d - 1e-3).verdict,
            vb::Verdict::kSatisfied);
  EXPECT_EQ(vb::check_spatial_separation(parabola, line, d - 1e-3).verdict,
            vb::Verdict::kSatisfied);
  EXPECT_EQ(vb::check_temporal_separation(parabola, line, d + 1e-3).verdict,
            vb::Verdict::kViolated);
  EXPECT_EQ(vb::check_spatial_separation(parabola, line, d + 1e-3).verdict, vb::Verdict::kViolated);
  const vb::Distance t = vb::temporal_distance(parabola, line);
  EXPECT_LE(t.lower, d);
  EXPECT_GE(t.upper, d);
  EXPECT_LE(t.width(), kTolerance + 2 * t.rounding);
  const vb::Distance s = vb::spatial_distance(parabola, line);
  EXPECT_LE(s.lower, d);
  EXPECT_GE(s.upper, d);
  EXPECT_NEAR(s.time_a, 0.0, 1e-3);

  // A translated copy (exact offsets): ‖a(t) − b(t)‖ = d for every t.
  Eigen::Matrix<double, 3, 5> cp;
  cp << 0, 0.25, 1, 1.5, 2, 0, 1, -1, 0.5, 0, 0, 0.125, 0.5, 1, 0;
  const vb::Curve<3, 4> a(cp, 3.0, 5.0);
  const vb::Curve<3, 4> b = a.translated(Eigen::Vector3d(0, 0, d));
  EXPECT_NE(vb::check_temporal_separation(a, b, d).verdict, vb::Verdict::kViolated);
  EXPECT_EQ(vb::check_temporal_separation(a, b, d - 1e-6).verdict, vb::Verdict::kSatisfied);
  EXPECT_EQ(vb::check_temporal_separation(a, b, d + 1e-6).verdict, vb::Verdict::kViolated);
  // Spatially the paths (a planar-ish curve and its copy shifted along z) are d apart with a
  // continuum of closest pairs: a hard case for the pair search.
  Eigen::Matrix<double, 3, 5> flat = cp;
  flat.row(2).setZero();
  const vb::Curve<3, 4> f(flat, 3.0, 5.0);
  const vb::Distance sp = vb::spatial_distance(f, f.translated(Eigen::Vector3d(0, 0, d)));
  EXPECT_EQ(sp.status, vb::BoundStatus::kConverged);
  EXPECT_LE(sp.lower, d);
  EXPECT_GE(sp.upper, d);
  EXPECT_LE(sp.width(), kTolerance + 2 * sp.rounding);

  // Disc touched from outside: Eq. 23 with d = 0 allows touching, never reports a violation.
  Eigen::Matrix<double, 2, 2> tangent;
  tangent << -2, 2, 1, 1;  // y = 1, tangent to the unit circle at (0, 1)
  const vb::Curve<2, 1> tl(tangent, 0.0, 4.0);
  EXPECT_NE(vb::check_clearance(tl, vb::Disc<2>{Eigen::Vector2d::Zero(), 1.0}, 0.0).verdict,
            vb::Verdict::kViolated);
  EXPECT_EQ(vb::check_clearance(tl, vb::Disc<2>{Eigen::Vector2d::Zero(), 0.999}, 0.0).verdict,
            vb::Verdict::kSatisfied);
  EXPECT_EQ(vb::check_clearance(tl, vb::Disc<2>{Eigen::Vector2d::Zero(), 1.001}, 0.0).verdict,
            vb::Verdict::kViolated);
  const vb::Distance disc = vb::distance_to_disc(tl, Eigen::Vector2d::Zero(), 1.0);
  EXPECT_EQ(disc.lower, 0.0);
  EXPECT_LE(disc.upper, kTolerance);
  // Polygon touched along an edge.
  Eigen::Matrix2Xd square(2, 4);
  square << -1, 1, 1, -1, -1, -1, 0, 0;
  const vb::Distance ps = vb::distance_to_polygon(tl, square);
  EXPECT_LE(ps.lower, 1.0);
  EXPECT_GE(ps.upper, 1.0);
  EXPECT_NE(vb::check_clearance(tl, vb::Polygon{square}, 1.0).verdict, vb::Verdict::kViolated);
}

TEST(DistanceTest, CrossingAndParallelCurves) {
  // An X: a(t) = (t, t), b(t) = (t, −t) on [−1, 1] meet at t = 0.
  Eigen::Matrix<double, 2, 2> pa, pb;
  pa << -1, 1, -1, 1;
  pb << -1, 1, 1, -1;
  const vb::Curve<2, 1> a(pa, -1.0, 1.0), b(pb, -1.0, 1.0);
  const vb::Distance t = vb::temporal_distance(a, b);
  EXPECT_EQ(t.lower, 0.0);
  EXPECT_LE(t.upper, kTolerance);
  EXPECT_NEAR(t.time_a, 0.0, 1e-6);
  const vb::Distance s = vb::spatial_distance(a, b);
  EXPECT_EQ(s.lower, 0.0);
  EXPECT_LE(s.upper, kTolerance);
  const auto chk = vb::check_temporal_separation(a, b, 0.1);
  EXPECT_EQ(chk.verdict, vb::Verdict::kViolated);
  EXPECT_LT(chk.distance, 0.1);
  EXPECT_LT((a(chk.time_a) - b(chk.time_a)).norm(), 0.1);

  // Meeting at t* = 1.234567 s with kilometre-scale coordinates: the squared-distance polynomial
  // alone resolves only ≈ 1e-7 × 2 km near 0; the result must still be within the tolerance.
  {
    const double ts = 1.234567;
    const Eigen::Vector2d w(200.0, -300.0);
    Eigen::Matrix<double, 2, 2> ka, kb;
    ka << -700, 1300, -650, 1410;
    kb.col(0) = ka.col(0) + (0.0 - ts) * w;
    kb.col(1) = ka.col(1) + (3.0 - ts) * w;
    const vb::Curve<2, 1> fa(ka, 0.0, 3.0), fb(kb, 0.0, 3.0);
    const vb::Distance k = vb::temporal_distance(fa, fb);
    EXPECT_EQ(k.status, vb::BoundStatus::kConverged);
    EXPECT_EQ(k.lower, 0.0);
    EXPECT_LE(k.upper, kTolerance);
    EXPECT_LE(k.rounding, kMaxRounding * 2000.0);
    EXPECT_NEAR(k.time_a, ts, 1e-6);
    const vb::Distance kp = vb::distance_to_point(fa, fa(ts));
    EXPECT_LE(kp.upper, kTolerance);
  }

  // Crossing at an irrational point in time and space: quadratics in 3-D.
  Rng rng(0xd157a009);
  for (int c = 0; c < 100; ++c) {
    const Eigen::Vector3d x(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    Eigen::Matrix3d qa, qb;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) qa(i, k) = rng.uniform(-2, 2), qb(i, k) = rng.uniform(-2, 2);
    DynCurve<3> ca(qa, 0.0, 3.0), cb(qb, -1.0, 4.0);
    // Make both pass through x: at t = 1.3 for a, t = 2.1 for b.
    ca = ca.translated(x - ca(1.3));
    cb = cb.translated(x - cb(2.1));
    const vb::Distance sd = vb::spatial_distance(ca, cb);
    EXPECT_EQ(sd.lower, 0.0);
    EXPECT_LE(sd.upper, kTolerance);
    EXPECT_EQ(vb::check_spatial_separation(ca, cb, 1e-4).verdict, vb::Verdict::kViolated);
  }

  // Parallel lines 1 apart, on different intervals.
  Eigen::Matrix<double, 2, 2> la, lb;
  la << 0, 10, 0, 0;
  lb << -3, 4, 1, 1;
  const vb::Curve<2, 1> l1(la, 0.0, 10.0), l2(lb, 2.0, 9.0);
  const vb::Distance ps = vb::spatial_distance(l1, l2);
  EXPECT_NEAR(ps.lower, 1.0, kTolerance);
  EXPECT_NEAR(ps.upper, 1.0, kTolerance);
  const vb::Distance pt = vb::temporal_distance(l1, l2);
  // At t ∈ [2, 9]: a = (t, 0), b = (−3 + (t − 2), 1): dx = 5, distance √26.
  EXPECT_NEAR(pt.lower, std::sqrt(26.0), kTolerance);
  EXPECT_NEAR(pt.upper, std::sqrt(26.0), kTolerance);
}

TEST(DistanceTest, DegreeZeroAndOne) {
  // Constant points.
  const vb::Curve<3, 0> p(Eigen::Vector3d(1, 2, 3), 0.0, 1.5),
      q(Eigen::Vector3d(1, 2, 5), 1.0, 2.0);
  for (const vb::Distance& d : {vb::temporal_distance(p, q), vb::spatial_distance(p, q),
                                vb::distance_to_point(p, Eigen::Vector3d(1, 2, 5))}) {
    EXPECT_NEAR(d.lower, 2.0, 1e-12);
    EXPECT_NEAR(d.upper, 2.0, 1e-12);
  }
  EXPECT_NEAR(vb::distance_to_disc(p, Eigen::Vector3d(1, 2, 5), 0.5).lower, 1.5, 1e-12);
  EXPECT_EQ(vb::distance_to_disc(p, Eigen::Vector3d(1, 2, 5), 2.5).upper, 0.0);
  // Segment against a point: closest interior point.
  Eigen::Matrix<double, 2, 2> s;
  s << 0, 4, 0, 0;
  const vb::Curve<2, 1> seg(s, 10.0, 14.0);
  const vb::Distance d = vb::distance_to_point(seg, Eigen::Vector2d(1, 3));
  EXPECT_NEAR(d.lower, 3.0, kTolerance);
  EXPECT_NEAR(d.upper, 3.0, kTolerance);
  EXPECT_NEAR(d.time_a, 11.0, 1e-3);
  // Point arguments accept Eigen expressions.
  EXPECT_NEAR(vb::distance_to_point(seg, Eigen::Vector2d::UnitY() * 3.0).upper, 3.0, kTolerance);
  EXPECT_EQ(vb::check_clearance(seg, Eigen::Vector2d(1, 1) + Eigen::Vector2d(0, 2), 2.5).verdict,
            vb::Verdict::kSatisfied);
  // Degree 0 against a segment, spatially.
  const vb::Curve<2, 0> pt(Eigen::Vector2d(5, 1), 0.0, 1.0);
  const vb::Distance sd = vb::spatial_distance(seg, pt);
  EXPECT_NEAR(sd.lower, std::sqrt(2.0), kTolerance);
  EXPECT_NEAR(sd.upper, std::sqrt(2.0), kTolerance);
  EXPECT_NEAR(sd.time_a, 14.0, 1e-9);
}

TEST(DistanceTest, FixedAndDynamicDegreesAgree) {
  Rng rng(0xd157a00a);
  for (int c = 0; c < 30; ++c) {
    const Interval ia = vigil::test::random_interval(rng);
    const auto a = vigil::test::random_curve_on<2, 4>(rng, ia, 4);
    const auto b = vigil::test::random_curve_on<2, 7>(
        rng, vigil::test::random_overlapping_interval(rng, ia), 7);
    const DynCurve<2> ad(a), bd(b);
    EXPECT_EQ(vb::temporal_distance(a, b).upper, vb::temporal_distance(ad, bd).upper);
    EXPECT_EQ(vb::spatial_distance(a, b).upper, vb::spatial_distance(ad, bd).upper);
  }
}

TEST(DistanceTest, FarFromTheOriginAndTranslationInvariance) {
  Rng rng(0xd157a00b);
  for (int c = 0; c < 40; ++c) {
    const auto curves = random_pair<3>(rng, true);
    const auto& a = curves.first;
    const auto& b = curves.second;
    const Eigen::Vector3d off(3e4, -2e4, 1e3);
    const vb::Distance t0 = vb::temporal_distance(a, b),
                       t1 = vb::temporal_distance(a.translated(off), b.translated(off));
    const vb::Distance s0 = vb::spatial_distance(a, b),
                       s1 = vb::spatial_distance(a.translated(off), b.translated(off));
    // Both intervals contain the same minimum (up to the translation's own rounding).
    const double slack = 1e-11 * off.norm();
    EXPECT_LE(t1.lower, t0.upper + slack);
    EXPECT_LE(t0.lower, t1.upper + slack);
    EXPECT_LE(s1.lower, s0.upper + slack);
    EXPECT_LE(s0.lower, s1.upper + slack);
    EXPECT_EQ(t1.status, vb::BoundStatus::kConverged);
    EXPECT_EQ(s1.status, vb::BoundStatus::kConverged);
  }
}

TEST(DistanceTest, InvalidInputAndLimits) {
  Eigen::Matrix<double, 2, 2> la;
  la << 0, 1, 0, 0;
  const vb::Curve<2, 1> a(la, 0.0, 1.0), b(la, 2.0, 3.0), c(la, 1.0, 2.0);
  const vb::Distance none = vb::temporal_distance(a, b);
  EXPECT_EQ(none.status, vb::BoundStatus::kInvalidInput);
  EXPECT_NE(none.message.find("no common time"), std::string::npos);
  EXPECT_FALSE(none.bounded());
  EXPECT_EQ(vb::check_temporal_separation(a, b, 1.0).verdict, vb::Verdict::kUndecided);
  // One shared instant: the distance at t = 1 between a(1) = (1, 0) and c(1) = (0, 0).
  const vb::Distance instant = vb::temporal_distance(a, c);
  EXPECT_EQ(instant.status, vb::BoundStatus::kConverged);
  EXPECT_NEAR(instant.lower, 1.0, 1e-12);
  EXPECT_NEAR(instant.upper, 1.0, 1e-12);
  EXPECT_EQ(vb::check_temporal_separation(a, c, 0.5).verdict, vb::Verdict::kSatisfied);
  EXPECT_EQ(vb::check_temporal_separation(a, c, 1.5).verdict, vb::Verdict::kViolated);

  vb::DistanceOptions bad;
  bad.tolerance = 0.0;
  ASSERT_TRUE(bad.validate().has_value());
  EXPECT_NE(bad.validate()->find("tolerance"), std::string::npos);
  EXPECT_EQ(vb::spatial_distance(a, b, bad).status, vb::BoundStatus::kInvalidInput);
  EXPECT_NE(vb::temporal_distance(a, c, bad).message.find("DistanceOptions.tolerance"),
            std::string::npos);
  bad = {};
  bad.max_iterations = 0;
  EXPECT_NE(bad.validate()->find("max_iterations"), std::string::npos);
  EXPECT_FALSE(vb::DistanceOptions{}.validate().has_value());

  const auto neg = vb::check_spatial_separation(a, b, -1.0);
  EXPECT_EQ(neg.verdict, vb::Verdict::kUndecided);
  EXPECT_EQ(neg.bounds.status, vb::BoundStatus::kInvalidInput);
  EXPECT_NE(neg.bounds.message.find("separation d"), std::string::npos);
  EXPECT_EQ(vb::check_clearance(a, Eigen::Vector2d(0, 0), NAN).bounds.status,
            vb::BoundStatus::kInvalidInput);
  EXPECT_EQ(vb::distance_to_disc(a, Eigen::Vector2d(0, 0), -1.0).status,
            vb::BoundStatus::kInvalidInput);
  EXPECT_EQ(vb::distance_to_polygon(a, Eigen::Matrix2Xd(2, 0)).status,
            vb::BoundStatus::kInvalidInput);
  EXPECT_EQ(vb::distance_to_point(a, Eigen::Vector2d(NAN, 0)).status,
            vb::BoundStatus::kInvalidInput);

  Eigen::Matrix<double, 2, 2> huge = la;
  huge(0, 1) = 1e200;
  const vb::Curve<2, 1> h(huge, 0.0, 1.0);
  EXPECT_EQ(vb::spatial_distance(a, h).status, vb::BoundStatus::kInvalidInput);
  EXPECT_NE(vb::temporal_distance(a, h).message.find("1e150"), std::string::npos);

  // d = 0 is trivially satisfied, even for touching curves.
  EXPECT_EQ(vb::check_spatial_separation(a, a, 0.0).verdict, vb::Verdict::kSatisfied);
  EXPECT_EQ(vb::check_temporal_separation(a, a, 0.0).verdict, vb::Verdict::kSatisfied);

  // Iteration limit: a valid but wide interval, flagged.
  Rng rng(0xd157a00c);
  vb::DistanceOptions one;
  one.max_iterations = 1;
  for (int k = 0; k < 20; ++k) {
    const auto curves = random_pair<2>(rng, true);
    const auto& p = curves.first;
    const auto& q = curves.second;
    const Sampled ref = dense_spatial(p, q);
    const vb::Distance d = vb::spatial_distance(p, q, one);
    ASSERT_TRUE(d.bounded());
    EXPECT_LE(d.lower, ref.min + kEvalSlack * magnitude(p, q));
    if (d.status == vb::BoundStatus::kToleranceNotReached) {
      EXPECT_FALSE(d.message.empty());
    }
    const auto chk = vb::check_spatial_separation(p, q, 0.5 * d.lower, one);
    EXPECT_NE(chk.verdict, vb::Verdict::kViolated);
  }
}
