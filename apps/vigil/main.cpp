// vigil — command-line entry point. The mission commands (run, check, render) arrive with the
// mission layer; until then the tool reports its version and what it can do.
#include <cstdio>
#include <cstring>

namespace {
constexpr const char* kUsage =
    "vigil 0.1.0 — certified Bernstein-polynomial planning for persistent UAV monitoring\n"
    "\n"
    "usage: vigil [--help] [--version]\n"
    "\n"
    "The kernel (certified bounds, extrema and distances of Bernstein polynomials) is available\n"
    "as the C++ library vigil::vigil; see examples/01_kernel_tour.cpp. Mission commands\n"
    "(vigil run SCENARIO.yaml --out DIR, vigil check, vigil render) are not built yet.\n";
}  // namespace

int main(int argc, char** argv) {
  if (argc == 1 ||
      (argc == 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")))) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc == 2 && !std::strcmp(argv[1], "--version")) {
    std::puts("vigil 0.1.0");
    return 0;
  }
  std::fprintf(stderr, "vigil: unknown command or option '%s' (try vigil --help)\n", argv[1]);
  return 2;
}
