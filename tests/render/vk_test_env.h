// Shared set-up of the render tests: one Vulkan instance + device (lavapipe in CI) with
// the validation layers on (MEIHUA_VALIDATE=1 from tests/CMakeLists.txt), and a check
// that the layers reported no error. Tests skip (not fail) only when the machine has no
// Vulkan device at all; with MEIHUA_VALIDATE set, missing layers are a failure.
#pragma once

#include "render/device.h"

#include <gtest/gtest.h>

#include <cstdlib>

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
    if (s.code == Status::no_device) GTEST_SKIP() << s.message;
    ASSERT_TRUE(s) << s.message;
    ASSERT_TRUE(instance.validation);
    s = createDevice(device, instance);
    if (s.code == Status::no_device) GTEST_SKIP() << s.message;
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
