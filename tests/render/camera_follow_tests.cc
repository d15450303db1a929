// render/scene.h follow_camera_at() and PerformanceScene::follow_camera(): the follow
// camera of `meihua render --camera follow`, a function of the frame's time.
#include "render/performance_scene.h"
#include "render/scene.h"

#include "core/anim/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace meihua::render {
namespace {

constexpr float kAspect = 16.0f / 9.0f;

bool same_bits(const OrbitCamera& a, const OrbitCamera& b) {
  return std::memcmp(&a.target, &b.target, sizeof a.target) == 0 && std::memcmp(&a.distance, &b.distance, sizeof(float)) == 0 &&
         a.yaw == b.yaw && a.pitch == b.pitch;
}

TEST(CameraFollow, LinearMotionIsFollowedWithoutLag) {
  // The window is symmetric: a target moving at constant speed is followed exactly.
  OrbitCamera base;
  const auto framed = [&](double s) {
    OrbitCamera c = base;
    c.target = glm::vec3(static_cast<float>(2.0 * s), 1.0f, 0.0f);
    c.distance = static_cast<float>(4.0 + s);
    return c;
  };
  for (double t : {0.0, 1.0, 7.25}) {
    const OrbitCamera c = follow_camera_at(base, t, framed);
    EXPECT_NEAR(c.target.x, 2.0 * t, 1e-4);
    EXPECT_NEAR(c.target.y, 1.0, 1e-6);
    EXPECT_NEAR(c.distance, 4.0 + t, 1e-4);
    EXPECT_EQ(c.yaw, base.yaw);
    EXPECT_EQ(c.pitch, base.pitch);
  }
}

TEST(CameraFollow, AJumpOfTheTargetIsSmoothedOverTheWindow) {
  OrbitCamera base;
  const auto step = [&](double s) {
    OrbitCamera c = base;
    c.target = glm::vec3(s < 0.0 ? 0.0f : 1.0f, 0.0f, 0.0f);
    return c;
  };
  const FollowWindow w;
  EXPECT_NEAR(follow_camera_at(base, -w.half_width - 0.01, step).target.x, 0.0, 1e-6);  // before the window reaches it
  EXPECT_NEAR(follow_camera_at(base, w.half_width + 0.01, step).target.x, 1.0, 1e-6);   // after it has passed
  const float at = follow_camera_at(base, 0.0, step).target.x;  // halfway through the change
  EXPECT_NEAR(at, 0.5, 0.05);
  // Monotonic in between: no overshoot, no jitter.
  float previous = -1.0f;
  for (double t = -w.half_width; t <= w.half_width; t += 0.01) {
    const float x = follow_camera_at(base, t, step).target.x;
    EXPECT_GE(x, previous - 1e-6f) << "t " << t;
    previous = x;
  }
}

TEST(CameraFollow, DependsOnTheTimeAloneNotOnTheFramesBefore) {
  const PerformanceScene scene;
  const OrbitCamera from = scene.frame(0.0, kAspect).camera;
  // The same time gives the same bits whatever was evaluated before (forwards, backwards).
  std::vector<OrbitCamera> forward;
  for (int f = 290; f <= 300; ++f) forward.push_back(scene.follow_camera(f / 30.0, from, kAspect));
  for (int f = 300; f >= 290; --f) {
    EXPECT_TRUE(same_bits(scene.follow_camera(f / 30.0, from, kAspect), forward[static_cast<size_t>(f - 290)])) << "frame " << f;
  }
  // And it moves with the performer: frames a second apart frame different points.
  EXPECT_GT(glm::length(scene.follow_camera(10.0, from, kAspect).target - scene.follow_camera(11.0, from, kAspect).target), 0.01f);
}

// The performer's joints (and lion head) through `cam` in normalised device coordinates.
void projected_bounds(const PoseSample& pose, const OrbitCamera& cam, glm::vec2& lo, glm::vec2& hi) {
  const glm::mat4 vp = cam.projection(kAspect) * cam.view();
  lo = glm::vec2(1e9f);
  hi = glm::vec2(-1e9f);
  auto add = [&](const glm::vec3& p) {
    const glm::vec4 c = vp * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(c) / c.w;
    lo = glm::min(lo, ndc);
    hi = glm::max(hi, ndc);
  };
  for (const glm::mat4& m : pose.model) add(glm::vec3(m[3]));
  add(glm::vec3(pose.lion_head.matrix()[3]));
}

TEST(CameraFollow, KeepsThePerformerFramedThroughTheDemo) {
  const PerformanceScene scene;
  const Skeleton skeleton;
  const OrbitCamera from = scene.frame(0.0, kAspect).camera;
  int checked = 0;
  for (double t = 0.0; t <= scene.duration(); t += 0.5) {
    const OrbitCamera cam = scene.follow_camera(t, from, kAspect);
    PoseSample pose;
    ASSERT_TRUE(sample_pose(scene.performance(), skeleton, t, pose));
    glm::vec2 lo, hi;
    projected_bounds(pose, cam, lo, hi);
    // NDC spans -1..1: the joints' box stays in the middle of the image...
    const glm::vec2 centre = 0.5f * (lo + hi);
    EXPECT_LT(std::abs(centre.x), 0.25f) << "t " << t;
    EXPECT_LT(std::abs(centre.y), 0.25f) << "t " << t;
    EXPECT_GT(lo.x, -1.0f) << "t " << t;
    EXPECT_LT(hi.x, 1.0f) << "t " << t;
    EXPECT_GT(lo.y, -1.0f) << "t " << t;
    EXPECT_LT(hi.y, 1.0f) << "t " << t;
    // ...and fills about half of it (the taller of its height or width share).
    const glm::vec2 share = 0.5f * (hi - lo);
    const float fill = std::max(share.x, share.y);
    EXPECT_GT(fill, 0.25f) << "t " << t;
    EXPECT_LT(fill, 0.85f) << "t " << t;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace meihua::render
