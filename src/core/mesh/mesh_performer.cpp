// The skinned performer mesh (mesh.h): each body part a closed tube along its bones,
// weighted to the joints it spans.
#include "mesh_common.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

namespace meihua {
namespace {

using namespace mesh_detail;

// A cross-section along a part's axis: centre offset from the axis (model space) and
// the two radii along the part's u and v directions.
struct Station {
  float s;
  float ru, rv;
  glm::vec3 offset{0.0f};
};

// A joint of a part's chain: it drives the part from axis coordinate `s` on, blending
// with the previous joint over [s - blend, s + blend].
struct ChainJoint {
  int joint;
  float s;
  float blend;
};

enum class PartKind { torso, arm, thumb, leg, foot };

struct PartSpec {
  PartKind kind = PartKind::torso;
  Side side = Side::left;
  glm::vec3 origin{0.0f};           // model-space point at axis coordinate 0
  glm::vec3 axis{0.0f, 1.0f, 0.0f};
  glm::vec3 u{1.0f, 0.0f, 0.0f};    // v = axis x u
  std::vector<Station> stations;    // ascending s; the first and last are capped
  float cap0 = 0.0f, cap1 = 0.0f;   // cap lengths past the first / last station
  float exponent = 2.0f;            // superellipse exponent of the cross-section
  std::vector<ChainJoint> chain;    // ascending s; chain[0].s is ignored
};

// Monotone cubic (PCHIP) interpolation of one station channel: smooth and never
// overshoots, so radii never go negative or bulge between stations.
template <typename Get>
float pchip(const std::vector<Station>& st, float s, Get get) {
  const size_t n = st.size();
  if (s <= st.front().s) return get(st.front());
  if (s >= st.back().s) return get(st.back());
  size_t k = 0;
  while (k + 2 < n && s > st[k + 1].s) ++k;
  auto secant = [&](size_t i) { return (get(st[i + 1]) - get(st[i])) / (st[i + 1].s - st[i].s); };
  auto slope = [&](size_t i) {
    if (i == 0) return secant(0);
    if (i == n - 1) return secant(n - 2);
    const float d0 = secant(i - 1), d1 = secant(i);
    if (d0 * d1 <= 0.0f) return 0.0f;
    const float h0 = st[i].s - st[i - 1].s, h1 = st[i + 1].s - st[i].s;
    const float w1 = 2.0f * h1 + h0, w2 = h1 + 2.0f * h0;
    return (w1 + w2) / (w1 / d0 + w2 / d1);
  };
  const float h = st[k + 1].s - st[k].s;
  const float t = (s - st[k].s) / h;
  const float t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * get(st[k]) + (t3 - 2 * t2 + t) * h * slope(k) +
         (-2 * t3 + 3 * t2) * get(st[k + 1]) + (t3 - t2) * h * slope(k + 1);
}

struct Ring {
  float s;       // axis coordinate of the ring
  float s_prof;  // where the profile and the weights are sampled (clamped for caps)
  float scale;   // radius scale (1 on the body, cos(theta) in the caps)
};

int clamp_rings_per_metre(const MeshDetail& d) {
  return std::clamp(d.rings_per_metre > 0 ? d.rings_per_metre : 3 * clamp_segments(d), 8, 4096);
}
int cap_ring_count(int segments) { return std::max(2, segments / 4); }

std::vector<Ring> part_rings(const PartSpec& p, const MeshDetail& detail) {
  const int seg = clamp_segments(detail);
  const int k_cap = cap_ring_count(seg);
  const float s0 = p.stations.front().s, s1 = p.stations.back().s;
  const int body = std::max(2, static_cast<int>(std::ceil((s1 - s0) * static_cast<float>(clamp_rings_per_metre(detail)))) + 1);
  std::vector<Ring> rings;
  rings.reserve(static_cast<size_t>(body + 2 * (k_cap - 1)));
  for (int k = k_cap - 1; k >= 1; --k) {
    const float th = static_cast<float>(k) / static_cast<float>(k_cap) * (0.5f * kPi);
    rings.push_back({s0 - p.cap0 * std::sin(th), s0, std::cos(th)});
  }
  for (int i = 0; i < body; ++i) {
    const float s = s0 + (s1 - s0) * static_cast<float>(i) / static_cast<float>(body - 1);
    rings.push_back({s, s, 1.0f});
  }
  for (int k = 1; k < k_cap; ++k) {
    const float th = static_cast<float>(k) / static_cast<float>(k_cap) * (0.5f * kPi);
    rings.push_back({s1 + p.cap1 * std::sin(th), s1, std::cos(th)});
  }
  return rings;
}

// Up to 4 (joint, weight) pairs.
struct Influences {
  std::array<int, 8> joint{};
  std::array<float, 8> weight{};
  int count = 0;
  void add(int j, float w) {
    if (!(w > 1e-6f)) return;
    for (int i = 0; i < count; ++i) {
      if (joint[static_cast<size_t>(i)] == j) {
        weight[static_cast<size_t>(i)] += w;
        return;
      }
    }
    if (count < 8) {
      joint[static_cast<size_t>(count)] = j;
      weight[static_cast<size_t>(count)] = w;
      ++count;
    }
  }
};

// Chain weights at axis coordinate s: t_k = smoothstep over joint k's blend region, and
// w_k = t_k - t_{k+1} (a partition of unity that is smooth wherever the t_k are).
void chain_weights(const std::vector<ChainJoint>& chain, float s, float scale, Influences& out) {
  const size_t n = chain.size();
  float t_prev = 1.0f;
  for (size_t k = 0; k < n; ++k) {
    const float t_next = k + 1 < n ? smoothstep(chain[k + 1].s - chain[k + 1].blend, chain[k + 1].s + chain[k + 1].blend, s) : 0.0f;
    out.add(chain[k].joint, scale * (t_prev - t_next));
    t_prev = t_next;
  }
}

void finish_weights(Influences& in, glm::u8vec4& joints, glm::vec4& weights) {
  std::array<std::pair<float, int>, 8> sorted{};
  for (int i = 0; i < in.count; ++i) sorted[static_cast<size_t>(i)] = {in.weight[static_cast<size_t>(i)], in.joint[static_cast<size_t>(i)]};
  // Insertion sort, descending (at most 8 entries).
  for (int i = 1; i < in.count; ++i) {
    for (int k = i; k > 0 && sorted[static_cast<size_t>(k)].first > sorted[static_cast<size_t>(k - 1)].first; --k) {
      std::swap(sorted[static_cast<size_t>(k)], sorted[static_cast<size_t>(k - 1)]);
    }
  }
  const int n = std::min(in.count, 4);
  float sum = 0.0f;
  for (int i = 0; i < n; ++i) sum += sorted[static_cast<size_t>(i)].first;
  joints = glm::u8vec4(0);
  weights = glm::vec4(0.0f);
  for (int i = 0; i < n; ++i) {
    joints[i] = static_cast<uint8_t>(sorted[static_cast<size_t>(i)].second);
    weights[i] = sorted[static_cast<size_t>(i)].first / sum;
  }
  // Put the rounding residue on the largest weight so the sum is 1 to the last bit
  // (and keep the order should two top weights have been equal to the last bit).
  weights[0] = 1.0f - (weights[1] + weights[2] + weights[3]);
  if (weights[0] < weights[1]) {
    std::swap(weights[0], weights[1]);
    std::swap(joints[0], joints[1]);
  }
}

// Position on the body in height units (q = p / h), for colours and extra weights.
Color part_color(const PartSpec& p, const glm::vec3& q, float cos_phi, float sin_phi, const Skeleton& sk) {
  const float h = sk.proportions().height;
  switch (p.kind) {
    case PartKind::torso: {
      const float pelvis = sk.bind_position(joint::pelvis).y / h;
      const float spine = sk.bind_position(joint::spine).y / h;
      const float neck = sk.bind_position(joint::neck).y / h;
      const float head = sk.bind_position(joint::head).y / h;
      const float sash_lo = pelvis + 0.35f * (spine - pelvis), sash_hi = spine - 0.005f;
      if (q.y < sash_lo) return Palette::gold;
      if (q.y < sash_hi) return Palette::red;
      if (q.y < neck - 0.004f) return Palette::top;
      if (q.y < neck + 0.004f) return Palette::red;  // collar
      // Hairline: high over the forehead, down to the ears at the sides, lower at the back.
      const float front = std::clamp((q.z - sk.bind_position(joint::head).z / h) / 0.06f, -1.0f, 1.0f);
      const float hairline = head + 0.06f + 0.025f * std::max(front, 0.0f) + 0.04f * std::min(front, 0.0f);
      return mix_color(Palette::skin, Palette::hair, smoothstep(hairline - 0.006f, hairline + 0.006f, q.y));
    }
    case PartKind::arm: {
      const float wrist = std::abs(sk.bind_position(joint::left_wrist).x) / h;
      const float ax = std::abs(q.x);
      if (ax < wrist - 0.035f) return Palette::top;
      if (ax < wrist - 0.005f) return Palette::red;
      return Palette::skin;
    }
    case PartKind::leg: {
      if (q.y > 0.075f) return Palette::gold;
      if (q.y > 0.055f) return Palette::red;
      return Palette::shoe;
    }
    case PartKind::thumb:
      return Palette::skin;
    case PartKind::foot:
      (void)cos_phi;
      return sin_phi < -0.55f ? Palette::sole : Palette::shoe;
  }
  return Palette::skin;
}

void extra_weights(const PartSpec& p, const glm::vec3& q, const Skeleton& sk, Influences& out, float& rest) {
  rest = 1.0f;
  if (p.kind != PartKind::torso) return;
  const float h = sk.proportions().height;
  const float chest = sk.bind_position(joint::chest).y / h;
  const float neck = sk.bind_position(joint::neck).y / h;
  const float hip = sk.bind_position(joint::left_hip).y / h;
  const float hip_x = sk.bind_position(joint::left_hip).x / h;
  const bool left = q.x > 0.0f;
  // Shoulder tops follow the clavicle a little, so raised arms pull the trapezius.
  const float clav = 0.6f * smoothstep(0.055f, 0.10f, std::abs(q.x)) *
                     smoothstep(chest + 0.3f * (neck - chest), chest + 0.65f * (neck - chest), q.y);
  if (clav > 0.0f) {
    out.add(left ? joint::left_clavicle : joint::right_clavicle, clav);
    rest -= clav;
    return;
  }
  // Buttocks and groin follow the thighs a little.
  const float thigh = 0.5f * smoothstep(hip + 0.025f, hip - 0.025f, q.y) * smoothstep(0.1f * hip_x, 0.9f * hip_x, std::abs(q.x));
  if (thigh > 0.0f) {
    out.add(left ? joint::left_hip : joint::right_hip, thigh);
    rest -= thigh;
  }
}

std::vector<PartSpec> performer_parts(const Skeleton& sk) {
  const float h = sk.proportions().height;
  auto pos = [&](int j) { return sk.bind_position(j); };
  std::vector<PartSpec> parts;

  {  // Torso, neck and head in one part along +Y (s = y).
    PartSpec t;
    t.kind = PartKind::torso;
    t.axis = {0, 1, 0};
    t.u = {1, 0, 0};
    const float hip = pos(joint::left_hip).y, pelvis = pos(joint::pelvis).y, spine = pos(joint::spine).y;
    const float chest = pos(joint::chest).y, neck = pos(joint::neck).y, head = pos(joint::head).y;
    auto st = [&](float y, float rx, float rz, float z) { return Station{y, rx * h, rz * h, glm::vec3(0, 0, z * h)}; };
    t.stations = {
        st(hip - 0.025f * h, 0.082f, 0.066f, -0.006f),
        st(hip + 0.012f * h, 0.104f, 0.080f, -0.008f),
        st(pelvis, 0.106f, 0.081f, -0.008f),
        st(pelvis + 0.6f * (spine - pelvis), 0.094f, 0.071f, -0.006f),
        st(spine, 0.088f, 0.066f, -0.004f),
        st(spine + 0.5f * (chest - spine), 0.097f, 0.071f, 0.000f),
        st(chest, 0.108f, 0.076f, 0.003f),
        st(chest + 0.55f * (neck - chest), 0.113f, 0.072f, 0.000f),
        st(neck - 0.02f * h, 0.094f, 0.060f, -0.002f),
        st(neck, 0.048f, 0.045f, 0.000f),
        st(neck + 0.3f * (head - neck), 0.034f, 0.036f, 0.004f),
        st(head - 0.005f * h, 0.036f, 0.040f, 0.007f),
        st(head + 0.015f * h, 0.050f, 0.060f, 0.014f),
        st(head + 0.055f * h, 0.058f, 0.068f, 0.014f),
    };
    t.cap0 = 0.022f * h;
    t.cap1 = std::max(0.02f * h, h - (head + 0.055f * h));  // the crown touches the height
    t.chain = {{joint::pelvis, 0.0f, 0.0f},
               {joint::spine, spine, 0.04f * h},
               {joint::chest, chest, 0.04f * h},
               {joint::neck, neck, 0.015f * h},
               {joint::head, head, 0.015f * h}};
    parts.push_back(std::move(t));
  }

  for (Side side : {Side::left, Side::right}) {
    const float sx = side == Side::left ? 1.0f : -1.0f;
    const bool l = side == Side::left;
    const int clav = l ? joint::left_clavicle : joint::right_clavicle;
    const int sh = l ? joint::left_shoulder : joint::right_shoulder;
    const int el = l ? joint::left_elbow : joint::right_elbow;
    const int wr = l ? joint::left_wrist : joint::right_wrist;
    {  // Arm along +-X, s = |x|: upper arm, forearm and a flat hand (palm down).
      PartSpec a;
      a.kind = PartKind::arm;
      a.side = side;
      a.origin = {0.0f, pos(sh).y, pos(sh).z};
      a.axis = {sx, 0, 0};
      a.u = {0, 1, 0};
      const float s_sh = std::abs(pos(sh).x), s_el = std::abs(pos(el).x), s_wr = std::abs(pos(wr).x);
      auto at = [](float s_a, float s_b, float f) { return s_a + f * (s_b - s_a); };
      auto st = [&](float s, float ry, float rz) { return Station{s, ry * h, rz * h, glm::vec3(0.0f)}; };
      a.stations = {
          st(s_sh - 0.05f * h, 0.030f, 0.030f),
          st(s_sh, 0.037f, 0.034f),
          st(at(s_sh, s_el, 0.3f), 0.032f, 0.030f),
          st(at(s_sh, s_el, 0.85f), 0.026f, 0.026f),
          st(s_el, 0.025f, 0.025f),
          st(at(s_el, s_wr, 0.25f), 0.028f, 0.028f),
          st(at(s_el, s_wr, 0.8f), 0.021f, 0.024f),
          st(s_wr, 0.016f, 0.021f),
          st(s_wr + 0.025f * h, 0.013f, 0.029f),
          st(s_wr + 0.065f * h, 0.011f, 0.028f),
          st(s_wr + 0.095f * h, 0.008f, 0.022f),
      };
      a.cap0 = 0.02f * h;
      a.cap1 = 0.015f * h;
      a.chain = {{clav, 0.0f, 0.0f}, {sh, s_sh, 0.045f * h}, {el, s_el, 0.04f * h}, {wr, s_wr, 0.02f * h}};
      parts.push_back(std::move(a));
    }
    {  // Thumb: from the heel of the palm, forward and along the hand.
      PartSpec t;
      t.kind = PartKind::thumb;
      t.side = side;
      t.origin = pos(wr) + glm::vec3(sx * 0.022f * h, -0.004f * h, 0.016f * h);
      t.axis = glm::normalize(glm::vec3(sx * 0.55f, -0.1f, 0.83f));
      t.u = glm::normalize(glm::cross(glm::vec3(0, 1, 0), t.axis));
      auto st = [&](float s, float ru, float rv) { return Station{s * h, ru * h, rv * h, glm::vec3(0.0f)}; };
      t.stations = {st(0.0f, 0.011f, 0.010f), st(0.03f, 0.009f, 0.008f), st(0.05f, 0.008f, 0.007f)};
      t.cap0 = 0.01f * h;
      t.cap1 = 0.008f * h;
      t.chain = {{wr, 0.0f, 0.0f}};
      parts.push_back(std::move(t));
    }
    const int hip = l ? joint::left_hip : joint::right_hip;
    const int knee = l ? joint::left_knee : joint::right_knee;
    const int ankle = l ? joint::left_ankle : joint::right_ankle;
    const int toe = l ? joint::left_toe : joint::right_toe;
    {  // Leg along -Y, s = -y: thigh and shin (loose trousers).
      PartSpec g;
      g.kind = PartKind::leg;
      g.side = side;
      g.origin = {pos(hip).x, 0.0f, pos(hip).z};
      g.axis = {0, -1, 0};
      g.u = {1, 0, 0};
      const float y_hip = pos(hip).y, y_knee = pos(knee).y, y_ankle = pos(ankle).y;
      auto at = [](float a, float b, float f) { return -(a + f * (b - a)); };
      auto st = [&](float s, float rx, float rz) { return Station{s, rx * h, rz * h, glm::vec3(0.0f)}; };
      g.stations = {
          st(-(y_hip + 0.035f * h), 0.036f, 0.044f),
          st(-y_hip, 0.048f, 0.056f),
          st(at(y_hip, y_knee, 0.3f), 0.051f, 0.055f),
          st(at(y_hip, y_knee, 0.75f), 0.043f, 0.046f),
          st(-y_knee, 0.038f, 0.040f),
          st(at(y_knee, y_ankle, 0.2f), 0.039f, 0.042f),
          st(at(y_knee, y_ankle, 0.6f), 0.032f, 0.035f),
          st(at(y_knee, y_ankle, 0.88f), 0.025f, 0.027f),
          st(-y_ankle, 0.024f, 0.026f),
      };
      g.cap0 = 0.02f * h;
      g.cap1 = 0.015f * h;
      g.chain = {{joint::pelvis, 0.0f, 0.0f}, {hip, -y_hip, 0.055f * h}, {knee, -y_knee, 0.05f * h}, {ankle, -y_ankle, 0.02f * h}};
      parts.push_back(std::move(g));
    }
    {  // Foot along +Z from the heel to the toe tip, s = z - ankle z; a flat-bottomed shoe.
      PartSpec f;
      f.kind = PartKind::foot;
      f.side = side;
      f.origin = {pos(ankle).x, 0.0f, pos(ankle).z};
      f.axis = {0, 0, 1};
      f.u = {1, 0, 0};
      f.exponent = 2.6f;
      const float s_toe = pos(toe).z - pos(ankle).z;
      auto st = [&](float s, float rx, float ry, float cy) { return Station{s, rx * h, ry * h, glm::vec3(0, cy * h, 0)}; };
      f.stations = {
          st(-0.035f * h, 0.024f, 0.030f, 0.033f),
          st(0.0f, 0.030f, 0.034f, 0.036f),
          st(0.5f * s_toe, 0.033f, 0.028f, 0.030f),
          st(s_toe, 0.034f, 0.018f, 0.019f),
          st(s_toe + 0.03f * h, 0.030f, 0.014f, 0.015f),
      };
      f.cap0 = 0.012f * h;
      f.cap1 = 0.02f * h;
      f.chain = {{ankle, 0.0f, 0.0f}, {toe, s_toe, 0.02f * h}};
      parts.push_back(std::move(f));
    }
  }
  return parts;
}

float superellipse(float c, float e) { return std::copysign(std::pow(std::abs(c), 2.0f / e), c); }

}  // namespace

MeshSize performer_mesh_size(const Skeleton& skeleton, const MeshDetail& detail) {
  const size_t seg = static_cast<size_t>(clamp_segments(detail));
  MeshSize size;
  const float h = skeleton.proportions().height;
  if (!(h > 0.0f) || !std::isfinite(h)) return size;
  for (const PartSpec& p : performer_parts(skeleton)) {
    const size_t rings = part_rings(p, detail).size();
    size.vertices += rings * seg + 2;
    size.triangles += 2 * seg * rings;
  }
  return size;
}

MeshDetail performer_detail_for_vertices(const Skeleton& skeleton, size_t vertices) {
  MeshDetail d;
  for (int s = 6; s <= 512; ++s) {
    d.segments = s;
    if (performer_mesh_size(skeleton, d).vertices >= vertices) return d;
  }
  return d;
}

SkinnedMesh build_performer_mesh(const Skeleton& skeleton, const MeshDetail& detail) {
  const int seg = clamp_segments(detail);
  const float h = skeleton.proportions().height;
  SkinnedMesh m;
  if (!(h > 0.0f) || !std::isfinite(h)) return m;
  const MeshSize size = performer_mesh_size(skeleton, detail);
  m.positions.reserve(size.vertices);
  m.joints.reserve(size.vertices);
  m.weights.reserve(size.vertices);
  m.colors.reserve(size.vertices);
  m.indices.reserve(size.triangles * 3);

  std::vector<float> cos_phi(static_cast<size_t>(seg)), sin_phi(static_cast<size_t>(seg));
  for (int j = 0; j < seg; ++j) {
    const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(seg);
    cos_phi[static_cast<size_t>(j)] = std::cos(phi);
    sin_phi[static_cast<size_t>(j)] = std::sin(phi);
  }

  for (const PartSpec& p : performer_parts(skeleton)) {
    const std::vector<Ring> rings = part_rings(p, detail);
    const glm::vec3 v = glm::cross(p.axis, p.u);
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    auto profile = [&](float s, float& ru, float& rv, glm::vec3& off) {
      ru = pchip(p.stations, s, [](const Station& x) { return x.ru; });
      rv = pchip(p.stations, s, [](const Station& x) { return x.rv; });
      off = {pchip(p.stations, s, [](const Station& x) { return x.offset.x; }),
             pchip(p.stations, s, [](const Station& x) { return x.offset.y; }),
             pchip(p.stations, s, [](const Station& x) { return x.offset.z; })};
    };
    auto add_vertex = [&](const glm::vec3& pos, float s_prof, float c, float sn) {
      const glm::vec3 q = pos / h;
      Influences inf;
      float rest = 1.0f;
      extra_weights(p, q, skeleton, inf, rest);
      chain_weights(p.chain, s_prof, rest, inf);
      glm::u8vec4 jv;
      glm::vec4 wv;
      finish_weights(inf, jv, wv);
      m.positions.push_back(pos);
      m.joints.push_back(jv);
      m.weights.push_back(wv);
      m.colors.push_back(part_color(p, q, c, sn, skeleton));
    };
    auto pole = [&](float s, float s_prof, float dir) {
      float ru, rv;
      glm::vec3 off;
      profile(s_prof, ru, rv, off);
      add_vertex(p.origin + p.axis * s + off, s_prof, 0.0f, dir);
    };
    pole(rings.front().s_prof - p.cap0, rings.front().s_prof, 0.0f);
    for (const Ring& r : rings) {
      float ru, rv;
      glm::vec3 off;
      profile(r.s_prof, ru, rv, off);
      const glm::vec3 centre = p.origin + p.axis * r.s + off;
      for (int j = 0; j < seg; ++j) {
        const float c = cos_phi[static_cast<size_t>(j)], sn = sin_phi[static_cast<size_t>(j)];
        const float cu = p.exponent == 2.0f ? c : superellipse(c, p.exponent);
        const float cv = p.exponent == 2.0f ? sn : superellipse(sn, p.exponent);
        const glm::vec3 pos = centre + r.scale * (p.u * (ru * cu) + v * (rv * cv));
        add_vertex(pos, r.s_prof, c, sn);
      }
    }
    pole(rings.back().s_prof + p.cap1, rings.back().s_prof, 0.0f);
    const size_t first_index = m.indices.size();
    append_tube_indices(m.indices, base, static_cast<int>(rings.size()), seg);
    accumulate_normals(m.positions, m.indices, first_index, m.normals);
  }
  normalize_all(m.normals);
  return m;
}

}  // namespace meihua
