// meihua core: checked preconditions. MEIHUA_CHECK(condition, message) stops the program
// with one line on stderr when `condition` is false:
//
//   meihua: internal error: <message> [<condition> at <file>:<line>]
//
// It is for what a caller or the build must guarantee (an argument in its documented
// range, the data files the build embeds), never for a user's input, which is an Error
// (core/error.h). The message says how to fix the cause, in the manner of Dear ImGui's
// IM_ASSERT messages: "data/poser_params.json: ...; fix the file and rebuild". The check
// is on in every build type: it guards what release builds ship.
#pragma once

#include <string>

namespace meihua {

[[noreturn]] void check_failed(const char* condition, const char* file, int line, const std::string& message);

}  // namespace meihua

#define MEIHUA_CHECK(condition, message)                                        \
  do {                                                                          \
    if (!(condition)) ::meihua::check_failed(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
