// AddressSanitizer defaults for the libFuzzer targets (ASAN_OPTIONS still overrides them).
//
// malloc_context_size=2: every allocation records the stack that made it, for the reports of a
// use after free or a leak. Debian's libyaml-cpp has no frame pointers, so ASan's fast unwinder
// walks on through garbage once it is inside yaml-cpp: each allocation there records a new,
// meaningless stack, and ASan's stack depot (never freed) grows by 1–2 MB per 1000 inputs. Past
// half of -rss_limit_mb libFuzzer then purges the allocator every second, and the scenario target
// fell from ~1600 to ~250 inputs/s after 400 000 inputs (fuzz/README.md). Two frames (the
// allocator and its caller) are still exact, and the depot stays small; detection is unchanged
// (the crash's own stack is always complete). For full allocation stacks when reproducing a
// report: ASAN_OPTIONS=malloc_context_size=30 build-.../vigil_fuzz_scenario crash-...
extern "C" const char* __asan_default_options() {
  return "malloc_context_size=2";
}
