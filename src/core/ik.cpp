#include "core/ik.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meihua {
namespace {

using glm::dmat3;
using glm::dquat;
using glm::dvec3;

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kPiD = 3.141592653589793238463;

// Angle wrapped into (-pi, pi].
double wrap_angle(double a) {
  if (a > -kPiD && a <= kPiD) return a;
  a = std::remainder(a, kTwoPi);
  return a <= -kPiD ? a + kTwoPi : a;
}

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

// Derived constants of one JointLimits: cosines and half-angle tangents, so the
// per-phi checks need no trigonometry.
struct LimitTerms {
  double swivel_min = -kPiD, swivel_max = kPiD;
  bool swivel_full = true;
  double flex_max = kPiD;
  // Per joint (0 root, 1 end): swing as cos >= c; twist as tan(tau/2) in [tmin, tmax].
  double cos_swing[2] = {-1, -1};
  bool swing_on[2] = {false, false};
  double tan_min[2] = {0, 0}, tan_max[2] = {0, 0};
  bool tmin_on[2] = {false, false}, tmax_on[2] = {false, false};
  double swing_max[2] = {kPiD, kPiD}, twist_min[2] = {-kPiD, -kPiD}, twist_max[2] = {kPiD, kPiD};
};

LimitTerms make_terms(const JointLimits& l) {
  LimitTerms t;
  t.swivel_min = l.swivel_min;
  t.swivel_max = l.swivel_max;
  t.swivel_full = static_cast<double>(l.swivel_max) - l.swivel_min >= kTwoPi - 1e-9;
  t.flex_max = std::clamp(static_cast<double>(l.mid_flex_max), 0.0, kPiD);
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

// The sampler calls this for the same few limits every frame: remember the last ones.
const LimitTerms& terms_for(const JointLimits& l) {
  thread_local JointLimits key;
  thread_local LimitTerms terms;
  thread_local bool set = false;
  if (!set || std::memcmp(&key, &l, sizeof(JointLimits)) != 0) {
    key = l;
    terms = make_terms(l);
    set = true;
  }
  return terms;
}

// The quantities the limits bound, for a rotation matrix R and its bind axis a:
// S = a.(R a) = cos(swing); U = a.axial(R) = 2w(v.a); D = (1 + tr R)/2 = 2w^2, so the
// swing-twist twist is tau = 2 atan2(U, D). Each is linear in R's entries, hence of the
// form A cos(phi) + B sin(phi) + C (IKAN): see Solver::limited_swivel().
struct JointMeasures {
  double s, u, d;
};
JointMeasures measure(const dmat3& r, const dvec3& a) {
  const dvec3 axial(r[1][2] - r[2][1], r[2][0] - r[0][2], r[0][1] - r[1][0]);  // glm is column-major
  return {glm::dot(a, r * a), 0.5 * glm::dot(a, axial), 0.5 * (1.0 + r[0][0] + r[1][1] + r[2][2])};
}

constexpr int kConstraints = 6;  // per joint: swing, twist >= min, twist <= max

void constraint_values(const JointMeasures m[2], const LimitTerms& t, double g[kConstraints]) {
  for (int j = 0; j < 2; ++j) {
    g[3 * j + 0] = t.swing_on[j] ? m[j].s - t.cos_swing[j] : 1.0;
    g[3 * j + 1] = t.tmin_on[j] ? m[j].u - t.tan_min[j] * m[j].d : 1.0;
    g[3 * j + 2] = t.tmax_on[j] ? t.tan_max[j] * m[j].d - m[j].u : 1.0;
  }
}

double violation(const JointMeasures m[2], const LimitTerms& t) {
  double v = 0.0;
  for (int j = 0; j < 2; ++j) {
    const double swing = std::acos(std::clamp(m[j].s, -1.0, 1.0));
    v += std::max(0.0, swing - t.swing_max[j]);
    if (m[j].d < 1e-9) {
      // A half turn: the twist is +-pi and flips sign with rounding, so count the worse.
      v += std::max({0.0, kPiD - t.twist_max[j], t.twist_min[j] + kPiD});
      continue;
    }
    const double twist = 2.0 * std::atan2(m[j].u, m[j].d);
    v += std::max({0.0, t.twist_min[j] - twist, twist - t.twist_max[j]});
  }
  return v;
}

// Everything of one solve that does not depend on the swivel angle, in the parent's frame.
struct Solver {
  dvec3 s, n, u, v;       // root position, unit root->end axis, swivel frame
  dvec3 a1, h, a1xh;      // bind upper-bone direction, hinge axis, their cross (bind frame)
  double a = 0, r = 0;    // swivel circle: centre s + a n, radius r
  double l1 = 0;
  dmat3 mid_m{1.0};       // R_mid
  dquat mid_q{1, 0, 0, 0};
  dmat3 goal_m{1.0};      // goal rotation in the parent's frame
  dquat goal_q{1, 0, 0, 0};

  dmat3 root_matrix(double c, double sn) const {
    const dvec3 rho = c * u + sn * v;
    const dvec3 b1 = (a * n + r * rho) / l1;
    const dvec3 normal = glm::cross(rho, n);  // normal of the plane (s, e, w)
    const dvec3 b3 = glm::cross(b1, normal);
    // R maps (a1, h, a1 x h) to (b1, normal, b1 x normal).
    return glm::outerProduct(b1, a1) + glm::outerProduct(normal, h) + glm::outerProduct(b3, a1xh);
  }

  void measures(double phi, JointMeasures m[2]) const {
    const dmat3 root = root_matrix(std::cos(phi), std::sin(phi));
    m[0] = measure(root, a1);
    m[1] = measure(glm::transpose(root * mid_m) * goal_m, a1);
  }
};

bool in_swivel_range(double phi, const LimitTerms& t) {
  if (t.swivel_full) return true;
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
      const double amp = std::hypot(g[k].a, g[k].b);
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
  constexpr int kSamples = 64;
  auto cost = [&](double phi) {
    JointMeasures m[2];
    measures_at(phi, m);
    return violation(m, t);
  };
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
  for (int i = 0; i <= kSamples; ++i) {
    const double phi = lo + step * i;
    const double c = cost(phi);
    if (c < best_cost - 1e-12) {
      best_cost = c;
      best = phi;
    }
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
  for (int i = 0; i < 24; ++i) {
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

bool finite_limits(const JointLimits& l) {
  const float v[] = {l.swivel_min, l.swivel_max, l.mid_flex_max, l.root_swing_max, l.root_twist_min,
                     l.root_twist_max, l.end_swing_max, l.end_twist_min, l.end_twist_max};
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return l.swivel_min <= l.swivel_max && l.mid_flex_max >= 0.0f && l.root_swing_max >= 0.0f &&
         l.end_swing_max >= 0.0f && l.root_twist_min <= l.root_twist_max && l.end_twist_min <= l.end_twist_max;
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
  return glm::normalize(glm::vec3(0.3f * out, -1.0f, -0.5f));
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

bool LimbIkJob::validate() const {
  if (skeleton == nullptr || pose.size() < static_cast<size_t>(kJointCount)) return false;
  if (static_cast<unsigned>(limb) > static_cast<unsigned>(Limb::right_leg)) return false;
  for (int c = 0; c < 4; ++c) {
    if (!is_finite(glm::vec3(parent_model[c])) || !std::isfinite(parent_model[c][3])) return false;
  }
  // A rigid parent: orthonormal rotation columns.
  const glm::mat3 rot(parent_model);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const float want = i == j ? 1.0f : 0.0f;
      if (std::fabs(glm::dot(rot[i], rot[j]) - want) > 1e-3f) return false;
    }
  }
  if (glm::determinant(rot) < 0.0f) return false;
  if (!is_finite(goal_position) || !is_finite(goal_rotation) || !std::isfinite(swivel)) return false;
  const float qn = glm::dot(goal_rotation, goal_rotation);
  if (!(qn > 1e-6f)) return false;
  if (pole && (!is_finite(*pole) || !(glm::dot(*pole, *pole) > 1e-12f))) return false;
  if (limits && !finite_limits(*limits)) return false;
  const LimbJoints lj = limb_joints(limb);
  const glm::vec3 t1 = skeleton->bind_local()[static_cast<size_t>(lj.mid)].translation;
  const glm::vec3 t2 = skeleton->bind_local()[static_cast<size_t>(lj.end)].translation;
  const float l1 = glm::length(t1), l2 = glm::length(t2);
  if (!(l1 > 0.0f) || !(l2 > 0.0f)) return false;
  if (glm::length(glm::cross(t1, t2)) > 1e-4f * l1 * l2 || glm::dot(t1, t2) <= 0.0f) return false;
  for (int j : {lj.root, lj.mid, lj.end}) {
    if (!is_finite(pose[static_cast<size_t>(j)].translation)) return false;
  }
  const float tol = 1e-5f * (l1 + l2);
  if (glm::length(pose[static_cast<size_t>(lj.mid)].translation - t1) > tol) return false;
  if (glm::length(pose[static_cast<size_t>(lj.end)].translation - t2) > tol) return false;
  return true;
}

bool LimbIkJob::run() const {
  if (!validate()) return false;
  const LimbJoints lj = limb_joints(limb);
  const dvec3 t1 = dvec3(skeleton->bind_local()[static_cast<size_t>(lj.mid)].translation);
  const dvec3 t2 = dvec3(skeleton->bind_local()[static_cast<size_t>(lj.end)].translation);
  const double l1 = glm::length(t1), l2 = glm::length(t2);

  Solver sv;
  sv.l1 = l1;
  sv.s = dvec3(pose[static_cast<size_t>(lj.root)].translation);
  sv.a1 = t1 / l1;
  const dvec3 hinge0 = dvec3(limb_hinge_axis(limb));
  sv.h = glm::normalize(hinge0 - sv.a1 * glm::dot(sv.a1, hinge0));
  sv.a1xh = glm::cross(sv.a1, sv.h);

  // Goal into the parent's frame.
  const dquat parent_q = glm::normalize(glm::quat_cast(dmat3(glm::mat3(parent_model))));
  const dquat parent_inv = glm::conjugate(parent_q);
  const dvec3 parent_t = dvec3(parent_model[3]);
  const dvec3 w = parent_inv * (dvec3(goal_position) - parent_t);
  sv.goal_q = parent_inv * glm::normalize(dquat(goal_rotation));
  sv.goal_m = glm::mat3_cast(sv.goal_q);

  const JointLimits chosen = limits ? *limits : limits_for(limb);
  const LimitTerms* terms = apply_limits ? &terms_for(chosen) : nullptr;

  // 1. Reach: clamp the distance into the shell the elbow/knee can make.
  const double dmax = l1 + l2, dmin0 = std::fabs(l1 - l2);
  double dmin = dmin0;
  if (terms && terms->flex_max < kPiD) {
    dmin = std::sqrt(std::max(dmin0 * dmin0, l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * std::cos(terms->flex_max)));
  }
  const dvec3 to_goal = w - sv.s;
  const double d = glm::length(to_goal);
  // Goal at the root: no axis to aim along, so keep the bind direction.
  sv.n = d > 1e-9 * dmax ? to_goal / d : sv.a1;
  const double dc = std::clamp(d, dmin, dmax);
  const double shortfall = d > dmax ? d - dmax : (d < dmin ? dmin - d : 0.0);

  // 2. Flexion gamma from straight: 1 -/+ cos(gamma) in factored form, exact near straight.
  const double two_l1l2 = 2.0 * l1 * l2;
  const double sin2 = std::max(0.0, (dmax - dc) * (dmax + dc) / (2.0 * two_l1l2));  // sin^2(gamma/2)
  const double cos2 = std::max(0.0, (dc - dmin0) * (dc + dmin0) / (2.0 * two_l1l2));  // cos^2(gamma/2)
  const double norm = std::sqrt(sin2 + cos2);
  const double sh = std::sqrt(sin2) / norm, ch = std::sqrt(cos2) / norm;
  sv.mid_q = dquat(ch, sh * sv.h.x, sh * sv.h.y, sh * sv.h.z);
  sv.mid_m = glm::mat3_cast(sv.mid_q);

  // 3. Swivel circle and frame.
  if (dc > 1e-12) {
    sv.a = (dc * dc + l1 * l1 - l2 * l2) / (2.0 * dc);
    sv.r = l1 * l2 * (2.0 * sh * ch) / dc;  // triangle area: r dc = L1 L2 sin(gamma)
  } else {
    sv.a = 0.0;  // L1 == L2 folded flat: the elbow may be anywhere around
    sv.r = l1;
  }
  dvec3 p = pole ? parent_inv * dvec3(*pole) : dvec3(default_pole(limb, glm::vec3(sv.n)));
  dvec3 u = p - sv.n * glm::dot(sv.n, p);
  if (glm::dot(u, u) < 1e-6 * glm::dot(p, p)) {
    // Pole along the axis: fall back to the no-twist direction, then to anything.
    u = glm::cross(sv.n, sv.h);
    if (glm::dot(u, u) < 1e-6) u = any_perpendicular(sv.n);
  }
  sv.u = glm::normalize(u);
  sv.v = swivel_sign(limb) * glm::cross(sv.n, sv.u);

  // 6. Limits pick the swivel.
  double phi = wrap_angle(static_cast<double>(swivel));
  bool limited = false;
  if (terms) {
    phi = clamp_to_swivel_range(phi, *terms);
    JointMeasures m[2];
    sv.measures(phi, m);
    if (!feasible(m, *terms)) limited = !limited_swivel(sv, *terms, wrap_angle(static_cast<double>(swivel)), &phi);
  }

  // 4-5. Root rotation from the elbow, end rotation from the goal.
  const double cs = phi == 0.0 ? 1.0 : std::cos(phi), sn = phi == 0.0 ? 0.0 : std::sin(phi);
  const dmat3 root_m = sv.root_matrix(cs, sn);
  const dquat root_q = glm::normalize(glm::quat_cast(root_m));
  const dquat end_q = glm::normalize(glm::conjugate(root_q * sv.mid_q) * sv.goal_q);

  pose[static_cast<size_t>(lj.root)].rotation = glm::normalize(glm::quat(root_q));
  pose[static_cast<size_t>(lj.mid)].rotation = glm::normalize(glm::quat(sv.mid_q));
  pose[static_cast<size_t>(lj.end)].rotation = glm::normalize(glm::quat(end_q));

  if (result) {
    const dvec3 elbow = sv.s + root_m * t1;
    const dvec3 wrist = elbow + root_m * (sv.mid_m * t2);
    const dvec3 effector = parent_q * wrist + parent_t;
    result->effector = glm::vec3(effector);
    result->shortfall = static_cast<float>(shortfall);
    result->reached = glm::length(effector - dvec3(goal_position)) <= 1e-5;
    result->limited = limited;
    result->swivel = static_cast<float>(phi);
  }
  return true;
}

}  // namespace meihua
