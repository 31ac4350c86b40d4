// Mission benchmark: the whole simulated mission (planning, replanning, certificates, metrics) of
// the paper's three scenarios, repeated; per scenario the wall-time distribution, the per-solve
// times and the mission metrics that the reference implementation is compared on
// (../shared/reference-notes.md: 2.2-3.1 s per mission, coverage 0.778, view 0.61-0.78).
//
//   vigil_bench_mission [--runs N] [--seeds K]
// Each scenario is run N times for each of the seeds 1..K (the seed draws the entry angles).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "vigil/mission/mission.hpp"

namespace vm = vigil::mission;

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5, seeds = 10;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: vigil_bench_mission [--runs N] [--seeds K]\n");
      return 2;
    }
  }
  if (runs < 1 || seeds < 1) {
    std::fprintf(stderr, "vigil_bench_mission: --runs and --seeds must be >= 1\n");
    return 2;
  }
  std::printf(
      "| scenario | missions | wall median ms | p90 | max | plans | replans | fallbacks |"
      " solve median ms | solve p99 | solve max | coverage min | view min | view median |"
      " all certified | min separation m |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : {1, 2, 3}) {
    std::vector<double> wall, solve, view;
    double plans = 0, replans = 0, fallbacks = 0, coverage = 1.0, separation = 1e300;
    int certified = 0, missions = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      vm::Scenario s = vm::paper_scenario(n);
      s.seed = static_cast<std::uint64_t>(seed);
      for (int k = 0; k < runs; ++k) {
        const vm::MissionResult r = vm::run_mission(s);
        ++missions;
        wall.push_back(r.metrics.wall_time * 1e3);
        for (const auto& e : r.solves) solve.push_back(e.wall_time * 1e3);
        view.push_back(r.metrics.view_fraction);
        plans += r.metrics.plans;
        replans += r.metrics.replans;
        fallbacks += r.metrics.fallbacks;
        coverage = std::min(coverage, r.metrics.coverage);
        separation = std::min(separation, r.metrics.min_separation);
        certified += r.metrics.all_certified ? 1 : 0;
      }
    }
    std::printf(
        "| %d | %d | %.2f | %.2f | %.2f | %.1f | %.1f | %.2f | %.3f | %.3f | %.3f | %.4f |"
        " %.4f | %.4f | %d/%d | %.2f |\n",
        n, missions, percentile(wall, 0.5), percentile(wall, 0.9), percentile(wall, 1.0),
        plans / missions, replans / missions, fallbacks / missions, percentile(solve, 0.5),
        percentile(solve, 0.99), percentile(solve, 1.0), coverage,
        *std::min_element(view.begin(), view.end()), percentile(view, 0.5), certified, missions,
        separation);
  }
  return 0;
}
