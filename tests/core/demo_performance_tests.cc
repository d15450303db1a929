#include "core/choreography/demo_performance.h"

#include "core/choreography/choreography.h"
#include "core/io/performance_io.h"
#include "core/anim/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace meihua {
namespace {

const Performance& demo() {
  static const Performance p = make_demo_performance();
  return p;
}

TEST(DemoPerformance, StageLooksLikeACompetitionStage) {
  const Performance& p = demo();
  EXPECT_GE(p.poles.size(), 21u);
  std::set<float> heights;
  float lowest = 1e9f, highest = 0.0f, min_gap = 1e9f, max_gap = 0.0f;
  for (const Pole& a : p.poles) {
    heights.insert(a.height);
    lowest = std::min(lowest, a.height);
    highest = std::max(highest, a.height);
    float nearest = 1e9f;
    for (const Pole& b : p.poles) {
      if (&a != &b) nearest = std::min(nearest, glm::length(a.ground - b.ground));
    }
    min_gap = std::min(min_gap, nearest);
    max_gap = std::max(max_gap, nearest);
  }
  EXPECT_GE(heights.size(), 10u);
  EXPECT_GE(lowest, 1.0f);
  EXPECT_LE(highest, 2.5f);
  EXPECT_GE(highest - lowest, 1.0f);
  EXPECT_GE(min_gap, 0.6f);   // nearest-neighbour spacing between 0.6 and 1.8 m
  EXPECT_LE(max_gap, 1.8f);
  EXPECT_GT(max_gap, 1.0f);
}

TEST(DemoPerformance, RoutineHasEveryKindOfMove) {
  const Performance& p = demo();
  int triangles_in_a_row = 0, best_run = 0, side_steps = 0, standing = 0, pole_jumps = 0, gestures = 0,
      high_arcs = 0;
  std::set<std::string> gesture_names;
  for (const RoutineItem& it : p.routine) {
    triangles_in_a_row = it.kind == RoutineItem::Kind::action && it.name == "AS4" ? triangles_in_a_row + 1
                         : it.kind == RoutineItem::Kind::gesture                 ? triangles_in_a_row
                                                                                 : 0;
    best_run = std::max(best_run, triangles_in_a_row);
    side_steps += it.name == "AS5";
    standing += it.kind == RoutineItem::Kind::jump && it.name == "standing";
    pole_jumps += it.kind == RoutineItem::Kind::jump && it.name == "pole";
    high_arcs += it.kind == RoutineItem::Kind::jump && it.jump.high_arc;
    if (it.kind == RoutineItem::Kind::gesture) {
      ++gestures;
      gesture_names.insert(it.name);
    }
  }
  EXPECT_GE(best_run, 2);  // (AS4, AS4)
  EXPECT_GE(side_steps, 2);
  EXPECT_GE(standing, 1);
  EXPECT_GE(pole_jumps, 2);
  EXPECT_GE(high_arcs, 1);
  EXPECT_GE(gesture_names.size(), 4u);
  // Jumps between poles of different distance and height.
  const Timeline& tl = p.timeline;
  ASSERT_GE(tl.jumps.size(), 4u);
  std::set<int> flight_ms, rise_cm;
  for (const JumpSpan& j : tl.jumps) {
    const auto& pelvis = tl.track(TrackId::pelvis).keys;
    const TrackValue a = evaluate_track(pelvis, j.takeoff, p.g), b = evaluate_track(pelvis, j.landing, p.g);
    flight_ms.insert(static_cast<int>(std::lround((j.landing - j.takeoff) * 1000)));
    rise_cm.insert(static_cast<int>(std::lround((b.position.y - a.position.y) * 100)));
    EXPECT_GE(j.routine_index, 0);
  }
  EXPECT_GE(flight_ms.size(), 4u);
  EXPECT_GE(rise_cm.size(), 4u);
}

TEST(DemoPerformance, KeysAreCleanAndLastLongEnough) {
  const Performance& p = demo();
  EXPECT_GE(p.timeline.duration(), 30.0);
  for (const Track& tr : p.timeline.tracks) {
    for (size_t i = 1; i < tr.keys.size(); ++i) {
      ASSERT_GT(tr.keys[i].time, tr.keys[i - 1].time) << track_name(tr.id);
    }
    for (const Key& k : tr.keys) {
      ASSERT_TRUE(std::isfinite(k.position.x) && std::isfinite(k.position.y) && std::isfinite(k.position.z));
      if (k.pole < 0) continue;
      ASSERT_TRUE(tr.id == TrackId::left_foot || tr.id == TrackId::right_foot);
      const Pole* pole = p.find_pole(k.pole);
      ASSERT_NE(pole, nullptr);
      EXPECT_EQ(k.position.y, pole->height);
      EXPECT_LE(glm::length(glm::vec2(k.position.x, k.position.z) - pole->ground), pole->radius);
    }
  }
  // Regenerating gives the same keys (the routine alone defines them).
  Performance again = make_demo_routine();
  ASSERT_EQ(generate_timeline(again), std::nullopt);
  EXPECT_EQ(again.timeline.key_count(), p.timeline.key_count());
}

// The demo goes through the performance file unchanged (the editor saves it).
TEST(DemoPerformance, SurvivesThePerformanceFile) {
  const Performance& p = demo();
  const std::string text = performance_to_json(p);
  const PerformanceLoadResult loaded = parse_performance(text, "demo.json");
  ASSERT_TRUE(loaded.ok()) << (loaded.errors.empty() ? std::string("?") : loaded.errors[0].to_string());
  EXPECT_EQ(loaded.performance->timeline.key_count(), p.timeline.key_count());
  EXPECT_EQ(loaded.performance->timeline.jumps.size(), p.timeline.jumps.size());
  EXPECT_EQ(loaded.performance->routine.size(), p.routine.size());
  EXPECT_EQ(performance_to_json(*loaded.performance), text);
  // Regenerating the loaded routine gives the same file.
  Performance again = *loaded.performance;
  ASSERT_EQ(generate_timeline(again), std::nullopt);
  EXPECT_EQ(performance_to_json(again), text);
}

// Independent of the posers' helpers: hip from the bind offsets, ankle from the sole
// offset, both turned by their track's yaw, sampled at the frame rate.
TEST(DemoPerformance, LimbsStayInReachAtEveryFrame) {
  const Performance& p = demo();
  const Skeleton sk;
  const float leg = sk.bone_length(joint::left_knee) + sk.bone_length(joint::left_ankle);
  const float fold = std::fabs(sk.bone_length(joint::left_knee) - sk.bone_length(joint::left_ankle));
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  const int frames = frame_count(p.timeline.duration(), p.fps);
  ASSERT_GT(frames, 900);
  float worst = 0.0f;
  for (int f = 0; f < frames; ++f) {
    const double t = f / p.fps;
    const TrackValue pelvis = evaluate_track(p.timeline.track(TrackId::pelvis).keys, t, p.g);
    for (int s = 0; s < 2; ++s) {
      const int hip = s == 0 ? joint::left_hip : joint::right_hip;
      const TrackValue foot =
          evaluate_track(p.timeline.track(s == 0 ? TrackId::left_foot : TrackId::right_foot).keys, t, p.g);
      const glm::vec3 h = pelvis.position + glm::angleAxis(pelvis.yaw, up) *
                                                (sk.bind_position(hip) - sk.bind_position(joint::pelvis));
      const glm::vec3 a = foot.position - glm::angleAxis(foot.yaw, up) * sk.sole_offset();
      const float d = glm::length(h - a);
      worst = std::max(worst, d / leg);
      ASSERT_LE(d, 0.97f * leg + 1e-4f) << "leg " << s << " at t = " << t;
      ASSERT_GE(d, fold + 0.01f) << "leg " << s << " at t = " << t;
    }
  }
  EXPECT_GT(worst, 0.85f);  // the legs do work
  EXPECT_EQ(check_reach(p, sk, 1.0 / p.fps), std::nullopt);
}

// A sole point never passes through a pole: over a top disc it is on or above the top.
TEST(DemoPerformance, FeetNeverGoThroughAPole) {
  const Performance& p = demo();
  const int frames = frame_count(p.timeline.duration(), p.fps) * 4;
  for (int f = 0; f < frames; ++f) {
    const double t = f / (4.0 * p.fps);
    for (TrackId id : {TrackId::left_foot, TrackId::right_foot}) {
      const glm::vec3 sole = evaluate_track(p.timeline.track(id).keys, t, p.g).position;
      for (const Pole& pole : p.poles) {
        if (glm::length(glm::vec2(sole.x, sole.z) - pole.ground) > pole.radius) continue;
        ASSERT_GE(sole.y, pole.height - 1e-3f) << track_name(id) << " inside pole " << pole.id << " at t = " << t;
      }
    }
  }
}

// The whole pipeline: every frame through the sampler, planted feet on their pole tops
// within 1 mm and every limb reached.
TEST(DemoPerformance, SamplesCleanlyOverItsWholeLength) {
  const Performance& p = demo();
  const Skeleton sk;
  const int frames = frame_count(p.timeline.duration(), p.fps);
  PoseSample sample;
  int planted_frames = 0;
  for (int f = 0; f < frames; ++f) {
    SamplePoseJob job{&p, &sk, f / p.fps, true, &sample};
    ASSERT_TRUE(job.run());
    for (int s = 0; s < 2; ++s) {
      const int pole_id = sample.planted[static_cast<size_t>(s)];
      if (pole_id < 0) continue;
      ++planted_frames;
      const Pole* pole = p.find_pole(pole_id);
      ASSERT_NE(pole, nullptr);
      const glm::vec3 c = sample.contacts[static_cast<size_t>(s)];
      ASSERT_NEAR(c.y, pole->height, 1e-3f) << "foot " << s << " frame " << f;
      ASSERT_LE(glm::length(glm::vec2(c.x, c.z) - pole->ground), pole->radius + 1e-3f) << "frame " << f;
    }
    for (size_t l = 0; l < 4; ++l) ASSERT_TRUE(sample.ik[l].reached) << "limb " << l << " frame " << f;
  }
  EXPECT_GT(planted_frames, frames);  // mostly both feet down
}

}  // namespace
}  // namespace meihua
