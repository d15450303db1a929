// `meihua devices [--json] [--validate]`: the Vulkan devices this machine offers, which
// one meihua would pick, and why any cannot be used. Exit 3 without a driver or device.
#include "app/command.h"

#if MEIHUA_HAS_RENDER
#include "render/device.h"

#include <cstdio>

namespace meihua::app {
namespace {

int run_devices(bool json, bool validate) {
  render::Instance instance;
  render::InstanceOptions options;
  options.validate = validate;
  if (render::Status s = render::createInstance(instance, options); !s) {
    throw CommandError(s.code == render::Status::no_device ? kExitNoDevice : kExitFailure, s.message);
  }
  const auto devices = render::listDevices(instance);
  // Which one the default choice takes: open it, as the renderer would.
  render::Device device;
  const render::Status chosen = render::createDevice(device, instance);
  const int chosen_index = chosen ? static_cast<int>(device.info.index) : -1;
  render::destroyDevice(device);
  render::destroyInstance(instance);
  if (devices.empty()) {
    throw CommandError(kExitNoDevice, "no Vulkan device found; install mesa-vulkan-drivers (lavapipe) or a GPU driver");
  }

  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& d : devices) {
      list.push_back({{"index", d.index},
                      {"name", d.name},
                      {"type", d.type},
                      {"api_version", std::to_string(VK_API_VERSION_MAJOR(d.api_version)) + "." +
                                          std::to_string(VK_API_VERSION_MINOR(d.api_version)) + "." +
                                          std::to_string(VK_API_VERSION_PATCH(d.api_version))},
                      {"driver", d.driver},
                      {"device_local_mib", d.device_local_bytes >> 20},
                      {"suitable", d.suitable},
                      {"unsuitable_reason", d.unsuitable_reason},
                      {"default", static_cast<int>(d.index) == chosen_index}});
    }
    print_json({{"devices", list}});
  } else {
    for (const auto& d : devices) {
      std::printf("%c %u: %s [%s] Vulkan %u.%u.%u, %s, %llu MiB%s%s\n",
                  static_cast<int>(d.index) == chosen_index ? '*' : ' ', d.index, d.name.c_str(), d.type.c_str(),
                  VK_API_VERSION_MAJOR(d.api_version), VK_API_VERSION_MINOR(d.api_version),
                  VK_API_VERSION_PATCH(d.api_version), d.driver.c_str(),
                  static_cast<unsigned long long>(d.device_local_bytes >> 20), d.suitable ? "" : " - unusable: ",
                  d.unsuitable_reason.c_str());
    }
    std::printf("(* = used by default; choose another with --device N|NAME)\n");
  }
  if (chosen_index < 0) throw CommandError(kExitNoDevice, chosen.message);
  return kExitOk;
}

const bool registered = register_command({"devices", "List the Vulkan devices and the one meihua uses",
    [](CLI::App& sub) {
      auto json = std::make_shared<bool>(false);
      auto validate = std::make_shared<bool>(false);
      sub.add_flag("--json", *json, "Print JSON");
      sub.add_flag("--validate", *validate, "Enable the Vulkan validation layers");
      return [=] { return run_devices(*json, *validate); };
    }, 70});

}  // namespace
}  // namespace meihua::app
#endif
