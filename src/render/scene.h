// meihua render: what one frame of the scene shows (plain data built from core types),
// and the orbit camera that looks at it. Nothing here touches Vulkan, so the editor and
// the command line fill a SceneFrame the same way.
//
// Space: world (right-handed, +Y up, metres; the floor is y = 0). Angles in radians.
#pragma once

#include "core/anim/rig.h"

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace meihua::render {

// Orbit camera: looks at `target` from `distance` metres away, from the direction given
// by yaw (about +Y; 0 = from +Z, i.e. facing the performer's rest-pose front; positive
// turns toward +X) and pitch (above the horizon).
struct OrbitCamera {
  glm::vec3 target{0.0f, 1.3f, 0.0f};  // world, metres
  float yaw = 0.6f;                    // radians
  float pitch = 0.30f;                 // radians, clamped to (-1.55, 1.55)
  float distance = 9.0f;               // metres, > 0
  float fov_y = 0.70f;                 // vertical field of view, radians
  float near_plane = 0.05f;            // metres
  float far_plane = 200.0f;            // metres

  glm::vec3 position() const;
  glm::mat4 view() const;
  // Vulkan clip space: y down, depth in [0, 1].
  glm::mat4 projection(float aspect) const;

  // Editor gestures: orbit by angles, pan by fractions of the view height, zoom by a
  // factor (< 1 moves in).
  void orbit(float delta_yaw, float delta_pitch);
  void pan(float right, float up);
  void zoom(float factor);
};

struct ScenePole {
  int id = 0;
  float x = 0.0f, z = 0.0f;  // ground position of the axis, metres
  float height = 1.5f;       // top disc height, metres, > 0
  float radius = 0.15f;      // metres, > 0
};

struct SceneArc {
  std::vector<glm::vec3> points;            // world, a polyline (>= 2 points to show)
  glm::u8vec4 color{255, 196, 64, 255};     // sRGB
};

struct SceneFrame {
  // World-space model matrix of every performer joint (FK output with the performer's
  // placement as root). Empty: the bind pose.
  std::vector<glm::mat4> joint_model;
  glm::mat4 lion_head{1.0f};               // lion-head frame (core lion_head_frame) in world
  bool show_lion_head = true;
  std::vector<ScenePole> poles;
  std::vector<SceneArc> arcs;              // jump arcs
  std::optional<glm::vec3> highlight;      // a marked point (e.g. a selected target), world
  OrbitCamera camera;
  float time = 0.0f;                       // seconds (for subtle animation only)
};

// A camera that frames the stage (every pole plus standing room above the tallest) for
// the given aspect ratio, seen from the front-right and a little above.
OrbitCamera frame_stage(std::span<const ScenePole> poles, float aspect);

// The least height of the camera above the floor (y = 0), metres: orbiting and panning
// never take it under the stage.
constexpr float kCameraFloorClearance = 0.1f;
// Raises `cam` (pitch first, then the orbited point) so its eye is at least
// kCameraFloorClearance above the floor.
void keep_above_floor(OrbitCamera& cam);

// `from` turned to frame the performer: the same yaw and pitch, orbiting the middle of
// the joints' box (lion head included), at the distance that makes the box `fill` of the
// view's height (or width, whichever is tighter). `from` unchanged when there are no joints.
OrbitCamera frame_performer(std::span<const glm::mat4> joint_model, const glm::mat4& lion_head, const OrbitCamera& from,
                            float aspect, float fill = 0.7f);

// A camera that follows the performer smoothly: each step moves the orbited point (and
// the distance, when `follow_distance`) toward the framed one by 1 - exp(-dt / tau).
// It carries state from step to step, so it suits the editor's live view; a render uses
// follow_camera_at() instead, whose camera depends on the frame's time alone.
struct CameraFollow {
  float tau = 0.35f;  // seconds: the time constant of the smoothing
  bool primed = false;
  // The first step jumps to `framed`; later ones ease toward it.
  void step(OrbitCamera& cam, const OrbitCamera& framed, float dt, bool follow_distance);
};

// The window follow_camera_at() smooths over: the framed camera at the times
// t + k * step for |k * step| <= half_width, weighted by a Gaussian of `sigma`.
struct FollowWindow {
  double sigma = 0.25;         // seconds
  double half_width = 0.75;    // seconds (3 sigma: the weights past it are under 1.2 %)
  double step = 1.0 / 60.0;    // seconds between samples
  int samples_each_side() const;  // floor(half_width / step), 0..600
};

// The follow camera at time `t`, a function of `t` alone: `base` with the orbited point
// and the distance the weighted means of framed_at(s) over the window around `t` (yaw,
// pitch and the lens stay base's). Any range of frames therefore renders the same
// pictures as a longer render that contains it, so renders split into chunks splice.
// framed_at(s) gives the camera framing the performer at time s (frame_performer()) and
// is called once per sample, at times that may lie before 0 or past the end (the caller
// clamps them to the performance).
OrbitCamera follow_camera_at(const OrbitCamera& base, double t, const std::function<OrbitCamera(double)>& framed_at,
                             const FollowWindow& window = {});

}  // namespace meihua::render
