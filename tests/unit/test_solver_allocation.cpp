// Proof that a DenseInteriorPoint solve of an already-seen size performs no heap allocation:
// malloc/calloc/realloc/free are interposed in this test binary (forwarding to glibc's
// __libc_* entry points) and counted while a flag is set. Eigen allocates through malloc and
// operator new does too, so every heap allocation in the solve is seen. Not available under
// AddressSanitizer (which owns malloc) or on non-glibc systems: the test then skips.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <random>

#include "unit/test_solver_problems.hpp"
#include "vigil/problems/trajectory_problem.hpp"
#include "vigil/solver/dense_interior_point.hpp"

// GCC says it builds with a sanitizer by __SANITIZE_ADDRESS__ / __SANITIZE_THREAD__, clang (the
// sanitizer build, make asan) by __has_feature.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define VIGIL_SANITIZED_BUILD 1
#endif
#endif
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) && \
    !defined(VIGIL_SANITIZED_BUILD)
#define VIGIL_COUNT_MALLOC 1
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_realloc(p, n);
}
void free(void* p) {
  __libc_free(p);
}
}
#endif

namespace vigil::solver::testing {
namespace {

#ifdef VIGIL_COUNT_MALLOC
long count_allocations(const std::function<void()>& fn) {
  g_allocations = 0;
  g_counting = true;
  fn();
  g_counting = false;
  return g_allocations.load();
}
#endif

TEST(SolverAllocation, SecondSolveOfSameSizeDoesNotAllocate) {
#ifndef VIGIL_COUNT_MALLOC
  GTEST_SKIP() << "malloc interposition unavailable (sanitizer or non-glibc build)";
#else
  // The counter works at all:
  EXPECT_GT(count_allocations([] {
              Vector v(100);
              v.setZero();
            }),
            0);

  std::mt19937_64 rng(5);
  Vector x0;
  auto pb = flight_like(rng, &x0);  // bounds-free, 16 variables, 315 constraints
  KnownProblem hs = hs71();         // bounds and an equality
  DenseInteriorPoint solver;
  Result r;
  solver.solve(*pb, x0, nullptr, r);  // sizes the workspace and the result
  ASSERT_TRUE(r.converged()) << r.brief_report();
  const long n1 = count_allocations([&] { solver.solve(*pb, x0, nullptr, r); });
  EXPECT_TRUE(r.converged()) << r.brief_report();
  EXPECT_GT(r.iterations, 5);
  EXPECT_EQ(n1, 0) << "heap allocations during a " << r.iterations << "-iteration solve";
  const Multipliers warm = r.multipliers;
  const long n2 = count_allocations([&] { solver.solve(*pb, r.x, &warm, r); });
  EXPECT_EQ(n2, 0) << "warm-started solve";

  Result rh;
  solver.solve(*hs.problem, hs.x0, nullptr, rh);  // resize for HS71
  ASSERT_TRUE(rh.converged()) << rh.brief_report();
  const long n3 = count_allocations([&] { solver.solve(*hs.problem, hs.x0, nullptr, rh); });
  EXPECT_TRUE(rh.converged());
  EXPECT_EQ(n3, 0) << "HS71 (bounds + equality)";

  // A real flight problem (the paper's first flight of UAV 0, with a crossing UAV): its
  // evaluation kernels and the solver's pooled workspace allocate nothing either.
  problems::FlightSpec f;
  f.start = problems::UavState::from_heading(0.0, Eigen::Vector2d(0.0, 0.0), 0.0, 3.0, 0.0);
  f.tf = 30.0;
  bernstein::Curve2d::ControlPoints t(2, 2);
  t.col(0) = Eigen::Vector2d(25.0, 25.0);
  t.col(1) = Eigen::Vector2d(115.0, 25.0);
  f.target = bernstein::Curve2d(t, 0.0, 30.0);
  f.entry_angle = 0.0;
  bernstein::Curve2d::ControlPoints o(2, 2);
  o.col(0) = Eigen::Vector2d(20.0, -20.0);
  o.col(1) = Eigen::Vector2d(20.0, 40.0);
  f.others.push_back({1, bernstein::Curve2d(o, 0.0, 30.0)});
  problems::TrajectoryProblem flight = problems::make_flight_problem(f);
  Result rf;
  solver.solve(flight, flight.initial_guess(), nullptr, rf);
  ASSERT_TRUE(rf.converged()) << rf.brief_report();
  const long n4 =
      count_allocations([&] { solver.solve(flight, flight.initial_guess(), nullptr, rf); });
  EXPECT_TRUE(rf.converged());
  EXPECT_GT(rf.iterations, 3);
  EXPECT_EQ(n4, 0) << "trajectory problem, " << rf.iterations << " iterations";
#endif
}

}  // namespace
}  // namespace vigil::solver::testing
