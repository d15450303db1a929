// meihua editor: the editor's one result type. A command (ui/commands.h,
// ui/routine_commands.h, ui/rhythm.h, ...) returns a Result: ok, or refused with one line
// that also went to the status bar. Starting the window and running it
// (ui/editor_window.h, ui/editor_app.h) return one too; its exit code is what
// `meihua edit` exits with (core/exit_codes.h).
#pragma once

#include "core/exit_codes.h"

#include <string>
#include <utility>

namespace meihua::ui {

struct Result {
  bool ok = true;
  std::string error;                // one line when !ok
  int failure_code = kExitFailure;  // when !ok: the exit code if this failure ends the program

  explicit operator bool() const { return ok; }
  // 0 when ok, else failure_code.
  int exit_code() const { return ok ? kExitOk : failure_code; }
};

// A failure with its exit code (kExitUsage: a bad option; kExitNoDevice: no display or
// no Vulkan device; kExitFailure: anything else).
inline Result failure(int exit_code, std::string message) { return Result{false, std::move(message), exit_code}; }

}  // namespace meihua::ui
