// BVH export: the text parses back (a reader written here from the format, not from the
// exporter), and joint positions rebuilt from it equal SamplePoseJob at every frame.
#include "core/choreography/demo_performance.h"
#include "core/anim/sampler.h"
#include "export/export_bvh.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <sstream>

namespace meihua {
namespace {

const Performance& demo() {
  static const Performance p = make_demo_performance();
  return p;
}

struct BvhJoint {
  std::string name;
  int parent = -1;
  glm::dvec3 offset{0.0};
  std::vector<std::string> channels;
};

struct Bvh {
  std::vector<BvhJoint> joints;
  int end_sites = 0;
  int frames = 0;
  double frame_time = 0.0;
  std::vector<std::vector<double>> motion;
};

// A strict reader: every token where the grammar puts it, every frame complete.
bool parse_bvh(const std::string& text, Bvh& out, std::string& error) {
  std::istringstream in(text);
  std::string tok;
  auto expect = [&](const std::string& want) {
    if (!(in >> tok) || tok != want) {
      error = "expected '" + want + "', got '" + tok + "'";
      return false;
    }
    return true;
  };
  if (!expect("HIERARCHY")) return false;
  std::vector<int> stack;
  bool end_site = false;
  while (in >> tok) {
    if (tok == "ROOT" || tok == "JOINT") {
      if ((tok == "ROOT") != stack.empty()) {
        error = "ROOT must come first and once";
        return false;
      }
      BvhJoint j;
      in >> j.name;
      j.parent = stack.empty() ? -1 : stack.back();
      if (!expect("{")) return false;
      stack.push_back(static_cast<int>(out.joints.size()));
      out.joints.push_back(j);
    } else if (tok == "End") {
      if (!expect("Site") || !expect("{") || !expect("OFFSET")) return false;
      double x, y, z;
      if (!(in >> x >> y >> z)) return false;
      if (!expect("}")) return false;
      ++out.end_sites;
    } else if (tok == "OFFSET") {
      BvhJoint& j = out.joints.at(static_cast<size_t>(stack.back()));
      if (!(in >> j.offset.x >> j.offset.y >> j.offset.z)) return false;
    } else if (tok == "CHANNELS") {
      int n = 0;
      in >> n;
      BvhJoint& j = out.joints.at(static_cast<size_t>(stack.back()));
      for (int i = 0; i < n; ++i) {
        in >> tok;
        j.channels.push_back(tok);
      }
    } else if (tok == "}") {
      if (stack.empty()) {
        error = "unbalanced }";
        return false;
      }
      stack.pop_back();
    } else if (tok == "MOTION") {
      break;
    } else {
      error = "unexpected '" + tok + "'";
      return false;
    }
  }
  (void)end_site;
  if (!stack.empty()) {
    error = "unclosed joint";
    return false;
  }
  if (!expect("Frames:") || !(in >> out.frames)) return false;
  if (!expect("Frame") || !expect("Time:") || !(in >> out.frame_time)) return false;
  size_t columns = 0;
  for (const BvhJoint& j : out.joints) columns += j.channels.size();
  for (int f = 0; f < out.frames; ++f) {
    std::vector<double> row(columns);
    for (double& v : row) {
      if (!(in >> v)) {
        error = "frame " + std::to_string(f) + " is short";
        return false;
      }
    }
    out.motion.push_back(std::move(row));
  }
  if (in >> tok) {
    error = "text after the last frame: '" + tok + "'";
    return false;
  }
  return true;
}

// World positions of the joints at one frame: channels applied in their listed order.
std::vector<glm::dvec3> rebuild(const Bvh& bvh, int frame, double to_metres) {
  std::vector<glm::dmat4> world(bvh.joints.size());
  std::vector<glm::dvec3> pos(bvh.joints.size());
  size_t col = 0;
  const auto& row = bvh.motion.at(static_cast<size_t>(frame));
  for (size_t i = 0; i < bvh.joints.size(); ++i) {
    const BvhJoint& j = bvh.joints[i];
    glm::dmat4 local = glm::translate(glm::dmat4(1.0), j.offset * to_metres);
    for (const std::string& c : j.channels) {
      const double v = row[col++];
      if (c == "Xposition") local = glm::translate(local, glm::dvec3(v * to_metres, 0, 0));
      if (c == "Yposition") local = glm::translate(local, glm::dvec3(0, v * to_metres, 0));
      if (c == "Zposition") local = glm::translate(local, glm::dvec3(0, 0, v * to_metres));
      if (c == "Xrotation") local = glm::rotate(local, glm::radians(v), glm::dvec3(1, 0, 0));
      if (c == "Yrotation") local = glm::rotate(local, glm::radians(v), glm::dvec3(0, 1, 0));
      if (c == "Zrotation") local = glm::rotate(local, glm::radians(v), glm::dvec3(0, 0, 1));
    }
    world[i] = j.parent < 0 ? local : world[static_cast<size_t>(j.parent)] * local;
    pos[i] = glm::dvec3(world[i][3]);
  }
  return pos;
}

void check_every_frame(bool centimetres, double start, double end, double fps) {
  BvhExportOptions o;
  o.centimetres = centimetres;
  o.start = start;
  o.end = end;
  o.fps = fps;
  std::string text;
  BvhExportReport report;
  ASSERT_FALSE(build_bvh(demo(), o, text, &report));
  Bvh bvh;
  std::string error;
  ASSERT_TRUE(parse_bvh(text, bvh, error)) << error;
  ASSERT_EQ(bvh.joints.size(), static_cast<size_t>(kJointCount));
  EXPECT_EQ(bvh.end_sites, 5);  // head, two wrists, two toes
  EXPECT_NEAR(bvh.frame_time, 1.0 / fps, 1e-8);
  const double span = (end < 0 ? demo().timeline.duration() : end) - start;
  EXPECT_EQ(bvh.frames, frame_count(span, fps));
  EXPECT_EQ(report.frames, bvh.frames);
  // Names and channels: the rig's joints, ZXY rotations, the root's position first.
  std::vector<int> rig_index(bvh.joints.size());
  for (size_t i = 0; i < bvh.joints.size(); ++i) {
    rig_index[i] = Skeleton::find(bvh.joints[i].name);
    ASSERT_GE(rig_index[i], 0) << bvh.joints[i].name;
    const std::vector<std::string> zxy{"Zrotation", "Xrotation", "Yrotation"};
    std::vector<std::string> want = zxy;
    if (i == 0) want.insert(want.begin(), {"Xposition", "Yposition", "Zposition"});
    EXPECT_EQ(bvh.joints[i].channels, want) << bvh.joints[i].name;
  }
  EXPECT_EQ(bvh.joints[0].name, "pelvis");
  const Skeleton skeleton;
  PoseSample pose;
  SamplePoseJob job{&demo(), &skeleton, 0.0, true, &pose};
  double worst = 0.0;
  for (int f = 0; f < bvh.frames; ++f) {
    job.time = start + f / fps;
    ASSERT_TRUE(job.run());
    const auto pos = rebuild(bvh, f, centimetres ? 0.01 : 1.0);
    for (size_t i = 0; i < pos.size(); ++i) {
      const glm::dvec3 truth(glm::vec3(pose.model[static_cast<size_t>(rig_index[i])][3]));
      worst = std::max(worst, glm::length(pos[i] - truth));
    }
  }
  EXPECT_LE(worst, 1e-3);
  EXPECT_LE(report.max_error, 1e-3);
}

TEST(ExportBvh, WholeDemoInMetresMatchesTheSamplerAtEveryFrame) { check_every_frame(false, 0.0, -1.0, 30.0); }

TEST(ExportBvh, CentimetresAndOtherRatesToo) { check_every_frame(true, 5.0, 15.0, 24.0); }

TEST(ExportBvh, AnglesAreUnwrapped) {
  // No rotation channel jumps by more than 90 degrees between frames at 60 fps.
  BvhExportOptions o;
  o.fps = 60.0;
  std::string text;
  ASSERT_FALSE(build_bvh(demo(), o, text));
  Bvh bvh;
  std::string error;
  ASSERT_TRUE(parse_bvh(text, bvh, error)) << error;
  for (int f = 1; f < bvh.frames; ++f) {
    for (size_t c = 3; c < bvh.motion[0].size(); ++c) {
      ASSERT_LT(std::fabs(bvh.motion[static_cast<size_t>(f)][c] - bvh.motion[static_cast<size_t>(f) - 1][c]), 90.0)
          << "frame " << f << " column " << c;
    }
  }
}

TEST(ExportBvh, RefusesBadOptions) {
  std::string text;
  BvhExportOptions o;
  o.fps = -1.0;
  EXPECT_TRUE(build_bvh(demo(), o, text).has_value());
  o.fps = 30.0;
  o.start = 3.0;
  o.end = 2.0;
  EXPECT_TRUE(build_bvh(demo(), o, text).has_value());
  o.start = 0.0;
  o.end = 86400.0;  // a day at 30 fps: 2.6 million frames
  const auto err = build_bvh(demo(), o, text);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message.find("at most 1000000"), std::string::npos) << err->message;
}

}  // namespace
}  // namespace meihua
