cmake_minimum_required(VERSION 3.25)
project(vigil VERSION 0.1.0 DESCRIPTION "Certified Bernstein-polynomial planning for persistent UAV monitoring" LANGUAGES CXX)

option(VIGIL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VIGIL_BUILD_BENCHMARKS "Build the Google Benchmark binaries in bench/" OFF)
option(VIGIL_BUILD_EXAMPLES "Build the numbered examples" ON)
option(VIGIL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(VIGIL_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(VIGIL_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; implies address,undefined)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Optional solver back ends: compiled only where their library is found.
find_package(NLopt 2.7 QUIET CONFIG)
# File formats (src/io): scenario files in YAML, mission.json; the command-line parser of the tool.
find_package(yaml-cpp REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
# Figures (src/plot): cairo draws PNG, SVG and PDF from one drawing code.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)  # PNG encoding (cairo's dependency)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)  # plot::release_caches

# Flags shared by every target built here (not exported to consumers).
add_library(vigil_build_flags INTERFACE)
target_compile_options(vigil_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(VIGIL_WARNINGS_AS_ERRORS)
  target_compile_options(vigil_build_flags INTERFACE -Werror)
endif()
if(VIGIL_BUILD_FUZZERS)
  # The libFuzzer targets need the sanitizers (and clang); the library gets libFuzzer's coverage
  # instrumentation below.
  set(VIGIL_SANITIZE "address,undefined")
endif()
if(VIGIL_SANITIZE)
  target_compile_options(vigil_build_flags INTERFACE -fsanitize=${VIGIL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(vigil_build_flags INTERFACE -fsanitize=${VIGIL_SANITIZE})
  # Scratch arrays that are not cleared between solves are filled with NaN (a read before a write
  # then fails a test).
  target_compile_definitions(vigil_build_flags INTERFACE VIGIL_POISON_WORKSPACES=1)
endif()

# ---- the library -------------------------------------------------------------------------------
# Every translation unit under src/ belongs to the one library target, except the optional back
# ends under src/solver/backends/<name>/, added only when their dependency is found.
file(GLOB_RECURSE VIGIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER VIGIL_SOURCES EXCLUDE REGEX "/src/solver/backends/")
add_library(vigil ${VIGIL_SOURCES})
add_library(vigil::vigil ALIAS vigil)
if(VIGIL_BUILD_FUZZERS)
  # Coverage feedback for libFuzzer (fuzz/) from the readers of outside input and the scenario's
  # checks that they call. Only these: in the numeric kernels the instrumentation made the
  # sanitizer build's tests up to 1.7 times slower (PlannerRandom: 140 s instead of 84 s with
  # src/problems/quadratic.cpp alone instrumented), and the readers never reach them. The
  # sanitizers themselves cover everything; without libFuzzer linked in (the tests, the tool) the
  # sanitizer runtime's empty callbacks take the coverage calls.
  file(GLOB VIGIL_FUZZ_COVERED CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp)
  list(APPEND VIGIL_FUZZ_COVERED ${CMAKE_CURRENT_SOURCE_DIR}/src/mission/scenario.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mission/variations.cpp)
  set_source_files_properties(${VIGIL_FUZZ_COVERED} PROPERTIES COMPILE_OPTIONS
    -fsanitize=fuzzer-no-link)
endif()
target_include_directories(vigil PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vigil PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:vigil_build_flags>)
# yaml-cpp is a compiled library: a consumer of the static vigil links it too (vigilConfig.cmake
# finds it). nlohmann_json is header-only and used only inside src/io, so it stays a build-time
# dependency.
target_link_libraries(vigil PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# cairo and libpng are compiled libraries used only inside src/plot: linked privately, found again by
# vigilConfig.cmake for consumers of the static library.
target_link_libraries(vigil PRIVATE PkgConfig::CAIRO PkgConfig::LIBPNG PkgConfig::FONTCONFIG)
target_compile_features(vigil PUBLIC cxx_std_20)
if(NLopt_FOUND)
  file(GLOB VIGIL_NLOPT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/backends/nlopt/*.cpp)
  target_sources(vigil PRIVATE ${VIGIL_NLOPT_SOURCES})
  target_link_libraries(vigil PRIVATE NLopt::nlopt)
  target_compile_definitions(vigil PUBLIC VIGIL_HAVE_NLOPT=1)
endif()
set_target_properties(vigil PROPERTIES POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION})

# ---- the replay page's web files (src/replay) --------------------------------------------------
# web/replay/* and uPlot (npm, pinned by web/package-lock.json, installed by scripts/install-deps.sh)
# are compiled into the library as byte arrays, regenerated whenever one of them changes.
set(VIGIL_UPLOT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/uplot)
set(VIGIL_WEB_FILES
  page_html=${CMAKE_CURRENT_SOURCE_DIR}/web/replay/replay.html
  page_css=${CMAKE_CURRENT_SOURCE_DIR}/web/replay/replay.css
  page_js=${CMAKE_CURRENT_SOURCE_DIR}/web/replay/replay.js
  uplot_js=${VIGIL_UPLOT_DIR}/dist/uPlot.iife.min.js
  uplot_css=${VIGIL_UPLOT_DIR}/dist/uPlot.min.css
  uplot_licence=${VIGIL_UPLOT_DIR}/LICENSE)
set(VIGIL_WEB_PATHS ${VIGIL_WEB_FILES})
list(TRANSFORM VIGIL_WEB_PATHS REPLACE "^[a-z_]+=" "")
foreach(f IN LISTS VIGIL_WEB_PATHS)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} not found: the replay page embeds uPlot from web/node_modules; "
      "run scripts/install-deps.sh (it runs 'npm ci' in web/)")
  endif()
endforeach()
set(VIGIL_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/replay_assets.cpp)
list(JOIN VIGIL_WEB_FILES "|" VIGIL_WEB_ARG)
add_custom_command(OUTPUT ${VIGIL_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${VIGIL_WEB_CPP} -DNAMESPACE=vigil::replay::assets
    -DHEADER=${CMAKE_CURRENT_SOURCE_DIR}/src/replay/assets.hpp "-DFILES=${VIGIL_WEB_ARG}"
    -DTEMPLATES=page_html
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web.cmake
  DEPENDS ${VIGIL_WEB_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web.cmake
  COMMENT "Embedding the replay page's web files"
  VERBATIM)
target_sources(vigil PRIVATE ${VIGIL_WEB_CPP})

# ---- the command-line tool ---------------------------------------------------------------------
add_executable(vigil_cli apps/vigil/main.cpp apps/vigil/campaign.cpp)
set_target_properties(vigil_cli PROPERTIES OUTPUT_NAME vigil)
target_link_libraries(vigil_cli PRIVATE vigil::vigil CLI11::CLI11 vigil_build_flags)
target_sources(vigil_cli PRIVATE apps/vigil/figures_cli.cpp)  # vigil render, figure options of run

# ---- install and export ------------------------------------------------------------------------
install(TARGETS vigil vigil_cli EXPORT vigilTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vigil DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vigilTargets NAMESPACE vigil:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vigil)
configure_package_config_file(cmake/vigilConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/vigilConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vigil)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vigilConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vigilConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/vigilConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vigil)

if(VIGIL_BUILD_TESTS)
  enable_testing()
endif()
if(VIGIL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(VIGIL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(VIGIL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(VIGIL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
