// A counting replacement of the global allocation functions for this test program: the
// controller's step() must not allocate, and this counter proves it.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "legtune/control/controller.hpp"
#include "simple_walker.hpp"
#include "support/test_models.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept {
  return operator new(n, t);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace legtune::control {
namespace {

TEST(ControllerAllocation, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto p = std::make_unique<int>(3);
  EXPECT_GT(g_allocations.load(), before);  // the counter works, so a zero below means something
}

TEST(ControllerAllocation, StepNeverAllocates) {
  auto model = std::make_unique<ControllerModel>(test::make_controller_model());
  auto other = std::make_unique<ControllerModel>(test::make_controller_model(1.5));
  auto c = std::make_unique<Controller>(*model);
  test::SimpleWalker walker;
  ControllerOutputs out;
  const long before = g_allocations.load();
  double t = 0.0;
  for (int k = 0; k < 6000; ++k, t += walker.dt_s) {
    ControllerInputs in = walker.at(t);
    if (k == 2000) (void)c->offer_model(*other);                 // swap between ticks
    if (k > 3000 && k < 3010) in.knee_angle_rad = std::nan("");  // safe mode and back
    if (k > 4000) in.mode_request = ModeRequest::kSitStand;      // a mode change request
    c->step(in, out);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(c->active_model().stance[0].stiffness.values[0],
            other->stance[0].stiffness.values[0]);  // the swap did happen
}

}  // namespace
}  // namespace legtune::control
