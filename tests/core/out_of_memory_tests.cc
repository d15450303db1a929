// Out of memory is not a routine error: the choreographer lets std::bad_alloc through to
// its caller (the command line reports it with its own exit code) instead of turning it
// into an Error about the performance. This executable replaces the global operator new
// so that, once armed, an allocation throws std::bad_alloc.
#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

namespace {
std::atomic<long> g_allocations_left{-1};  // < 0: never fail
}  // namespace

// The replacements pair malloc with free; GCC cannot see that across the inlined
// standard allocators.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  if (g_allocations_left.load() >= 0 && g_allocations_left.fetch_sub(1) == 0) throw std::bad_alloc();
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace meihua {
namespace {

// Runs `f` with allocation n (counted from 0) failing, for n = 0, 1, 2, 4, 7, 11, ... up to
// the first n that `f` does not reach; true when std::bad_alloc came out of every run that
// reached its failing allocation. `what` names the failures.
template <class F>
bool bad_alloc_always_escapes(F&& f, std::string* what) {
  int runs = 0;
  for (long n = 0;; n = n + n / 2 + 1) {
    bool escaped = false;
    g_allocations_left = n;
    try {
      f();
    } catch (const std::bad_alloc&) {
      escaped = true;
    }
    const bool reached = g_allocations_left.load() < 0;
    g_allocations_left = -1;
    if (!reached) return runs > 0 && what->empty();
    ++runs;
    if (!escaped) what->append(1, ' ').append(std::to_string(n));
  }
}

class OutOfMemory : public ::testing::Test {
 protected:
  void SetUp() override {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer has its own operator new";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    GTEST_SKIP() << "AddressSanitizer has its own operator new";
#endif
#endif
  }
};

TEST_F(OutOfMemory, GenerateTimelineLetsBadAllocThrough) {
  const Performance routine = make_demo_routine();
  std::string caught;
  EXPECT_TRUE(bad_alloc_always_escapes([&] {
    Performance p = routine;
    (void)generate_timeline(p);
  }, &caught)) << "turned into an error at allocations" << caught;
}

TEST_F(OutOfMemory, GenerateItemAndStartStateLetBadAllocThrough) {
  const Performance stage = make_demo_routine();
  const Skeleton skeleton;
  Timeline keys;
  const std::optional<ChoreographyState> start = start_state(stage, skeleton, &keys);
  ASSERT_TRUE(start.has_value());
  ASSERT_FALSE(stage.routine.empty());
  std::string caught;
  EXPECT_TRUE(bad_alloc_always_escapes([&] {
    ChoreographyState state = *start;
    Timeline timeline = keys;
    (void)generate_item(stage, stage.routine.front(), 0, skeleton, state, timeline);
  }, &caught)) << "generate_item: turned into an error at allocations" << caught;
  caught.clear();
  EXPECT_TRUE(bad_alloc_always_escapes([&] { (void)start_state(stage, skeleton, nullptr); }, &caught))
      << "start_state: turned into nullopt at allocations" << caught;
}

TEST_F(OutOfMemory, RegenerateFromLetsBadAllocThrough) {
  Performance p = make_demo_routine();
  const Skeleton skeleton;
  std::vector<ChoreographyState> states;
  ASSERT_FALSE(generate_timeline(p, skeleton, &states));
  const size_t first = p.routine.size() / 2;
  std::string caught;
  EXPECT_TRUE(bad_alloc_always_escapes([&] {
    Performance q = p;
    std::vector<ChoreographyState> s = states;
    (void)regenerate_from(q, skeleton, first, &s);
  }, &caught)) << "turned into an error at allocations" << caught;
}

}  // namespace
}  // namespace meihua
