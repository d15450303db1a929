#include "core/choreography/posers.h"

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <vector>

namespace meihua {
namespace {

class PosersTest : public ::testing::Test {
 protected:
  Skeleton sk;
  std::vector<Pole> poles;
  PoseState state;

  void SetUp() override {
    // Left foot on pole 1 at +X, right foot on pole 0, facing +Z; pole 2 ahead-left.
    poles = {Pole{0, {-0.35f, 0.0f}, 1.2f, 0.15f}, Pole{1, {0.35f, 0.0f}, 1.3f, 0.15f},
             Pole{2, {0.30f, 0.70f}, 1.4f, 0.15f}, Pole{3, {4.0f, 0.0f}, 1.2f, 0.15f}};
    state.feet[0] = {poles[1].top(), 0.0f, 1};
    state.feet[1] = {poles[0].top(), 0.0f, 0};
    state.pelvis = {0.0f, 1.95f, 0.0f};
    state.support = Side::right;
  }

  bool run(PoserJob job, Key* key, TrackId* track, Error* err = nullptr) {
    job.skeleton = &sk;
    job.poles = poles;
    job.state = &state;
    job.key = key;
    job.track = track;
    job.error = err;
    return job.run();
  }
};

TEST_F(PosersTest, Validation) {
  Key key;
  TrackId track;
  Error err;
  PoserJob job;
  job.poser = Poser::PT1;
  EXPECT_FALSE(job.validate());  // nothing given
  job.skeleton = &sk;
  job.state = &state;
  job.key = &key;
  job.track = &track;
  job.error = &err;
  EXPECT_TRUE(job.validate());
  job.key = nullptr;
  EXPECT_FALSE(job.validate());
  job.key = &key;
  job.poser = Poser::manual;
  EXPECT_FALSE(job.validate());
  job.poser = Poser::PH1;
  EXPECT_FALSE(job.validate());
  EXPECT_NE(err.message.find("needs the hand"), std::string::npos) << err.message;
  job.poser = Poser::PF3;
  EXPECT_FALSE(job.validate());
  EXPECT_NE(err.message.find("PF3: needs a target pole"), std::string::npos) << err.message;
  job.poles = poles;
  job.target_pole = 42;
  EXPECT_FALSE(job.validate());
  EXPECT_NE(err.message.find("unknown pole 42"), std::string::npos) << err.message;
  job.target_pole = 2;
  EXPECT_TRUE(job.validate());
  PoserParams bad{{"lfit", 0.3f}};
  job.poser = Poser::PF2;
  job.params = &bad;
  EXPECT_FALSE(job.validate());
  EXPECT_NE(err.message.find("PF2: unknown parameter \"lfit\" (known: lift, tuck, min_extension)"), std::string::npos) << err.message;
  PoserParams far{{"lift", 3.0f}};
  job.params = &far;
  EXPECT_FALSE(job.validate());
  EXPECT_NE(err.message.find("lift = 3 is out of range"), std::string::npos) << err.message;
  PoserParams nan{{"lift", std::nanf("")}};
  job.params = &nan;
  EXPECT_FALSE(job.validate());
  job.params = nullptr;
  PoseState broken = state;
  broken.pelvis.x = INFINITY;
  job.state = &broken;
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
}

TEST_F(PosersTest, ParametersHaveDefaultsAndRanges) {
  for (int p = 0; p < kPoserCount - 1; ++p) {
    const Poser poser = static_cast<Poser>(p);
    ASSERT_FALSE(poser_params(poser).empty()) << poser_name(poser);
    for (const PoserParam& d : poser_params(poser)) {
      EXPECT_LE(d.min, d.value) << d.name;
      EXPECT_LE(d.value, d.max) << d.name;
      EXPECT_EQ(poser_param(poser, {}, d.name), d.value);
      EXPECT_FALSE(d.doc.empty()) << d.name;
      int same_name = 0;
      for (const PoserParam& other : poser_params(poser)) same_name += other.name == d.name;
      EXPECT_EQ(same_name, 1) << poser_name(poser) << "." << d.name;
    }
  }
  // The table (data/poser_params.json) as read: a few rows to the digit.
  EXPECT_EQ(poser_param(Poser::PF1, {}, "clearance"), 0.28f);
  EXPECT_EQ(poser_param(Poser::PT1, {}, "extension"), 0.88f);
  EXPECT_EQ(poser_params(Poser::PT3).size(), 4u);
  EXPECT_EQ(poser_params(Poser::PH3).back().name, "direction");
  EXPECT_EQ(poser_params(Poser::PH3).back().min, -1.0f);
  EXPECT_EQ(poser_param(Poser::PF2, {{"lift", 0.4f}}, "lift"), 0.4f);
  EXPECT_TRUE(poser_params(Poser::manual).empty());
  // A routine item's params serve all its posers: other posers' names pass there only.
  EXPECT_FALSE(check_poser_params(Poser::PF2, {{"depth", 0.1f}}, true));
  EXPECT_TRUE(check_poser_params(Poser::PF2, {{"depth", 0.1f}}, false));
  EXPECT_TRUE(check_poser_params(Poser::PF2, {{"nonsense", 0.1f}}, true));
}

TEST_F(PosersTest, Geometry) {
  for (float yaw : {-2.5f, -0.7f, 0.0f, 0.4f, 1.9f}) {
    const glm::vec3 v(0.3f, -0.2f, 0.8f);
    const glm::vec3 expected = glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * v;
    const glm::vec3 got = rotate_yaw(yaw, v);
    EXPECT_NEAR(glm::length(got - expected), 0.0f, 1e-6f);
    EXPECT_NEAR(yaw_of(rotate_yaw(yaw, {0, 0, 1})), yaw, 1e-6f);
  }
  EXPECT_NEAR(leg_length(sk), sk.bone_length(joint::right_knee) + sk.bone_length(joint::right_ankle), 1e-6f);
  // The pelvis height for an extension puts the hip exactly that far from the ankle.
  const FootState foot{{0.3f, 1.5f, 0.2f}, 0.3f, -1};
  const auto y = pelvis_height_for(sk, {0.0f, 0.0f}, 0.1f, Side::left, foot, 0.9f);
  ASSERT_TRUE(y);
  EXPECT_NEAR(leg_distance(sk, {0.0f, *y, 0.0f}, 0.1f, Side::left, foot.sole, foot.yaw), 0.9f * leg_length(sk), 1e-5f);
  EXPECT_FALSE(pelvis_height_for(sk, {3.0f, 0.0f}, 0.0f, Side::left, foot, 0.9f));
  // Sharing a pole: the second foot goes beside the first, inside the disc.
  const Pole& p = poles[0];
  const FootState other{p.top(), 0.0f, p.id};
  const glm::vec3 beside = sole_on_pole(p, Side::left, other, 0.0f, 0.13f);
  EXPECT_TRUE(on_pole_top(p, beside));
  EXPECT_GT(beside.x, p.top().x + 0.1f);
  EXPECT_EQ(sole_on_pole(p, Side::left, FootState{}, 0.0f, 0.13f), p.top());
}

TEST_F(PosersTest, PlaceFootLandsOnThePoleTop) {
  Key key;
  TrackId track;
  Error err;
  state.support = Side::right;  // left is free
  state.pelvis = {0.1f, 2.0f, 0.3f};
  PoserJob job;
  job.poser = Poser::PF3;
  job.target_pole = 2;
  job.target_yaw = 0.2f;
  job.time = 1.5;
  ASSERT_TRUE(run(job, &key, &track, &err)) << err.message;
  EXPECT_EQ(track, TrackId::left_foot);
  EXPECT_EQ(key.pole, 2);
  EXPECT_EQ(key.position, poles[2].top());
  EXPECT_EQ(key.poser, Poser::PF3);
  EXPECT_EQ(key.time, 1.5);
  EXPECT_FLOAT_EQ(key.yaw, 0.2f);
  EXPECT_EQ(key.params.at("max_extension"), poser_param(Poser::PF3, {}, "max_extension"));
  // Out of reach: named pole, leg and distance.
  job.target_pole = 3;
  EXPECT_FALSE(run(job, &key, &track, &err));
  EXPECT_NE(err.message.find("PF3: pole 3 is out of reach of the left leg"), std::string::npos) << err.message;
}

TEST_F(PosersTest, LiftFootRaisesTheFreeFoot) {
  Key key;
  TrackId track;
  PoserJob job;
  job.poser = Poser::PF2;
  const PoserParams straight_up{{"tuck", 0.0f}, {"lift", 0.25f}};
  job.params = &straight_up;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_EQ(track, TrackId::left_foot);
  EXPECT_EQ(key.pole, -1);
  EXPECT_NEAR(key.position.y, poles[1].height + 0.25f, 1e-6f);
  EXPECT_NEAR(key.position.x, poles[1].top().x, 1e-6f);
  // With tuck the foot moves in under the hip.
  const PoserParams tucked{{"tuck", 0.5f}};
  job.params = &tucked;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_LT(key.position.x, poles[1].top().x);
  // side = right lifts the right foot even though it supports.
  job.side = Side::right;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_EQ(track, TrackId::right_foot);
}

TEST_F(PosersTest, ShiftWeightCentresOrShifts) {
  Key key;
  TrackId track;
  PoserJob job;
  job.poser = Poser::PT1;
  const PoserParams centre{{"shift", 0.0f}};
  job.params = &centre;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_EQ(track, TrackId::pelvis);
  EXPECT_NEAR(key.position.x, 0.0f, 1e-6f);
  const float ext = poser_param(Poser::PT1, {}, "extension");
  const float dl = leg_distance(sk, key.position, key.yaw, Side::left, state.feet[0].sole, 0.0f);
  const float dr = leg_distance(sk, key.position, key.yaw, Side::right, state.feet[1].sole, 0.0f);
  EXPECT_LE(std::max(dl, dr), 0.95f * leg_length(sk) + 1e-5f);
  EXPECT_NEAR(dr, ext * leg_length(sk), 1e-4f);  // the support leg sets the height
  job.params = nullptr;  // default shift: towards the right (support) foot
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_LT(key.position.x, -0.05f);
  // Lower, then lift up: PT2 goes down by depth, PT3 rises.
  state.pelvis = key.position;
  job.poser = Poser::PT2;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_NEAR(key.position.y, state.pelvis.y - poser_param(Poser::PT2, {}, "depth"), 1e-5f);
  state.pelvis = key.position;
  job.poser = Poser::PT3;
  job.target_pole = 2;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_GT(key.position.y, state.pelvis.y);
  // PT3 direct (jumps) sets the position.
  job.target = glm::vec3(1.0f, 2.5f, 3.0f);
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_EQ(key.position, glm::vec3(1.0f, 2.5f, 3.0f));
}

TEST_F(PosersTest, ShiftFreeKeepsTheLegsApartOrMovesAFootDirectly) {
  Key key;
  TrackId track;
  // The free (left) foot heads for pole 0's neighbour across the support foot.
  state.support = Side::left;
  state.feet[1].sole.y += 0.3f;
  state.feet[1].pole = -1;
  PoserJob job;
  job.poser = Poser::PF1;
  job.target_pole = 2;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_EQ(track, TrackId::right_foot);
  const glm::vec2 d(key.position.x - state.feet[0].sole.x, key.position.z - state.feet[0].sole.z);
  EXPECT_GE(glm::length(d), poser_param(Poser::PF1, {}, "clearance") - 1e-4f);
  EXPECT_GT(key.position.y, poles[2].height);
  EXPECT_EQ(key.pole, -1);
  // Direct: onto a pole top, which the key names.
  job.target = poles[3].top();
  job.side = Side::left;
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_EQ(track, TrackId::left_foot);
  EXPECT_EQ(key.pole, 3);
  job.target = poles[3].top() + glm::vec3(0, 0.5f, 0);
  ASSERT_TRUE(run(job, &key, &track));
  EXPECT_EQ(key.pole, -1);
}

TEST_F(PosersTest, HandPosersMoveTheLionHead) {
  auto palm = [&](Poser p, Side s, const PoserParams& params = {}) {
    Key key;
    TrackId track;
    PoserJob job;
    job.poser = p;
    job.side = s;
    job.params = &params;
    EXPECT_TRUE(run(job, &key, &track));
    EXPECT_EQ(track, s == Side::left ? TrackId::left_hand : TrackId::right_hand);
    return key.position;
  };
  const glm::vec3 hold = palm(Poser::PH2, Side::left);
  EXPECT_GT(hold.x, 0.0f);
  EXPECT_LT(palm(Poser::PH2, Side::right).x, 0.0f);
  EXPECT_GT(palm(Poser::PH1, Side::left).y, hold.y + 0.2f);                       // raise
  EXPECT_LT(palm(Poser::PH2, Side::left, {{"drop", 0.1f}}).y, hold.y - 0.09f);   // lower
  EXPECT_GT(palm(Poser::PH3, Side::right).x, palm(Poser::PH2, Side::right).x + 0.1f);  // swing left
  EXPECT_LT(palm(Poser::PH3, Side::left, {{"direction", -1.0f}}).x, hold.x - 0.1f);  // swing right
  EXPECT_GT(palm(Poser::PH4, Side::left).z, hold.z + 0.05f);                     // thrust
  Key key;
  TrackId track;
  Error err;
  PoserJob job;
  job.poser = Poser::PH4;
  job.side = Side::left;
  const PoserParams far{{"reach", 0.7f}, {"height", 1.1f}};
  job.params = &far;
  EXPECT_FALSE(run(job, &key, &track, &err));
  EXPECT_NE(err.message.find("PH4: the left palm is"), std::string::npos) << err.message;
}

}  // namespace
}  // namespace meihua

#include <fstream>
#include <sstream>

namespace meihua {
namespace {

TEST(PoserDocs, EveryParameterIsDocumented) {
  std::ifstream in(std::string(MEIHUA_SOURCE_DIR) + "/docs/choreography.md");
  ASSERT_TRUE(in) << "docs/choreography.md is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (int p = 0; p < kPoserCount - 1; ++p) {
    for (const PoserParam& d : poser_params(static_cast<Poser>(p))) {
      std::string quoted = "`";
      quoted += d.name;
      quoted += '`';
      EXPECT_NE(doc.find(quoted), std::string::npos)
          << poser_name(static_cast<Poser>(p)) << " parameter " << d.name << " is not in docs/choreography.md";
    }
  }
}

}  // namespace
}  // namespace meihua

// A parameter name that is not the poser's is a caller's bug: a failed check that says
// where the names are, not a NaN that spreads through the pose.
TEST(PoserParamsDeathTest, AnUnknownNameIsAFailedCheckThatSaysWhereTheNamesAre) {
  EXPECT_DEATH(meihua::poser_param(meihua::Poser::PT1, {}, "no_such_parameter"),
               "internal error: poser_param: \"no_such_parameter\" is not a parameter of PT1; use a name of "
               "data/poser_params.json");
}
