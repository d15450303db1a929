// meihua app: subcommands register themselves here, so each lives in its own
// cmd_*.cpp and main.cpp never changes when one is added.
//
// Exit codes, everywhere: 0 ok; 1 runtime failure; 2 usage error or bad input (a
// malformed file, an unreachable jump); 3 no Vulkan device or no display.
#pragma once

#include "core/exit_codes.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <stdexcept>
#include <string>

namespace meihua::app {

// The exit codes (core/exit_codes.h), as app:: names too.
using meihua::kExitFailure;
using meihua::kExitNoDevice;
using meihua::kExitOk;
using meihua::kExitUsage;

// Thrown by a command to stop with a one-line message and an exit code.
struct CommandError : std::runtime_error {
  CommandError(int exit_code, const std::string& message) : std::runtime_error(message), code(exit_code) {}
  int code;
};

struct Command {
  std::string name;
  std::string description;
  // Adds the command's options to `sub` and returns what runs it after parsing.
  std::function<std::function<int()>(CLI::App& sub)> setup;
  int order = 100;  // position in --help
};

// Returns true so it can initialise a namespace-scope constant in the command's file.
bool register_command(Command command);

// `meihua bench` report sections: each adds flat numeric figures (and `device`).
struct BenchOptions {
  bool quick = false;  // fewer repetitions (tests)
};
using BenchSection = std::function<void(nlohmann::json& report, const BenchOptions& options)>;
bool register_bench(std::string name, BenchSection section, int order = 100);

// Prints JSON to stdout: pretty by default, one line when compact.
void print_json(const nlohmann::json& j, bool compact = false);

}  // namespace meihua::app
