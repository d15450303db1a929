#include "core/anim/costume.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace meihua {
namespace {

glm::vec3 closest_on_segment(glm::vec3 a, glm::vec3 b, glm::vec3 p) {
  const glm::vec3 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return a + ab * t;
}

void mix_drive(const CostumeDrive& a, const CostumeDrive& b, float w, CostumeDrive& out) {
  out = a;  // then each value moved toward b's
  for (size_t i = 0; i < out.pins.size(); ++i) out.pins[i] = glm::mix(a.pins[i], b.pins[i], w);
  for (size_t i = 0; i < out.colliders.size(); ++i) {
    Capsule& c = out.colliders[i];
    c.a = glm::mix(a.colliders[i].a, b.colliders[i].a, w);
    c.b = glm::mix(a.colliders[i].b, b.colliders[i].b, w);
    c.radius = a.colliders[i].radius + (b.colliders[i].radius - a.colliders[i].radius) * w;
    c.side = w < 0.5f ? a.colliders[i].side : b.colliders[i].side;
  }
}

// A chain near its rest between the pins, so the settling has little to do: points
// between two pins evenly by rest length on the parabola that hangs the cloth's length
// between them (sag sqrt(3 c (L - c) / 8) for chord c and length L, the shallow-cable
// approximation of the catenary), points before the first or after the last hanging
// straight down from it.
void rest_between_pins(const CostumeChainSpec& spec, const std::vector<glm::vec3>& pins, std::vector<glm::vec3>& x) {
  const size_t n = spec.rest_lengths.size() + 1;
  x.assign(n, glm::vec3(0.0f));
  std::vector<float> along(n, 0.0f);
  for (size_t i = 1; i < n; ++i) along[i] = along[i - 1] + spec.rest_lengths[i - 1];
  const auto& pinned = spec.pinned;
  for (size_t p = 0; p < pinned.size(); ++p) x[static_cast<size_t>(pinned[p])] = pins[p];
  for (size_t p = 0; p + 1 < pinned.size(); ++p) {
    const size_t a = static_cast<size_t>(pinned[p]), b = static_cast<size_t>(pinned[p + 1]);
    const float span = along[b] - along[a];
    const float chord = glm::length(x[b] - x[a]);
    // (a surplus within float rounding of the lengths' sum is none)
    const float sag = span > chord * (1.0f + 1e-5f) ? std::sqrt(3.0f * chord * (span - chord) / 8.0f) : 0.0f;
    for (size_t i = a + 1; i < b; ++i) {
      const float u = span > 0.0f ? (along[i] - along[a]) / span : 0.0f;
      x[i] = glm::mix(x[a], x[b], u) - glm::vec3(0.0f, 4.0f * sag * u * (1.0f - u), 0.0f);
    }
  }
  const size_t first = static_cast<size_t>(pinned.front()), last = static_cast<size_t>(pinned.back());
  for (size_t i = first; i-- > 0;) x[i] = x[i + 1] - glm::vec3(0.0f, spec.rest_lengths[i], 0.0f);
  for (size_t i = last + 1; i < n; ++i) x[i] = x[i - 1] - glm::vec3(0.0f, spec.rest_lengths[i - 1], 0.0f);
}

// One XPBD distance constraint between points i and j. `unilateral`: only when closer
// than `rest` (a limit, not a spring).
void solve_distance(std::vector<glm::vec3>& x, const std::vector<float>& w, size_t i, size_t j, float rest,
                    float alpha_tilde, float& lambda, bool unilateral = false) {
  const float wsum = w[i] + w[j];
  if (wsum <= 0.0f) return;
  glm::vec3 d = x[i] - x[j];
  const float len = glm::length(d);
  if (len <= 1e-9f || (unilateral && len >= rest)) return;
  d /= len;
  const float c = len - rest;
  const float dlambda = (-c - alpha_tilde * lambda) / (wsum + alpha_tilde);
  lambda += dlambda;
  x[i] += w[i] * dlambda * d;
  x[j] -= w[j] * dlambda * d;
}

// Pushes a point found inside a capsule out to its surface. The costume lies on the
// dancers' backs: a point inside on the far side of the axis leaves on the capsule's
// `side`, never under the body, so the cloth cannot drape a body one way in one run and
// the other way in another.
void push_out(const Capsule& c, glm::vec3& p) {
  const glm::vec3 q = closest_on_segment(c.a, c.b, p);
  glm::vec3 d = p - q;
  const float len = glm::length(d);
  if (len >= c.radius) return;
  const float across = glm::dot(d, c.side);
  if (across < 0.0f) d -= 2.0f * across * c.side;
  p = q + (len > 1e-9f ? d / len : c.side) * c.radius;
}

}  // namespace

float capsule_depth(const Capsule& c, glm::vec3 p) { return c.radius - glm::length(p - closest_on_segment(c.a, c.b, p)); }

CostumeSimulation::CostumeSimulation(CostumeChainSpec spec, std::function<CostumeDrive(double)> drive_at, double start)
    : spec_(std::move(spec)), drive_at_(std::move(drive_at)), start_(start), n_(spec_.rest_lengths.size() + 1) {
  assert(!spec_.rest_lengths.empty() && !spec_.pinned.empty() &&
         "CostumeSimulation: give the chain at least one link and one pinned point");
  assert(spec_.substep > 0.0 && spec_.drive_step > 0.0 && spec_.settle >= 0.0 && spec_.iterations >= 1 &&
         spec_.keep_every >= 1 && "CostumeSimulation: substep and drive_step > 0, settle >= 0, iterations and keep_every >= 1");
  drive0_ = drive_at_(start_);
  assert(drive0_.pins.size() == spec_.pinned.size() && "CostumeSimulation: the drive must give one position per pinned point");
  rest_between_pins(spec_, drive0_.pins, x_);
  v_.assign(n_, glm::vec3(0.0f));
  // Settling: the cloth hangs under the start pose (the drive held at `start`), so the
  // performance starts with it at rest. Then the clock starts at `start`.
  settling_ = true;
  const long long settle_steps = static_cast<long long>(std::ceil(spec_.settle / spec_.substep));
  for (long long k = 0; k < settle_steps; ++k) step();
  settling_ = false;
  steps_ = 0;
  v_.assign(n_, glm::vec3(0.0f));
  states_.assign(x_.begin(), x_.end());
}

const CostumeDrive& CostumeSimulation::drive_sample(long long m) {
  for (int i = 0; i < 2; ++i) {
    if (cache_index_[i] == m) return cache_[i];
  }
  // Samples are asked for in increasing order: replace the older one.
  const int slot = cache_index_[0] < cache_index_[1] ? 0 : 1;
  cache_[slot] = m == 0 ? drive0_ : drive_at_(start_ + static_cast<double>(m) * spec_.drive_step);
  cache_index_[slot] = m;
  return cache_[slot];
}

double CostumeSimulation::simulated() const { return static_cast<double>(steps_) * spec_.substep; }

void CostumeSimulation::step() {
  const float h = static_cast<float>(spec_.substep);
  // The drive at the end of this substep; while settling, the start pose.
  CostumeDrive drive;
  if (settling_) {
    drive = drive0_;
  } else {
    const double s = static_cast<double>(steps_ + 1) * spec_.substep / spec_.drive_step;
    const long long m = static_cast<long long>(std::floor(s));
    const CostumeDrive& a = drive_sample(m);
    const CostumeDrive& b = drive_sample(m + 1);
    mix_drive(a, b, static_cast<float>(s - static_cast<double>(m)), drive);
  }
  std::vector<float> w(n_, 1.0f);
  for (int p : spec_.pinned) w[static_cast<size_t>(p)] = 0.0f;
  const std::vector<glm::vec3> prev = x_;
  const float decay = std::exp(-spec_.damping * h);
  for (size_t i = 0; i < n_; ++i) {
    if (w[i] == 0.0f) continue;
    v_[i].y -= spec_.gravity * h;
    v_[i] *= decay;
    x_[i] += v_[i] * h;
  }
  for (size_t p = 0; p < spec_.pinned.size(); ++p) x_[static_cast<size_t>(spec_.pinned[p])] = drive.pins[p];
  const float stretch_alpha = spec_.stretch_compliance / (h * h);
  const float bend_alpha = spec_.bend_compliance / (h * h);
  const float cos_fold = std::cos(spec_.max_fold);
  std::vector<float> lambda_stretch(n_ - 1, 0.0f), lambda_bend(n_ > 2 ? n_ - 2 : 0, 0.0f);
  for (int it = 0; it < spec_.iterations; ++it) {
    // The fold limit: the distance between every second point may not fall below what two
    // links make at the sharpest fold allowed (law of cosines); it may grow freely (a
    // bend spring toward straight would buckle a chain whose pins come closer than its
    // length, up or down as chance has it).
    for (size_t i = 0; i + 2 < n_; ++i) {
      const float a = spec_.rest_lengths[i], b = spec_.rest_lengths[i + 1];
      const float limit = std::sqrt(std::max(0.0f, a * a + b * b + 2.0f * a * b * cos_fold));
      solve_distance(x_, w, i, i + 2, limit, bend_alpha, lambda_bend[i], true);
    }
    for (size_t i = 0; i + 1 < n_; ++i) solve_distance(x_, w, i, i + 1, spec_.rest_lengths[i], stretch_alpha, lambda_stretch[i]);
    // Contacts in every pass, so links and contacts settle together.
    for (size_t i = 0; i < n_; ++i) {
      if (w[i] == 0.0f) continue;
      for (const Capsule& c : drive.colliders) push_out(c, x_[i]);
    }
  }
  for (size_t i = 0; i < n_; ++i) v_[i] = w[i] == 0.0f ? glm::vec3(0.0f) : (x_[i] - prev[i]) / h;
  if (!settling_) ++steps_;
}

void CostumeSimulation::at(double t, std::vector<glm::vec3>& points) {
  const double f = std::max(0.0, (t - start_) / (spec_.substep * spec_.keep_every));
  const size_t kept_before = static_cast<size_t>(std::floor(f));
  const size_t need = kept_before + 2;  // the kept states around t
  while (states_.size() / n_ < need) {
    for (int k = 0; k < spec_.keep_every; ++k) step();
    states_.insert(states_.end(), x_.begin(), x_.end());
  }
  const float w = static_cast<float>(f - static_cast<double>(kept_before));
  points.resize(n_);
  const glm::vec3* a = states_.data() + kept_before * n_;
  const glm::vec3* b = a + n_;
  for (size_t i = 0; i < n_; ++i) points[i] = w == 0.0f ? a[i] : glm::mix(a[i], b[i], w);
}

}  // namespace meihua
