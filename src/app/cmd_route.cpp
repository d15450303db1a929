// `meihua route [FILE] --from POLE[,POLE] --to POLE[,POLE] [--via POLE,...] [--max-v0 V]
// [--prefer time|steps|jumps] [--write OUT] [--json]`: plans the stance actions and jumps
// from one stance to another over the stage of FILE (the demo without one); see
// core/route/route.h. --write saves the stage with the planned routine and its keys. --json
// prints {"feasible": true, "cost", "items": [{"kind", "name", "left_pole", "right_pole",
// "duration"}...], "expanded"}. No route: exit 2 with the gap that could not be crossed.
#include "perf/timing.h"
#include "app/command.h"
#include "app/performance_input.h"
#include "core/choreography/demo_performance.h"
#include "core/route/stage_layout.h"
#include "core/io/performance_io.h"
#include "core/route/route.h"
#include "core/choreography/routine_edits.h"

#include <chrono>
#include <cstdio>
#include <sstream>

namespace meihua::app {
namespace {

using Json = nlohmann::ordered_json;

struct RouteOptions {
  std::string file;
  std::string from, to, via;
  double max_v0 = 5.0;
  std::string prefer = "time";
  std::string write;
  bool json = false;
  int64_t max_states = 200000;
  int64_t max_search_mb = 1024;
};

std::vector<int> parse_poles(const std::string& text, const char* option) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size() || v < 0) {
      throw CommandError(kExitUsage, std::string("route: ") + option + " " + text + ": expected pole ids (e.g. 3 or 3,4)");
    }
    out.push_back(v);
  }
  if (out.empty() && !text.empty()) {
    throw CommandError(kExitUsage, std::string("route: ") + option + " " + text + ": expected pole ids");
  }
  return out;
}

RouteStance parse_stance(const std::string& text, const char* option) {
  const std::vector<int> ids = parse_poles(text, option);
  if (ids.size() != 1 && ids.size() != 2) {
    throw CommandError(kExitUsage, std::string("route: ") + option + " " + text +
                                       ": give LEFT,RIGHT (the poles under the left and the right foot) or one pole for both");
  }
  return {ids[0], ids.back()};
}

Performance load_stage(const std::string& file) {
  if (file.empty()) return make_demo_routine();
  std::optional<Performance> p = load_performance_or_demo(file);
  if (!p) throw CommandError(kExitUsage, "route: " + file + " does not load");
  return std::move(*p);
}

int run_route(const RouteOptions& o) {
  const Performance stage = load_stage(o.file);
  RouteRequest rq;
  rq.stage = &stage;
  rq.from = parse_stance(o.from, "--from");
  rq.to = parse_stance(o.to, "--to");
  rq.via = parse_poles(o.via, "--via");
  rq.max_v0 = o.max_v0;
  if (o.max_states < 1 || o.max_states > 100000000) throw CommandError(kExitUsage, "route: --max-states must be in [1, 100000000]");
  if (o.max_search_mb < 16 || o.max_search_mb > 1048576) throw CommandError(kExitUsage, "route: --max-search-mb must be in [16, 1048576]");
  rq.max_expansions = static_cast<size_t>(o.max_states);
  rq.max_search_bytes = static_cast<size_t>(o.max_search_mb) << 20;
  if (!(o.max_v0 > 0.0) || o.max_v0 > 20.0) throw CommandError(kExitUsage, "route: --max-v0 must be in (0, 20] m/s");
  if (o.prefer == "time") {
    rq.prefer = RoutePrefer::time;
  } else if (o.prefer == "steps") {
    rq.prefer = RoutePrefer::steps;
  } else if (o.prefer == "jumps") {
    rq.prefer = RoutePrefer::jumps;
  } else {
    throw CommandError(kExitUsage, "route: --prefer " + o.prefer + ": expected time, steps or jumps");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const RouteResult r = plan_route(rq);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!r.feasible) {
    if (o.json && r.gap) {
      Json j = {{"feasible", false},
                {"gap",
                 {{"from_pole", r.gap->from_pole},
                  {"to_pole", r.gap->to_pole},
                  {"distance", r.gap->distance},
                  {"rise", r.gap->rise},
                  {"least_v0", r.gap->least_v0},
                  {"longest_step", r.gap->longest_step}}},
                {"expanded", r.expanded}};
      std::printf("%s\n", j.dump(2).c_str());
    }
    throw CommandError(r.bad_request ? kExitUsage : (r.gap ? kExitUsage : kExitFailure), "route: " + message_of(r.error));
  }
  if (!o.write.empty()) {
    Performance out;
    if (auto err = route_performance(rq, r, &out)) throw CommandError(kExitFailure, "route: " + err->message);
    if (auto err = save_performance(out, o.write)) throw CommandError(kExitFailure, "route: " + err->message);
  }
  if (o.json) {
    Json items = Json::array();
    for (const RouteMove& m : r.moves) {
      items.push_back({{"kind", routine_kind_name(m.item.kind)},
                       {"name", m.item.name},
                       {"left_pole", m.item.left_pole},
                       {"right_pole", m.item.right_pole},
                       {"duration", m.duration}});
    }
    Json j = {{"feasible", true}, {"cost", r.cost}, {"items", items}, {"expanded", r.expanded}};
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  for (size_t i = 0; i < r.moves.size(); ++i) {
    const RouteMove& m = r.moves[i];
    std::printf("%3zu  %-6s %-8s left %-4d right %-4d %6.2f s", i + 1, std::string(routine_kind_name(m.item.kind)).c_str(),
                m.item.name.c_str(), m.item.left_pole, m.item.right_pole, m.duration);
    if (m.item.kind == RoutineItem::Kind::jump) {
      std::printf("  v0 %.2f m/s %s arc", m.item.jump.v0, m.item.jump.high_arc ? "high" : "low");
    }
    std::printf("\n");
  }
  const char* unit = rq.prefer == RoutePrefer::time ? " s" : rq.prefer == RoutePrefer::steps ? " steps" : " jumps";
  std::printf("cost %.6g%s, %zu moves, %.2f s; %zu states expanded, %zu moves generated, %.1f ms%s%s\n", r.cost, unit,
              r.moves.size(), r.duration, r.expanded, r.generated, ms, o.write.empty() ? "" : "; wrote ",
              o.write.c_str());
  return kExitOk;
}

// `meihua bench` section "route": the demo stage from its start to its last pair, and
// corner to corner on a 200-pole random stage (seed 1), in thread CPU time.
void bench_route(nlohmann::json& report, const BenchOptions& options) {
  const int runs = options.quick ? 3 : 9;
  auto time_plan = [&](const Performance& stage, RouteStance from, RouteStance to, const char* key) {
    RouteRequest rq;
    rq.stage = &stage;
    rq.from = from;
    rq.to = to;
    RouteResult r;
    const double s = bench::median_seconds(runs, [&] { r = plan_route(rq); });
    report[std::string(key) + "_ms"] = s * 1e3;
    report[std::string(key) + "_expanded"] = r.expanded;
    report[std::string(key) + "_generated"] = r.generated;
    report[std::string(key) + "_feasible"] = r.feasible ? 1 : 0;
  };
  const Performance demo = make_demo_routine();
  time_plan(demo, {demo.start_left_pole, demo.start_right_pole}, {19, 20}, "route_demo");
  StageLayoutSpec spec;
  spec.kind = StageLayoutSpec::Kind::random;
  spec.count = 200;
  spec.seed = 1;
  const Performance big = make_new_performance(make_stage_layout(spec), "random:200");
  time_plan(big, {big.start_left_pole, big.start_right_pole}, far_corner_stance(big), "route_200");
}

const bool bench_registered = register_bench("route", bench_route, 70);

// `meihua bench` section "routine": a routine change on the demo with hand edits kept -
// item 7 changed (regenerate_demo_ms) and item 0 changed (everything regenerated).
void bench_routine(nlohmann::json& report, const BenchOptions& options) {
  const int runs = options.quick ? 3 : 9;
  const Performance demo = make_demo_performance();
  GeneratedRoutine generated;
  if (generate_routine(demo, &generated)) return;
  Performance edited = demo;
  edited.timeline.track(TrackId::pelvis).keys[10].position.y -= 0.02f;  // one hand edit
  for (auto [item, key] : {std::pair{size_t{7}, "regenerate_demo_ms"}, std::pair{size_t{0}, "regenerate_demo_all_ms"}}) {
    std::vector<RoutineItem> routine = demo.routine;
    routine[item].params["swing"] = 0.2f;
    if (routine[item].kind != RoutineItem::Kind::gesture) routine[item].params = {{"depth", 0.12f}};
    std::vector<double> times;
    bool ok = true;
    for (int r = 0; r < runs + 1; ++r) {
      Performance doc = edited;
      GeneratedRoutine g = generated;
      const double t0 = bench::thread_seconds();
      ok = !change_routine(doc, g, routine) && ok;
      if (r > 0) times.push_back(bench::thread_seconds() - t0);
    }
    report[key] = ok ? bench::median(times) * 1e3 : -1.0;  // -1: the change did not generate
  }
}

const bool routine_bench_registered = register_bench("routine", bench_routine, 71);

const bool registered = register_command({"route", "Plan the steps and jumps from one stance to another over the poles",
    [](CLI::App& sub) {
      auto o = std::make_shared<RouteOptions>();
      sub.add_option("file", o->file, "The performance whose stage to plan on (default: the demo)");
      sub.add_option("--from", o->from, "Start stance LEFT,RIGHT (pole ids), or one pole for both feet")->required();
      sub.add_option("--to", o->to, "Goal stance LEFT,RIGHT, or one pole for both feet")->required();
      sub.add_option("--via", o->via, "Poles a foot must stand on on the way, in order (comma-separated)");
      sub.add_option("--max-v0", o->max_v0, "Fastest jump launch speed, m/s")->capture_default_str();
      sub.add_option("--prefer", o->prefer, "Cost: time (seconds), steps (stance actions) or jumps")->capture_default_str();
      sub.add_option("--write", o->write, "Write the stage with the planned routine and its keys");
      sub.add_flag("--json", o->json, "Print the plan as JSON");
      sub.add_option("--max-states", o->max_states,
                     "The search gives up (and says so) after this many states, per leg between via poles")
          ->capture_default_str();
      sub.add_option("--max-search-mb", o->max_search_mb,
                     "... or when its states and queue would take more than this many MiB of memory (per leg; the "
                     "process needs this much more than the stage itself)")
          ->capture_default_str();
      return [=] { return run_route(*o); };
    }, 45});

}  // namespace
}  // namespace meihua::app
