/// \file
/// Google Benchmark of the certified minimum-distance queries of distance.hpp (and the GJK hull
/// distance they rest on), linked into vigil_bench_kernel. Names read "op/tolerance/degree".
///
/// Inputs model two UAVs flying near each other: a is a random smooth 2-D path on [12.5, 42.5] s
/// (bench_common.hpp) and b = a + a random smooth offset that starts 5–40 m away and drifts by a
/// few m/s, so that the closest approach ranges from a near-miss to a crossing. Sixteen such pairs
/// are cycled. Points for distance_to_point lie within 40 m of the path's start. The separation
/// checks use, per pair, d = 0.9 × the certified minimum distance (satisfied) or 1.1 × it + 0.1 m
/// (violated). Counter "nodes": mean sub-intervals (temporal) or split nodes (spatial) per query.
///
/// Acceptance target (issue): minimum distance between two degree-10 curves to 1e-6 < 50 µs.

#include <cmath>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "vigil/bernstein/distance.hpp"
#include "vigil/bernstein/gjk.hpp"

namespace vigil::bench {
namespace {

using namespace vigil::bernstein;

struct Pair {
  Curve<2> a;
  Curve<2> b;
};

std::vector<Pair> pair_pool(int n, std::uint64_t seed = kSeed + 20) {
  Rng rng(seed);
  std::vector<Pair> out;
  out.reserve(kCurvePool);
  for (int i = 0; i < kCurvePool; ++i) {
    const Eigen::Matrix<double, 2, Eigen::Dynamic> a = smooth_points<2>(rng, n);
    Eigen::Matrix<double, 2, Eigen::Dynamic> offset(2, n + 1);
    const double r = uniform(rng, 5.0, 40.0);
    const double phi = uniform(rng, 0.0, 6.283185307179586);
    Eigen::Vector2d v(uniform(rng, -3.0, 3.0), uniform(rng, -3.0, 3.0));
    offset.col(0) = Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi));
    const double dt = (kTf - kT0) / n;
    for (int k = 1; k <= n; ++k) {
      v += Eigen::Vector2d(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0));
      offset.col(k) = offset.col(k - 1) + v * dt;
    }
    out.push_back({Curve<2>(a, kT0, kTf), Curve<2>(a + offset, kT0, kTf)});
  }
  return out;
}

DistanceOptions options_with(double tolerance) {
  DistanceOptions o;
  o.tolerance = tolerance;
  return o;
}

void report_iterations(benchmark::State& state, double total) {
  state.counters["nodes"] = benchmark::Counter(total, benchmark::Counter::kAvgIterations);
}

template <int N>
void bm_temporal(benchmark::State& state, double tolerance) {
  const auto ps = pair_pool(N);
  const DistanceOptions o = options_with(tolerance);
  unsigned i = 0;
  double total = 0;
  for (auto _ : state) {
    const Pair& p = ps[i % kCurvePool];
    const Distance d = temporal_distance(p.a, p.b, o);
    benchmark::DoNotOptimize(d.lower);
    total += d.iterations;
    ++i;
  }
  report_iterations(state, total);
}

template <int N>
void bm_spatial(benchmark::State& state, double tolerance) {
  const auto ps = pair_pool(N);
  const DistanceOptions o = options_with(tolerance);
  unsigned i = 0;
  double total = 0;
  for (auto _ : state) {
    const Pair& p = ps[i % kCurvePool];
    const Distance d = spatial_distance(p.a, p.b, o);
    benchmark::DoNotOptimize(d.lower);
    total += d.iterations;
    ++i;
  }
  report_iterations(state, total);
}

template <int N>
void bm_point(benchmark::State& state, double tolerance) {
  const auto cs = curve_pool<2, Dynamic>(N);
  Rng rng(kSeed + 21);
  std::vector<Eigen::Vector2d> points;
  for (const auto& c : cs)
    points.push_back(c.start() + Eigen::Vector2d(uniform(rng, -40, 40), uniform(rng, -40, 40)));
  const DistanceOptions o = options_with(tolerance);
  unsigned i = 0;
  double total = 0;
  for (auto _ : state) {
    const unsigned k = i % kCurvePool;
    const Distance d = distance_to_point(cs[k], points[k], o);
    benchmark::DoNotOptimize(d.lower);
    total += d.iterations;
    ++i;
  }
  report_iterations(state, total);
}

template <int N>
void bm_separation(benchmark::State& state, double tolerance, bool satisfied) {
  const auto ps = pair_pool(N);
  const DistanceOptions o = options_with(tolerance);
  std::vector<double> ds;
  for (const Pair& p : ps) {
    const Distance d = temporal_distance(p.a, p.b, options_with(1e-9));
    ds.push_back(satisfied ? 0.9 * d.lower : 1.1 * d.upper + 0.1);
  }
  unsigned i = 0;
  double total = 0;
  for (auto _ : state) {
    const unsigned k = i % kCurvePool;
    const SeparationCheck c = check_temporal_separation(ps[k].a, ps[k].b, ds[k], o);
    benchmark::DoNotOptimize(c.verdict);
    total += c.bounds.iterations;
    ++i;
  }
  report_iterations(state, total);
}

/// GJK distance of the two control polygons (the lower bound of one spatial node).
template <int N>
void bm_gjk(benchmark::State& state) {
  const auto ps = pair_pool(N);
  unsigned i = 0;
  for (auto _ : state) {
    const Pair& p = ps[i % kCurvePool];
    const GjkResult<2> g =
        gjk_distance<2>(p.a.control_points().data(), N + 1, p.b.control_points().data(), N + 1);
    benchmark::DoNotOptimize(g.lower);
    ++i;
  }
}

// ---- registration -------------------------------------------------------------------------------

template <int N, class Bm>
void add_one(const std::string& op, const char* tol_name, double tol, Bm bm) {
  benchmark::RegisterBenchmark(
      label(op + "/" + tol_name, N).c_str(),
      [tol, bm](benchmark::State& s) { bm.template operator()<N>(s, tol); });
}

/// op/tol1e-6/{5,10,20} then op/tol1e-9/{5,10,20}; bm is a lambda template <int N>(state, tol).
template <class Bm>
void add_all(const std::string& op, Bm bm) {
  add_one<5>(op, "tol1e-6", 1e-6, bm);
  add_one<10>(op, "tol1e-6", 1e-6, bm);
  add_one<20>(op, "tol1e-6", 1e-6, bm);
  add_one<5>(op, "tol1e-9", 1e-9, bm);
  add_one<10>(op, "tol1e-9", 1e-9, bm);
  add_one<20>(op, "tol1e-9", 1e-9, bm);
}

[[maybe_unused]] const bool registered = [] {
  add_all("temporal_distance", []<int N>(benchmark::State& s, double t) { bm_temporal<N>(s, t); });
  add_all("spatial_distance", []<int N>(benchmark::State& s, double t) { bm_spatial<N>(s, t); });
  add_all("distance_to_point", []<int N>(benchmark::State& s, double t) { bm_point<N>(s, t); });
  add_all("check_temporal_separation_ok",
          []<int N>(benchmark::State& s, double t) { bm_separation<N>(s, t, true); });
  add_all("check_temporal_separation_violated",
          []<int N>(benchmark::State& s, double t) { bm_separation<N>(s, t, false); });
  benchmark::RegisterBenchmark(label("gjk_control_polygons/raw", 5).c_str(), &bm_gjk<5>);
  benchmark::RegisterBenchmark(label("gjk_control_polygons/raw", 10).c_str(), &bm_gjk<10>);
  benchmark::RegisterBenchmark(label("gjk_control_polygons/raw", 20).c_str(), &bm_gjk<20>);
  return true;
}();

}  // namespace
}  // namespace vigil::bench
