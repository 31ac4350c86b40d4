// Replay benchmark: what DIR/replay.html costs `vigil run` (the issue allows the figures and the
// replay together 0.5 s on a 120 s scenario; the replay's share is meant to be ≲ 50 ms). Per
// paper scenario: the page's size, the time of replay::html (the target motion included, as
// vigil run builds it) and of the atomic write that vigil run does (fsync included).
//
//   vigil_bench_replay [--runs N] [--dir DIR]   (DIR: where the page is written; default /tmp)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "vigil/io/io.hpp"
#include "vigil/mission/mission.hpp"
#include "vigil/replay/replay.hpp"

namespace vm = vigil::mission;

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 50;
  std::filesystem::path dir = std::filesystem::temp_directory_path();
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--dir") && i + 1 < argc) {
      dir = argv[++i];
    } else {
      std::fprintf(stderr, "usage: vigil_bench_replay [--runs N] [--dir DIR]\n");
      return 2;
    }
  }
  if (runs < 1) {
    std::fprintf(stderr, "vigil_bench_replay: --runs must be >= 1\n");
    return 2;
  }
  const std::filesystem::path file = dir / "vigil_bench_replay.html";
  std::printf("%-10s %9s %26s %26s\n", "scenario", "bytes", "replay::html ms (med/p90/max)",
              "write_atomically ms");
  for (int n = 1; n <= 3; ++n) {
    const vm::Scenario s = vm::paper_scenario(n);
    const vm::MissionResult r = vm::run_mission(s);
    std::vector<double> build, write;
    std::size_t bytes = 0;
    for (int k = 0; k < runs; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const vigil::target::TargetMotion motion(s.target, s.duration, s.seed);
      const std::string page = vigil::replay::html(r, motion);
      build.push_back(ms_since(t0));
      const auto t1 = std::chrono::steady_clock::now();
      vigil::io::write_atomically(file, page);
      write.push_back(ms_since(t1));
      bytes = page.size();
    }
    std::printf("scenario%-2d %9zu %10.2f /%6.2f /%6.2f %10.2f /%6.2f /%6.2f\n", n, bytes,
                percentile(build, 0.5), percentile(build, 0.9), percentile(build, 1.0),
                percentile(write, 0.5), percentile(write, 0.9), percentile(write, 1.0));
  }
  std::filesystem::remove(file);
  return 0;
}
