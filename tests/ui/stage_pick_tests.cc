// ui/stage_pick.h: the ray through a viewport pixel meets the floor where that floor
// point projects, hits the nearest pole (side or top disc, never one hidden behind
// another), misses between poles, and a route's path runs over the pole tops.
#include "ui/stage_pick.h"

#include "ui/scene_frame.h"

#include <gtest/gtest.h>

#include <cmath>

namespace meihua::ui {
namespace {

render::OrbitCamera camera() {
  render::OrbitCamera c;
  c.target = {0.5f, 0.8f, -0.2f};
  c.yaw = 0.4f;
  c.pitch = 0.7f;
  c.distance = 8.0f;
  return c;
}

constexpr glm::vec2 kSize{743.0f, 400.0f};

Pole pole(int id, float x, float z, float h = 1.5f, float r = 0.15f) {
  Pole p;
  p.id = id;
  p.ground = {x, z};
  p.height = h;
  p.radius = r;
  return p;
}

TEST(StagePick, FloorPointRoundTrips) {
  const render::OrbitCamera c = camera();
  for (const glm::vec2 floor : {glm::vec2(0.0f, 0.0f), glm::vec2(1.7f, -0.9f), glm::vec2(-2.0f, 1.3f)}) {
    const auto px = viewport_point(c, {floor.x, 0.0f, floor.y}, kSize);
    ASSERT_TRUE(px);
    EXPECT_GT(px->x, 0.0f);
    EXPECT_LT(px->x, kSize.x);
    const auto back = ray_plane(viewport_ray(c, *px, kSize));
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->x, floor.x, 1e-3f);
    EXPECT_NEAR(back->y, floor.y, 1e-3f);
  }
  // The viewport's centre looks at the camera's target.
  const PickRay r = viewport_ray(c, kSize * 0.5f, kSize);
  const glm::vec3 to = glm::normalize(c.target - c.position());
  EXPECT_NEAR(glm::dot(r.dir, to), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::length(r.origin - c.position()), 0.0f, 1e-5f);
}

TEST(StagePick, AboveTheHorizonMissesTheFloor) {
  render::OrbitCamera c = camera();
  c.pitch = 0.05f;
  // The top row of the view looks up, above the horizon.
  EXPECT_FALSE(ray_plane(viewport_ray(c, {kSize.x * 0.5f, 0.0f}, kSize)));
  EXPECT_TRUE(ray_plane(viewport_ray(c, {kSize.x * 0.5f, kSize.y - 1.0f}, kSize)));
}

TEST(StagePick, HitsTheTopDiscAndTheSide) {
  const render::OrbitCamera c = camera();
  const std::vector<Pole> poles = {pole(3, 0.0f, 0.0f, 1.5f), pole(7, 1.5f, 0.0f, 1.2f)};
  // The middle of a top disc.
  auto px = viewport_point(c, poles[0].top(), kSize);
  ASSERT_TRUE(px);
  auto hit = pick_pole(viewport_ray(c, *px, kSize), poles);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, 3);
  EXPECT_TRUE(hit->top);
  EXPECT_NEAR(hit->at.y, 1.5f, 1e-3f);
  // Halfway up the side facing the camera.
  const glm::vec3 eye = c.position();
  const glm::vec2 toward = glm::normalize(glm::vec2(eye.x, eye.z) - poles[1].ground);
  const glm::vec2 side = poles[1].ground + toward * 0.14f;
  px = viewport_point(c, {side.x, 0.6f, side.y}, kSize);
  ASSERT_TRUE(px);
  hit = pick_pole(viewport_ray(c, *px, kSize), poles);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, 7);
  EXPECT_FALSE(hit->top);
  EXPECT_NEAR(hit->at.y, 0.6f, 0.02f);
  // The floor between them: no pole.
  px = viewport_point(c, {0.75f, 0.0f, 0.9f}, kSize);
  ASSERT_TRUE(px);
  EXPECT_FALSE(pick_pole(viewport_ray(c, *px, kSize), poles));
  // Just beside a pole (to its right as the camera sees it): missed, but hit with some slack.
  const glm::vec3 right(std::cos(c.yaw), 0.0f, -std::sin(c.yaw));
  px = viewport_point(c, poles[0].top() + 0.22f * right, kSize);
  ASSERT_TRUE(px);
  EXPECT_FALSE(pick_pole(viewport_ray(c, *px, kSize), poles));
  hit = pick_pole(viewport_ray(c, *px, kSize), poles, 0.1f);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, 3);
}

TEST(StagePick, TheNearerPoleWins) {
  // Two poles on one line of sight: the one nearer the eye is hit, whatever the order.
  render::OrbitCamera c;
  c.target = {0.0f, 1.0f, 0.0f};
  c.yaw = 0.0f;  // looking along -Z
  c.pitch = 0.0f;
  c.distance = 6.0f;
  std::vector<Pole> poles = {pole(1, 0.0f, -1.0f, 2.0f), pole(2, 0.0f, 1.0f, 2.0f)};
  const PickRay r = viewport_ray(c, kSize * 0.5f, kSize);
  auto hit = pick_pole(r, poles);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, 2);
  EXPECT_NEAR(hit->at.z, 1.15f, 1e-3f);
  std::swap(poles[0], poles[1]);
  hit = pick_pole(r, poles);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, 2);
  // Above the shorter pole's top: the ray passes over it.
  poles = {pole(2, 0.0f, 1.0f, 0.8f), pole(1, 0.0f, -1.0f, 2.0f)};
  hit = pick_pole(r, poles);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->id, 1);
}

TEST(StagePick, Overlap) {
  const std::vector<Pole> poles = {pole(0, 0.0f, 0.0f), pole(1, 1.0f, 0.0f)};
  EXPECT_EQ(overlapping_pole(poles, {0.25f, 0.0f}, 0.15f), 0);
  EXPECT_FALSE(overlapping_pole(poles, {0.5f, 0.0f}, 0.15f));
  EXPECT_FALSE(overlapping_pole(poles, {0.1f, 0.0f}, 0.15f, 0));  // the pole itself, being moved
}

TEST(StagePick, RoutePathRunsOverThePoleTops) {
  const std::vector<Pole> poles = {pole(0, 0.0f, 0.0f, 1.2f), pole(1, 0.0f, 0.8f, 1.2f), pole(2, 1.0f, 0.0f, 1.4f),
                                   pole(3, 2.5f, 0.0f, 1.3f)};
  std::vector<RouteMove> moves(2);
  moves[0].item.kind = RoutineItem::Kind::action;
  moves[0].item.left_pole = 2;
  moves[0].item.right_pole = 1;
  moves[1].item.kind = RoutineItem::Kind::jump;
  moves[1].item.left_pole = 3;
  moves[1].item.right_pole = 3;
  const auto path = route_path(poles, {0, 1}, moves, 10);
  ASSERT_EQ(path.size(), 1u + 1u + 10u);
  EXPECT_NEAR(path.front().x, 0.0f, 1e-5f);
  EXPECT_NEAR(path.front().z, 0.4f, 1e-5f);
  EXPECT_NEAR(path.front().y, 1.25f, 1e-5f);
  EXPECT_NEAR(path[1].x, 0.5f, 1e-5f);
  EXPECT_NEAR(path[1].y, 1.35f, 1e-5f);
  EXPECT_NEAR(path.back().x, 2.5f, 1e-5f);
  EXPECT_NEAR(path.back().y, 1.35f, 1e-5f);
  // The jump arches above the straight line between its ends.
  const glm::vec3 mid = path[1 + 5];
  EXPECT_GT(mid.y, 0.5f * (path[1].y + path.back().y) + 0.3f);
  // An unknown pole: no path.
  moves[1].item.left_pole = 42;
  EXPECT_TRUE(route_path(poles, {0, 1}, moves).empty());
  EXPECT_TRUE(route_path(poles, {0, 1}, {}).empty());
}

// The plan on show goes to the renderer as one more arc, in its own colour.
TEST(StagePick, ThePlanIsDrawnAsAnArc) {
  EditorModel m;
  Performance p;
  p.poles = {pole(0, 0.0f, 0.0f), pole(1, 1.0f, 0.0f)};
  p.start_left_pole = p.start_right_pole = 0;
  m.reset(p, "");
  const Skeleton skeleton;
  std::vector<RouteMove> moves(1);
  moves[0].item.kind = RoutineItem::Kind::jump;
  moves[0].item.left_pole = moves[0].item.right_pole = 1;
  const std::vector<glm::vec3> path = route_path(m.doc.poles, {0, 0}, moves);
  render::SceneFrame frame;
  SceneFrameJob job;
  job.model = &m;
  job.skeleton = &skeleton;
  job.output = &frame;
  ASSERT_TRUE(job.run());
  const size_t without = frame.arcs.size();
  job.route_preview = &path;
  ASSERT_TRUE(job.run());
  ASSERT_EQ(frame.arcs.size(), without + 1);
  EXPECT_EQ(frame.arcs.back().points.size(), path.size());
  EXPECT_EQ(frame.arcs.back().color, kRoutePreview);
}

}  // namespace
}  // namespace meihua::ui
