// `meihua jump --distance R --v0 V [--rise DH] [--g G] [--json]`: the launch angle,
// apex and flight time of both arcs of one jump (docs/design.md §6).
#include "app/command.h"
#include "core/choreography/jump.h"
#include "core/anim/transform.h"

#include <cmath>
#include <cstdio>

namespace meihua::app {
namespace {

struct JumpOptions {
  double distance = std::nan("");
  double v0 = std::nan("");
  double rise = 0.0;
  double g = 9.81;
  bool json = false;
};

nlohmann::json arc_json(const JumpArc& arc) {
  return {{"theta_deg", arc.theta * 180.0 / 3.14159265358979323846},
          {"apex", arc.apex},
          {"flight_time", arc.flight_time}};
}

int run_jump(const JumpOptions& o) {
  // Ranges far beyond any stage, small enough that no figure overflows or underflows
  // (apex <= v0^2 / 2g = 5e6 m at the extremes).
  if (!std::isfinite(o.distance) || o.distance < 0.0 || o.distance > 1000.0) {
    throw CommandError(kExitUsage, "jump: --distance R must be a finite number of metres in [0, 1000]");
  }
  if (!std::isfinite(o.v0) || o.v0 <= 0.0 || o.v0 > 1000.0) {
    throw CommandError(kExitUsage, "jump: --v0 V must be a speed in (0, 1000] m/s");
  }
  if (!std::isfinite(o.rise) || std::fabs(o.rise) > 1000.0) {
    throw CommandError(kExitUsage, "jump: --rise DH must be a finite number of metres in [-1000, 1000]");
  }
  if (!std::isfinite(o.g) || o.g < 0.1 || o.g > 1000.0) {
    throw CommandError(kExitUsage, "jump: --g G must be in [0.1, 1000] m/s^2");
  }
  JumpSolution s;
  JumpJob job{o.distance, o.rise, o.v0, o.g, &s};
  if (!job.run()) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "jump: distance %.2f m, rise %.2f m is out of reach at v0 %.2f m/s: least v0 %.2f m/s", o.distance,
                  o.rise, o.v0, s.least_v0);
    throw CommandError(kExitUsage, buf);
  }
  if (o.json) {
    print_json({{"distance", o.distance}, {"v0", o.v0}, {"rise", o.rise}, {"g", o.g},
                {"low", arc_json(s.low)}, {"high", arc_json(s.high)}});
    return kExitOk;
  }
  std::printf("jump: distance %.3f m, rise %.3f m, v0 %.3f m/s, g %.3f m/s^2 (least v0 %.2f m/s)\n", o.distance,
              o.rise, o.v0, o.g, s.least_v0);
  for (const auto& [name, arc] : {std::pair{"low ", s.low}, std::pair{"high", s.high}}) {
    std::printf("  %s  theta %6.2f deg  apex %.3f m above take-off at %.3f s  flight time %.3f s\n", name,
                rad_to_deg(static_cast<float>(arc.theta)), arc.apex, arc.apex_time, arc.flight_time);
  }
  return kExitOk;
}

const bool registered = register_command({"jump", "Solve a jump: launch angle, apex and flight time of both arcs",
    [](CLI::App& sub) {
      auto o = std::make_shared<JumpOptions>();
      sub.add_option("--distance", o->distance, "R: horizontal take-off to landing distance, metres")->required();
      sub.add_option("--v0", o->v0, "Launch speed, m/s")->required();
      sub.add_option("--rise", o->rise, "Landing minus take-off height, metres (default 0)");
      sub.add_option("--g", o->g, "Gravity, m/s^2 (default 9.81)");
      sub.add_flag("--json", o->json, "Print JSON");
      return [=] { return run_jump(*o); };
    }, 41});

}  // namespace
}  // namespace meihua::app
