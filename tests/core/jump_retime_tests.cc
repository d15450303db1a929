// core/choreography/jump_retime.h: a jump's flight gets a new length; the keys inside it scale, the
// keys after it shift, and the mid-flight body keys move onto the new parabola.
#include "core/choreography/jump_retime.h"

#include <gtest/gtest.h>

namespace meihua {
namespace {

Key key_at(double t, glm::vec3 p, Interp interp = Interp::bezier) {
  Key k;
  k.time = t;
  k.position = p;
  k.interp = interp;
  return k;
}

// A jump from t = 1 (takeoff) to 1.5 (landing) with an apex key at 1.25, a key before
// and one after; the left foot has a mid-flight key too, the right hand none.
Performance jump_doc() {
  Performance p;
  p.g = 9.81;
  auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  pelvis = {key_at(0.5, {0, 1.0f, 0}), key_at(1.0, {0, 1.1f, 0}, Interp::ballistic), key_at(1.25, {0, 1.4f, 0.2f}),
            key_at(1.5, {0, 1.1f, 0.4f}), key_at(2.0, {0, 1.0f, 0.4f})};
  p.timeline.track(TrackId::left_foot).keys = {key_at(1.0, {0.1f, 1.2f, 0}), key_at(1.25, {0.1f, 1.5f, 0.2f}),
                                                key_at(1.5, {0.1f, 1.2f, 0.4f})};
  p.timeline.track(TrackId::right_hand).keys = {key_at(0.75, {0, 0, 0}), key_at(1.75, {0, 0, 0})};
  p.timeline.jumps = {JumpSpan{0.6, 1.0, 1.5, 1.9, 0, 0, 1}};
  return p;
}

TEST(RetimeFlight, KeysInsideScaleKeysAfterShift) {
  Performance p = jump_doc();
  retime_flight(p, 1.0, 1.5, 0.8);
  const auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  EXPECT_DOUBLE_EQ(pelvis[0].time, 0.5);   // before: unchanged
  EXPECT_DOUBLE_EQ(pelvis[1].time, 1.0);   // takeoff: unchanged
  EXPECT_DOUBLE_EQ(pelvis[2].time, 1.4);   // inside: 1 + 0.25 * 0.8 / 0.5
  EXPECT_DOUBLE_EQ(pelvis[3].time, 1.8);   // landing: shifted by +0.3
  EXPECT_DOUBLE_EQ(pelvis[4].time, 2.3);
  const auto& hand = p.timeline.track(TrackId::right_hand).keys;
  EXPECT_DOUBLE_EQ(hand[0].time, 0.75);
  EXPECT_DOUBLE_EQ(hand[1].time, 2.05);    // after the landing
  const JumpSpan& s = p.timeline.jumps[0];
  EXPECT_DOUBLE_EQ(s.anticipate_start, 0.6);
  EXPECT_DOUBLE_EQ(s.takeoff, 1.0);
  EXPECT_DOUBLE_EQ(s.landing, 1.8);
  EXPECT_DOUBLE_EQ(s.recover_end, 2.2);
}

TEST(RetimeFlight, MidFlightKeysLieOnTheNewParabola) {
  Performance p = jump_doc();
  retime_flight(p, 1.0, 1.5, 0.8);
  // The pelvis path from (0, 1.1, 0) to (0, 1.1, 0.4) in 0.8 s: at its middle the height
  // is the chord's plus g T^2 / 8.
  const auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  const double apex = 1.1 + 9.81 * 0.8 * 0.8 / 8.0;
  EXPECT_NEAR(pelvis[2].position.y, apex, 1e-5);
  EXPECT_NEAR(pelvis[2].position.z, 0.2, 1e-6);
  EXPECT_NEAR(pelvis[2].position.x, 0.0, 1e-6);
  // The foot keeps its offset from the pelvis (0.1, +0.1, 0) at the apex.
  const Key& foot = p.timeline.track(TrackId::left_foot).keys[1];
  EXPECT_DOUBLE_EQ(foot.time, 1.4);
  EXPECT_NEAR(foot.position.x - pelvis[2].position.x, 0.1, 1e-6);
  EXPECT_NEAR(foot.position.y - pelvis[2].position.y, 0.1, 1e-5);
  EXPECT_NEAR(foot.position.z - pelvis[2].position.z, 0.0, 1e-6);
  // Takeoff and landing keys keep their positions.
  EXPECT_EQ(pelvis[1].position, glm::vec3(0, 1.1f, 0));
  EXPECT_EQ(pelvis[3].position, glm::vec3(0, 1.1f, 0.4f));
}

TEST(RetimeFlight, WithoutMidFlightPelvisKeysOnlyTimesChange) {
  Performance p = jump_doc();
  auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  pelvis.erase(pelvis.begin() + 2);  // no apex key
  const glm::vec3 foot_before = p.timeline.track(TrackId::left_foot).keys[1].position;
  retime_flight(p, 1.0, 1.5, 0.4);
  EXPECT_DOUBLE_EQ(pelvis[2].time, 1.4);  // landing shifted by -0.1
  const Key& foot = p.timeline.track(TrackId::left_foot).keys[1];
  EXPECT_DOUBLE_EQ(foot.time, 1.2);       // scaled by 0.8
  EXPECT_EQ(foot.position, foot_before);
}

TEST(JumpSpanFields, IndexAndOrder) {
  JumpSpan s{1.0, 0.5, 2.0, 1.5, 0, 0, 1};
  EXPECT_EQ(&span_field(s, 0), &s.anticipate_start);
  EXPECT_EQ(&span_field(s, 2), &s.landing);
  EXPECT_EQ(&span_field(s, 7), &s.recover_end);
  order_span(s);
  EXPECT_DOUBLE_EQ(s.takeoff, 1.0);
  EXPECT_DOUBLE_EQ(s.recover_end, 2.0);
  const std::vector<Key> keys{key_at(0.0, {}), key_at(1.0, {}), key_at(2.0, {})};
  EXPECT_EQ(key_near(keys, 1.0 + 1e-7, 1e-6), 1);
  EXPECT_EQ(key_near(keys, 1.0 - 1e-7, 1e-6), 1);
  EXPECT_EQ(key_near(keys, 1.5, 1e-6), -1);
}

}  // namespace
}  // namespace meihua
