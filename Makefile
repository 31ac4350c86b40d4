# vigil — the user's entry point over CMake.
#   make demo    install what is missing, build (Release), run the paper's Scenario 2 into DEMO_OUT
#   make test    install what is missing, build, run every test
#   make asan    the same tests in an AddressSanitizer + UndefinedBehaviorSanitizer build
#   make bench   build and run the benchmarks in bench/
#   make fuzz    the libFuzzer targets (clang) for FUZZ_RUNS executions each (fuzz/README.md)
#   make format  clang-format the sources in place; make format-check only checks
# Variables: BUILD_DIR (build), WERROR=ON (warnings are errors), JOBS (parallel build jobs),
# DEMO_OUT (out/demo: where make demo writes mission.json and samples.csv).

BUILD_DIR ?= build
ASAN_DIR ?= build-asan
BENCH_DIR ?= build-bench
FUZZ_DIR ?= build-fuzz
FUZZ_RUNS ?= 100000
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
WERROR ?= OFF
CMAKE ?= cmake
CTEST ?= ctest
DEMO_OUT ?= out/demo
# Optimisation of the sanitizer build: -O1 with line tables compiles in about half the time of
# -O2 -g (the sanitizers dominate compile time; CI builds this on two cores).
ASAN_OPT ?= -O1 -g1 -DNDEBUG

SOURCES := $(shell git ls-files '*.cpp' '*.hpp' 2>/dev/null || find include src apps tests bench examples -name '*.[ch]pp')

.PHONY: all deps configure build demo test asan bench fuzz format format-check clean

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

asan: deps
	@mkdir -p $(ASAN_DIR)
	@$(CMAKE) -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVIGIL_BUILD_TESTS=ON \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(ASAN_OPT)" \
	  -DVIGIL_BUILD_EXAMPLES=OFF -DVIGIL_SANITIZE=address,undefined \
	  -DVIGIL_WARNINGS_AS_ERRORS=$(WERROR) > $(ASAN_DIR)/configure.log 2>&1 \
	  || (cat $(ASAN_DIR)/configure.log; exit 1)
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

fuzz: deps
	@command -v clang++ > /dev/null || { echo "make fuzz needs clang and libFuzzer:" \
	  "apt-get install clang libclang-rt-14-dev"; exit 1; }
	@mkdir -p $(FUZZ_DIR)
	@$(CMAKE) -S . -B $(FUZZ_DIR) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(ASAN_OPT)" -DVIGIL_BUILD_FUZZERS=ON \
	  -DVIGIL_BUILD_TESTS=OFF -DVIGIL_BUILD_EXAMPLES=OFF > $(FUZZ_DIR)/configure.log 2>&1 \
	  || (cat $(FUZZ_DIR)/configure.log; exit 1)
	@$(CMAKE) --build $(FUZZ_DIR) -j $(JOBS) --target vigil_fuzz_scenario vigil_fuzz_mission
	@for t in scenario mission; do mkdir -p $(FUZZ_DIR)/corpus-$$t; \
	  $(FUZZ_DIR)/fuzz/vigil_fuzz_$$t -runs=$(FUZZ_RUNS) -max_len=32768 -timeout=10 \
	    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=$(FUZZ_DIR)/ \
	    $(FUZZ_DIR)/corpus-$$t fuzz/corpus/$$t > $(FUZZ_DIR)/fuzz-$$t.log 2>&1 \
	    || { tail -40 $(FUZZ_DIR)/fuzz-$$t.log; exit 1; }; \
	  echo "fuzz $$t: $$(grep -h number_of_executed_units $(FUZZ_DIR)/fuzz-$$t.log)"; done

format:
	@clang-format -i $(SOURCES)

format-check:
	@clang-format --dry-run -Werror $(SOURCES)

clean:
	@rm -rf $(BUILD_DIR) $(ASAN_DIR) $(BENCH_DIR) $(FUZZ_DIR)
