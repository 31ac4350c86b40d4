# Benchmarks (opt-in: -DVIGIL_BUILD_BENCHMARKS=ON; `make bench` runs every vigil_bench_* binary).
# Debian: libbenchmark-dev.
find_package(benchmark REQUIRED)

# Kernel operations: curves, elevation, products, certified bounds, minimum distances.
add_executable(vigil_bench_kernel bench_kernel.cpp bench_distance.cpp)
target_include_directories(vigil_bench_kernel PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vigil_bench_kernel PRIVATE vigil::vigil benchmark::benchmark vigil_build_flags)

# Solver back ends on a representative dense NLP.
add_executable(vigil_bench_solver bench_solver.cpp)
target_include_directories(vigil_bench_solver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(vigil_bench_solver PRIVATE vigil::vigil benchmark::benchmark vigil_build_flags)

# Planner statistics over seeded random flight and monitoring problems (a table, not Google Benchmark).
add_executable(vigil_bench_planner bench_planner.cpp)
target_include_directories(vigil_bench_planner PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(vigil_bench_planner PRIVATE vigil::vigil vigil_build_flags)

# Whole missions of the paper's scenarios (a table, not Google Benchmark).
add_executable(vigil_bench_mission bench_mission.cpp)
target_link_libraries(vigil_bench_mission PRIVATE vigil::vigil vigil_build_flags)

# What writing DIR/replay.html costs vigil run (a table, not Google Benchmark).
add_executable(vigil_bench_replay bench_replay.cpp)
target_link_libraries(vigil_bench_replay PRIVATE vigil::vigil vigil_build_flags)
