/// \file
/// Google Benchmark of the Bernstein kernel: every curve operation at degrees 5, 10 and 20 (2-D
/// curves unless the operation is 1-D), in fixed-degree (stack) and dynamic-degree (heap) storage,
/// plus the certified bounds. Names read "op/storage/degree"; "raw" entries call the
/// allocation-free routines of binomial.hpp / bounds.hpp directly on coefficient arrays. Binary
/// operations take operands of different degrees: sum/difference add a degree-n curve on
/// [12.5, 42.5] s and a degree-n/2 curve on [20, 50] s; product_1d multiplies degrees n and n/2;
/// dot/cross multiply two degree-n curves. Certified searches use tolerance 1e-9 and report the
/// mean number of sub-intervals examined.
///
///   vigil_bench_kernel --benchmark_min_time=0.2
///   vigil_bench_kernel --benchmark_filter='minimum' --benchmark_repetitions=5
///   vigil_bench_kernel --benchmark_out=kernel.json --benchmark_out_format=json
/// (not --benchmark_format=csv: Google Benchmark's CSV reporter aborts when, as here, only some
/// benchmarks have user counters.)
///
/// Acceptance targets (issue): eval/fixed/10 < 50 ns, elevate10 of a degree-10 curve < 300 ns,
/// certified minimum of a degree-30 polynomial to 1e-9 < 10 µs (distance: bench_distance.cpp).

#include <algorithm>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "vigil/bernstein/binomial.hpp"
#include "vigil/bernstein/bounds.hpp"
#include "vigil/bernstein/curve.hpp"
#include "vigil/bernstein/rational.hpp"

namespace vigil::bench {
namespace {

using namespace vigil::bernstein;

/// Degree template argument: N in fixed storage, Dynamic otherwise.
template <int N, bool Fixed>
inline constexpr int kDeg = Fixed ? N : Dynamic;

/// The second operand of binary operations has a lower degree (different degrees on purpose).
constexpr int half(int n) {
  return n / 2;
}

// ---- evaluation ---------------------------------------------------------------------------------

template <int N, bool F>
struct Eval {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    const auto ts = time_pool(kT0, kTf);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool](ts[i % kTimePool]));
      ++i;
    }
  }
};

template <int N, bool F>
struct Eval100 {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    std::vector<double> t(100);
    Rng rng(kSeed + 3);
    for (double& x : t) x = uniform(rng, kT0, kTf);
    std::sort(t.begin(), t.end());
    const Eigen::VectorXd times = Eigen::Map<const Eigen::VectorXd>(t.data(), 100);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool](times));
      ++i;
    }
    state.SetItemsProcessed(state.iterations() * 100);
  }
};

/// The same 100 evaluations as Eval100, but by 100 single-time calls (reference for the batch
/// overload: it should never be slower than this).
template <int N, bool F>
struct Eval100Loop {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    std::vector<double> t(100);
    Rng rng(kSeed + 3);
    for (double& x : t) x = uniform(rng, kT0, kTf);
    std::sort(t.begin(), t.end());
    Eigen::Matrix<double, 2, Eigen::Dynamic> out(2, 100);
    unsigned i = 0;
    for (auto _ : state) {
      const auto& c = cs[i % kCurvePool];
      for (int j = 0; j < 100; ++j) out.col(j) = c(t[j]);
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
      ++i;
    }
    state.SetItemsProcessed(state.iterations() * 100);
  }
};

// ---- calculus -----------------------------------------------------------------------------------

template <int N, bool F>
struct Derivative {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].derivative());
      ++i;
    }
  }
};

template <int N, bool F>
struct DerivativeAt {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    const auto ts = time_pool(kT0, kTf);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].derivative_at(ts[i % kTimePool], 1));
      ++i;
    }
  }
};

template <int N, bool F>
struct Antiderivative {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].antiderivative());
      ++i;
    }
  }
};

template <int N, bool F>
struct Integral {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].integral());
      ++i;
    }
  }
};

// ---- elevation ----------------------------------------------------------------------------------

/// Compile-time elevation elevate<10>() (fixed degree: cached matrix; dynamic: elevate_raw).
template <int N, bool F>
struct ElevateStatic {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].template elevate<10>());
      ++i;
    }
  }
};

/// Run-time elevation elevate(10) (always a dynamic-degree result).
template <int N, bool F>
struct ElevateDynamic {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].elevate(10));
      ++i;
    }
  }
};

/// elevate_raw by 10 into a preallocated buffer (no allocation, no validation).
template <int N>
struct ElevateRaw {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, N>(N);
    std::vector<double> out(2 * (N + 11));
    unsigned i = 0;
    for (auto _ : state) {
      elevate_raw(cs[i % kCurvePool].control_points().data(), 2, N, N + 10, 2, out.data(), 2);
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
      ++i;
    }
  }
};

// ---- subdivision --------------------------------------------------------------------------------

template <int N, bool F>
struct Split {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    const auto ts = time_pool(kT0 + 0.3, kTf - 0.3);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].split(ts[i % kTimePool]));
      ++i;
    }
  }
};

template <int N, bool F>
struct Restrict {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    const double w = kTf - kT0;
    const auto as = time_pool(kT0 + 0.01 * w, kT0 + 0.4 * w, kSeed + 4);
    const auto bs = time_pool(kT0 + 0.6 * w, kTf - 0.01 * w, kSeed + 5);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cs[i % kCurvePool].restrict(as[i % kTimePool], bs[i % kTimePool]));
      ++i;
    }
  }
};

// ---- algebra ------------------------------------------------------------------------------------

/// a + b (or a − b), deg a = N on [12.5, 42.5], deg b = N/2 on [20, 50]: both are restricted to
/// [20, 42.5], b is elevated to N, then added.
template <int N, bool F, bool Subtract>
struct SumOrDifference {
  static void run(benchmark::State& state) {
    const auto as = curve_pool<2, kDeg<N, F>>(N);
    const auto bs = curve_pool<2, kDeg<half(N), F>>(half(N), kSeed + 6, 20.0, 50.0);
    unsigned i = 0;
    for (auto _ : state) {
      if constexpr (Subtract) {
        benchmark::DoNotOptimize(difference(as[i % kCurvePool], bs[(i + 5) % kCurvePool]));
      } else {
        benchmark::DoNotOptimize(sum(as[i % kCurvePool], bs[(i + 5) % kCurvePool]));
      }
      ++i;
    }
  }
};
template <int N, bool F>
using Sum = SumOrDifference<N, F, false>;
template <int N, bool F>
using Difference = SumOrDifference<N, F, true>;

/// 1-D product of degrees N and N/2 on the same interval (degree 3N/2).
template <int N, bool F>
struct Product {
  static void run(benchmark::State& state) {
    const auto as = curve_pool<1, kDeg<N, F>>(N);
    const auto bs = curve_pool<1, kDeg<half(N), F>>(half(N), kSeed + 7);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(product(as[i % kCurvePool], bs[(i + 3) % kCurvePool]));
      ++i;
    }
  }
};

/// product_raw of degrees N and N/2 into a preallocated buffer.
template <int N>
struct ProductRaw {
  static void run(benchmark::State& state) {
    const auto as = polynomial_pool(N);
    const auto bs = polynomial_pool(half(N), kSeed + 8);
    std::vector<double> out(N + half(N) + 1);
    unsigned i = 0;
    for (auto _ : state) {
      product_raw(as[i % kCurvePool].data(), N, bs[(i + 3) % kCurvePool].data(), half(N),
                  out.data());
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
      ++i;
    }
  }
};

/// a·b of two 2-D degree-N curves on the same interval (degree 2N).
template <int N, bool F>
struct Dot {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(dot(cs[i % kCurvePool], cs[(i + 1) % kCurvePool]));
      ++i;
    }
  }
};

template <int N, bool F>
struct Cross {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(cross(cs[i % kCurvePool], cs[(i + 1) % kCurvePool]));
      ++i;
    }
  }
};

template <int N, bool F>
struct SquaredNorm {
  static void run(benchmark::State& state) {
    const auto cs = curve_pool<2, kDeg<N, F>>(N);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(squared_norm(cs[i % kCurvePool]));
      ++i;
    }
  }
};

// ---- rational curves ----------------------------------------------------------------------------

/// kCurvePool 2-D (or 1-D) rational curves of degree n: smooth points, weights in [0.5, 2].
template <int Dim>
std::vector<RationalCurve<Dim>> rational_pool(int n, std::uint64_t seed = kSeed + 9) {
  Rng rng(seed);
  std::vector<RationalCurve<Dim>> out;
  out.reserve(kCurvePool);
  for (int i = 0; i < kCurvePool; ++i) {
    Eigen::Matrix<double, Dim, Eigen::Dynamic> p = smooth_points<Dim>(rng, n);
    if constexpr (Dim == 1) {
      for (int k = 0; k <= n; ++k) p(0, k) = uniform(rng, -1.0, 1.0);
    }
    Eigen::VectorXd w(n + 1);
    for (int k = 0; k <= n; ++k) w(k) = uniform(rng, 0.5, 2.0);
    out.emplace_back(p, w, kT0, kTf);
  }
  return out;
}

template <int N>
struct RationalEval {
  static void run(benchmark::State& state) {
    const auto rs = rational_pool<2>(N);
    const auto ts = time_pool(kT0, kTf);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(rs[i % kCurvePool](ts[i % kTimePool]));
      ++i;
    }
  }
};

template <int N>
struct RationalSplit {
  static void run(benchmark::State& state) {
    const auto rs = rational_pool<2>(N);
    const auto ts = time_pool(kT0 + 0.3, kTf - 0.3);
    unsigned i = 0;
    for (auto _ : state) {
      benchmark::DoNotOptimize(rs[i % kCurvePool].split(ts[i % kTimePool]));
      ++i;
    }
  }
};

// ---- certified bounds ---------------------------------------------------------------------------

/// Mean number of sub-intervals examined per search, as a counter.
void report_subintervals(benchmark::State& state, double total) {
  state.counters["subintervals"] = benchmark::Counter(total, benchmark::Counter::kAvgIterations);
}

/// Certified minimum of random degree-N polynomials (coefficients in [−1, 1]) on [12.5, 42.5].
template <int N>
struct Minimum {
  static void run(benchmark::State& state) {
    const auto ps = polynomial_pool(N);
    BoundOptions o;
    o.tolerance = 1e-9;
    unsigned i = 0;
    double total = 0;
    for (auto _ : state) {
      const Extremum e = minimum(ps[i % kCurvePool].data(), N, kT0, kTf, o);
      benchmark::DoNotOptimize(e.lower);
      total += e.iterations;
      ++i;
    }
    report_subintervals(state, total);
  }
};

/// certify_at_least(f, c) with c 0.01 below (satisfied) or above (violated) the certified minimum,
/// i.e. a margin of 0.5 % of the coefficient range.
template <int N, bool Satisfied>
struct CertifyAtLeast {
  static void run(benchmark::State& state) {
    const auto ps = polynomial_pool(N);
    BoundOptions o;
    o.tolerance = 1e-9;
    std::vector<double> cs;
    for (const auto& p : ps) {
      const Extremum e = minimum(p.data(), N, kT0, kTf, o);
      cs.push_back(Satisfied ? e.lower - 0.01 : e.upper + 0.01);
    }
    unsigned i = 0;
    double total = 0;
    for (auto _ : state) {
      const unsigned k = i % kCurvePool;
      const BoundCheck b = certify_at_least(ps[k].data(), N, kT0, kTf, cs[k], o);
      benchmark::DoNotOptimize(b.verdict);
      total += b.extremum.iterations;
      ++i;
    }
    report_subintervals(state, total);
  }
};

/// Certified minimum (Dinkelbach) of random 1-D rational curves, weights in [0.5, 2].
template <int N>
struct RationalMinimum {
  static void run(benchmark::State& state) {
    const auto rs = rational_pool<1>(N);
    BoundOptions o;
    o.tolerance = 1e-9;
    unsigned i = 0;
    double total = 0;
    for (auto _ : state) {
      const Extremum e = minimum(rs[i % kCurvePool], o);
      benchmark::DoNotOptimize(e.lower);
      total += e.iterations;
      ++i;
    }
    report_subintervals(state, total);
  }
};

// ---- registration -------------------------------------------------------------------------------

void add(const std::string& name, void (*fn)(benchmark::State&)) {
  benchmark::RegisterBenchmark(name.c_str(), fn);
}

/// op/fixed/{5,10,20} then op/dynamic/{5,10,20}.
template <template <int, bool> class B>
void both_storages(const std::string& op) {
  add(label(op + "/fixed", 5), &B<5, true>::run);
  add(label(op + "/fixed", 10), &B<10, true>::run);
  add(label(op + "/fixed", 20), &B<20, true>::run);
  add(label(op + "/dynamic", 5), &B<5, false>::run);
  add(label(op + "/dynamic", 10), &B<10, false>::run);
  add(label(op + "/dynamic", 20), &B<20, false>::run);
}

template <template <int> class B>
void degrees_5_10_20(const std::string& op) {
  add(label(op, 5), &B<5>::run);
  add(label(op, 10), &B<10>::run);
  add(label(op, 20), &B<20>::run);
}

template <int N>
using CertifySatisfied = CertifyAtLeast<N, true>;
template <int N>
using CertifyViolated = CertifyAtLeast<N, false>;

template <template <int> class B>
void degrees_5_10_20_30(const std::string& op) {
  degrees_5_10_20<B>(op);
  add(label(op, 30), &B<30>::run);
}

[[maybe_unused]] const bool registered = [] {
  both_storages<Eval>("eval");
  both_storages<Eval100>("eval_100_times");
  both_storages<Eval100Loop>("eval_100_times_by_single_calls");
  both_storages<Derivative>("derivative");
  both_storages<DerivativeAt>("derivative_at");
  both_storages<Antiderivative>("antiderivative");
  both_storages<Integral>("integral");
  both_storages<ElevateStatic>("elevate<10>");
  both_storages<ElevateDynamic>("elevate(10)");
  degrees_5_10_20<ElevateRaw>("elevate_raw(+10)/raw");
  both_storages<Split>("split");
  both_storages<Restrict>("restrict");
  both_storages<Sum>("sum");
  both_storages<Difference>("difference");
  both_storages<Product>("product_1d");
  degrees_5_10_20<ProductRaw>("product_raw/raw");
  both_storages<Dot>("dot");
  both_storages<Cross>("cross");
  both_storages<SquaredNorm>("squared_norm");
  degrees_5_10_20<RationalEval>("rational_eval/dynamic");
  degrees_5_10_20<RationalSplit>("rational_split/dynamic");
  degrees_5_10_20_30<Minimum>("minimum/raw");
  degrees_5_10_20_30<CertifySatisfied>("certify_at_least_ok/raw");
  degrees_5_10_20_30<CertifyViolated>("certify_at_least_violated/raw");
  degrees_5_10_20<RationalMinimum>("rational_minimum/dynamic");
  return true;
}();

}  // namespace
}  // namespace vigil::bench

BENCHMARK_MAIN();
