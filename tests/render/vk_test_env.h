// Shared set-up of the render tests: one Vulkan instance + device (lavapipe in CI) with
// the validation layers on (MEIHUA_VALIDATE=1 from tests/CMakeLists.txt), and a check
// that the layers reported no error. Tests skip (not fail) only when the machine has no
// Vulkan device at all, and never under CI=true: there a missing lavapipe fails, so a CI
// run cannot go green without the render tests. With MEIHUA_VALIDATE set, missing layers
// are a failure.
#pragma once

#include "render/device.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string_view>

namespace meihua::render::testing {

// True when the tests run in CI (CI=true, as CI services set it).
inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string_view(ci) == "true";
}

}  // namespace meihua::render::testing

// In a test body or SetUp: a Status of no_device skips the test, or fails it under CI.
#define MEIHUA_SKIP_IF_NO_DEVICE(status)                                                       \
  if ((status).code == ::meihua::render::Status::no_device) {                                 \
    if (::meihua::render::testing::in_ci()) {                                                 \
      FAIL() << "no Vulkan device under CI=true (install mesa-vulkan-drivers): " << (status).message; \
    }                                                                                         \
    GTEST_SKIP() << (status).message;                                                         \
  }

namespace meihua::render::testing {

struct VulkanFixture : ::testing::Test {
  Instance instance;
  Device device;
  ValidationCounts before;

  void SetUp() override {
    before = validation_counts();
    InstanceOptions options;
    options.validate = true;
    Status s = createInstance(instance, options);
    MEIHUA_SKIP_IF_NO_DEVICE(s);
    ASSERT_TRUE(s) << s.message;
    ASSERT_TRUE(instance.validation);
    s = createDevice(device, instance);
    MEIHUA_SKIP_IF_NO_DEVICE(s);
    ASSERT_TRUE(s) << s.message;
  }
  void TearDown() override {
    destroyDevice(device);
    destroyInstance(instance);
    // Counted through destruction too, so leaked objects fail the test.
    EXPECT_EQ(validation_counts().errors, before.errors) << "Vulkan validation errors (printed above)";
  }
};

}  // namespace meihua::render::testing
