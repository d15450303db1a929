// `meihua rig [--json]`: the performer skeleton in its bind pose.
#include "app/command.h"
#include "core/mesh/mesh.h"
#include "core/anim/rig.h"

#include <cstdio>

namespace meihua::app {
namespace {

nlohmann::json vec_json(const glm::vec3& v) { return {v.x, v.y, v.z}; }

int run_rig(bool json) {
  const Skeleton skeleton;
  nlohmann::json joints = nlohmann::json::array();
  for (int j = 0; j < kJointCount; ++j) {
    const int p = skeleton.parents()[static_cast<size_t>(j)];
    joints.push_back({{"name", joint_name(j)},
                      {"parent", p < 0 ? nlohmann::json(nullptr) : nlohmann::json(joint_name(p))},
                      {"bind_position", vec_json(skeleton.bind_position(j))}});
  }
  nlohmann::json out = {{"joints", joints}};
  // The procedural performer mesh at its default level of detail.
  const MeshSize mesh = performer_mesh_size(skeleton);
  out["vertices"] = mesh.vertices;
  out["triangles"] = mesh.triangles;
  if (json) {
    print_json(out);
    return kExitOk;
  }
  std::printf("performer skeleton, height %.2f m, %d joints\n", skeleton.proportions().height, kJointCount);
  std::printf("performer mesh (default detail): %zu vertices, %zu triangles\n", mesh.vertices, mesh.triangles);
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3 p = skeleton.bind_position(j);
    const int parent = skeleton.parents()[static_cast<size_t>(j)];
    std::printf("  %-15s parent %-15s at (%6.3f, %6.3f, %6.3f)\n", std::string(joint_name(j)).c_str(),
                parent < 0 ? "-" : std::string(joint_name(parent)).c_str(), p.x, p.y, p.z);
  }
  return kExitOk;
}

const bool registered = register_command({"rig", "Print the performer skeleton (and its mesh size)",
    [](CLI::App& sub) {
      auto json = std::make_shared<bool>(false);
      sub.add_flag("--json", *json, "Print JSON");
      return [=] { return run_rig(*json); };
    }, 30});

}  // namespace
}  // namespace meihua::app
