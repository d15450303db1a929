// glTF export: the file loads back with tinygltf, and its animation, evaluated here from
// the file alone (samplers read from the accessors, nodes composed from the scene down),
// puts every joint where SamplePoseJob does.
#include "core/choreography/demo_performance.h"
#include "core/anim/easing.h"
#include "core/mesh/mesh.h"
#include "core/anim/sampler.h"
#include "export/export_gltf.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cstring>
#include <map>
#include <random>
#include <set>

namespace meihua {
namespace {

const Performance& demo() {
  static const Performance p = make_demo_performance();
  return p;
}

// ---- reading the file back (independent of the exporter's own data) ----

template <typename T>
std::vector<T> read_accessor(const tinygltf::Model& m, int index, int components) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<size_t>(index));
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<size_t>(a.bufferView));
  const tinygltf::Buffer& b = m.buffers.at(static_cast<size_t>(v.buffer));
  const size_t elem = sizeof(T) * static_cast<size_t>(components);
  const size_t stride = v.byteStride ? v.byteStride : elem;
  std::vector<T> out(a.count * static_cast<size_t>(components));
  for (size_t i = 0; i < a.count; ++i) {
    std::memcpy(&out[i * static_cast<size_t>(components)], b.data.data() + v.byteOffset + a.byteOffset + i * stride, elem);
  }
  return out;
}

struct Sampler {
  std::vector<float> input;
  std::vector<float> output;  // flat
  std::string interpolation;
  int comps = 0;
};

struct FileAnimation {
  std::map<std::pair<int, std::string>, Sampler> channels;  // (node, path)
};

FileAnimation read_animation(const tinygltf::Model& m) {
  FileAnimation out;
  const tinygltf::Animation& a = m.animations.at(0);
  for (const tinygltf::AnimationChannel& ch : a.channels) {
    const tinygltf::AnimationSampler& s = a.samplers.at(static_cast<size_t>(ch.sampler));
    Sampler smp;
    smp.comps = ch.target_path == "rotation" ? 4 : 3;
    smp.input = read_accessor<float>(m, s.input, 1);
    smp.output = read_accessor<float>(m, s.output, smp.comps);
    smp.interpolation = s.interpolation;
    out.channels[{ch.target_node, ch.target_path}] = std::move(smp);
  }
  return out;
}

// The glTF 2.0 sampler rules (Appendix C): clamp outside the keys; STEP; LINEAR (slerp for
// rotations); CUBICSPLINE Hermite with tangents scaled by the key interval, normalised
// for rotations.
std::vector<double> sample(const Sampler& s, double t) {
  const int c = s.comps;
  const size_t n = s.input.size();
  const bool cubic = s.interpolation == "CUBICSPLINE";
  auto value = [&](size_t k, int which) {  // which: 0 in, 1 value, 2 out (cubic)
    std::vector<double> v(static_cast<size_t>(c));
    const size_t base = cubic ? (3 * k + static_cast<size_t>(which)) * static_cast<size_t>(c) : k * static_cast<size_t>(c);
    for (int i = 0; i < c; ++i) v[static_cast<size_t>(i)] = s.output[base + static_cast<size_t>(i)];
    return v;
  };
  if (t <= s.input.front()) return value(0, 1);
  if (t >= s.input.back()) return value(n - 1, 1);
  size_t k = 0;
  while (k + 1 < n && s.input[k + 1] <= t) ++k;
  const double t0 = s.input[k], t1 = s.input[k + 1], td = t1 - t0, u = (t - t0) / td;
  std::vector<double> r(static_cast<size_t>(c));
  if (s.interpolation == "STEP") return value(k, 1);
  if (cubic) {
    const auto p0 = value(k, 1), m0 = value(k, 2), p1 = value(k + 1, 1), m1 = value(k + 1, 0);
    const double u2 = u * u, u3 = u2 * u;
    for (size_t i = 0; i < r.size(); ++i) {
      r[i] = (2 * u3 - 3 * u2 + 1) * p0[i] + td * (u3 - 2 * u2 + u) * m0[i] + (-2 * u3 + 3 * u2) * p1[i] + td * (u3 - u2) * m1[i];
    }
  } else {
    const auto a = value(k, 1), b = value(k + 1, 1);
    if (c == 4) {
      const glm::dquat qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
      const glm::dquat q = glm::slerp(qa, qb, u);
      return {q.x, q.y, q.z, q.w};
    }
    for (size_t i = 0; i < r.size(); ++i) r[i] = a[i] + (b[i] - a[i]) * u;
  }
  if (c == 4) {
    double len = 0;
    for (double x : r) len += x * x;
    for (double& x : r) x /= std::sqrt(len);
  }
  return r;
}

// World matrices of every node at time t: node TRS (animated where a channel says so),
// composed from the scene's roots down.
std::vector<glm::dmat4> world_at(const tinygltf::Model& m, const FileAnimation& anim, double t) {
  std::vector<glm::dmat4> world(m.nodes.size(), glm::dmat4(1.0));
  auto local = [&](int i) {
    const tinygltf::Node& n = m.nodes[static_cast<size_t>(i)];
    glm::dvec3 tr(0.0);
    glm::dquat rot(1, 0, 0, 0);
    glm::dvec3 sc(1.0);
    if (n.translation.size() == 3) tr = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.rotation.size() == 4) rot = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (n.scale.size() == 3) sc = {n.scale[0], n.scale[1], n.scale[2]};
    if (auto it = anim.channels.find({i, "translation"}); it != anim.channels.end()) {
      const auto v = sample(it->second, t);
      tr = {v[0], v[1], v[2]};
    }
    if (auto it = anim.channels.find({i, "rotation"}); it != anim.channels.end()) {
      const auto v = sample(it->second, t);
      rot = glm::dquat(v[3], v[0], v[1], v[2]);
    }
    return glm::translate(glm::dmat4(1.0), tr) * glm::mat4_cast(rot) * glm::scale(glm::dmat4(1.0), sc);
  };
  auto visit = [&](auto&& self, int i, const glm::dmat4& parent) -> void {
    world[static_cast<size_t>(i)] = parent * local(i);
    for (int c : m.nodes[static_cast<size_t>(i)].children) self(self, c, world[static_cast<size_t>(i)]);
  };
  for (int r : m.scenes.at(static_cast<size_t>(m.defaultScene)).nodes) visit(visit, r, glm::dmat4(1.0));
  return world;
}

int node_named(const tinygltf::Model& m, const std::string& name) {
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    if (m.nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

tinygltf::Model load_glb(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned>(bytes.size()));
  EXPECT_TRUE(ok) << err;
  EXPECT_EQ(err, "");
  EXPECT_EQ(warn, "");
  return model;
}

struct Exported {
  std::string bytes;
  GltfExportReport report;
  tinygltf::Model model;
};

Exported export_demo(KeyInterpolation mode, double start = 0.0, double end = -1.0, int lod = 16) {
  Exported e;
  GltfExportOptions o;
  o.bake.fps = 30.0;
  o.bake.interpolation = mode;
  o.bake.start = start;
  o.bake.end = end;
  o.lod = lod;
  const auto err = build_gltf(demo(), o, e.bytes, &e.report);
  EXPECT_FALSE(err.has_value()) << err->message;
  e.model = load_glb(e.bytes);
  return e;
}

const Exported& demo_auto() {
  static const Exported e = export_demo(KeyInterpolation::automatic);
  return e;
}

// Largest distance of any joint (and the lion head) between the file and the sampler at
// export times `times` (performance time = start + t).
double max_joint_error(const tinygltf::Model& m, const std::vector<double>& times, double start) {
  const FileAnimation anim = read_animation(m);
  const Skeleton skeleton;
  PoseSample pose;
  SamplePoseJob job{&demo(), &skeleton, 0.0, true, &pose};
  double worst = 0.0;
  for (double t : times) {
    job.time = start + t;
    EXPECT_TRUE(job.run());
    const auto world = world_at(m, anim, t);
    for (int j = 0; j < kJointCount; ++j) {
      const int node = node_named(m, std::string(joint_name(j)));
      EXPECT_GE(node, 0);
      const glm::dvec3 p(world[static_cast<size_t>(node)][3]);
      worst = std::max(worst, glm::length(p - glm::dvec3(glm::vec3(pose.model[static_cast<size_t>(j)][3]))));
    }
    const int lion = node_named(m, "lion_head");
    worst = std::max(worst, glm::length(glm::dvec3(world[static_cast<size_t>(lion)][3]) - glm::dvec3(pose.lion_head.translation)));
  }
  return worst;
}

std::vector<double> random_times(double duration, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, duration);
  std::vector<double> t(static_cast<size_t>(count));
  for (double& x : t) x = u(rng);
  return t;
}

TEST(ExportGltf, LoadsBackWithTheRigAndTheScene) {
  const tinygltf::Model& m = demo_auto().model;
  EXPECT_EQ(m.asset.version, "2.0");
  ASSERT_EQ(m.skins.size(), 1u);
  const tinygltf::Skin& skin = m.skins[0];
  ASSERT_EQ(skin.joints.size(), static_cast<size_t>(kJointCount));
  const Skeleton skeleton;
  // Joints under the rig's names, parented like the skeleton.
  for (int j = 0; j < kJointCount; ++j) {
    const tinygltf::Node& n = m.nodes.at(static_cast<size_t>(skin.joints[static_cast<size_t>(j)]));
    EXPECT_EQ(n.name, joint_name(j));
    for (int c : n.children) EXPECT_EQ(skeleton.parents()[static_cast<size_t>(c)], j) << joint_name(c);
  }
  EXPECT_EQ(skin.skeleton, node_named(m, "pelvis"));
  // Inverse bind matrices: the skeleton's.
  const auto ibm = read_accessor<float>(m, skin.inverseBindMatrices, 16);
  ASSERT_EQ(ibm.size(), 16u * kJointCount);
  for (int j = 0; j < kJointCount; ++j) {
    const glm::mat4& ref = skeleton.inverse_bind_model()[static_cast<size_t>(j)];
    for (int k = 0; k < 16; ++k) EXPECT_FLOAT_EQ(ibm[static_cast<size_t>(16 * j + k)], glm::value_ptr(ref)[k]);
  }
  // The skinned mesh: the four attributes on every primitive, a material per colour.
  const int performer = node_named(m, "performer");
  ASSERT_GE(performer, 0);
  const tinygltf::Mesh& mesh = m.meshes.at(static_cast<size_t>(m.nodes[static_cast<size_t>(performer)].mesh));
  EXPECT_GE(mesh.primitives.size(), 5u);
  std::set<int> mats;
  for (const auto& p : mesh.primitives) {
    for (const char* a : {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"}) EXPECT_TRUE(p.attributes.count(a)) << a;
    mats.insert(p.material);
  }
  EXPECT_EQ(mats.size(), mesh.primitives.size());
  // The lion head, every pole and the mat.
  EXPECT_GE(node_named(m, "lion_head"), 0);
  for (const Pole& p : demo().poles) EXPECT_GE(node_named(m, "pole_" + std::to_string(p.id)), 0) << p.id;
  EXPECT_GE(node_named(m, "floor_mat"), 0);
  // One animation: every joint's rotation, the pelvis's translation, the lion head's motion.
  ASSERT_EQ(m.animations.size(), 1u);
  const FileAnimation anim = read_animation(m);
  for (int j = 0; j < kJointCount; ++j) EXPECT_TRUE(anim.channels.count({node_named(m, std::string(joint_name(j))), "rotation"}));
  EXPECT_TRUE(anim.channels.count({node_named(m, "pelvis"), "translation"}));
  EXPECT_TRUE(anim.channels.count({node_named(m, "lion_head"), "translation"}));
  EXPECT_TRUE(anim.channels.count({node_named(m, "lion_head"), "rotation"}));
  EXPECT_EQ(anim.channels.size(), static_cast<size_t>(kJointCount + 3));
}

TEST(ExportGltf, JointsMatchTheSamplerAtFiftyTimes) {
  const Exported& e = demo_auto();
  const double worst = max_joint_error(e.model, random_times(e.report.bake.duration, 50, 11), 0.0);
  EXPECT_LE(worst, 1e-3);
  // The exporter's own figure covers every key and midpoint; it agrees in size.
  EXPECT_LE(e.report.bake.max_error, 1e-3);
  EXPECT_GT(e.report.bake.check_points, 2u * static_cast<size_t>(e.report.bake.frames) - 10);
}

TEST(ExportGltf, CubicSplineAndLinearModes) {
  const Exported cubic = export_demo(KeyInterpolation::cubicspline, 10.0, 20.0);
  EXPECT_LE(max_joint_error(cubic.model, random_times(10.0, 50, 5), 10.0), 1e-3);
  const Exported linear = export_demo(KeyInterpolation::linear, 10.0, 20.0);
  for (const auto& s : linear.model.animations[0].samplers) EXPECT_EQ(s.interpolation, "LINEAR");
  // Linear keys are exact at the frames; between them the error is the chord's.
  std::vector<double> frames;
  for (int f = 0; f < 300; f += 6) frames.push_back(f / 30.0);
  EXPECT_LE(max_joint_error(linear.model, frames, 10.0), 1e-4);
  // Straight lines between the frames miss the curved motion by more than the Hermite pieces.
  EXPECT_GT(linear.report.bake.max_error, cubic.report.bake.max_error);
}

TEST(ExportGltf, AutoKeysTheExactSpansSparsely) {
  const Exported& a = demo_auto();
  const Exported cubic = export_demo(KeyInterpolation::cubicspline);
  EXPECT_LT(a.report.keys, cubic.report.keys);
  // The pelvis's ballistic flights are parabolas: exact pieces, not baked.
  const CurveReport& pelvis = a.report.bake.reports[0];
  ASSERT_EQ(a.report.bake.curves[0].path, AnimCurve::Path::translation);
  EXPECT_GT(pelvis.exact_pieces, static_cast<int>(demo().timeline.jumps.size()));
  // Every jump's flight is inside an exact piece.
  for (const JumpSpan& j : demo().timeline.jumps) {
    const double mid = 0.5 * (j.takeoff + j.landing);
    for (const TimeSpan& s : pelvis.baked) EXPECT_FALSE(mid > s.start && mid < s.end) << "flight at " << mid << " baked";
  }
}

// A pelvis glide whose ease has its handles at 1/3 and 2/3 is a cubic in time: one exact
// piece. The same glide with the default ease-in-out (0.42) is not, so it is baked.
TEST(ExportGltf, EaseIsExactOnlyWithHandlesAtThirds) {
  auto glide = [](Ease ease) {
    Performance p;
    p.poles = {Pole{0, {0.0f, 0.0f}, 1.0f, 0.2f}};
    Key a, b;
    a.time = 0.0;
    a.position = {0.0f, 0.9f, 0.0f};
    a.ease = ease;
    b.time = 1.0;
    b.position = {0.3f, 0.85f, 0.1f};
    p.timeline.track(TrackId::pelvis).keys = {a, b};
    return p;
  };
  const Skeleton skeleton;
  BakeOptions o;
  o.interpolation = KeyInterpolation::automatic;
  AnimationBake thirds, css;
  ASSERT_FALSE(bake_animation(glide(Ease{1.0f / 3.0f, 0.0f, 2.0f / 3.0f, 1.0f}), skeleton, o, thirds));
  ASSERT_FALSE(bake_animation(glide(Ease::ease_in_out()), skeleton, o, css));
  EXPECT_EQ(thirds.curves[0].times.size(), 2u);
  EXPECT_TRUE(thirds.reports[0].baked.empty());
  EXPECT_FALSE(css.reports[0].baked.empty());
  EXPECT_GT(css.curves[0].times.size(), 20u);
  EXPECT_LE(thirds.max_error, 1e-3);
  EXPECT_LE(css.max_error, 1e-3);
}

// A hold key steps at the next key: the file holds the value until a millisecond before,
// ramps over that millisecond and has the new value from the step on.
TEST(ExportGltf, HoldKeysStepWithinAMillisecond) {
  Performance p;
  p.poles = {Pole{0, {0.0f, 0.0f}, 1.0f, 0.2f}};
  Key a, b, c;
  a.time = 0.0;
  a.position = {0.0f, 0.9f, 0.0f};
  a.interp = Interp::hold;
  b.time = 0.5;
  b.position = {0.2f, 0.85f, 0.0f};
  c.time = 1.0;
  c.position = {0.2f, 0.85f, 0.3f};
  p.timeline.track(TrackId::pelvis).keys = {a, b, c};
  const Skeleton skeleton;
  BakeOptions o;
  AnimationBake bake;
  ASSERT_FALSE(bake_animation(p, skeleton, o, bake));
  const AnimCurve& pelvis = bake.curves[0];
  EXPECT_NEAR(evaluate_curve(pelvis, 0.4985f).x, 0.0f, 1e-6f);
  EXPECT_NEAR(evaluate_curve(pelvis, 0.5f).x, 0.2f, 1e-6f);
  // Halfway up the ramp, not refined into a sharper step.
  EXPECT_NEAR(evaluate_curve(pelvis, 0.4995f).x, 0.1f, 0.02f);
  EXPECT_NEAR(evaluate_curve(pelvis, 0.75f).z, glm::mix(0.0f, 0.3f, ease(Ease::ease_in_out(), 0.5f)), 1e-4f);
  EXPECT_LE(bake.max_error, 1e-3);
}

TEST(ExportGltf, FrameRangeStartsAtTimeZero) {
  const Exported part = export_demo(KeyInterpolation::automatic, 100 / 30.0, 190 / 30.0);
  EXPECT_NEAR(part.report.bake.duration, 3.0, 1e-9);
  EXPECT_LE(max_joint_error(part.model, random_times(3.0, 50, 7), 100 / 30.0), 1e-3);
  for (const auto& s : part.model.animations[0].samplers) {
    EXPECT_EQ(part.model.accessors[static_cast<size_t>(s.input)].minValues.at(0), 0.0);
  }
}

// The skinned mesh, posed from the file, stands on the poles: when both feet are planted
// the lowest vertex is at the lower planted pole's top (the sole's thickness apart).
TEST(ExportGltf, SkinnedMeshStandsOnThePoles) {
  const Exported& e = demo_auto();
  const tinygltf::Model& m = e.model;
  const FileAnimation anim = read_animation(m);
  const tinygltf::Mesh& mesh = m.meshes.at(static_cast<size_t>(m.nodes[static_cast<size_t>(node_named(m, "performer"))].mesh));
  const auto& attr = mesh.primitives[0].attributes;
  const auto pos = read_accessor<float>(m, attr.at("POSITION"), 3);
  const auto jnt = read_accessor<uint8_t>(m, attr.at("JOINTS_0"), 4);
  const auto wgt = read_accessor<float>(m, attr.at("WEIGHTS_0"), 4);
  const auto ibm = read_accessor<float>(m, m.skins[0].inverseBindMatrices, 16);
  const Skeleton skeleton;
  PoseSample pose;
  SamplePoseJob job{&demo(), &skeleton, 0.0, true, &pose};
  int checked = 0;
  for (double t = 0.5; t < e.report.bake.duration && checked < 6; t += 2.9) {
    job.time = t;
    job.run();
    if (pose.planted[0] < 0 || pose.planted[1] < 0) continue;
    const float top = std::min(demo().find_pole(pose.planted[0])->height, demo().find_pole(pose.planted[1])->height);
    const auto world = world_at(m, anim, t);
    std::vector<glm::dmat4> palette(kJointCount);
    for (int j = 0; j < kJointCount; ++j) {
      glm::dmat4 inv;
      for (int k = 0; k < 16; ++k) glm::value_ptr(inv)[k] = ibm[static_cast<size_t>(16 * j + k)];
      palette[static_cast<size_t>(j)] = world[static_cast<size_t>(m.skins[0].joints[static_cast<size_t>(j)])] * inv;
    }
    double lowest = 1e9;
    for (size_t v = 0; v < pos.size() / 3; ++v) {
      glm::dmat4 s(0.0);
      for (int k = 0; k < 4; ++k) s += palette[jnt[4 * v + static_cast<size_t>(k)]] * static_cast<double>(wgt[4 * v + static_cast<size_t>(k)]);
      const glm::dvec4 p = s * glm::dvec4(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0);
      lowest = std::min(lowest, p.y);
    }
    EXPECT_NEAR(lowest, top, 0.02) << "t = " << t;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(ExportGltf, TextGltfLoadsToo) {
  GltfExportOptions o;
  o.binary = false;
  o.lod = 8;
  o.bake.start = 0.0;
  o.bake.end = 2.0;
  o.bake.interpolation = KeyInterpolation::automatic;  // exact between frames, to 1 mm at random times
  std::string text;
  ASSERT_FALSE(build_gltf(demo(), o, text));
  EXPECT_EQ(text.rfind("{", 0), 0u);
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadASCIIFromString(&model, &err, &warn, text.data(), static_cast<unsigned>(text.size()), ""))
      << err;
  EXPECT_EQ(model.animations.size(), 1u);
  EXPECT_LE(max_joint_error(model, random_times(2.0, 20, 9), 0.0), 1e-3);
}

TEST(ExportGltf, RefusesBadOptions) {
  std::string bytes;
  GltfExportOptions o;
  o.lod = 3;
  EXPECT_TRUE(build_gltf(demo(), o, bytes).has_value());
  o.lod = 16;
  o.bake.fps = 0.0;
  EXPECT_TRUE(build_gltf(demo(), o, bytes).has_value());
  o.bake.fps = 30.0;
  o.bake.start = 5.0;
  o.bake.end = 4.0;
  EXPECT_TRUE(build_gltf(demo(), o, bytes).has_value());
  // A routine of a day would need gigabytes of samples: refused with the reason.
  Performance long_one = demo();
  Key late = long_one.timeline.track(TrackId::pelvis).keys.back();
  late.time = 86400.0;
  long_one.timeline.track(TrackId::pelvis).keys.push_back(late);
  o.bake.start = 0.0;
  o.bake.end = -1.0;
  const auto err = build_gltf(long_one, o, bytes);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message.find("at most 200000"), std::string::npos) << err->message;
}

TEST(ExportGltf, UnwritablePathLeavesNothing) {
  GltfExportOptions o;
  o.bake.end = 1.0;
  o.lod = 8;
  const std::string dir = std::string(MEIHUA_BINARY_DIR) + "/test-scratch/no_such_folder";
  const auto err = export_gltf(demo(), dir + "/x.glb", o);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message.find("no_such_folder"), std::string::npos) << err->message;
}

}  // namespace
}  // namespace meihua
