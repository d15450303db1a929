#include "app/render_scene.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace meihua::app {
namespace {

// Preview motion (until the performance sampler exists): the performer hops from pole
// to pole along the stage, both feet on one pole top, crouching before each take-off
// and after each landing, holding the lion head up in front. FK only, no IK: a crouch
// flexes hip, knee and ankle by (-a, 2a, -a), which keeps the feet on the pole top.
constexpr double kStand = 0.55;   // seconds standing (crouch, rise, crouch)
constexpr double kFlight = 0.60;  // seconds in the air

Performance demo_performance() {
  Performance p;
  p.name = "demo (preview motion)";
  p.fps = 30.0;
  // A competition-like stage: 3 rows of 7 poles, 0.9-1.3 m apart, 1.2-2.5 m high.
  const float heights[21] = {1.2f, 1.5f, 1.8f, 2.1f, 1.8f, 1.5f, 1.3f, 1.6f, 1.9f, 2.3f, 2.5f,
                             2.2f, 1.8f, 1.5f, 1.4f, 1.7f, 2.0f, 2.2f, 1.9f, 1.6f, 1.3f};
  int id = 0;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 7; ++col) {
      Pole pole;
      pole.id = id;
      pole.ground = {(static_cast<float>(col) - 3.0f) * 1.1f + (row == 1 ? 0.35f : 0.0f),
                     (static_cast<float>(row) - 1.0f) * 1.2f};
      pole.height = heights[id];
      pole.radius = 0.15f;
      p.poles.push_back(pole);
      ++id;
    }
  }
  return p;
}

glm::quat axis_angle(float angle, const glm::vec3& axis) { return glm::angleAxis(angle, axis); }

}  // namespace

SceneSource::SceneSource() : performance_(demo_performance()) { init(); }
SceneSource::SceneSource(Performance performance) : performance_(std::move(performance)) { init(); }

void SceneSource::init() {
  poles_.clear();
  for (const Pole& p : performance_.poles) poles_.push_back({p.id, p.ground.x, p.ground.y, p.height, p.radius});
  // Visit the poles in a snake through the stage: along each row, then the next row back.
  path_.clear();
  std::vector<int> order(poles_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& pa = poles_[static_cast<size_t>(a)];
    const auto& pb = poles_[static_cast<size_t>(b)];
    if (std::abs(pa.z - pb.z) > 0.3f) return pa.z < pb.z;
    return pa.x < pb.x;
  });
  // Rows by z; alternate direction.
  std::vector<std::vector<int>> rows;
  for (int i : order) {
    if (rows.empty() || std::abs(poles_[static_cast<size_t>(rows.back().front())].z - poles_[static_cast<size_t>(i)].z) > 0.3f) {
      rows.emplace_back();
    }
    rows.back().push_back(i);
  }
  for (size_t r = 0; r < rows.size(); ++r) {
    if (r % 2 == 1) std::reverse(rows[r].begin(), rows[r].end());
    for (int i : rows[r]) path_.push_back(i);
  }
  const size_t hops = path_.empty() ? 0 : path_.size() - 1;
  duration_ = kStand + static_cast<double>(hops) * (kFlight + kStand);
  if (path_.empty()) duration_ = 2.0;
}

render::SceneFrame SceneSource::frame(double t, float aspect) const {
  render::SceneFrame f;
  f.poles = poles_;
  f.camera = render::frame_stage(poles_, aspect);
  f.time = static_cast<float>(t);
  t = std::clamp(t, 0.0, duration_);

  const float hip_to_ankle = skeleton_.bone_length(joint::left_knee) + skeleton_.bone_length(joint::left_ankle);
  const float stand_height = skeleton_.pelvis_height();
  glm::vec3 root(0.0f, stand_height, 0.0f);
  float heading = 0.0f;
  float crouch = 0.0f;  // radians of hip flexion
  float tuck = 0.0f;    // extra leg tuck in flight
  if (!path_.empty()) {
    const double cycle = kFlight + kStand;
    const int hops = static_cast<int>(path_.size()) - 1;
    const int k = std::min(hops, static_cast<int>(std::floor(t / cycle)));
    const double local = t - k * cycle;
    auto top = [&](int index) {
      const auto& p = poles_[static_cast<size_t>(path_[static_cast<size_t>(std::clamp(index, 0, hops))])];
      return glm::vec3(p.x, p.height, p.z);
    };
    const glm::vec3 from = top(k), to = top(k + 1);
    const glm::vec3 next_dir = (k < hops) ? to - from : from - top(k - 1);
    heading = std::atan2(next_dir.x, next_dir.z);
    if (local < kStand || k >= hops) {
      // Standing on `from`: crouch -> rise -> crouch (the take-off's anticipation).
      const double u = std::min(local / kStand, 1.0);
      crouch = static_cast<float>(0.55 * (0.5 + 0.5 * std::cos(2.0 * kPi * u)));
      if (k == 0 && local < kStand * 0.5) crouch *= static_cast<float>(local / (kStand * 0.5));
      root = from + glm::vec3(0.0f, stand_height - hip_to_ankle * (1.0f - std::cos(crouch)), 0.0f);
    } else {
      // Flight: the pelvis on a parabola from `from` to `to` with a 0.45 m apex.
      const double u = (local - kStand) / kFlight;
      const glm::vec3 a = from + glm::vec3(0.0f, stand_height - hip_to_ankle * (1.0f - std::cos(0.55f)), 0.0f);
      const glm::vec3 b = to + glm::vec3(0.0f, stand_height - hip_to_ankle * (1.0f - std::cos(0.55f)), 0.0f);
      root = glm::mix(a, b, static_cast<float>(u));
      root.y += static_cast<float>(4.0 * 0.45 * u * (1.0 - u));
      crouch = 0.55f;
      tuck = static_cast<float>(0.5 * std::sin(kPi * u));
    }
    // The arc of the current (or next) jump.
    render::SceneArc arc;
    const int j = std::min(k, hops - 1);
    if (j >= 0) {
      const glm::vec3 a = top(j), b = top(j + 1);
      for (int s = 0; s <= 24; ++s) {
        const float u = static_cast<float>(s) / 24.0f;
        glm::vec3 p = glm::mix(a, b, u) + glm::vec3(0.0f, stand_height - 0.15f, 0.0f);
        p.y += 4.0f * 0.45f * u * (1.0f - u);
        arc.points.push_back(p);
      }
      f.arcs.push_back(arc);
    }
  }

  std::vector<Transform> local = bind_pose(skeleton_);
  local[joint::pelvis].translation = root;
  local[joint::pelvis].rotation = axis_angle(heading, {0, 1, 0});
  const glm::vec3 x(1, 0, 0);
  for (int s = 0; s < 2; ++s) {
    const int hip = s == 0 ? joint::left_hip : joint::right_hip;
    local[static_cast<size_t>(hip)].rotation = axis_angle(-(crouch + tuck), x);
    local[static_cast<size_t>(hip + 1)].rotation = axis_angle(2.0f * (crouch + tuck), x);
    local[static_cast<size_t>(hip + 2)].rotation = axis_angle(-(crouch + tuck), x);
  }
  local[joint::spine].rotation = axis_angle(0.25f * crouch, x);
  // Arms forward and up, elbows bent: the hands hold the lion head above the dancer's head.
  const float bob = 0.1f * std::sin(static_cast<float>(t) * 5.0f);
  for (int s = 0; s < 2; ++s) {
    const float sx = s == 0 ? 1.0f : -1.0f;
    const int shoulder = s == 0 ? joint::left_shoulder : joint::right_shoulder;
    // Bind arm along +-X: swing it forward (+Z) about Y, then lift it about the body's X.
    const glm::quat forward = axis_angle(-sx * 1.25f, {0, 1, 0});
    const glm::quat lift = axis_angle(-(1.0f + bob), x);
    local[static_cast<size_t>(shoulder)].rotation = lift * forward;
    local[static_cast<size_t>(shoulder + 1)].rotation = axis_angle(sx * 0.9f, {0, 1, 0});
  }

  f.joint_model.resize(kJointCount);
  LocalToModelJob fk;
  fk.parents = skeleton_.parents();
  fk.local = local;
  fk.model = f.joint_model;
  fk.run();
  f.lion_head = lion_head_frame(skeleton_, f.joint_model[joint::left_wrist], f.joint_model[joint::right_wrist],
                                f.joint_model[joint::chest])
                    .matrix();
  return f;
}

}  // namespace meihua::app
