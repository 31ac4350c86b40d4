# vigil — the user's entry point over CMake.
#   make demo    install what is missing, build (Release), run the paper's Scenario 2 into DEMO_OUT
#   make test    install what is missing, build, run every test
#   make asan    the same tests in an AddressSanitizer + UndefinedBehaviorSanitizer build (clang,
#                with the libFuzzer targets of fuzz/ and a short fuzz run of each as ctest tests)
#   make bench   build and run the benchmarks in bench/
#   make fuzz    the libFuzzer targets (the asan build) for FUZZ_RUNS executions each, new inputs
#                into ASAN_DIR/corpus-*, never into fuzz/corpus (fuzz/README.md)
#   make format  clang-format the sources in place; make format-check only checks
# Variables: BUILD_DIR (build), WERROR=ON (warnings are errors), JOBS (parallel build jobs),
# DEMO_OUT (out/demo: where make demo writes mission.json and samples.csv).

BUILD_DIR ?= build
ASAN_DIR ?= build-asan
BENCH_DIR ?= build-bench
FUZZ_RUNS ?= 100000
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
WERROR ?= OFF
CMAKE ?= cmake
CTEST ?= ctest
DEMO_OUT ?= out/demo
# Optimisation of the sanitizer build: -O1 with line tables compiles in about half the time of
# -O2 -g (the sanitizers dominate compile time; CI builds this on two cores).
ASAN_OPT ?= -O1 -g1 -DNDEBUG
# The sanitizer build is clang's, so that the libFuzzer targets link against the same library.
ASAN_CXX ?= clang++

SOURCES := $(shell git ls-files '*.cpp' '*.hpp' 2>/dev/null || find include src apps tests bench examples -name '*.[ch]pp')

.PHONY: all deps configure build demo test asan-configure asan bench fuzz format format-check clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@mkdir -p $(BUILD_DIR)
	@$(CMAKE) -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DVIGIL_BUILD_TESTS=ON \
	  -DVIGIL_BUILD_EXAMPLES=ON -DVIGIL_WARNINGS_AS_ERRORS=$(WERROR) > $(BUILD_DIR)/configure.log 2>&1 \
	  || (cat $(BUILD_DIR)/configure.log; exit 1)

build: configure
	@$(CMAKE) --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@$(BUILD_DIR)/vigil run examples/scenarios/scenario2.yaml --out $(DEMO_OUT)

test: build
	@$(CTEST) --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

asan-configure: deps
	@command -v $(ASAN_CXX) > /dev/null || { echo "make asan needs clang and its runtimes:" \
	  "scripts/install-deps.sh (apt-get install clang libclang-rt-14-dev)"; exit 1; }
	@mkdir -p $(ASAN_DIR)
	@$(CMAKE) -S . -B $(ASAN_DIR) -DCMAKE_CXX_COMPILER=$(ASAN_CXX) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(ASAN_OPT)" -DVIGIL_BUILD_TESTS=ON \
	  -DVIGIL_BUILD_EXAMPLES=OFF -DVIGIL_BUILD_FUZZERS=ON \
	  -DVIGIL_WARNINGS_AS_ERRORS=$(WERROR) > $(ASAN_DIR)/configure.log 2>&1 \
	  || (cat $(ASAN_DIR)/configure.log; exit 1)

# The tests include fuzz_scenario and fuzz_mission (label fuzz): 30 000 and 60 000 inputs from
# the committed corpus with a fixed seed (fuzz/CMakeLists.txt).
asan: asan-configure
	@$(CMAKE) --build $(ASAN_DIR) -j $(JOBS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  $(CTEST) --test-dir $(ASAN_DIR) --output-on-failure -j $(JOBS)

bench: deps
	@mkdir -p $(BENCH_DIR)
	@$(CMAKE) -S . -B $(BENCH_DIR) -DCMAKE_BUILD_TYPE=Release -DVIGIL_BUILD_TESTS=OFF \
	  -DVIGIL_BUILD_EXAMPLES=OFF -DVIGIL_BUILD_BENCHMARKS=ON > $(BENCH_DIR)/configure.log 2>&1 \
	  || (cat $(BENCH_DIR)/configure.log; exit 1)
	@$(CMAKE) --build $(BENCH_DIR) -j $(JOBS)
	@for b in $(BENCH_DIR)/bench/vigil_bench_*; do echo "== $$b"; $$b $(BENCH_ARGS) || exit 1; done

fuzz: asan-configure
	@$(CMAKE) --build $(ASAN_DIR) -j $(JOBS) --target vigil_fuzz_scenario vigil_fuzz_mission
	@for t in scenario mission; do mkdir -p $(ASAN_DIR)/corpus-$$t; \
	  if [ $$t = scenario ]; then len=4096; else len=32768; fi; \
	  $(ASAN_DIR)/fuzz/vigil_fuzz_$$t -runs=$(FUZZ_RUNS) -max_len=$$len -timeout=10 \
	    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=$(ASAN_DIR)/ \
	    $(ASAN_DIR)/corpus-$$t fuzz/corpus/$$t > $(ASAN_DIR)/fuzz-$$t.log 2>&1 \
	    || { tail -40 $(ASAN_DIR)/fuzz-$$t.log; exit 1; }; \
	  echo "fuzz $$t: $$(grep -h -e number_of_executed_units -e average_exec_per_sec \
	    $(ASAN_DIR)/fuzz-$$t.log | tr -s ' \n' ' ')"; done

format:
	@clang-format -i $(SOURCES)

format-check:
	@clang-format --dry-run -Werror $(SOURCES)

clean:
	@rm -rf $(BUILD_DIR) $(ASAN_DIR) $(BENCH_DIR)
