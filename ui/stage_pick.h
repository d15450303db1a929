// meihua editor: what a click in the viewport hits (no ImGui, no Vulkan), and the path a
// planned route draws over the pole tops.
//
// Viewport pixels: (0, 0) is the viewport's top-left corner, `size` its width and height
// in the same units (the overlay's logical pixels); the camera is the viewport's
// render::OrbitCamera, whose projection is Vulkan's (y down).
#pragma once

#include "core/performance.h"
#include "core/route/route.h"
#include "render/scene.h"

#include <glm/glm.hpp>

#include <optional>
#include <span>
#include <vector>

namespace meihua::ui {

struct PickRay {
  glm::vec3 origin{0.0f};
  glm::vec3 dir{0.0f, 0.0f, -1.0f};  // unit length
};

// The ray from the eye through viewport pixel `pixel`.
PickRay viewport_ray(const render::OrbitCamera& camera, glm::vec2 pixel, glm::vec2 size);
// Where world point `p` shows in the viewport (nullopt behind the eye).
std::optional<glm::vec2> viewport_point(const render::OrbitCamera& camera, glm::vec3 p, glm::vec2 size);

// Where the ray meets the horizontal plane y = `height` in front of the eye, as (x, z).
std::optional<glm::vec2> ray_plane(const PickRay& ray, float height = 0.0f);

struct PoleHit {
  int id = -1;          // the pole hit
  float distance = 0;   // along the ray from the eye, metres
  glm::vec3 at{0.0f};   // the point hit, world
  bool top = false;     // on the top disc (else on the side)
};
// The nearest pole the ray hits: its side (a cylinder from the floor to its height,
// `slack` metres wider than the pole so thin poles can be clicked) or its top disc
// (`slack` wider too). nullopt when it misses every pole.
std::optional<PoleHit> pick_pole(const PickRay& ray, std::span<const Pole> poles, float slack = 0.0f);

// What a click at floor point `at` does not do: the first pole whose top disc a pole of
// `radius` there would overlap (nullopt when none).
std::optional<int> overlapping_pole(std::span<const Pole> poles, glm::vec2 at, float radius, int ignore_id = -1);

// The route's path over the pole tops: from the middle of the `from` stance's pole tops
// through the middle of each move's stance, 5 cm above the discs; a jump is an arch
// (`jump_segments` segments rising to a third of its length, at most 0.6 m) and a step a
// straight line. Empty when a pole is unknown or there are no moves.
std::vector<glm::vec3> route_path(std::span<const Pole> poles, RouteStance from, std::span<const RouteMove> moves,
                                  int jump_segments = 12);

}  // namespace meihua::ui
