// meihua: the process exit codes, one set for the CLI (src/app) and the editor (ui/):
// 0 ok; 1 runtime failure; 2 usage error or bad input (a malformed file, an unreachable
// jump); 3 no Vulkan device or no display.
#pragma once

namespace meihua {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitNoDevice = 3;

}  // namespace meihua
