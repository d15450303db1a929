// `meihua bench [--json] [--quick]`: the figures users care about, measured here, as one
// flat JSON object of numbers. Sections are registered by the cmd_*/bench_* files.
#include "app/command.h"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace meihua::app {
namespace {

struct Section {
  std::string name;
  BenchSection run;
  int order;
};

std::vector<Section>& sections() {
  static std::vector<Section> list;
  return list;
}

int run_bench(bool json, const BenchOptions& options, const std::vector<std::string>& only) {
  auto& list = sections();
  // By order, then by name (sections register from static initialisers in any order).
  std::sort(list.begin(), list.end(), [](const Section& a, const Section& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  for (const std::string& name : only) {
    if (std::none_of(list.begin(), list.end(), [&](const Section& s) { return s.name == name; })) {
      std::string known;
      for (const Section& s : list) known += (known.empty() ? "" : ", ") + s.name;
      throw CommandError(kExitUsage, "bench: --only " + name + ": no such section (known: " + known + ")");
    }
  }
  nlohmann::json report = nlohmann::json::object();
  for (const Section& s : list) {
    if (!only.empty() && std::find(only.begin(), only.end(), s.name) == only.end()) continue;
    if (!json) std::fprintf(stderr, "bench: %s...\n", s.name.c_str());
    s.run(report, options);
  }
  if (json) {
    print_json(report);
  } else {
    for (auto& [key, value] : report.items()) {
      if (value.is_number_float()) {
        std::printf("%-28s %.6g\n", key.c_str(), value.get<double>());
      } else {
        std::printf("%-28s %s\n", key.c_str(), value.dump().c_str());
      }
    }
  }
  return kExitOk;
}

const bool registered = register_command({"bench", "Measure speed on this machine (one flat JSON object with --json)",
    [](CLI::App& sub) {
      auto json = std::make_shared<bool>(false);
      auto options = std::make_shared<BenchOptions>();
      auto only = std::make_shared<std::vector<std::string>>();
      sub.add_flag("--json", *json, "Print one flat JSON object");
      sub.add_flag("--quick", options->quick, "Fewer repetitions (noisier figures)");
      sub.add_option("--only", *only, "Run only these sections (core, pose, render, ...)");
      return [=] { return run_bench(*json, *options, *only); };
    }, 90});

}  // namespace

bool register_bench(std::string name, BenchSection section, int order) {
  sections().push_back({std::move(name), std::move(section), order});
  return true;
}

}  // namespace meihua::app
