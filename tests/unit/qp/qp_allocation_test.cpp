// Proves that a QpSolver reused on problems of the same size allocates nothing: malloc is
// interposed (Eigen allocates through malloc, the standard library through operator new → malloc)
// and counted while `counting` is set. glibc's __libc_malloc is the real allocator, so memory from
// here is released by the ordinary free.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "legtune/qp/qp.hpp"
#include "qp_problems.hpp"

// AddressSanitizer owns malloc (its interceptors keep the heap's shadow and redzones): replacing
// malloc there breaks its start-up. Under ASan these tests are skipped; the release build runs
// them, and the property they check is of the release build.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LEGTUNE_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define LEGTUNE_TEST_ASAN 1
#endif

#ifndef LEGTUNE_TEST_ASAN
extern "C" void* __libc_malloc(size_t size);
extern "C" void* __libc_calloc(size_t count, size_t size);
extern "C" void* __libc_realloc(void* ptr, size_t size);
extern "C" void* __libc_memalign(size_t alignment, size_t size);

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// Not inlined, so that a debugger can break on it to see who allocates.
extern "C" __attribute__((noinline)) void legtune_test_counted_allocation() {
  allocations.fetch_add(1, std::memory_order_relaxed);
}

namespace {
void count() {
  if (counting.load(std::memory_order_relaxed)) legtune_test_counted_allocation();
}
}  // namespace

extern "C" void* malloc(size_t size) {
  count();
  return __libc_malloc(size);
}
extern "C" void* calloc(size_t n, size_t size) {
  count();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* ptr, size_t size) {
  count();
  return __libc_realloc(ptr, size);
}
extern "C" int posix_memalign(void** out, size_t alignment, size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : ENOMEM;
}
extern "C" void* aligned_alloc(size_t alignment, size_t size) {
  count();
  return __libc_memalign(alignment, size);
}

#endif  // LEGTUNE_TEST_ASAN

namespace legtune::qp {
namespace {

#ifdef LEGTUNE_TEST_ASAN
TEST(QpSolverAllocation, SkippedUnderAddressSanitizer) {
  GTEST_SKIP() << "malloc cannot be interposed under ASan; the release build runs these tests";
}
#else

TEST(QpSolverAllocation, CounterSeesEigenAllocations) {
  counting = true;
  allocations = 0;
  Eigen::VectorXd v(100);
  v.setZero();
  counting = false;
  EXPECT_GE(allocations.load(), 1);
}

TEST(QpSolverAllocation, ReuseOnSameSizeAllocatesNothing) {
  test::Rng rng(21);
  const QpProblem first = test::make_stance_like_problem(rng);
  const QpProblem second = test::make_stance_like_problem(rng, 1.3);
  const QpProblem dense = [&] {
    QpProblem p = second;
    p.hessian = p.hessian_factor.transpose() * p.hessian_factor;
    p.hessian_factor.resize(0, 0);
    return p;
  }();
  QpSolver solver;
  QpResult result;
  solver.solve(first, result);  // sizes the workspace and the result
  solver.solve(dense, result);  // sizes the Cholesky storage
  ASSERT_EQ(result.status, QpStatus::kSolved);
  const std::vector<int> warm = result.active_set;

  counting = true;
  allocations = 0;
  solver.solve(second, result);
  solver.solve(second, result, warm);
  solver.solve(dense, result);
  counting = false;
  EXPECT_EQ(result.status, QpStatus::kSolved);
  EXPECT_EQ(allocations.load(), 0);
}

#endif  // LEGTUNE_TEST_ASAN

}  // namespace
}  // namespace legtune::qp
