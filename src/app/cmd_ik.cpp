// `meihua ik --limb L --goal X,Y,Z [--swivel DEG] [--no-limits] [--json]`: solve one
// limb of the bind-pose performer for a model-space goal (docs/design.md §5). The goal keeps the
// end joint's bind orientation; an unreachable goal is reported, not an error.
#include "app/command.h"
#include "core/anim/ik.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace meihua::app {
namespace {

glm::vec3 parse_goal(const std::string& text) {
  const std::string what =
      "ik: --goal '" + text + "' must be three finite numbers X,Y,Z (metres, model space, each within +-1000)";
  std::vector<double> values;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v) ||
        std::fabs(v) > 1000.0) {
      throw CommandError(kExitUsage, what);
    }
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != 3) throw CommandError(kExitUsage, what);
  return {static_cast<float>(values[0]), static_cast<float>(values[1]), static_cast<float>(values[2])};
}

// A float as the shortest decimal that reads back as it (0.3, not 0.30000001192092896).
double shortest(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(v));
  return std::strtod(text, nullptr);
}

nlohmann::json quat_json(const glm::quat& q) { return {shortest(q.x), shortest(q.y), shortest(q.z), shortest(q.w)}; }

int run_ik(const std::string& limb_text, const std::string& goal_text, double swivel_deg, bool no_limits, bool json) {
  const std::optional<Limb> limb = parse_limb(limb_text);
  if (!limb) {
    throw CommandError(kExitUsage, "ik: unknown --limb '" + limb_text + "'; use left-arm, right-arm, left-leg or right-leg");
  }
  const glm::vec3 goal = parse_goal(goal_text);
  if (!std::isfinite(swivel_deg) || std::fabs(swivel_deg) > 1e6) {
    throw CommandError(kExitUsage, "ik: --swivel must be a finite angle in degrees, within +-1e6");
  }

  const Skeleton skeleton;
  std::vector<Transform> pose = bind_pose(skeleton);
  const LimbJoints lj = limb_joints(*limb);
  IkResult result;
  LimbIkJob job;
  job.skeleton = &skeleton;
  job.limb = *limb;
  job.parent_model = skeleton.bind_model()[static_cast<size_t>(lj.parent)];
  job.goal_position = goal;
  job.goal_rotation = glm::normalize(glm::quat_cast(glm::mat3(skeleton.bind_model()[static_cast<size_t>(lj.end)])));
  job.swivel = static_cast<float>(swivel_deg * (3.14159265358979323846 / 180.0));
  job.apply_limits = !no_limits;
  job.pose = pose;
  job.result = &result;
  if (!job.run()) throw CommandError(kExitFailure, "ik: the solver refused the job for " + limb_text);

  const int joints[3] = {lj.root, lj.mid, lj.end};
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (int j : joints) {
      list.push_back({{"name", joint_name(j)}, {"rotation", quat_json(pose[static_cast<size_t>(j)].rotation)}});
    }
    print_json({{"limb", limb_name(*limb)},
                {"reached", result.reached},
                {"shortfall", shortest(result.shortfall)},
                {"effector", {shortest(result.effector.x), shortest(result.effector.y), shortest(result.effector.z)}},
                {"joints", list}});
    return kExitOk;
  }
  std::printf("%s: %s", std::string(limb_name(*limb)).c_str(), result.reached ? "reached" : "NOT reached");
  if (!result.reached) std::printf(" (%.4f m short)", static_cast<double>(result.shortfall));
  std::printf(", swivel %.1f deg%s\n", static_cast<double>(rad_to_deg(result.swivel)),
              result.limited ? ", limits could not all be met" : "");
  std::printf("  effector (%.4f, %.4f, %.4f)\n", static_cast<double>(result.effector.x),
              static_cast<double>(result.effector.y), static_cast<double>(result.effector.z));
  for (int j : joints) {
    const glm::quat q = pose[static_cast<size_t>(j)].rotation;
    std::printf("  %-15s rotation (x %.5f, y %.5f, z %.5f, w %.5f)\n", std::string(joint_name(j)).c_str(),
                static_cast<double>(q.x), static_cast<double>(q.y), static_cast<double>(q.z), static_cast<double>(q.w));
  }
  return kExitOk;
}

const bool registered = register_command({"ik", "Solve one limb (closed-form 7-DOF IK) for a model-space goal",
    [](CLI::App& sub) {
      auto limb = std::make_shared<std::string>();
      auto goal = std::make_shared<std::string>();
      auto swivel = std::make_shared<double>(0.0);
      auto no_limits = std::make_shared<bool>(false);
      auto json = std::make_shared<bool>(false);
      sub.add_option("--limb", *limb, "left-arm, right-arm, left-leg or right-leg")->required();
      sub.add_option("--goal", *goal, "End joint (wrist/ankle) goal X,Y,Z in metres, bind-pose model space")->required();
      sub.add_option("--swivel", *swivel, "Swivel of the elbow/knee around the root->goal axis, degrees (+ = outward)");
      sub.add_flag("--no-limits", *no_limits, "Ignore joint limits");
      sub.add_flag("--json", *json, "Print JSON {limb, reached, shortfall, effector, joints}");
      return [=] { return run_ik(*limb, *goal, *swivel, *no_limits, *json); };
    }, 41});

}  // namespace
}  // namespace meihua::app
