#include "core/anim/rig.h"

#include <glm/gtc/matrix_inverse.hpp>

namespace meihua {
namespace {

constexpr std::array<std::string_view, kJointCount> kJointNames{
    "pelvis",         "spine",         "chest",          "neck",         "head",
    "left_clavicle",  "left_shoulder", "left_elbow",     "left_wrist",
    "right_clavicle", "right_shoulder", "right_elbow",   "right_wrist",
    "left_hip",       "left_knee",     "left_ankle",     "left_toe",
    "right_hip",      "right_knee",    "right_ankle",    "right_toe"};

constexpr std::array<int16_t, kJointCount> kParents{
    -1,           joint::pelvis,         joint::spine,          joint::chest,          joint::neck,
    joint::chest, joint::left_clavicle,  joint::left_shoulder,  joint::left_elbow,
    joint::chest, joint::right_clavicle, joint::right_shoulder, joint::right_elbow,
    joint::pelvis, joint::left_hip,      joint::left_knee,      joint::left_ankle,
    joint::pelvis, joint::right_hip,     joint::right_knee,     joint::right_ankle};

}  // namespace

std::string_view joint_name(int joint_index) {
  if (joint_index < 0 || joint_index >= kJointCount) return "unknown";
  return kJointNames[static_cast<size_t>(joint_index)];
}

std::string_view limb_name(Limb limb) {
  switch (limb) {
    case Limb::left_arm: return "left-arm";
    case Limb::right_arm: return "right-arm";
    case Limb::left_leg: return "left-leg";
    case Limb::right_leg: return "right-leg";
  }
  return "unknown";
}

std::optional<Limb> parse_limb(std::string_view name) {
  for (Limb l : kLimbs) {
    if (limb_name(l) == name) return l;
  }
  return std::nullopt;
}

Skeleton::Skeleton(const Proportions& proportions) : proportions_(proportions), parents_(kParents) {
  const float h = proportions.height;
  // Offsets from each joint's parent as fractions of the height (anthropometric
  // ratios, e.g. Drillis & Contini); x is mirrored for the right side.
  auto set = [&](int j, float x, float y, float z) { bind_local_[static_cast<size_t>(j)].translation = glm::vec3(x, y, z) * h; };
  set(joint::pelvis, 0.0f, 0.530f, 0.0f);
  set(joint::spine, 0.0f, 0.070f, -0.005f);
  set(joint::chest, 0.0f, 0.120f, 0.000f);
  set(joint::neck, 0.0f, 0.115f, 0.005f);
  set(joint::head, 0.0f, 0.045f, 0.010f);
  for (int s = 0; s < 2; ++s) {
    const float sx = s == 0 ? 1.0f : -1.0f;
    const int base_arm = s == 0 ? joint::left_clavicle : joint::right_clavicle;
    set(base_arm + 0, sx * 0.020f, 0.080f, 0.010f);   // clavicle (sterno-clavicular joint)
    set(base_arm + 1, sx * 0.090f, 0.015f, -0.010f);  // shoulder
    set(base_arm + 2, sx * 0.175f, 0.000f, 0.000f);   // elbow: upper arm
    set(base_arm + 3, sx * 0.150f, 0.000f, 0.000f);   // wrist: forearm
    const int base_leg = s == 0 ? joint::left_hip : joint::right_hip;
    set(base_leg + 0, sx * 0.055f, -0.040f, 0.000f);  // hip
    set(base_leg + 1, 0.0f, -0.225f, 0.000f);         // knee: thigh
    set(base_leg + 2, 0.0f, -0.220f, 0.000f);         // ankle: shin (ankle 0.045 h above floor)
    set(base_leg + 3, 0.0f, -0.030f, 0.075f);         // toe: ball of the foot
  }
  sole_offset_ = glm::vec3(0.0f, -0.045f, 0.025f) * h;
  grip_length_ = 0.045f * h;

  for (int j = 0; j < kJointCount; ++j) {
    const int p = parents_[static_cast<size_t>(j)];
    const glm::mat4 local = bind_local_[static_cast<size_t>(j)].matrix();
    bind_model_[static_cast<size_t>(j)] = p < 0 ? local : bind_model_[static_cast<size_t>(p)] * local;
    inverse_bind_model_[static_cast<size_t>(j)] = glm::affineInverse(bind_model_[static_cast<size_t>(j)]);
  }
}

int Skeleton::find(std::string_view name) {
  for (int j = 0; j < kJointCount; ++j) {
    if (kJointNames[static_cast<size_t>(j)] == name) return j;
  }
  return -1;
}

float Skeleton::bone_length(int joint_index) const {
  if (joint_index <= 0 || joint_index >= kJointCount) return 0.0f;
  return glm::length(bind_local_[static_cast<size_t>(joint_index)].translation);
}

glm::vec3 Skeleton::grip_offset(Side side) const {
  return glm::vec3(side == Side::left ? grip_length_ : -grip_length_, 0.0f, 0.0f);
}

bool LocalToModelJob::validate() const {
  if (local.size() != parents.size() || model.size() < local.size()) return false;
  for (size_t j = 0; j < parents.size(); ++j) {
    if (parents[j] >= static_cast<int>(j)) return false;  // parents must come first
  }
  return true;
}

bool LocalToModelJob::run() const {
  if (!validate()) return false;
  for (size_t j = 0; j < local.size(); ++j) {
    const int p = parents[j];
    model[j] = child_model(p < 0 ? root : model[static_cast<size_t>(p)], local[j]);
  }
  return true;
}

Transform lion_head_frame(const Skeleton& skeleton, const glm::mat4& left_wrist,
                          const glm::mat4& right_wrist, const glm::mat4& chest) {
  const glm::vec3 left = glm::vec3(left_wrist * glm::vec4(skeleton.grip_offset(Side::left), 1.0f));
  const glm::vec3 right = glm::vec3(right_wrist * glm::vec4(skeleton.grip_offset(Side::right), 1.0f));
  glm::vec3 x = left - right;
  const float span = glm::length(x);
  x = span > 1e-6f ? x / span : glm::normalize(glm::vec3(chest[0]));
  glm::vec3 z = glm::vec3(chest[2]);
  z -= x * glm::dot(z, x);
  if (glm::dot(z, z) < 1e-8f) {
    // Hands lined up with the chest's forward: fall back to the chest's up.
    z = glm::cross(x, glm::vec3(chest[1]));
  }
  z = glm::normalize(z);
  const glm::vec3 y = glm::cross(z, x);
  const glm::mat3 basis(x, y, z);
  return {(left + right) * 0.5f, glm::normalize(glm::quat_cast(basis))};
}

std::vector<Transform> bind_pose(const Skeleton& skeleton) {
  return {skeleton.bind_local().begin(), skeleton.bind_local().end()};
}

}  // namespace meihua
