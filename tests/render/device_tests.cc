// render/device: instance, validation messenger, device choice and shutdown.
#include "render/device.h"
#include "render/resources.h"
#include "render/vk_test_env.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

namespace meihua::render {
namespace {

using testing::VulkanFixture;

// Sets an environment variable for one scope and puts the old value back.
struct ScopedEnv {
  std::string name;
  std::optional<std::string> old;
  ScopedEnv(const char* n, const char* value) : name(n) {
    if (const char* v = std::getenv(n)) old = v;
    setenv(n, value, 1);
  }
  ~ScopedEnv() {
    if (old) setenv(name.c_str(), old->c_str(), 1);
    else unsetenv(name.c_str());
  }
};

// MEIHUA_VALIDATE=1 turns the layers on for an instance that did not ask for them, and
// the layers then count a real error: a sampler with anisotropy, which the device was
// created without, is invalid (VUID-VkSamplerCreateInfo-anisotropyEnable-01070).
TEST(Validation, EnvVariableTurnsItOn) {
  ScopedEnv env("MEIHUA_VALIDATE", "1");
  Instance instance;
  InstanceOptions options;
  options.validate = false;
  options.print_messages = false;
  Status s = createInstance(instance, options);
  MEIHUA_SKIP_IF_NO_DEVICE(s);
  ASSERT_TRUE(s) << s.message;
  EXPECT_TRUE(instance.validation);
  EXPECT_NE(instance.messenger, VK_NULL_HANDLE);
  Device device;
  s = createDevice(device, instance);
  ASSERT_TRUE(s) << s.message;
  const ValidationCounts before = validation_counts();
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.anisotropyEnable = VK_TRUE;
  info.maxAnisotropy = 4.0f;
  VkSampler sampler = VK_NULL_HANDLE;
  vkCreateSampler(device.device, &info, nullptr, &sampler);
  EXPECT_GT(validation_counts().errors, before.errors) << "the validation layers did not report an invalid sampler";
  if (sampler != VK_NULL_HANDLE) vkDestroySampler(device.device, sampler, nullptr);
  destroyDevice(device);
  destroyInstance(instance);
}

// MEIHUA_VALIDATE=0 (or unset) leaves an instance that did not ask for validation without it.
TEST(Validation, EnvVariableZeroLeavesItOff) {
  ScopedEnv env("MEIHUA_VALIDATE", "0");
  EXPECT_FALSE(validation_requested_by_env());
  Instance instance;
  Status s = createInstance(instance, {});
  MEIHUA_SKIP_IF_NO_DEVICE(s);
  ASSERT_TRUE(s) << s.message;
  EXPECT_FALSE(instance.validation);
  EXPECT_EQ(instance.messenger, VK_NULL_HANDLE);
  destroyInstance(instance);
}

TEST(Device, ListsAtLeastOneSuitableDevice) {
  Instance instance;
  Status s = createInstance(instance, {});
  MEIHUA_SKIP_IF_NO_DEVICE(s);
  ASSERT_TRUE(s) << s.message;
  const auto devices = listDevices(instance);
  ASSERT_FALSE(devices.empty());
  bool any = false;
  for (const auto& d : devices) {
    EXPECT_FALSE(d.name.empty());
    EXPECT_EQ(d.suitable, d.unsuitable_reason.empty());
    any |= d.suitable;
  }
  EXPECT_TRUE(any);
  destroyInstance(instance);
  EXPECT_EQ(instance.instance, VK_NULL_HANDLE);
}

TEST_F(VulkanFixture, DefaultChoiceHasAGraphicsComputeQueue) {
  EXPECT_NE(device.device, VK_NULL_HANDLE);
  EXPECT_NE(device.queue, VK_NULL_HANDLE);
  EXPECT_TRUE(device.info.suitable);
  EXPECT_NE(device.commands.begin_rendering, nullptr);
  EXPECT_NE(device.commands.end_rendering, nullptr);
  EXPECT_GE(device.properties.apiVersion, VK_API_VERSION_1_2);
}

TEST_F(VulkanFixture, SelectByIndexAndByNameSubstring) {
  const auto devices = listDevices(instance);
  Device by_index;
  DeviceOptions o;
  o.select = std::to_string(device.info.index);
  ASSERT_TRUE(createDevice(by_index, instance, o));
  EXPECT_EQ(by_index.info.name, device.info.name);
  destroyDevice(by_index);

  // A lower-case piece of the name, matched case-insensitively.
  std::string piece = device.info.name.substr(0, 4);
  for (char& c : piece) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  Device by_name;
  o.select = piece;
  ASSERT_TRUE(createDevice(by_name, instance, o));
  EXPECT_EQ(by_name.info.name, device.info.name);
  destroyDevice(by_name);
}

// Naming a device that is not there is the caller's mistake (exit 2), not a missing device.
TEST_F(VulkanFixture, BadSelectionIsABadRequestNotACrash) {
  Device d;
  DeviceOptions o;
  o.select = "99";
  Status s = createDevice(d, instance, o);
  EXPECT_EQ(s.code, Status::bad_request);
  EXPECT_NE(s.message.find("99"), std::string::npos);
  EXPECT_EQ(d.device, VK_NULL_HANDLE);
  destroyDevice(d);  // no-op on an empty handle
  o.select = "no-such-gpu-anywhere";
  s = createDevice(d, instance, o);
  EXPECT_EQ(s.code, Status::bad_request);
  EXPECT_NE(s.message.find("no-such-gpu-anywhere"), std::string::npos);
}

TEST(Device, WithoutAnInstanceIsAnErrorValue) {
  Instance none;
  Device d;
  const Status s = createDevice(d, none);
  EXPECT_FALSE(s);
  EXPECT_FALSE(s.message.empty());
}

TEST_F(VulkanFixture, ValidationCountsAnError) {
  // Provoke one real validation error (a buffer of size 0 is invalid usage) and check the
  // messenger counted it; then forgive it so the fixture's zero-error check still holds.
  const ValidationCounts start = validation_counts();
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = 0;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  const VkResult r = vkCreateBuffer(device.device, &info, nullptr, &buffer);
  if (r == VK_SUCCESS && buffer) vkDestroyBuffer(device.device, buffer, nullptr);
  EXPECT_GT(validation_counts().errors, start.errors);
  before.errors += validation_counts().errors - start.errors;
}

TEST_F(VulkanFixture, BuffersMapAndSubmitAndWaitCopies) {
  VkCommandPool pool = createCommandPool(device);
  Buffer a, b;
  createBuffer(a, device, 1024, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
  createBuffer(b, device, 1024, VK_BUFFER_USAGE_TRANSFER_DST_BIT, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
  ASSERT_NE(a.data, nullptr);
  for (int i = 0; i < 1024; ++i) static_cast<uint8_t*>(a.data)[i] = static_cast<uint8_t>(i * 7);
  submitAndWait(device, pool, [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, 1024};
    vkCmdCopyBuffer(cmd, a.buffer, b.buffer, 1, &region);
  });
  EXPECT_EQ(std::memcmp(a.data, b.data, 1024), 0);
  destroyBuffer(b, device);
  destroyBuffer(a, device);
  vkDestroyCommandPool(device.device, pool, nullptr);
}

}  // namespace
}  // namespace meihua::render
