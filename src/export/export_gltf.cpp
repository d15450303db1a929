#include "export/export_gltf.h"

#include "core/mesh/mesh.h"
#include "core/io/file_io.h"
#include "export/export_file.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <streambuf>
#include <string_view>
#include <vector>

namespace meihua {
namespace {

constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

float srgb_to_linear(uint8_t c) {
  const float v = static_cast<float>(c) / 255.0f;
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

std::string hex_color(const glm::u8vec4& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02x%02x%02x", c.x, c.y, c.z);
  return buf;
}

uint32_t color_key(const glm::u8vec4& c) {
  return static_cast<uint32_t>(c.x) << 16 | static_cast<uint32_t>(c.y) << 8 | c.z;
}

// Appends buffer views and accessors to one binary buffer.
class Builder {
 public:
  explicit Builder(tinygltf::Model& m) : m_(m) { m_.buffers.emplace_back(); }

  int view(const void* data, size_t bytes, int target) {
    auto& buf = m_.buffers[0].data;
    while (buf.size() % 4 != 0) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    m_.bufferViews.push_back(v);
    return static_cast<int>(m_.bufferViews.size()) - 1;
  }

  int accessor(int view_index, int component, int type, size_t count, std::vector<double> min = {},
               std::vector<double> max = {}) {
    tinygltf::Accessor a;
    a.bufferView = view_index;
    a.byteOffset = 0;
    a.componentType = component;
    a.type = type;
    a.count = count;
    a.minValues = std::move(min);
    a.maxValues = std::move(max);
    m_.accessors.push_back(std::move(a));
    return static_cast<int>(m_.accessors.size()) - 1;
  }

  int vec3s(const std::vector<glm::vec3>& v, bool bounds, int target = kArrayBuffer) {
    std::vector<double> lo, hi;
    if (bounds && !v.empty()) {
      glm::vec3 a = v[0], b = v[0];
      for (const glm::vec3& p : v) {
        a = glm::min(a, p);
        b = glm::max(b, p);
      }
      lo = {a.x, a.y, a.z};
      hi = {b.x, b.y, b.z};
    }
    return accessor(view(v.data(), v.size() * sizeof(glm::vec3), target), TINYGLTF_COMPONENT_TYPE_FLOAT,
                    TINYGLTF_TYPE_VEC3, v.size(), lo, hi);
  }

  // Triangle indices, 16 bit when the vertices allow.
  int indices(const std::vector<uint32_t>& idx, size_t vertex_count) {
    if (vertex_count <= 65535) {
      std::vector<uint16_t> s(idx.begin(), idx.end());
      return accessor(view(s.data(), s.size() * 2, kElementArrayBuffer), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                      TINYGLTF_TYPE_SCALAR, s.size());
    }
    return accessor(view(idx.data(), idx.size() * 4, kElementArrayBuffer), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                    TINYGLTF_TYPE_SCALAR, idx.size());
  }

  int material(const std::string& name, const glm::u8vec4& srgb, float roughness) {
    tinygltf::Material mat;
    mat.name = name;
    mat.pbrMetallicRoughness.baseColorFactor = {srgb_to_linear(srgb.x), srgb_to_linear(srgb.y), srgb_to_linear(srgb.z), 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = roughness;
    m_.materials.push_back(std::move(mat));
    return static_cast<int>(m_.materials.size()) - 1;
  }

  tinygltf::Model& model() { return m_; }

 private:
  tinygltf::Model& m_;
};

// Triangles grouped by colour: the colour most of a triangle's vertices share (the first
// vertex's when all differ), mapped to the nearest of the colours that cover at least
// `min_share` of the vertices (blends across a seam join one side).
std::vector<std::pair<glm::u8vec4, std::vector<uint32_t>>> split_by_color(const std::vector<glm::u8vec4>& colors,
                                                                          const std::vector<uint32_t>& indices,
                                                                          double min_share) {
  std::map<uint32_t, size_t> count;
  for (const glm::u8vec4& c : colors) ++count[color_key(c)];
  std::vector<glm::u8vec4> parts;
  for (const auto& [key, n] : count) {
    if (static_cast<double>(n) >= min_share * static_cast<double>(colors.size())) {
      parts.push_back(glm::u8vec4(key >> 16 & 255, key >> 8 & 255, key & 255, 255));
    }
  }
  if (parts.empty() && !colors.empty()) parts.push_back(colors[0]);
  auto nearest = [&](const glm::u8vec4& c) {
    size_t best = 0;
    int best_d = 1 << 30;
    for (size_t i = 0; i < parts.size(); ++i) {
      const glm::ivec3 d = glm::ivec3(c) - glm::ivec3(parts[i]);
      const int dd = d.x * d.x + d.y * d.y + d.z * d.z;
      if (dd < best_d) {
        best_d = dd;
        best = i;
      }
    }
    return best;
  };
  std::vector<std::vector<uint32_t>> groups(parts.size());
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::u8vec4 a = colors[indices[t]], b = colors[indices[t + 1]], c = colors[indices[t + 2]];
    const glm::u8vec4 pick = (color_key(b) == color_key(c)) ? b : a;
    auto& g = groups[nearest(pick)];
    g.insert(g.end(), {indices[t], indices[t + 1], indices[t + 2]});
  }
  std::vector<std::pair<glm::u8vec4, std::vector<uint32_t>>> out;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!groups[i].empty()) out.emplace_back(parts[i], std::move(groups[i]));
  }
  return out;
}

// A rigid mesh, one primitive per colour (or one with COLOR_0 when `vertex_colors`).
int add_rigid_mesh(Builder& b, const Mesh& mesh, const std::string& name, const std::string& material_prefix,
                   bool vertex_colors, std::map<std::string, int>& materials) {
  tinygltf::Model& m = b.model();
  tinygltf::Mesh out;
  out.name = name;
  const int position = b.vec3s(mesh.positions, true);
  const int normal = b.vec3s(mesh.normals, false);
  auto material_for = [&](const std::string& mat_name, const glm::u8vec4& c, float roughness) {
    auto it = materials.find(mat_name);
    if (it != materials.end()) return it->second;
    const int i = b.material(mat_name, c, roughness);
    materials[mat_name] = i;
    return i;
  };
  if (vertex_colors) {
    std::vector<glm::vec3> linear(mesh.colors.size());
    for (size_t i = 0; i < mesh.colors.size(); ++i) {
      linear[i] = {srgb_to_linear(mesh.colors[i].x), srgb_to_linear(mesh.colors[i].y), srgb_to_linear(mesh.colors[i].z)};
    }
    tinygltf::Primitive p;
    p.attributes = {{"POSITION", position}, {"NORMAL", normal}, {"COLOR_0", b.vec3s(linear, false)}};
    p.indices = b.indices(mesh.indices, mesh.vertex_count());
    p.material = material_for(material_prefix, glm::u8vec4(255), 0.7f);
    p.mode = TINYGLTF_MODE_TRIANGLES;
    out.primitives.push_back(std::move(p));
  } else {
    for (auto& [color, idx] : split_by_color(mesh.colors, mesh.indices, 0.0)) {
      tinygltf::Primitive p;
      p.attributes = {{"POSITION", position}, {"NORMAL", normal}};
      p.indices = b.indices(idx, mesh.vertex_count());
      p.material = material_for(material_prefix + "_" + hex_color(color), color, 0.8f);
      p.mode = TINYGLTF_MODE_TRIANGLES;
      out.primitives.push_back(std::move(p));
    }
  }
  m.meshes.push_back(std::move(out));
  return static_cast<int>(m.meshes.size()) - 1;
}

std::vector<double> vec_d(const glm::vec3& v) { return {v.x, v.y, v.z}; }
std::vector<double> quat_d(const glm::vec4& q) {
  const glm::vec4 n = glm::normalize(q);
  return {n.x, n.y, n.z, n.w};
}

}  // namespace

namespace {

// Node 22: the skinned performer at `lod` segments a ring, its costume colours as
// materials, and its skin.
void add_performer(tinygltf::Model& model, Builder& b, const Skeleton& skeleton, int lod,
                   std::map<std::string, int>& materials, GltfExportReport& report) {
  MeshDetail detail;
  detail.segments = lod;
  const SkinnedMesh mesh = build_performer_mesh(skeleton, detail);
  report.performer_vertices = mesh.vertex_count();
  report.performer_triangles = mesh.triangle_count();
  tinygltf::Mesh out;
  out.name = "performer";
  const int position = b.vec3s(mesh.positions, true);
  const int normal = b.vec3s(mesh.normals, false);
  const int joints = b.accessor(b.view(mesh.joints.data(), mesh.joints.size() * 4, kArrayBuffer),
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, mesh.joints.size());
  const int weights = b.accessor(b.view(mesh.weights.data(), mesh.weights.size() * sizeof(glm::vec4), kArrayBuffer),
                                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, mesh.weights.size());
  // Colours that cover at least 0.5 % of the body are its costume parts; the blends at
  // the hairline join the nearest.
  for (auto& [color, idx] : split_by_color(mesh.colors, mesh.indices, 0.005)) {
    tinygltf::Primitive p;
    p.attributes = {{"POSITION", position}, {"NORMAL", normal}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}};
    p.indices = b.indices(idx, mesh.vertex_count());
    const std::string name = "costume_" + hex_color(color);
    auto it = materials.find(name);
    p.material = it != materials.end() ? it->second : (materials[name] = b.material(name, color, 0.8f));
    p.mode = TINYGLTF_MODE_TRIANGLES;
    out.primitives.push_back(std::move(p));
  }
  model.meshes.push_back(std::move(out));

  tinygltf::Skin skin;
  skin.name = "performer";
  skin.skeleton = joint::pelvis;
  for (int j = 0; j < kJointCount; ++j) skin.joints.push_back(j);
  const auto ibm = skeleton.inverse_bind_model();
  skin.inverseBindMatrices = b.accessor(b.view(ibm.data(), ibm.size() * sizeof(glm::mat4), 0),
                                        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, ibm.size());
  model.skins.push_back(std::move(skin));

  tinygltf::Node n;
  n.name = "performer";
  n.mesh = static_cast<int>(model.meshes.size()) - 1;
  n.skin = 0;
  model.nodes.push_back(std::move(n));
}

// Node 23 (`stage_node`): the poles (a mesh per size) and the floor mat under them.
void add_stage(tinygltf::Model& model, Builder& b, const Performance& performance, int stage_node,
               std::map<std::string, int>& materials) {
  model.nodes.emplace_back();
  model.nodes.back().name = "stage";
  std::map<std::pair<float, float>, int> pole_meshes;
  glm::vec2 lo(1e9f), hi(-1e9f);
  for (const Pole& pole : performance.poles) {
    const auto key = std::make_pair(pole.radius, pole.height);
    auto it = pole_meshes.find(key);
    if (it == pole_meshes.end()) {
      char name[64];
      std::snprintf(name, sizeof name, "pole_r%.3f_h%.3f", pole.radius, pole.height);
      it = pole_meshes.emplace(key, add_rigid_mesh(b, build_pole_mesh(pole.radius, pole.height, 28), name, "pole", false, materials)).first;
    }
    tinygltf::Node n;
    n.name = "pole_" + std::to_string(pole.id);
    n.mesh = it->second;
    n.translation = {pole.ground.x, 0.0, pole.ground.y};
    model.nodes.push_back(std::move(n));
    model.nodes[static_cast<size_t>(stage_node)].children.push_back(static_cast<int>(model.nodes.size()) - 1);
    lo = glm::min(lo, pole.ground);
    hi = glm::max(hi, pole.ground);
  }
  if (performance.poles.empty()) lo = hi = glm::vec2(0.0f);
  // The mat the renderer draws: the poles' footprint and 0.9 m around it.
  const glm::vec2 centre = (lo + hi) * 0.5f, half = (hi - lo) * 0.5f + glm::vec2(0.9f);
  Mesh mat = build_floor_grid(1.0f, 20);
  for (glm::vec3& p : mat.positions) p = glm::vec3(centre.x + p.x * half.x, 0.0f, centre.y + p.z * half.y);
  tinygltf::Node n;
  n.name = "floor_mat";
  n.mesh = add_rigid_mesh(b, mat, "floor_mat", "floor_mat", false, materials);
  model.nodes.push_back(std::move(n));
  model.nodes[static_cast<size_t>(stage_node)].children.push_back(static_cast<int>(model.nodes.size()) - 1);
}

// The animation: a sampler and channel a curve, key times shared between curves.
void add_animation(tinygltf::Model& model, Builder& b, const AnimationBake& bake, int lion_node, GltfExportReport& report) {
  tinygltf::Animation anim;
  anim.name = "performance";
  std::map<std::vector<float>, int> inputs;  // shared key times
  for (const AnimCurve& c : bake.curves) {
    if (c.times.empty()) continue;
    auto it = inputs.find(c.times);
    if (it == inputs.end()) {
      const int acc = b.accessor(b.view(c.times.data(), c.times.size() * 4, 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TYPE_SCALAR, c.times.size(), {c.times.front()}, {c.times.back()});
      it = inputs.emplace(c.times, acc).first;
    }
    int output;
    if (c.path == AnimCurve::Path::translation) {
      std::vector<glm::vec3> v;
      v.reserve(c.values.size());
      for (const glm::vec4& x : c.values) v.emplace_back(x);
      output = b.vec3s(v, false, 0);
    } else {
      output = b.accessor(b.view(c.values.data(), c.values.size() * sizeof(glm::vec4), 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                          TINYGLTF_TYPE_VEC4, c.values.size());
    }
    tinygltf::AnimationSampler s;
    s.input = it->second;
    s.output = output;
    s.interpolation = c.cubic ? "CUBICSPLINE" : "LINEAR";
    anim.samplers.push_back(std::move(s));
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = c.target == kLionHeadTarget ? lion_node : c.target;
    ch.target_path = c.path == AnimCurve::Path::translation ? "translation" : "rotation";
    anim.channels.push_back(std::move(ch));
    report.keys += c.times.size();
  }
  model.animations.push_back(std::move(anim));
}

// The asset as a tinygltf model (the binary buffer laid out), and the report but its
// byte count.
std::optional<Error> build_gltf_model(const Performance& performance, const GltfExportOptions& options,
                                      tinygltf::Model& model, GltfExportReport& report) {
  if (options.lod < 6 || options.lod > 512) return "--lod must be in [6, 512] (segments around each ring)";
  const Skeleton skeleton;
  if (auto err = bake_animation(performance, skeleton, options.bake, report.bake)) return err;
  const AnimationBake& bake = report.bake;

  model.asset.version = "2.0";
  model.asset.generator = std::string("meihua ") + MEIHUA_VERSION;
  Builder b(model);
  std::map<std::string, int> materials;

  // ---- nodes 0..20: the joints, at their bind offsets, posed as at the first frame
  const auto bind = skeleton.bind_local();
  const auto parents = skeleton.parents();
  auto curve_for = [&](int target, AnimCurve::Path path) -> const AnimCurve* {
    for (const AnimCurve& c : bake.curves) {
      if (c.target == target && c.path == path) return &c;
    }
    return nullptr;
  };
  for (int j = 0; j < kJointCount; ++j) {
    tinygltf::Node n;
    n.name = std::string(joint_name(j));
    glm::vec3 t = bind[static_cast<size_t>(j)].translation;
    if (const AnimCurve* c = curve_for(j, AnimCurve::Path::translation)) t = glm::vec3(evaluate_curve(*c, 0.0f));
    n.translation = vec_d(t);
    if (const AnimCurve* c = curve_for(j, AnimCurve::Path::rotation)) n.rotation = quat_d(evaluate_curve(*c, 0.0f));
    model.nodes.push_back(std::move(n));
  }
  for (int j = 0; j < kJointCount; ++j) {
    const int p = parents[static_cast<size_t>(j)];
    if (p >= 0) model.nodes[static_cast<size_t>(p)].children.push_back(j);
  }

  // ---- node 21: the lion head
  const int lion_node = kJointCount;
  {
    MeshDetail detail;
    detail.segments = options.lod;
    tinygltf::Node n;
    n.name = "lion_head";
    n.mesh = add_rigid_mesh(b, build_lion_head_mesh(detail), "lion_head", "lion_head", true, materials);
    if (const AnimCurve* c = curve_for(kLionHeadTarget, AnimCurve::Path::translation)) {
      n.translation = vec_d(glm::vec3(evaluate_curve(*c, 0.0f)));
    }
    if (const AnimCurve* c = curve_for(kLionHeadTarget, AnimCurve::Path::rotation)) n.rotation = quat_d(evaluate_curve(*c, 0.0f));
    model.nodes.push_back(std::move(n));
  }

  // ---- node 22: the skinned performer
  const int performer_node = kJointCount + 1;
  add_performer(model, b, skeleton, options.lod, materials, report);

  // ---- node 23: the stage: poles and the floor mat under them
  const int stage_node = kJointCount + 2;
  add_stage(model, b, performance, stage_node, materials);

  // ---- the animation
  add_animation(model, b, bake, lion_node, report);

  tinygltf::Scene scene;
  scene.name = performance.name;
  scene.nodes = {joint::pelvis, lion_node, performer_node, stage_node};
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
  report.materials = model.materials.size();
  return std::nullopt;
}

// An output stream into a file being saved (core/io/file_io.h), a megabyte at a time:
// the serialised asset goes to the file instead of a second copy in memory. The first
// write error is kept and stops the rest.
class SaveStreamBuf : public std::streambuf {
 public:
  explicit SaveStreamBuf(AtomicFile& file) : file_(file), buf_(1 << 20) { setp(buf_.data(), buf_.data() + buf_.size()); }
  std::optional<Error> flush_all() {
    sync();
    return error_;
  }
  size_t written() const { return written_ + static_cast<size_t>(pptr() - pbase()); }

 protected:
  int_type overflow(int_type c) override {
    if (sync() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override {
    const size_t n = static_cast<size_t>(pptr() - pbase());
    if (n > 0 && !error_) error_ = file_.write(std::string_view(pbase(), n));
    written_ += n;
    setp(buf_.data(), buf_.data() + buf_.size());
    return error_ ? -1 : 0;
  }

 private:
  AtomicFile& file_;
  std::vector<char> buf_;
  size_t written_ = 0;
  std::optional<Error> error_;
};

}  // namespace

std::optional<Error> build_gltf(const Performance& performance, const GltfExportOptions& options,
                                      std::string& bytes, GltfExportReport* report_out) {
  tinygltf::Model model;
  GltfExportReport report;
  if (auto err = build_gltf_model(performance, options, model, report)) return err;
  tinygltf::TinyGLTF writer;
  std::ostringstream os;
  if (!writer.WriteGltfSceneToStream(&model, os, !options.binary, options.binary)) return "tinygltf could not serialise the asset";
  bytes = std::move(os).str();
  report.bytes = bytes.size();
  if (report_out) *report_out = std::move(report);
  return std::nullopt;
}

std::optional<Error> export_gltf(const Performance& performance, const std::string& path,
                                       const GltfExportOptions& options, GltfExportReport* report_out) {
  // The target is checked (and its temporary made) before the work; the asset is
  // serialised straight into it, so the buffer is held once, not twice.
  AtomicFile file;
  if (auto e = file.open(path)) return e;
  tinygltf::Model model;
  GltfExportReport report;
  if (auto err = build_gltf_model(performance, options, model, report)) return err;
  SaveStreamBuf sb(file);
  std::ostream os(&sb);
  tinygltf::TinyGLTF writer;
  const bool serialised = writer.WriteGltfSceneToStream(&model, os, !options.binary, options.binary);
  if (auto e = sb.flush_all()) return e;
  if (!serialised) return "tinygltf could not serialise the asset";
  report.bytes = sb.written();
  if (auto e = file.commit()) return e;
  if (report_out) *report_out = std::move(report);
  return std::nullopt;
}

}  // namespace meihua
