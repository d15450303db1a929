#include "core/choreography/choreography.h"

#include "core/choreography/jump.h"
#include "core/choreography/posers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace meihua {
namespace {

// Two rows of poles 0.7 m apart, ranks 0.65 m apart, then a pair 1.3 m further on.
Performance small_stage() {
  Performance p;
  p.poles = {Pole{0, {-0.35f, 0.0f}, 1.2f, 0.15f},  Pole{1, {0.35f, 0.0f}, 1.25f, 0.15f},
             Pole{2, {-0.35f, 0.65f}, 1.3f, 0.15f}, Pole{3, {0.35f, 0.65f}, 1.35f, 0.15f},
             Pole{4, {0.0f, 1.2f}, 1.4f, 0.15f},    Pole{5, {-0.35f, 2.0f}, 1.6f, 0.15f},
             Pole{6, {0.35f, 2.0f}, 1.55f, 0.15f},  Pole{7, {0.0f, 6.0f}, 1.5f, 0.15f},
             Pole{8, {1.05f, 0.3f}, 2.2f, 0.15f}};
  p.start_left_pole = 1;
  p.start_right_pole = 0;
  return p;
}

RoutineItem action(const std::string& name, int left, int right) {
  RoutineItem it;
  it.name = name;
  it.left_pole = left;
  it.right_pole = right;
  return it;
}

RoutineItem jump_to(int left, int right, float v0) {
  RoutineItem it;
  it.kind = RoutineItem::Kind::jump;
  it.name = "standing";
  it.left_pole = left;
  it.right_pole = right;
  it.jump.v0 = v0;
  return it;
}

// The posers of the keys in [t0, t1] on the pelvis and feet, in time order, without
// anchors (copies of the previous key of a track that hold it still); keys of one group
// print as {...} in track order (left foot, right foot, pelvis).
std::string poser_sequence(const Timeline& tl, double t0, double t1) {
  struct Item {
    double time;
    int group;
    int order;
    std::string name;
  };
  std::vector<Item> items;
  const std::pair<TrackId, const char*> tracks[] = {
      {TrackId::left_foot, "(L)"}, {TrackId::right_foot, "(R)"}, {TrackId::pelvis, ""}};
  for (int o = 0; o < 3; ++o) {
    const auto& keys = tl.track(tracks[o].first).keys;
    for (size_t i = 0; i < keys.size(); ++i) {
      const Key& k = keys[i];
      if (k.time < t0 - 1e-9 || k.time > t1 + 1e-9) continue;
      if (i > 0 && keys[i - 1].poser == k.poser && keys[i - 1].position == k.position &&
          keys[i - 1].yaw == k.yaw && k.group < 0) {
        continue;  // an anchor
      }
      std::string name(poser_name(k.poser));
      if (k.group >= 0 && tracks[o].first != TrackId::pelvis) name += tracks[o].second;
      items.push_back({k.time, k.group, o, name});
    }
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.time != b.time ? a.time < b.time : a.order < b.order;
  });
  std::string s;
  for (size_t i = 0; i < items.size();) {
    size_t j = i + 1;
    while (j < items.size() && items[i].group >= 0 && items[j].group == items[i].group) ++j;
    if (!s.empty()) s += ' ';
    if (j - i > 1) {
      s += '{';
      for (size_t k = i; k < j; ++k) s += (k > i ? " " : "") + items[k].name;
      s += '}';
    } else {
      s += items[i].name;
    }
    i = j;
  }
  return s;
}

void expect_clean(const Performance& p) {
  for (const Track& tr : p.timeline.tracks) {
    for (size_t i = 1; i < tr.keys.size(); ++i) {
      ASSERT_GT(tr.keys[i].time, tr.keys[i - 1].time) << track_name(tr.id) << " key " << i;
    }
    if (tr.id != TrackId::left_foot && tr.id != TrackId::right_foot) continue;
    for (const Key& k : tr.keys) {
      if (k.pole < 0) continue;
      const Pole* pole = p.find_pole(k.pole);
      ASSERT_NE(pole, nullptr);
      EXPECT_NEAR(k.position.y, pole->height, 1e-6f) << track_name(tr.id) << " at " << k.time;
      EXPECT_LE(glm::length(glm::vec2(k.position.x, k.position.z) - pole->ground), pole->radius);
    }
  }
  static const Skeleton sk;
  EXPECT_EQ(check_reach(p, sk, 1.0 / 120.0), std::nullopt);
  // No sole point passes through a pole.
  for (double t = 0.0; t <= p.timeline.duration(); t += 1.0 / 120.0) {
    for (TrackId id : {TrackId::left_foot, TrackId::right_foot}) {
      const glm::vec3 sole = evaluate_track(p.timeline.track(id).keys, t, p.g).position;
      for (const Pole& pole : p.poles) {
        if (glm::length(glm::vec2(sole.x, sole.z) - pole.ground) > pole.radius) continue;
        ASSERT_GE(sole.y, pole.height - 1e-3f) << track_name(id) << " inside pole " << pole.id << " at t = " << t;
      }
    }
  }
}

TEST(Choreography, ContinuousTriangleStepFollowsTheSeed) {
  Performance p = small_stage();
  p.routine = {action("AS4", -1, 2), action("AS4", 3, -1)};
  ASSERT_EQ(generate_timeline(p), std::nullopt);
  expect_clean(p);
  // The second step is (AS4, AS4): the keys come out in the order of the thesis's
  // triangle step (chapter 5.1 of the thesis in docs/references.md; docs/design.md §3.3).
  const auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  // Find where the second action starts: the pelvis key after the first one's last PT1.
  std::vector<double> pt1;
  for (const Key& k : pelvis) {
    if (k.poser == Poser::PT1) pt1.push_back(k.time);
  }
  ASSERT_EQ(pt1.size(), 5u);  // start, step 1 (2), step 2 (2)
  EXPECT_EQ(poser_sequence(p.timeline, pt1[1], pt1[2]), "PT1 PT2 PF2 PT3 PF1 PF3 PT1");  // (AS1, AS4): no pivot
  EXPECT_EQ(poser_sequence(p.timeline, pt1[3], pt1[4]), "PT1 PT2 PF2 PT3 PF1 PF3 PF1 PT1");
  // The feet end on the poles asked for; the pelvis ends between them.
  EXPECT_EQ(p.timeline.track(TrackId::left_foot).keys.back().pole, 3);
  EXPECT_EQ(p.timeline.track(TrackId::right_foot).keys.back().pole, 2);
  const glm::vec3 end = pelvis.back().position;
  EXPECT_NEAR(end.x, 0.0f, 0.02f);
  EXPECT_NEAR(end.z, 0.65f, 0.02f);
}

TEST(Choreography, StepsAndSideSteps) {
  Performance p = small_stage();
  p.routine = {action("AS1", -1, -1), action("AS2", -1, 2), action("AS5", 2, -1), action("AS5", -1, 0),
               action("AS3", 1, -1), action("AS6", 3, -1)};
  const auto err = generate_timeline(p);
  ASSERT_EQ(err, std::nullopt) << err->message;
  expect_clean(p);
  // After the first side step both feet share pole 2, side by side on its disc.
  const auto& lf = p.timeline.track(TrackId::left_foot).keys;
  const auto& rf = p.timeline.track(TrackId::right_foot).keys;
  bool shared = false;
  for (const Key& k : lf) {
    if (k.pole != 2) continue;
    const TrackValue r = evaluate_track(rf, k.time, p.g);
    if (glm::length(glm::vec2(r.position.x, r.position.z) - p.poles[2].ground) < 0.15f &&
        std::abs(r.position.y - p.poles[2].height) < 1e-6f) {
      shared = true;
      EXPECT_GT(glm::length(r.position - k.position), 0.1f);
    }
  }
  EXPECT_TRUE(shared);
  EXPECT_GT(p.timeline.duration(), 10.0);
}

TEST(Choreography, StandingJumpIsBallisticOverTheFlightTime) {
  Performance p = small_stage();
  p.routine = {jump_to(6, 5, 5.2f)};
  const auto err = generate_timeline(p);
  ASSERT_EQ(err, std::nullopt) << err->message;
  expect_clean(p);
  ASSERT_EQ(p.timeline.jumps.size(), 1u);
  const JumpSpan& j = p.timeline.jumps[0];
  EXPECT_EQ(j.routine_index, 0);
  EXPECT_LT(j.anticipate_start, j.takeoff);
  EXPECT_LT(j.takeoff, j.landing);
  EXPECT_LT(j.landing, j.recover_end);
  EXPECT_EQ(poser_sequence(p.timeline, j.anticipate_start + 1e-3, j.recover_end),
            "PT2 {PF1(L) PF1(R) PT3} {PF1(L) PF1(R) PT3} {PF1(L) PF1(R) PT3} PT3");
  // The take-off and landing pelvis keys give R and the rise; the interval is T.
  const auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  const int i0 = find_segment(pelvis, j.takeoff);
  ASSERT_GE(i0, 0);
  const Key& k0 = pelvis[static_cast<size_t>(i0)];
  const Key& k2 = pelvis[static_cast<size_t>(i0) + 2];
  EXPECT_EQ(k0.interp, Interp::ballistic);
  EXPECT_EQ(pelvis[static_cast<size_t>(i0) + 1].interp, Interp::ballistic);
  EXPECT_NEAR(k2.time, j.landing, 1e-9);
  JumpSolution s;
  const double r = glm::length(glm::vec2(k2.position.x - k0.position.x, k2.position.z - k0.position.z));
  ASSERT_TRUE((JumpJob{r, double(k2.position.y) - k0.position.y, 5.2, p.g, &s}.run()));
  EXPECT_NEAR(j.landing - j.takeoff, s.low.flight_time, 1e-5);
  // The pelvis path reaches the apex H at V0 sin θ / g.
  const TrackValue apex = evaluate_track(pelvis, j.takeoff + s.low.apex_time, p.g);
  EXPECT_NEAR(apex.position.y - k0.position.y, s.low.apex, 1e-3);
  // Reaction: below standing height at landing, then it recovers.
  const float stand = evaluate_track(pelvis, j.recover_end, p.g).position.y;
  EXPECT_LT(k2.position.y, stand - 0.03f);
  // Three keys of a group share a time and a group id.
  const auto& lf = p.timeline.track(TrackId::left_foot).keys;
  const int f0 = find_segment(lf, j.takeoff);
  EXPECT_EQ(lf[static_cast<size_t>(f0)].time, j.takeoff);
  EXPECT_EQ(lf[static_cast<size_t>(f0)].group, k0.group);
  EXPECT_EQ(lf[static_cast<size_t>(f0)].poser, Poser::PF1);
  EXPECT_EQ(lf.back().pole, 6);
  EXPECT_EQ(p.timeline.track(TrackId::right_foot).keys.back().pole, 5);
  // The feet are off the poles in flight and follow the arc.
  const TrackValue mid = evaluate_track(lf, 0.5 * (j.takeoff + j.landing), p.g);
  EXPECT_GT(mid.position.y, 1.6f);
}

TEST(Choreography, GesturesRunWithTheBody) {
  Performance p = small_stage();
  RoutineItem g;
  g.kind = RoutineItem::Kind::gesture;
  g.name = "HA3";
  p.routine = {g, action("AS2", -1, 2)};
  ASSERT_EQ(generate_timeline(p), std::nullopt);
  expect_clean(p);
  const auto& lh = p.timeline.track(TrackId::left_hand).keys;
  const auto& rh = p.timeline.track(TrackId::right_hand).keys;
  ASSERT_EQ(lh.size(), rh.size());
  ASSERT_GE(lh.size(), 5u);  // hold at 0, then PH2 PH3 PH3 PH2
  for (size_t i = 0; i < lh.size(); ++i) {
    EXPECT_EQ(lh[i].time, rh[i].time);
    EXPECT_EQ(lh[i].group, rh[i].group);
    EXPECT_EQ(lh[i].poser, rh[i].poser);
  }
  // The gesture starts with the body, not after it.
  EXPECT_LT(lh.back().time, p.timeline.track(TrackId::pelvis).keys.back().time);
}

TEST(Choreography, ErrorsNameTheItem) {
  auto error_of = [](std::vector<RoutineItem> routine) {
    Performance p = small_stage();
    p.routine = std::move(routine);
    const Timeline before = p.timeline;
    const auto err = generate_timeline(p);
    if (err) {
      EXPECT_EQ(p.timeline.key_count(), before.key_count());  // left as it was
    }
    return err ? std::to_string(err->routine_index()) + ": " + err->message : std::string("none");
  };
  std::string e = error_of({action("AS2", -1, 2), action("AS2", 42, -1)});
  EXPECT_NE(e.find("1: routine[1] (action AS2): unknown pole 42"), std::string::npos) << e;
  e = error_of({action("AS9", -1, 2)});
  EXPECT_NE(e.find("routine[0] (action AS9): unknown stance action"), std::string::npos) << e;
  e = error_of({action("AS2", 3, 2)});
  EXPECT_NE(e.find("moves both feet"), std::string::npos) << e;
  e = error_of({action("AS4", -1, -1)});
  EXPECT_NE(e.find("needs a new pole"), std::string::npos) << e;
  e = error_of({action("AS7", -1, 2)});
  EXPECT_NE(e.find("is a jump"), std::string::npos) << e;
  e = error_of({action("AS2", -1, 7)});
  EXPECT_NE(e.find("routine[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("7"), std::string::npos) << e;
  // Pole 7 is 6 m away: no jump at 4 m/s reaches it; the message names both ends.
  e = error_of({action("AS1", -1, -1), jump_to(7, 7, 4.0f)});
  EXPECT_NE(e.find("1: routine[1] (jump standing): jump from poles 1 and 0 to pole 7"), std::string::npos) << e;
  EXPECT_NE(e.find("least v0 7."), std::string::npos) << e;
  // A fast low arc up onto a taller pole would land still rising.
  e = error_of({jump_to(8, 8, 7.0f)});
  EXPECT_NE(e.find("0: routine[0] (jump standing): the low arc at v0 7.00 m/s reaches pole 8 while still rising"),
            std::string::npos) << e;
  RoutineItem high = jump_to(8, 8, 7.0f);
  high.jump.high_arc = true;
  EXPECT_EQ(error_of({high}), "none");
  RoutineItem bad_kind = jump_to(5, 6, 4.5f);
  bad_kind.name = "somersault";
  e = error_of({bad_kind});
  EXPECT_NE(e.find("unknown jump kind"), std::string::npos) << e;
  RoutineItem bad_param = action("AS2", -1, 2);
  bad_param.params["lfit"] = 0.3f;
  e = error_of({bad_param});
  EXPECT_NE(e.find("unknown parameter \"lfit\""), std::string::npos) << e;
  bad_param.params = {{"lift", 9.0f}};
  e = error_of({bad_param});
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  RoutineItem g;
  g.kind = RoutineItem::Kind::gesture;
  g.name = "HA9";
  e = error_of({g});
  EXPECT_NE(e.find("unknown gesture"), std::string::npos) << e;
  Performance p = small_stage();
  p.start_left_pole = 99;
  EXPECT_NE(generate_timeline(p)->message.find("start pole 99"), std::string::npos);
  p = small_stage();
  p.poles[1].id = 0;
  EXPECT_NE(generate_timeline(p)->message.find("unique"), std::string::npos);
}

TEST(Choreography, DurationScalesAnItem) {
  Performance p = small_stage();
  p.routine = {action("AS2", -1, 2)};
  ASSERT_EQ(generate_timeline(p), std::nullopt);
  const double natural = p.timeline.duration();
  p.routine[0].beats = 2.0 * natural * kDefaultBpm / 60.0;
  ASSERT_EQ(generate_timeline(p), std::nullopt);
  EXPECT_NEAR(p.timeline.duration(), 2.0 * natural, 1e-6);
  expect_clean(p);
}

TEST(Choreography, CheckReachFindsAnOverStretchedLeg) {
  Performance p = small_stage();
  p.routine = {action("AS2", -1, 2)};
  ASSERT_EQ(generate_timeline(p), std::nullopt);
  static const Skeleton sk;
  EXPECT_EQ(check_reach(p, sk, 1.0 / 60.0), std::nullopt);
  // Lift the pelvis 30 cm at one key: the legs cannot reach the poles any more.
  p.timeline.track(TrackId::pelvis).keys[2].position.y += 0.3f;
  const auto bad = check_reach(p, sk, 1.0 / 60.0);
  ASSERT_TRUE(bad);
  EXPECT_NE(bad->message.find("leg at t = "), std::string::npos) << bad->message;
  EXPECT_TRUE(check_reach(p, sk, 0.0));
}

}  // namespace
}  // namespace meihua

#include <random>

namespace meihua {
namespace {

TEST(Choreography, EmptyRoutineStandsOnTheStartPoles) {
  Performance p = small_stage();
  ASSERT_EQ(generate_timeline(p), std::nullopt);
  EXPECT_EQ(p.timeline.duration(), 0.0);
  EXPECT_EQ(p.timeline.track(TrackId::left_foot).keys.at(0).pole, 1);
  EXPECT_EQ(p.timeline.track(TrackId::right_foot).keys.at(0).pole, 0);
  EXPECT_EQ(p.timeline.track(TrackId::pelvis).keys.size(), 1u);
  EXPECT_EQ(p.timeline.track(TrackId::left_hand).keys.size(), 1u);
  // Both feet starting on one pole stand side by side on it.
  p.start_right_pole = 1;
  ASSERT_EQ(generate_timeline(p), std::nullopt);
  const glm::vec3 l = p.timeline.track(TrackId::left_foot).keys[0].position;
  const glm::vec3 r = p.timeline.track(TrackId::right_foot).keys[0].position;
  EXPECT_GT(l.x, r.x);
  expect_clean(p);
}

// Random routines on the small stage: each either generates clean keys or fails with a
// one-line error naming a routine item; never a crash, NaN or a half-written timeline.
TEST(Choreography, RandomRoutinesGenerateCleanlyOrSayWhy) {
  std::mt19937 rng(1234);
  const char* actions[] = {"AS1", "AS2", "AS3", "AS4", "AS5", "AS6"};
  const char* gestures[] = {"HA1", "HA2", "HA3", "HA4", "HA5"};
  int generated = 0, refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Performance p = small_stage();
    const int n = 1 + static_cast<int>(rng() % 6);
    for (int i = 0; i < n; ++i) {
      const int kind = static_cast<int>(rng() % 6);
      const int pole = static_cast<int>(rng() % 7);
      if (kind == 0) {
        RoutineItem g;
        g.kind = RoutineItem::Kind::gesture;
        g.name = gestures[rng() % 5];
        p.routine.push_back(g);
      } else if (kind == 1) {
        p.routine.push_back(jump_to(pole, static_cast<int>(rng() % 7), 4.0f + static_cast<float>(rng() % 20) * 0.1f));
        p.routine.back().jump.high_arc = rng() % 2;
      } else {
        const bool left = rng() % 2;
        p.routine.push_back(action(actions[rng() % 6], left ? pole : -1, left ? -1 : pole));
      }
    }
    const auto err = generate_timeline(p);
    if (err) {
      ++refused;
      // Refusals are about the routine, never the planner's own keys.
      EXPECT_EQ(err->message.find("reach check"), std::string::npos) << err->message;
      EXPECT_EQ(err->message.find("internal"), std::string::npos) << err->message;
      EXPECT_GE(err->routine_index(), -1);
      EXPECT_LT(err->routine_index(), n);
      EXPECT_EQ(err->message.find('\n'), std::string::npos);
      if (err->routine_index() >= 0) {
        EXPECT_EQ(err->message.rfind("routine[" + std::to_string(err->routine_index()) + "]", 0), 0u) << err->message;
      }
      EXPECT_EQ(p.timeline.key_count(), 0u);
      continue;
    }
    ++generated;
    expect_clean(p);
  }
  EXPECT_GT(generated, 5);
  EXPECT_GT(refused, 5);
}

}  // namespace
}  // namespace meihua
