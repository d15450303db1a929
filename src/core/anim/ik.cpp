#include "core/anim/ik.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace meihua {
namespace {

using glm::dmat3;
using glm::dquat;
using glm::dvec3;

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kPiD = 3.141592653589793238463;

double swivel_sign(Limb limb) {
  // v = sign * (n x u): positive phi swings the mid joint away from the midline.
  switch (limb) {
    case Limb::left_arm: return 1.0;
    case Limb::right_arm: return -1.0;
    case Limb::left_leg: return -1.0;
    case Limb::right_leg: return 1.0;
  }
  return 1.0;
}

dvec3 any_perpendicular(const dvec3& n) {
  const dvec3 other = std::fabs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  return glm::normalize(glm::cross(n, other));
}

bool finite_limits(const JointLimits& l) {
  const float v[] = {l.swivel_min, l.swivel_max, l.mid_flex_max, l.root_swing_max, l.root_twist_min,
                     l.root_twist_max, l.end_swing_max, l.end_twist_min, l.end_twist_max};
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return l.swivel_min <= l.swivel_max && l.mid_flex_max >= 0.0f && l.root_swing_max >= 0.0f &&
         l.end_swing_max >= 0.0f && l.root_twist_min <= l.root_twist_max && l.end_twist_min <= l.end_twist_max;
}

// Derived constants of one JointLimits: cosines and half-angle tangents, so the
// per-phi checks need no trigonometry.
// (No member initialisers: make_terms() sets every field, and a trivially
// constructible thread_local needs no initialisation guard.)
struct LimitTerms {
  bool valid;  // finite_limits(): remembered with the rest, so a job checks it for free
  double swivel_min, swivel_max;
  bool swivel_full;
  double flex_max, cos_flex_max;
  // Per joint (0 root, 1 end): swing as cos >= c; twist as tan(tau/2) in [tmin, tmax].
  double cos_swing[2];
  bool swing_on[2];
  double tan_min[2], tan_max[2];
  bool tmin_on[2], tmax_on[2];
  double swing_max[2], twist_min[2], twist_max[2];
};

LimitTerms make_terms(const JointLimits& l) {
  LimitTerms t{};
  t.valid = finite_limits(l);
  t.swivel_min = l.swivel_min;
  t.swivel_max = l.swivel_max;
  t.swivel_full = static_cast<double>(l.swivel_max) - l.swivel_min >= kTwoPi - 1e-9;
  t.flex_max = std::clamp(static_cast<double>(l.mid_flex_max), 0.0, kPiD);
  t.cos_flex_max = std::cos(t.flex_max);
  const float swing[2] = {l.root_swing_max, l.end_swing_max};
  const float tmin[2] = {l.root_twist_min, l.end_twist_min};
  const float tmax[2] = {l.root_twist_max, l.end_twist_max};
  for (int j = 0; j < 2; ++j) {
    t.swing_max[j] = swing[j];
    t.twist_min[j] = tmin[j];
    t.twist_max[j] = tmax[j];
    t.swing_on[j] = swing[j] < kPiD;
    t.cos_swing[j] = std::cos(static_cast<double>(swing[j]));
    t.tmin_on[j] = tmin[j] > -kPiD;
    t.tmax_on[j] = tmax[j] < kPiD;
    t.tan_min[j] = t.tmin_on[j] ? std::tan(0.5 * tmin[j]) : 0.0;
    t.tan_max[j] = t.tmax_on[j] ? std::tan(0.5 * tmax[j]) : 0.0;
  }
  return t;
}

// The sampler solves the four limbs, each with its own limits, every frame: remember
// the terms of the last few limits (a one-entry memo missed on every call and paid
// seven cos/tan each time). Looked up by content, so a caller's changed limits are
// never served stale terms.
// (No member initialisers: a trivially constructible thread_local needs no guard.)
struct TermsMemo {
  static constexpr int kSlots = 8;
  unsigned char key[kSlots][sizeof(JointLimits)];
  LimitTerms terms[kSlots];
  int used, next, last;
};
const LimitTerms& terms_for(const JointLimits& l) {
  thread_local TermsMemo memo;
  // Callers cycle through their limbs in order: the slot after the last hit comes first.
  for (int k = 1; k <= memo.used; ++k) {
    const int i = memo.last + k < memo.used ? memo.last + k : memo.last + k - memo.used;  // (last + k) % used
    if (std::memcmp(memo.key[i], &l, sizeof(JointLimits)) == 0) {
      memo.last = i;
      return memo.terms[i];
    }
  }
  const int slot = memo.next;
  memo.next = (memo.next + 1) % TermsMemo::kSlots;
  memo.used = std::max(memo.used, slot + 1);
  std::memcpy(memo.key[slot], &l, sizeof(JointLimits));
  memo.terms[slot] = make_terms(l);
  memo.last = slot;
  return memo.terms[slot];
}

// The quantities the limits bound, for a unit rotation q = (w, v) and its bind axis a:
// S = a.(R a) = cos(swing) = 1 - 2(|v|^2 - (v.a)^2); U = 2w(v.a); D = 2w^2, so the
// swing-twist twist is tau = 2 atan2(U, D). In matrix terms S = a^T R a,
// U = a.axial(R - R^T)/2, D = (1 + tr R)/2: linear in R's entries, hence each of the
// form A cos(phi) + B sin(phi) + C (IKAN), see limited_swivel().
struct JointMeasures {
  double s, u, d;
};
JointMeasures measure(const dquat& q, const dvec3& a) {
  const dvec3 v(q.x, q.y, q.z);
  const double va = glm::dot(v, a);
  return {1.0 - 2.0 * (glm::dot(v, v) - va * va), 2.0 * q.w * va, 2.0 * q.w * q.w};
}

constexpr int kConstraints = 6;  // per joint: swing, twist >= min, twist <= max

void constraint_values(const JointMeasures m[2], const LimitTerms& t, double g[kConstraints]) {
  for (int j = 0; j < 2; ++j) {
    g[3 * j + 0] = t.swing_on[j] ? m[j].s - t.cos_swing[j] : 1.0;
    g[3 * j + 1] = t.tmin_on[j] ? m[j].u - t.tan_min[j] * m[j].d : 1.0;
    g[3 * j + 2] = t.tmax_on[j] ? t.tan_max[j] * m[j].d - m[j].u : 1.0;
  }
}

// Total excess over the bounds, radians. Trigonometry only for what is violated.
double violation(const JointMeasures m[2], const LimitTerms& t) {
  double v = 0.0;
  for (int j = 0; j < 2; ++j) {
    // Float trigonometry: this only ranks swivels by violation, and is 3x cheaper.
    if (t.swing_on[j] && m[j].s < t.cos_swing[j]) {
      v += std::max(0.0, static_cast<double>(std::acos(static_cast<float>(std::max(m[j].s, -1.0)))) - t.swing_max[j]);
    }
    if (!t.tmin_on[j] && !t.tmax_on[j]) continue;
    if (m[j].d < 1e-9) {
      // A half turn: the twist is +-pi and flips sign with rounding, so count the worse.
      v += std::max({0.0, kPiD - t.twist_max[j], t.twist_min[j] + kPiD});
      continue;
    }
    const bool below = t.tmin_on[j] && m[j].u < t.tan_min[j] * m[j].d;
    const bool above = t.tmax_on[j] && m[j].u > t.tan_max[j] * m[j].d;
    if (below || above) {
      const double twist = 2.0 * static_cast<double>(std::atan2(static_cast<float>(m[j].u), static_cast<float>(m[j].d)));
      v += std::max(0.0, below ? t.twist_min[j] - twist : twist - t.twist_max[j]);
    }
  }
  return v;
}

// Everything of one solve that does not depend on the swivel angle, in the parent's frame.
struct Solver {
  dvec3 s, n, u, v;       // root position, unit root->end axis, swivel frame
  dvec3 a1;               // bind upper-bone direction
  dquat bind_frame_inv;   // inverse of the bind frame (a1, hinge, a1 x hinge)
  double a = 0, r = 0;    // swivel circle: centre s + a n, radius r
  double inv_l1 = 0;
  dquat mid_q{1, 0, 0, 0};
  dquat goal_q{1, 0, 0, 0};  // goal rotation in the parent's frame

  // R_root maps the bind frame (a1, h, a1 x h) to (b1, normal, b1 x normal), where b1
  // points at the elbow and normal is that of the plane (s, e, w).
  dquat root_rotation(double c, double sn) const {
    const dvec3 rho = c * u + sn * v;
    const dvec3 b1 = (a * n + r * rho) * inv_l1;
    const dvec3 normal = glm::cross(rho, n);
    const dmat3 frame(b1, normal, glm::cross(b1, normal));
    // Orthonormal to rounding, so the product is a unit quaternion to ~1e-16.
    return glm::quat_cast(frame) * bind_frame_inv;
  }
  dquat end_rotation(const dquat& root_q) const { return glm::conjugate(root_q * mid_q) * goal_q; }

  void measures(const dquat& root_q, JointMeasures m[2]) const {
    m[0] = measure(root_q, a1);
    m[1] = measure(end_rotation(root_q), a1);
  }
  void measures(double phi, JointMeasures m[2]) const { measures(root_rotation(std::cos(phi), std::sin(phi)), m); }
};

bool in_swivel_range(double phi, const LimitTerms& t) {
  // Inside [min, max] as it stands (the usual case, e.g. swivel 0): the wrapped test below
  // would say so too, without the division and floor.
  if (t.swivel_full || (phi >= t.swivel_min && phi <= t.swivel_max)) return true;
  double x = phi - t.swivel_min;
  x -= kTwoPi * std::floor(x / kTwoPi);
  return t.swivel_min + x <= t.swivel_max + 1e-12 || x >= kTwoPi - 1e-12;
}

double clamp_to_swivel_range(double phi, const LimitTerms& t) {
  if (in_swivel_range(phi, t)) return phi;
  const double to_min = std::fabs(wrap_angle(phi - t.swivel_min));
  const double to_max = std::fabs(wrap_angle(phi - t.swivel_max));
  return to_min <= to_max ? t.swivel_min : t.swivel_max;
}

bool feasible(const JointMeasures m[2], const LimitTerms& t) {
  double g[kConstraints];
  constraint_values(m, t, g);
  for (double x : g) {
    if (x < -1e-9) return false;
  }
  // The twist forms are homogeneous in (U, D): at D = 0 (a half turn, twist +-pi) both
  // vanish and would pass, so a bounded twist also needs D > 0.
  for (int j = 0; j < 2; ++j) {
    if ((t.tmin_on[j] || t.tmax_on[j]) && m[j].d < 1e-9) return false;
  }
  return true;
}

// One of the six measures as A cos(phi) + B sin(phi) + C.
struct Harmonic {
  double a, b, c;
  double at(double cs, double sn) const { return a * cs + b * sn + c; }
};

// The swivel nearest `wanted` that keeps every angle inside its limits; false (with the
// least-violation swivel) when there is none. Each constraint g(phi) >= 0 is a harmonic
// inequality whose feasible set is one arc, so the nearest feasible phi is `wanted`
// itself or an end of one arc (or of the swivel range).
bool limited_swivel(const Solver& solver, const LimitTerms& t, double wanted, double* phi_out) {
  JointMeasures m0[2], m1[2], m2[2];
  solver.measures(0.0, m0);
  solver.measures(0.5 * kPiD, m1);
  solver.measures(kPiD, m2);
  Harmonic measure_h[2][3];
  for (int j = 0; j < 2; ++j) {
    const double f0[3] = {m0[j].s, m0[j].u, m0[j].d};
    const double f1[3] = {m1[j].s, m1[j].u, m1[j].d};
    const double f2[3] = {m2[j].s, m2[j].u, m2[j].d};
    for (int k = 0; k < 3; ++k) {
      const double c = 0.5 * (f0[k] + f2[k]);
      measure_h[j][k] = {0.5 * (f0[k] - f2[k]), f1[k] - c, c};
    }
  }
  auto measures_at = [&](double phi, JointMeasures m[2]) {
    const double cs = std::cos(phi), sn = std::sin(phi);
    for (int j = 0; j < 2; ++j) {
      m[j] = {measure_h[j][0].at(cs, sn), measure_h[j][1].at(cs, sn), measure_h[j][2].at(cs, sn)};
    }
  };

  double candidates[2 * kConstraints + 3];
  int count = 0;
  candidates[count++] = wanted;
  if (!t.swivel_full) {
    candidates[count++] = t.swivel_min;
    candidates[count++] = t.swivel_max;
  }
  for (int j = 0; j < 2; ++j) {
    const Harmonic& hs = measure_h[j][0];
    const Harmonic& hu = measure_h[j][1];
    const Harmonic& hd = measure_h[j][2];
    Harmonic g[3];
    int active = 0;
    if (t.swing_on[j]) g[active++] = {hs.a, hs.b, hs.c - t.cos_swing[j]};
    if (t.tmin_on[j]) g[active++] = {hu.a - t.tan_min[j] * hd.a, hu.b - t.tan_min[j] * hd.b, hu.c - t.tan_min[j] * hd.c};
    if (t.tmax_on[j]) g[active++] = {t.tan_max[j] * hd.a - hu.a, t.tan_max[j] * hd.b - hu.b, t.tan_max[j] * hd.c - hu.c};
    for (int k = 0; k < active; ++k) {
      const double amp = std::sqrt(g[k].a * g[k].a + g[k].b * g[k].b);
      if (amp < 1e-15 || std::fabs(g[k].c) >= amp) continue;  // always or never satisfied: no ends
      const double centre = std::atan2(g[k].b, g[k].a);
      const double half = std::acos(-g[k].c / amp);
      candidates[count++] = wrap_angle(centre - half);
      candidates[count++] = wrap_angle(centre + half);
    }
  }
  double best = 0.0, best_distance = kTwoPi;
  bool found = false;
  for (int i = 0; i < count; ++i) {
    const double phi = candidates[i];
    if (!in_swivel_range(phi, t)) continue;
    const double distance = std::fabs(wrap_angle(phi - wanted));
    if (distance >= best_distance) continue;
    JointMeasures m[2];
    measures_at(phi, m);
    if (!feasible(m, t)) continue;
    best = phi;
    best_distance = distance;
    found = true;
  }
  if (found) {
    *phi_out = best;
    return true;
  }

  // Nothing feasible: least total violation (radians), sampled then refined.
  const double lo = t.swivel_full ? -kPiD : t.swivel_min;
  const double span = t.swivel_full ? kTwoPi : t.swivel_max - t.swivel_min;
  constexpr int kSamples = 32;
  auto cost_at = [&](double cs, double sn) {
    JointMeasures m[2];
    for (int j = 0; j < 2; ++j) {
      m[j] = {measure_h[j][0].at(cs, sn), measure_h[j][1].at(cs, sn), measure_h[j][2].at(cs, sn)};
    }
    return violation(m, t);
  };
  auto cost = [&](double phi) { return cost_at(std::cos(phi), std::sin(phi)); };
  // The total violation has its kinks where a constraint turns on, i.e. at the arc ends
  // collected above: try those first, then a uniform grid.
  best = clamp_to_swivel_range(wanted, t);
  double best_cost = cost(best);
  for (int i = 1; i < count; ++i) {
    if (!in_swivel_range(candidates[i], t)) continue;
    const double c = cost(candidates[i]);
    if (c < best_cost - 1e-12) {
      best_cost = c;
      best = candidates[i];
    }
  }
  const double step = span / kSamples;
  // Walk the grid by rotating (cos, sin) instead of calling both every sample.
  const double step_c = std::cos(step), step_s = std::sin(step);
  double cs = std::cos(lo), sn = std::sin(lo);
  for (int i = 0; i <= kSamples; ++i) {
    const double c = cost_at(cs, sn);
    if (c < best_cost - 1e-12) {
      best_cost = c;
      best = lo + step * i;
    }
    const double next_cs = cs * step_c - sn * step_s;
    sn = sn * step_c + cs * step_s;
    cs = next_cs;
  }
  // Golden-section search in the neighbourhood of the best sample.
  double x0 = best - step, x1 = best + step;
  if (!t.swivel_full) {
    x0 = std::max(x0, t.swivel_min);
    x1 = std::min(x1, t.swivel_max);
  }
  constexpr double kGolden = 0.6180339887498949;
  double xa = x1 - kGolden * (x1 - x0), xb = x0 + kGolden * (x1 - x0);
  double ca = cost(xa), cb = cost(xb);
  for (int i = 0; i < 14; ++i) {  // the bracket shrinks to 0.2% of a grid step
    if (ca < cb) {
      x1 = xb;
      xb = xa;
      cb = ca;
      xa = x1 - kGolden * (x1 - x0);
      ca = cost(xa);
    } else {
      x0 = xa;
      xa = xb;
      ca = cb;
      xb = x0 + kGolden * (x1 - x0);
      cb = cost(xb);
    }
  }
  const double refined = ca < cb ? xa : xb;
  if (std::min(ca, cb) < best_cost) best = refined;
  *phi_out = wrap_angle(best);
  return false;
}

// Bit for bit: two integer compares where == on three floats is three compares and six
// branches (and a cache keyed this way never mistakes -0 for +0).
bool same_bits(const glm::vec3& a, const glm::vec3& b) { return std::memcmp(&a, &b, sizeof(glm::vec3)) == 0; }

// The bind geometry of one limb: the timeline solves the same four limbs every frame,
// so it is derived once per thread and kept, keyed by the bind offsets themselves.
// (No member initialisers: a trivially constructible thread_local needs no guard.)
struct LimbGeometry {
  glm::vec3 key_t1, key_t2;  // bind offsets of mid and end
  bool set;
  bool straight;  // both bones non-zero and collinear (validate() requires it)
  dvec3 t1, t2, a1, h;  // bind offsets, upper-bone direction, hinge axis
  dquat bind_frame_inv;  // inverse of the rotation with columns (a1, hinge, a1 x hinge)
  double l1, l2;
};

const LimbGeometry& limb_geometry(const Skeleton& skeleton, Limb limb, const LimbJoints& lj) {
  thread_local LimbGeometry cache[4];
  const glm::vec3& t1 = skeleton.bind_local()[static_cast<size_t>(lj.mid)].translation;
  const glm::vec3& t2 = skeleton.bind_local()[static_cast<size_t>(lj.end)].translation;
  LimbGeometry& g = cache[static_cast<size_t>(limb)];
  if (g.set && same_bits(g.key_t1, t1) && same_bits(g.key_t2, t2)) return g;
  g = LimbGeometry{};
  g.key_t1 = t1;
  g.key_t2 = t2;
  g.set = true;
  g.t1 = dvec3(t1);
  g.t2 = dvec3(t2);
  g.l1 = glm::length(g.t1);
  g.l2 = glm::length(g.t2);
  if (!(g.l1 > 0.0) || !(g.l2 > 0.0) || !std::isfinite(g.l1) || !std::isfinite(g.l2)) return g;
  g.straight = glm::length(glm::cross(g.t1, g.t2)) <= 1e-4 * g.l1 * g.l2 && glm::dot(g.t1, g.t2) > 0.0;
  g.a1 = g.t1 / g.l1;
  const dvec3 hinge0 = dvec3(limb_hinge_axis(limb));
  dvec3 h = hinge0 - g.a1 * glm::dot(g.a1, hinge0);
  if (glm::dot(h, h) < 1e-12) {
    g.straight = false;  // a bone along its own hinge cannot bend
    return g;
  }
  h = glm::normalize(h);
  g.h = h;
  g.bind_frame_inv = glm::conjugate(glm::normalize(glm::quat_cast(dmat3(g.a1, h, glm::cross(g.a1, h)))));
  return g;
}

// True when no value is an infinity or NaN (exponent bits all set). Bit tests, not a
// sum of x * 0: the float adds form one serial chain the compiler may not reorder, which
// cost ~30 dependent adds per solve.
bool all_finite(const float* values, int count) {
  uint32_t bad = 0;
  for (int i = 0; i < count; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &values[i], sizeof bits);
    bad |= (bits & 0x7f800000u) == 0x7f800000u;
  }
  return bad == 0;
}

// What a solve needs of its parent's rotation, the upper 3x3 of parent_model: whether it
// is finite and rigid (orthonormal columns within 1e-3, right-handed), and its unit
// quaternion normalize(quat_cast()). The sampler's four limbs hang from the pelvis and the
// two clavicles, which all keep the pelvis's rotation, so the last one is remembered:
// keyed by its float bits, a hit is exactly what the tests and the conversion would give.
struct ParentRotation {
  bool rigid;
  dquat q;
};
// (No member initialisers: a trivially constructible thread_local needs no guard.)
struct ParentRotationMemo {
  float key[3][3];
  bool set;
  ParentRotation value;
};

ParentRotation derive_parent_rotation(const glm::mat3& rot) {
  ParentRotation r;
  r.rigid = all_finite(&rot[0][0], 9);
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const float want = i == j ? 1.0f : 0.0f;
      r.rigid &= !(std::fabs(glm::dot(rot[i], rot[j]) - want) > 1e-3f);
    }
  }
  r.rigid &= !(glm::dot(glm::cross(rot[0], rot[1]), rot[2]) < 0.0f);
  r.q = glm::normalize(glm::quat_cast(dmat3(rot)));
  return r;
}

ParentRotation parent_rotation(const glm::mat4& model) {
  thread_local ParentRotationMemo memo;
  const glm::mat3 rot(model);
  if (!memo.set || std::memcmp(memo.key, &rot[0][0], sizeof memo.key) != 0) {
    static_assert(sizeof(glm::mat3) == sizeof(memo.key));
    std::memcpy(memo.key, &rot[0][0], sizeof memo.key);
    memo.set = true;
    memo.value = derive_parent_rotation(rot);
  }
  return memo.value;
}

}  // namespace

glm::vec3 limb_hinge_axis(Limb limb) {
  switch (limb) {
    case Limb::left_arm: return {0.0f, 0.0f, 1.0f};
    case Limb::right_arm: return {0.0f, 0.0f, -1.0f};
    case Limb::left_leg:
    case Limb::right_leg: return {1.0f, 0.0f, 0.0f};
  }
  return {1.0f, 0.0f, 0.0f};
}

glm::vec3 default_pole(Limb limb, const glm::vec3& axis) {
  if (is_leg(limb)) return glm::cross(axis, glm::vec3(1.0f, 0.0f, 0.0f)) + glm::vec3(0.0f, 0.0f, 0.1f);
  const float out = limb_side(limb) == Side::left ? 1.0f : -1.0f;
  return {0.3f * out, -1.0f, -0.5f};
}

JointLimits limits_for(Limb limb) {
  JointLimits l;
  if (is_leg(limb)) {
    l.swivel_min = -deg_to_rad(60.0f);
    l.swivel_max = deg_to_rad(60.0f);
    l.mid_flex_max = deg_to_rad(150.0f);   // the knee bends one way only, up to 150 degrees
    l.root_swing_max = deg_to_rad(125.0f);  // high steps and tucked jumps
    l.root_twist_min = -deg_to_rad(45.0f);
    l.root_twist_max = deg_to_rad(45.0f);
    l.end_swing_max = deg_to_rad(55.0f);    // dorsi/plantar flexion and inversion
    l.end_twist_min = -deg_to_rad(35.0f);
    l.end_twist_max = deg_to_rad(35.0f);
  } else {
    l.swivel_min = -deg_to_rad(90.0f);     // elbow swung in toward the body
    l.swivel_max = deg_to_rad(120.0f);     // elbow raised out ("chicken wing")
    l.mid_flex_max = deg_to_rad(150.0f);
    l.root_swing_max = deg_to_rad(170.0f);
    l.root_twist_min = -deg_to_rad(80.0f);
    l.root_twist_max = deg_to_rad(130.0f);  // hanging arm with the elbow back is ~+100
    l.end_swing_max = deg_to_rad(80.0f);
    l.end_twist_min = -deg_to_rad(80.0f);
    l.end_twist_max = deg_to_rad(80.0f);
  }
  if (limb_side(limb) == Side::right) {
    const float root_min = l.root_twist_min, end_min = l.end_twist_min;
    l.root_twist_min = -l.root_twist_max;
    l.root_twist_max = -root_min;
    l.end_twist_min = -l.end_twist_max;
    l.end_twist_max = -end_min;
  }
  return l;
}

namespace {

// limits_for() of each limb, built once.
const JointLimits& default_limits(Limb limb) {
  static const std::array<JointLimits, 4> limits = {limits_for(Limb::left_arm), limits_for(Limb::right_arm),
                                                    limits_for(Limb::left_leg), limits_for(Limb::right_leg)};
  return limits[static_cast<size_t>(limb)];
}

// The terms of limits_for(limb), derived once.
const LimitTerms& default_terms(Limb limb) {
  static const std::array<LimitTerms, 4> terms = {
      make_terms(default_limits(Limb::left_arm)), make_terms(default_limits(Limb::right_arm)),
      make_terms(default_limits(Limb::left_leg)), make_terms(default_limits(Limb::right_leg))};
  return terms[static_cast<size_t>(limb)];
}

// What validate() and run() share: the limb's bind geometry and the limit terms to solve
// with (both looked up once per solve).
struct CheckedJob {
  const LimbGeometry* geometry = nullptr;  // nullptr when the job is not valid
  const LimitTerms* terms = nullptr;       // nullptr without apply_limits
  dquat parent_q{1, 0, 0, 0};              // the parent's rotation
};

CheckedJob check(const LimbIkJob& job) {
  if (job.skeleton == nullptr || job.pose.size() < static_cast<size_t>(kJointCount)) return {};
  if (static_cast<unsigned>(job.limb) > static_cast<unsigned>(Limb::right_leg)) return {};
  const LimbJoints lj = limb_joints(job.limb);
  const glm::vec3& root_t = job.pose[static_cast<size_t>(lj.root)].translation;
  const glm::vec3 pole = job.pole.value_or(glm::vec3(0.0f));
  const glm::mat4& pm = job.parent_model;
  // The float inputs besides the parent's rotation side by side, so the finite test runs
  // four at a time: the goal, the swivel, the root joint's offset, the pole (0 without
  // one), the parent's translation.
  const float inputs[20] = {job.goal_position.x, job.goal_position.y, job.goal_position.z, job.goal_rotation.x,
                            job.goal_rotation.y, job.goal_rotation.z, job.goal_rotation.w, job.swivel,
                            root_t.x,            root_t.y,            root_t.z,            pole.x,
                            pole.y,              pole.z,              pm[3][0],            pm[3][1],
                            pm[3][2],            0.0f,                0.0f,                0.0f};
  // The tests joined by & rather than one early return each (fewer branches on data).
  const ParentRotation parent = parent_rotation(pm);
  bool ok = parent.rigid & all_finite(inputs, 20);
  ok &= (pm[0][3] == 0.0f) & (pm[1][3] == 0.0f) & (pm[2][3] == 0.0f) & (pm[3][3] == 1.0f);
  ok &= glm::dot(job.goal_rotation, job.goal_rotation) > 1e-6f;
  ok &= !job.pole | (glm::dot(pole, pole) > 1e-12f);
  if (!ok) return {};
  // Limits the caller gives are checked even without apply_limits (validate() says so).
  const LimitTerms* terms = job.limits ? &terms_for(*job.limits) : nullptr;
  if (terms && !terms->valid) return {};
  const LimbGeometry& geo = limb_geometry(*job.skeleton, job.limb, lj);
  if (!geo.straight) return {};
  // Bones never stretch: the pose keeps the bind offsets (as a rule, exactly).
  const glm::vec3& mid_t = job.pose[static_cast<size_t>(lj.mid)].translation;
  const glm::vec3& end_t = job.pose[static_cast<size_t>(lj.end)].translation;
  if (!same_bits(mid_t, geo.key_t1) || !same_bits(end_t, geo.key_t2)) {
    const double tol = 1e-5 * (geo.l1 + geo.l2);
    const dvec3 mid_off = dvec3(mid_t) - geo.t1;
    const dvec3 end_off = dvec3(end_t) - geo.t2;
    // Written so NaN fails too.
    if (!(glm::dot(mid_off, mid_off) <= tol * tol) || !(glm::dot(end_off, end_off) <= tol * tol)) return {};
  }
  if (!job.apply_limits) return {&geo, nullptr, parent.q};
  return {&geo, terms ? terms : &default_terms(job.limb), parent.q};
}

}  // namespace

bool LimbIkJob::validate() const { return check(*this).geometry != nullptr; }

bool LimbIkJob::run() const {
  const CheckedJob checked = check(*this);
  const LimbGeometry* geo = checked.geometry;
  if (geo == nullptr) return false;
  const LimbJoints lj = limb_joints(limb);
  const double l1 = geo->l1, l2 = geo->l2;

  Solver sv;
  sv.inv_l1 = 1.0 / l1;
  sv.s = dvec3(pose[static_cast<size_t>(lj.root)].translation);
  sv.a1 = geo->a1;
  sv.bind_frame_inv = geo->bind_frame_inv;

  // Goal into the parent's frame (v * M is M^T v: the inverse rotation).
  const dmat3 parent_m = dmat3(glm::mat3(parent_model));
  const dquat& parent_q = checked.parent_q;
  const dvec3 parent_t = dvec3(parent_model[3]);
  const dvec3 w = (dvec3(goal_position) - parent_t) * parent_m;
  sv.goal_q = glm::conjugate(parent_q) * glm::normalize(dquat(goal_rotation));

  const LimitTerms* terms = checked.terms;

  // 1. Reach: clamp the distance into the shell the elbow/knee can make.
  const double dmax = l1 + l2, dmin0 = std::fabs(l1 - l2);
  double dmin = dmin0;
  if (terms && terms->flex_max < kPiD) {
    dmin = std::sqrt(std::max(dmin0 * dmin0, l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * terms->cos_flex_max));
  }
  const dvec3 to_goal = w - sv.s;
  const double d = glm::length(to_goal);
  // Goal at the root: no axis to aim along, so keep the bind direction.
  sv.n = d > 1e-9 * dmax ? to_goal * (1.0 / d) : sv.a1;
  const double dc = std::clamp(d, dmin, dmax);
  const double shortfall = d > dmax ? d - dmax : (d < dmin ? dmin - d : 0.0);

  // 2. Flexion gamma from straight: 1 -/+ cos(gamma) in factored form, exact near straight.
  const double inv_4l1l2 = 1.0 / (4.0 * l1 * l2);
  const double sin2 = std::max(0.0, (dmax - dc) * (dmax + dc) * inv_4l1l2);  // sin^2(gamma/2)
  const double cos2 = std::max(0.0, (dc - dmin0) * (dc + dmin0) * inv_4l1l2);  // cos^2(gamma/2)
  // sin2 + cos2 = (dmax^2 - dmin0^2) / (4 L1 L2) = 1, so this is a unit quaternion.
  const double sh = std::sqrt(sin2), ch = std::sqrt(cos2);
  const dvec3& h = geo->h;
  sv.mid_q = dquat(ch, sh * h.x, sh * h.y, sh * h.z);

  // 3. Swivel circle and its frame.
  if (dc > 1e-12) {
    sv.a = (dc * dc + l1 * l1 - l2 * l2) / (2.0 * dc);
    sv.r = l1 * l2 * (2.0 * sh * ch) / dc;  // triangle area: r dc = L1 L2 sin(gamma)
  } else {
    sv.a = 0.0;  // L1 == L2 folded flat: the elbow may be anywhere around
    sv.r = l1;
  }
  const dvec3 p = pole ? dvec3(*pole) * parent_m : dvec3(default_pole(limb, glm::vec3(sv.n)));
  dvec3 u = p - sv.n * glm::dot(sv.n, p);
  if (glm::dot(u, u) < 1e-6 * glm::dot(p, p)) {
    // Pole along the axis: fall back to the no-twist direction, then to anything.
    u = glm::cross(sv.n, h);
    if (glm::dot(u, u) < 1e-6) u = any_perpendicular(sv.n);
  }
  sv.u = glm::normalize(u);
  sv.v = swivel_sign(limb) * glm::cross(sv.n, sv.u);

  // 4. Root rotation from the elbow at the requested swivel (clamped into its range).
  double phi = wrap_angle(static_cast<double>(swivel));
  if (terms) phi = clamp_to_swivel_range(phi, *terms);
  dquat root_q = phi == 0.0 ? sv.root_rotation(1.0, 0.0) : sv.root_rotation(std::cos(phi), std::sin(phi));

  // 5. The end rotation takes what is left of the goal orientation.
  dquat end_q = sv.end_rotation(root_q);

  // 6. Limits: keep that swivel if every angle fits, else the nearest one that does.
  bool limited = false;
  if (terms) {
    const JointMeasures m[2] = {measure(root_q, sv.a1), measure(end_q, sv.a1)};  // as Solver::measures
    if (!feasible(m, *terms)) {
      limited = !limited_swivel(sv, *terms, wrap_angle(static_cast<double>(swivel)), &phi);
      root_q = sv.root_rotation(std::cos(phi), std::sin(phi));
      end_q = sv.end_rotation(root_q);
    }
  }

  pose[static_cast<size_t>(lj.root)].rotation = glm::quat(root_q);
  pose[static_cast<size_t>(lj.mid)].rotation = glm::quat(sv.mid_q);
  pose[static_cast<size_t>(lj.end)].rotation = glm::quat(end_q);

  if (result) {
    // FK of the solution, from the triangle it was built on: R_root T_root puts the
    // elbow at s + a n + r rho, and R_mid T_mid then closes the triangle at s + dc n.
    const dvec3 effector = parent_m * (sv.s + dc * sv.n) + parent_t;
    result->effector = glm::vec3(effector);
    result->shortfall = static_cast<float>(shortfall);
    const dvec3 miss = effector - dvec3(goal_position);
    result->reached = glm::dot(miss, miss) <= 1e-10;
    result->limited = limited;
    result->swivel = static_cast<float>(phi);
  }
  return true;
}

}  // namespace meihua
