// `meihua new [--layout competition|line:N|grid:RxC|random:N] [--seed S] --write FILE`: a
// new performance on a stage of that layout, the performer standing on its first two
// poles, an empty routine (the start keys generated). `random` keeps the rules of a real
// stage (core/route/stage_layout.h).
#include "app/command.h"
#include "core/io/performance_io.h"
#include "core/route/stage_layout.h"

#include <cstdio>
#include <stdexcept>

namespace meihua::app {
namespace {

struct NewOptions {
  std::string layout = "competition";
  int64_t seed = 1;
  bool seed_given = false;
  std::string write;
};

int run_new(const NewOptions& o) {
  StageLayoutSpec spec;
  if (auto err = parse_stage_layout(o.layout, &spec)) throw CommandError(kExitUsage, "new: " + err->message);
  if (o.seed_given && spec.kind != StageLayoutSpec::Kind::random) {
    throw CommandError(kExitUsage, "new: --seed only applies to --layout random:N");
  }
  if (o.seed < 0 || o.seed > 0xffffffffLL) throw CommandError(kExitUsage, "new: --seed must be 0 to 4294967295");
  spec.seed = static_cast<uint32_t>(o.seed);
  Performance perf;
  try {
    perf = make_new_performance(make_stage_layout(spec), "new stage: " + format_stage_layout(spec));
  } catch (const std::invalid_argument& e) {
    throw CommandError(kExitFailure, std::string("new: ") + e.what());
  }
  if (auto err = save_performance(perf, o.write)) throw CommandError(kExitFailure, "new: " + err->message);
  std::printf("wrote %s: %zu poles (%s), start on poles %d and %d\n", o.write.c_str(), perf.poles.size(),
              format_stage_layout(spec).c_str(), perf.start_left_pole, perf.start_right_pole);
  return kExitOk;
}

const bool registered = register_command({"new", "Write a new performance: a stage layout, the performer on its first two poles",
    [](CLI::App& sub) {
      auto o = std::make_shared<NewOptions>();
      sub.add_option("--layout", o->layout, "competition (the demo's 21 poles), line:N, grid:RxC or random:N")
          ->capture_default_str();
      sub.add_option_function<int64_t>("--seed", [o](int64_t s) { o->seed = s; o->seed_given = true; },
                                       "Random layout seed (default 1)");
      sub.add_option("--write", o->write, "The performance file to write")->required();
      return [=] { return run_new(*o); };
    }, 12});

}  // namespace
}  // namespace meihua::app
