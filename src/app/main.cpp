// meihua: animate a lion-dance performer on plum-blossom poles (see README.md).
#include "app/command.h"

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <new>
#include <vector>

namespace meihua::app {
namespace {

std::vector<Command>& commands() {
  static std::vector<Command> list;
  return list;
}

}  // namespace

bool register_command(Command command) {
  commands().push_back(std::move(command));
  return true;
}

void print_json(const nlohmann::json& j, bool compact) {
  std::cout << (compact ? j.dump() : j.dump(2)) << '\n';
}

}  // namespace meihua::app

int main(int argc, char** argv) {
  using namespace meihua::app;
  // llvmpipe allocates and frees large blocks every frame; without this glibc hands
  // them back to the kernel and faults them in again (see docs/lavapipe.md).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);

  CLI::App app{"meihua - lion dance on plum-blossom poles: pose, ease, jump, render, edit", "meihua"};
  app.set_version_flag("--version", std::string("meihua ") + MEIHUA_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto& list = commands();
  // By order, then by name: commands register from static initialisers, whose order
  // across files the linker decides, so ties must not be left to it.
  std::sort(list.begin(), list.end(), [](const Command& a, const Command& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  std::function<int()> runner;
  std::vector<std::function<int()>> runners(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    CLI::App* sub = app.add_subcommand(list[i].name, list[i].description);
    runners[i] = list[i].setup(*sub);
    sub->callback([&runner, &runners, i] { runner = runners[i]; });
  }

  try {
    app.parse(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fputs("meihua: out of memory\n", stderr);
    return kExitFailure;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    std::fprintf(stderr, "meihua: %s (see meihua --help)\n", msg.c_str());
    return kExitUsage;
  }

  try {
    return runner ? runner() : kExitUsage;
  } catch (const CommandError& e) {
    std::fprintf(stderr, "meihua: %s\n", e.what());
    return e.code;
  } catch (const std::bad_alloc&) {
    // Anywhere, for any input: one line and a failure, never an abort.
    std::fputs("meihua: out of memory\n", stderr);
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meihua: error: %s\n", e.what());
    return kExitFailure;
  }
}
