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
#include "vigil/solver/dense_interior_point.hpp"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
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
#endif
}

}  // namespace
}  // namespace vigil::solver::testing
