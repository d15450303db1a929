// anim/costume: the cloth chain is a function of time (seekable, deterministic: the same
// bits whatever order times are asked in), keeps its links within 2 % of their rest
// length, never lies inside a collider, and hangs and trails as cloth does.
#include "core/anim/costume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace meihua {
namespace {

constexpr int kFrontLinks = 8;  // lion head to the tail dancer's shoulders, over the gap
constexpr int kBackLinks = 4;   // over the tail dancer's back to its hips
constexpr int kBodyLinks = kFrontLinks + kBackLinks;
constexpr int kTailLinks = 3;   // the tail, hanging free behind

// Two dancers walking along +Z with a bob and, from 2 s to 2.8 s, a jump (a parabola of
// 0.5 m); the tail dancer about 1.1 m behind the head dancer, bent forward with its back
// level. The cloth is pinned at the back of the lion head, carried on the tail dancer's
// shoulders and held at its hips; 1.25 m of cloth hangs over the gap between the dancers
// (0.9 to 1.2 m apart) and 0.70 m lies taut over the tail dancer's back.
CostumeDrive two_dancers(double t) {
  const auto forward = [](double s) { return 0.6 * s + 0.05 * std::sin(3.0 * s); };
  const auto jump = [](double s) { return (s > 2.0 && s < 2.8) ? 0.5 * (1.0 - std::pow((s - 2.4) / 0.4, 2.0)) : 0.0; };
  const float bob = static_cast<float>(0.03 * std::sin(6.0 * t));
  const float z_head = static_cast<float>(forward(t));
  const float z_tail = static_cast<float>(forward(t - 0.2) - 1.6);
  const float up_head = static_cast<float>(jump(t)), up_tail = static_cast<float>(jump(t - 0.05));
  CostumeDrive d;
  d.pins = {glm::vec3(0.0f, 1.5f + up_head + bob, z_head - 0.15f),
            glm::vec3(0.0f, 1.17f + up_tail - bob, z_tail + 0.5f),
            glm::vec3(0.0f, 1.17f + up_tail - bob, z_tail - 0.2f)};
  d.colliders = {
      {glm::vec3(0.0f, 0.95f + up_head, z_head - 0.25f), glm::vec3(0.0f, 1.35f + up_head + bob, z_head - 0.3f), 0.14f,
       glm::vec3(0.0f, 0.0f, -1.0f)},
      {glm::vec3(0.0f, 1.02f + up_tail - bob, z_tail), glm::vec3(0.0f, 1.02f + up_tail - bob, z_tail + 0.5f), 0.13f,
       glm::vec3(0.0f, 1.0f, 0.0f)},
  };
  return d;
}

CostumeChainSpec lion_chain() {
  CostumeChainSpec spec;
  spec.rest_lengths.assign(kFrontLinks, 1.25f / kFrontLinks);
  spec.rest_lengths.insert(spec.rest_lengths.end(), kBackLinks, 0.70f / kBackLinks);
  spec.rest_lengths.insert(spec.rest_lengths.end(), kTailLinks, 0.1f);
  spec.pinned = {0, kFrontLinks, kBodyLinks};
  return spec;
}

float max_difference(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  float m = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, glm::length(a[i] - b[i]));
  return m;
}

TEST(Costume, TheSameTimeGivesTheSameBitsWhateverCameBefore) {
  CostumeSimulation played(lion_chain(), two_dancers), sought(lion_chain(), two_dancers);
  std::vector<glm::vec3> a, b, other;
  for (int frame = 0; frame <= 75; ++frame) played.at(frame / 30.0, a);  // played up to 2.5 s
  sought.at(2.5, b);                                                       // sought at once
  ASSERT_EQ(a.size(), static_cast<size_t>(kBodyLinks + kTailLinks + 1));
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)), 0);
  sought.at(1.0, other);  // a scrub backwards, then forward again
  sought.at(2.5, b);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)), 0);
  EXPECT_GT(max_difference(a, other), 0.1f) << "different times, different shapes";
  // Between kept states the chain is interpolated: still a function of t alone.
  played.at(1.2345, a);
  CostumeSimulation fresh(lion_chain(), two_dancers);
  fresh.at(1.2345, b);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)), 0);
}

// Over the whole motion sampled at 120 fps: every link within 2 % of its rest length,
// no point inside a torso, pinned points exactly on their pins.
TEST(Costume, KeepsItsLengthAndStaysOutOfTheDancers) {
  CostumeChainSpec spec = lion_chain();
  spec.drive_step = 1.0 / 120.0;  // the drive on the frames checked, as the simulation saw it
  CostumeSimulation sim(spec, two_dancers);
  std::vector<glm::vec3> x;
  float worst_stretch = 0.0f, worst_depth = -1.0f;
  for (int frame = 0; frame <= 6 * 120; ++frame) {
    const double t = frame / 120.0;
    sim.at(t, x);
    for (size_t i = 0; i + 1 < x.size(); ++i) {
      const float rest = spec.rest_lengths[i];
      worst_stretch = std::max(worst_stretch, std::fabs(glm::length(x[i + 1] - x[i]) - rest) / rest);
    }
    const CostumeDrive d = two_dancers(t);
    // On their pins, as the drive is sampled every 1/60 s and interpolated in between.
    for (size_t p = 0; p < spec.pinned.size(); ++p) {
      EXPECT_LT(glm::length(x[static_cast<size_t>(spec.pinned[p])] - d.pins[p]), 1e-3f);
    }
    for (const Capsule& c : d.colliders) {
      for (const glm::vec3& p : x) worst_depth = std::max(worst_depth, capsule_depth(c, p));
    }
  }
  EXPECT_LE(worst_stretch, 0.02f);
  EXPECT_LE(worst_depth, 1e-5f);
}

// Between two still pins at one height the cloth sags; without gravity it stays straight.
TEST(Costume, HangsUnderGravity) {
  CostumeChainSpec spec;
  spec.rest_lengths.assign(10, 0.12f);  // 1.2 m of cloth for 1 m between the pins
  spec.pinned = {0, 10};
  const auto still = [](double) {
    CostumeDrive d;
    d.pins = {glm::vec3(0.0f, 1.5f, 0.0f), glm::vec3(0.0f, 1.5f, 1.0f)};
    return d;
  };
  std::vector<glm::vec3> x;
  CostumeSimulation(spec, still).at(10.0, x);
  EXPECT_LT(x[5].y, 1.5f - 0.2f) << "the middle hangs well below the pins";
  EXPECT_NEAR(x[5].z, 0.5f, 0.01f) << "symmetric";
  // The catenary's lowest point for 1.2 m of cloth over a 1 m span: about 0.32 m below the pins.
  EXPECT_NEAR(1.5f - x[5].y, 0.32f, 0.05f);
  spec.gravity = 0.0f;
  spec.rest_lengths.assign(10, 0.1f);
  CostumeSimulation(spec, still).at(10.0, x);
  for (const glm::vec3& p : x) EXPECT_NEAR(p.y, 1.5f, 1e-4f);
}

// The free tail trails: when the dancers run forward, it hangs behind its pin.
TEST(Costume, TheTailTrailsTheMotion) {
  CostumeSimulation sim(lion_chain(), two_dancers);
  std::vector<glm::vec3> x;
  sim.at(1.2, x);
  const glm::vec3 pin = x[kBodyLinks], tip = x.back();
  EXPECT_LT(tip.z, pin.z - 0.005f) << "the tip lags behind the pin along the travel";
  EXPECT_LT(tip.y, pin.y - 0.2f) << "and hangs down";
}

}  // namespace
}  // namespace meihua
