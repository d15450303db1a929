#include "export/export_anim.h"

#include "core/anim/sampler.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace meihua {
namespace {

constexpr int kCurveCount = 1 + kJointCount + 2;
constexpr int kPelvisTranslation = 0;
constexpr int kLionTranslation = 1 + kJointCount;
constexpr int kLionRotation = 2 + kJointCount;
int rotation_curve(int joint_index) { return 1 + joint_index; }

// Cuts closer than this merge (float key times must stay strictly increasing).
constexpr double kMinCutGap = 1e-3;
// A hold key's step becomes a ramp this long before the next key.
constexpr double kStepRamp = 1e-3;
// The lion head reaches about this far from its origin (for the rotation tolerance).
constexpr double kLionReach = 0.4;

using Values = std::array<glm::vec4, kCurveCount>;
using Positions = std::array<glm::vec3, kJointCount + 1>;

glm::vec4 quat_vec(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }
glm::quat vec_quat(const glm::vec4& v) { return glm::quat(v.w, v.x, v.y, v.z); }

bool is_rotation(int curve) { return curve != kPelvisTranslation && curve != kLionTranslation; }

// The pose at performance time t as curve values (rotations not yet sign-aligned) and
// world positions.
class PoseSource {
 public:
  PoseSource(const Performance& p, const Skeleton& s) : job_{&p, &s, 0.0, true, &pose_} {}
  void sample(double t, Values& v, Positions* world) {
    job_.time = t;
    job_.run();
    v[kPelvisTranslation] = glm::vec4(pose_.local[joint::pelvis].translation, 0.0f);
    for (int j = 0; j < kJointCount; ++j) v[static_cast<size_t>(rotation_curve(j))] = quat_vec(pose_.local[static_cast<size_t>(j)].rotation);
    v[kLionTranslation] = glm::vec4(pose_.lion_head.translation, 0.0f);
    v[kLionRotation] = quat_vec(pose_.lion_head.rotation);
    if (world) {
      for (int j = 0; j < kJointCount; ++j) (*world)[static_cast<size_t>(j)] = glm::vec3(pose_.model[static_cast<size_t>(j)][3]);
      (*world)[kJointCount] = pose_.lion_head.translation;
    }
    ++evaluations;
  }
  size_t evaluations = 0;

 private:
  PoseSample pose_;
  SamplePoseJob job_;
};

// Flips rotation values into the hemisphere of `ref` (q and -q are one rotation).
void align(Values& v, const Values& ref) {
  for (int c = 0; c < kCurveCount; ++c) {
    if (is_rotation(c) && glm::dot(v[static_cast<size_t>(c)], ref[static_cast<size_t>(c)]) < 0.0f) {
      v[static_cast<size_t>(c)] = -v[static_cast<size_t>(c)];
    }
  }
}

glm::vec4 hermite(const glm::vec4& p0, const glm::vec4& m0, const glm::vec4& p1, const glm::vec4& m1, float td, float s) {
  const float s2 = s * s, s3 = s2 * s;
  return (2.0f * s3 - 3.0f * s2 + 1.0f) * p0 + td * (s3 - 2.0f * s2 + s) * m0 + (-2.0f * s3 + 3.0f * s2) * p1 +
         td * (s3 - s2) * m1;
}

// Distance between two values of a curve: metres for translations, radians for rotations.
double value_error(int curve, const glm::vec4& a, const glm::vec4& b) {
  if (!is_rotation(curve)) return glm::length(glm::vec3(a) - glm::vec3(b));
  const glm::quat qa = glm::normalize(vec_quat(a)), qb = glm::normalize(vec_quat(b));
  const glm::quat rel = glm::conjugate(qa) * qb;
  const double s = std::min(1.0, static_cast<double>(glm::length(glm::vec3(rel.x, rel.y, rel.z))));
  return 2.0 * std::asin(s);
}

// The farthest any joint below `joint_index` (itself included) lies from it, bind pose.
double reach_below(const Skeleton& sk, int joint_index) {
  double r = 0.0;
  const glm::vec3 o = sk.bind_position(joint_index);
  for (int d = 0; d < kJointCount; ++d) {
    int a = d;
    while (a >= 0 && a != joint_index) a = sk.parents()[static_cast<size_t>(a)];
    if (a == joint_index) r = std::max(r, static_cast<double>(glm::length(sk.bind_position(d) - o)));
  }
  return r;
}

}  // namespace

std::string_view key_interpolation_name(KeyInterpolation k) {
  switch (k) {
    case KeyInterpolation::automatic: return "auto";
    case KeyInterpolation::linear: return "linear";
    case KeyInterpolation::cubicspline: return "cubicspline";
  }
  return "auto";
}

std::optional<KeyInterpolation> parse_key_interpolation(std::string_view name) {
  for (KeyInterpolation k : {KeyInterpolation::automatic, KeyInterpolation::linear, KeyInterpolation::cubicspline}) {
    if (key_interpolation_name(k) == name) return k;
  }
  return std::nullopt;
}

glm::vec4 evaluate_curve(const AnimCurve& c, float t) {
  const size_t n = c.times.size();
  if (n == 0) return glm::vec4(0.0f);
  const size_t stride = c.cubic ? 3 : 1;
  const size_t value_at = c.cubic ? 1 : 0;
  if (t <= c.times.front()) return c.values[value_at];
  if (t >= c.times.back()) return c.values[(n - 1) * stride + value_at];
  const size_t i = static_cast<size_t>(std::upper_bound(c.times.begin(), c.times.end(), t) - c.times.begin()) - 1;
  const float td = c.times[i + 1] - c.times[i];
  const float s = (t - c.times[i]) / td;
  const bool rotation = c.path == AnimCurve::Path::rotation;
  if (c.cubic) {
    const glm::vec4 v = hermite(c.values[3 * i + 1], c.values[3 * i + 2], c.values[3 * (i + 1) + 1], c.values[3 * (i + 1)], td, s);
    return rotation ? glm::normalize(v) : v;
  }
  if (rotation) return quat_vec(glm::slerp(vec_quat(c.values[i]), vec_quat(c.values[i + 1]), s));
  return glm::mix(c.values[i], c.values[i + 1], s);
}

std::string frame_range_seconds(const Performance& performance, double fps, int64_t first, int64_t last, double& start,
                                double& end) {
  const double duration = performance.timeline.duration();
  const int64_t last_available = static_cast<int64_t>(std::floor(std::min(duration * fps, 1e15) + 1e-9));
  if (first < 0 || (last >= 0 && last < first)) {
    return "--frames " + std::to_string(first) + ":" + std::to_string(last) + " is not a range A:B with 0 <= A <= B";
  }
  if (first > last_available || last > last_available) {
    char fps_text[32];
    std::snprintf(fps_text, sizeof(fps_text), "%g", fps);
    return "--frames " + std::to_string(first) + ":" + std::to_string(last) +
           " is past the end: the performance has frames 0.." + std::to_string(last_available) + " at " + fps_text + " fps";
  }
  start = static_cast<double>(first) / fps;
  end = last < 0 ? duration : static_cast<double>(last) / fps;
  return "";
}

namespace {

// The times every curve has a key at: the range's ends and every key time inside it
// (plus the start of the ramp before each hold step, whose (ramp, step) span goes to
// `steps`), at least kMinCutGap apart.
std::vector<double> bake_cuts(const Performance& performance, double start, double end, std::vector<TimeSpan>& steps) {
  std::vector<double> cuts{start, end};
  for (const Track& track : performance.timeline.tracks) {
    for (size_t k = 0; k < track.keys.size(); ++k) {
      const double t = track.keys[k].time;
      if (t > start && t < end) cuts.push_back(t);
      if (k + 1 < track.keys.size() && track.keys[k].interp == Interp::hold) {
        const double next = track.keys[k + 1].time;
        const double ramp = next - kStepRamp;
        if (ramp > t + kMinCutGap && next > start && ramp < end) {
          if (ramp > start) cuts.push_back(ramp);
          steps.push_back({ramp - start, next - start});
        }
      }
    }
  }
  std::sort(cuts.begin(), cuts.end());
  {
    std::vector<double> kept{start};
    for (double t : cuts) {
      if (t - kept.back() >= kMinCutGap - 1e-9 && end - t >= kMinCutGap - 1e-9) kept.push_back(t);
    }
    if (end > start) kept.push_back(end);
    cuts = std::move(kept);
  }
  return cuts;
}

// A time the curves are sampled at: a cut or a frame.
struct BakePoint {
  double t = 0.0;           // performance seconds
  bool cut = false;
  double prev_cut = 0.0, next_cut = 0.0;  // the cuts around it (itself when a cut)
  double prev_cut_before = 0.0, next_cut_after = 0.0;  // a cut's neighbouring cuts
  Values value{}, left{}, right{};        // value and slopes (per second) either side
  Positions world{};
  Values mid{};             // halfway to the next point
  Positions mid_world{};
  bool fresh = false;       // its slopes need (re)computing
};

// The cuts and every frame of the range not within `frame_gap` of one, in time order,
// each with the cuts around it.
std::vector<BakePoint> bake_points(const std::vector<double>& cuts, double start, double end, double fps, int frames,
                                   double frame_gap) {
  std::vector<BakePoint> pts;
  std::vector<std::pair<double, bool>> all;
  for (double t : cuts) all.push_back({t, true});
  for (int f = 0; f < frames; ++f) {
    const double tf = start + f / fps;
    const auto it = std::lower_bound(cuts.begin(), cuts.end(), tf);
    const bool near_next = it != cuts.end() && *it - tf < frame_gap;
    const bool near_prev = it != cuts.begin() && tf - *(it - 1) < frame_gap;
    if (!near_next && !near_prev && tf < end) all.push_back({tf, false});
  }
  std::sort(all.begin(), all.end());
  for (const auto& [t, cut] : all) {
    BakePoint p;
    p.t = t;
    p.cut = cut;
    pts.push_back(p);
  }
  double last = start;
  for (BakePoint& p : pts) {
    if (p.cut) last = p.t;
    p.prev_cut = last;
  }
  double next = end;
  for (size_t i = pts.size(); i-- > 0;) {
    if (pts[i].cut) next = pts[i].t;
    pts[i].next_cut = next;
  }
  return pts;
}

// The error of the curves in `out` against the sampler (the joints' and the lion head's
// world positions) at every point and midway between points, outside the step ramps.
void measure_bake_error(const Skeleton& skeleton, const std::vector<TimeSpan>& steps, const std::vector<BakePoint>& pts,
                        const std::vector<double>& times, const std::vector<float>& ftimes, double start,
                        AnimationBake& out) {
  const size_t n = pts.size();
  const auto bind = skeleton.bind_local();
  const auto parents = skeleton.parents();
  auto measure = [&](float t, const Positions& truth) {
    for (const TimeSpan& s : steps) {
      if (t > s.start && t < s.end) return;
    }
    std::array<glm::mat4, kJointCount> model;
    for (int j = 0; j < kJointCount; ++j) {
      Transform local = bind[static_cast<size_t>(j)];
      if (j == joint::pelvis) local.translation = glm::vec3(evaluate_curve(out.curves[kPelvisTranslation], t));
      local.rotation = glm::normalize(vec_quat(evaluate_curve(out.curves[static_cast<size_t>(rotation_curve(j))], t)));
      const int p = parents[static_cast<size_t>(j)];
      model[static_cast<size_t>(j)] = p < 0 ? local.matrix() : model[static_cast<size_t>(p)] * local.matrix();
    }
    for (int j = 0; j <= kJointCount; ++j) {
      const glm::vec3 p = j < kJointCount ? glm::vec3(model[static_cast<size_t>(j)][3])
                                          : glm::vec3(evaluate_curve(out.curves[kLionTranslation], t));
      const double e = glm::length(p - truth[static_cast<size_t>(j)]);
      if (e > out.max_error) {
        out.max_error = e;
        out.max_error_time = t;
        out.max_error_target = j;
      }
    }
    ++out.check_points;
  };
  for (size_t i = 0; i < n; ++i) {
    measure(ftimes[i], pts[i].world);
    if (i + 1 < n) measure(static_cast<float>(0.5 * (times[i] + times[i + 1]) - start), pts[i].mid_world);
  }
}

// Samples the performance for the bake: values, world positions and slopes.
class BakeSampler {
 public:
  BakeSampler(const Performance& performance, const Skeleton& skeleton) : source_(performance, skeleton) {}
  void sample(double t, Values& v, Positions* world) { source_.sample(t, v, world); }

  // Slopes of a point whose value is set: one-sided at a cut (the slope may jump there),
  // central elsewhere. The stencil reaches neither past the cuts around the point nor
  // past `near` (after refinement: the smaller gap to its neighbours), so a bend between
  // two points does not blur the slopes beside it.
  void slopes(BakePoint& p, double near) {
    if (p.cut) {
      const double gap_left = p.t - p.prev_cut_before, gap_right = p.next_cut_after - p.t;
      if (gap_right > 0.0) one_sided(p.t, std::min({0.01, gap_right / 3.5, near / 3.5}), p.value, p.right);
      if (gap_left > 0.0) {
        // From the left limit: at a key that steps (after a hold) the value at t is the
        // right-hand one.
        Values limit;
        source_.sample(p.t - 1e-7, limit, nullptr);
        align(limit, p.value);
        one_sided(p.t - 1e-7, -std::min({0.01, gap_left / 3.5, near / 3.5}), limit, p.left);
      }
      if (gap_right <= 0.0) p.right = p.left;
      if (gap_left <= 0.0) p.left = p.right;
      if (gap_left <= 0.0 && gap_right <= 0.0) p.left = p.right = Values{};
    } else {
      const double room = std::min(p.t - p.prev_cut, p.next_cut - p.t);
      central(p.t, std::min({0.005, room / 2.5, near / 2.5}), p.value, p.left);
      p.right = p.left;
    }
  }

  // The value and world positions halfway from `a` to `b`, into `a`.
  void sample_mid(BakePoint& a, const BakePoint& b) {
    source_.sample(0.5 * (a.t + b.t), a.mid, &a.mid_world);
    align(a.mid, a.value);
  }

 private:
  // Slope at t from four samples on one side (third order: exact for cubics), h > 0
  // going right, < 0 going left; or the fourth-order central difference (h > 0).
  void one_sided(double t, double h, const Values& ref, Values& d) {
    tmp_[0] = ref;
    for (int k = 1; k < 4; ++k) {
      source_.sample(t + k * h, tmp_[k], nullptr);
      align(tmp_[k], ref);
    }
    for (size_t c = 0; c < static_cast<size_t>(kCurveCount); ++c) {
      d[c] = (-11.0f * tmp_[0][c] + 18.0f * tmp_[1][c] - 9.0f * tmp_[2][c] + 2.0f * tmp_[3][c]) / static_cast<float>(6.0 * h);
    }
  }
  void central(double t, double h, const Values& ref, Values& d) {
    const double offs[4] = {-2 * h, -h, h, 2 * h};
    for (int k = 0; k < 4; ++k) {
      source_.sample(t + offs[k], tmp_[k], nullptr);
      align(tmp_[k], ref);
    }
    for (size_t c = 0; c < static_cast<size_t>(kCurveCount); ++c) {
      d[c] = (tmp_[0][c] - 8.0f * tmp_[1][c] + 8.0f * tmp_[2][c] - tmp_[3][c]) / static_cast<float>(12.0 * h);
    }
  }

  PoseSource source_;
  Values tmp_[4];
};

// Cuts on either side of each cut, for its one-sided stencils.
void set_neighbour_cuts(std::vector<BakePoint>& pts, double start, double end) {
  for (size_t i = 0; i < pts.size(); ++i) {
    pts[i].prev_cut_before = start;
    pts[i].next_cut_after = end;
  }
  double last = pts.empty() ? start : pts.front().t;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].cut) {
      pts[i].prev_cut_before = i == 0 ? pts[i].t : last;
      last = pts[i].t;
    }
  }
  double next = pts.empty() ? end : pts.back().t;
  for (size_t i = pts.size(); i-- > 0;) {
    if (pts[i].cut) {
      pts[i].next_cut_after = i + 1 == pts.size() ? pts[i].t : next;
      next = pts[i].t;
    }
  }
}

// How far each curve may be off: `tolerance` metres at the joint positions it moves.
std::array<double, kCurveCount> curve_tolerances(double tolerance, const Skeleton& skeleton) {
  std::array<double, kCurveCount> out{};
  out[kPelvisTranslation] = tolerance;
  out[kLionTranslation] = tolerance;
  out[kLionRotation] = tolerance / kLionReach;
  for (int j = 0; j < kJointCount; ++j) {
    out[static_cast<size_t>(rotation_curve(j))] = tolerance / std::max(0.1, reach_below(skeleton, j));
  }
  return out;
}

// The smaller gap from point i to its neighbours.
double near_gap(const std::vector<BakePoint>& v, size_t i) {
  double g = 1e300;
  if (i > 0) g = std::min(g, v[i].t - v[i - 1].t);
  if (i + 1 < v.size()) g = std::min(g, v[i + 1].t - v[i].t);
  return g;
}

// One round of refinement: every interval whose Hermite piece misses its midpoint (and
// is longer than 2 x min_piece, outside the step ramps) is split there, and the new
// points and their neighbours get their slopes. Whether any was split.
bool refine_once(std::vector<BakePoint>& pts, BakeSampler& sampler, const std::vector<TimeSpan>& steps,
                 const std::array<double, kCurveCount>& tolerance, double start, double min_piece) {
  std::vector<BakePoint> refined;
  refined.reserve(pts.size());
  bool split = false;
  for (size_t i = 0; i < pts.size(); ++i) {
    refined.push_back(pts[i]);
    if (i + 1 == pts.size()) break;
    const BakePoint& a = pts[i];
    const BakePoint& b = pts[i + 1];
    const float td = static_cast<float>(b.t - a.t);
    bool bad = false;
    bool in_step = false;  // a hold key's ramp stays a ramp
    for (const TimeSpan& st : steps) in_step = in_step || (a.t - start >= st.start - 1e-9 && b.t - start <= st.end + 1e-9);
    if (in_step) continue;
    for (int c = 0; c < kCurveCount && !bad && b.t - a.t > 2.0 * min_piece; ++c) {
      const size_t cc = static_cast<size_t>(c);
      glm::vec4 v = hermite(a.value[cc], a.right[cc], b.value[cc], b.left[cc], td, 0.5f);
      if (is_rotation(c)) v = glm::normalize(v);
      bad = value_error(c, v, a.mid[cc]) > tolerance[cc];
    }
    if (!bad) continue;
    split = true;
    BakePoint m;
    m.t = 0.5 * (a.t + b.t);
    m.cut = false;
    m.prev_cut = a.cut ? a.t : a.prev_cut;
    m.next_cut = b.cut ? b.t : b.next_cut;
    m.value = a.mid;
    m.world = a.mid_world;
    m.fresh = true;
    refined.back().fresh = true;
    sampler.sample_mid(refined.back(), m);
    sampler.sample_mid(m, b);
    refined.push_back(m);
    pts[i + 1].fresh = true;
  }
  if (!split) return false;
  pts = std::move(refined);
  // Slopes of the new points and of their neighbours, with the stencils the new gaps allow.
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].fresh) continue;
    sampler.slopes(pts[i], near_gap(pts, i));
  }
  for (BakePoint& p : pts) p.fresh = false;
  return true;
}

// Which points of curve `c` become keys: all of them (linear, cubicspline) or, for
// `automatic`, the cuts where one Hermite piece matches every check point from the
// previous key (found by doubling, then bisection) and every point where none does (the
// spans baked, into `report`).
std::vector<bool> keys_to_keep(int c, KeyInterpolation interpolation, const std::vector<BakePoint>& pts,
                               const std::vector<double>& times, const std::vector<float>& ftimes,
                               const std::vector<int>& cut_index, const std::array<double, kCurveCount>& tolerance,
                               double start, CurveReport& report) {
  const size_t n = pts.size();
  const size_t cuts_n = cut_index.size();
  // Whether one Hermite piece over baked times [a, b] matches every check point in it.
  auto fits = [&](size_t a, size_t b) {
    const size_t cc = static_cast<size_t>(c);
    const float td = ftimes[b] - ftimes[a];
    const glm::vec4 &p0 = pts[a].value[cc], &m0 = pts[a].right[cc], &p1 = pts[b].value[cc], &m1 = pts[b].left[cc];
    auto at = [&](float t) {
      const glm::vec4 v = hermite(p0, m0, p1, m1, td, (t - ftimes[a]) / td);
      return is_rotation(c) ? glm::normalize(v) : v;
    };
    for (size_t i = a; i < b; ++i) {
      if (i > a && value_error(c, at(ftimes[i]), pts[i].value[cc]) > tolerance[cc]) return false;
      const float tm = static_cast<float>(0.5 * (times[i] + times[i + 1]) - start);
      if (value_error(c, at(tm), pts[i].mid[cc]) > tolerance[cc]) return false;
    }
    return true;
  };
  std::vector<bool> keep(n, interpolation != KeyInterpolation::automatic);
  if (interpolation == KeyInterpolation::automatic && n > 0) {
    keep[0] = keep[n - 1] = true;
    auto bake_between = [&](size_t a, size_t b) {
      for (size_t i = a; i <= b; ++i) keep[i] = true;
      const TimeSpan span{times[a] - start, times[b] - start};
      if (!report.baked.empty() && report.baked.back().end >= span.start) {
        report.baked.back().end = span.end;
      } else {
        report.baked.push_back(span);
      }
    };
    size_t k = 0;
    while (k + 1 < cuts_n) {
      const size_t a = static_cast<size_t>(cut_index[k]);
      auto fits_to = [&](size_t m) { return fits(a, static_cast<size_t>(cut_index[m])); };
      if (!fits_to(k + 1)) {
        bake_between(a, static_cast<size_t>(cut_index[k + 1]));
        ++k;
        continue;
      }
      // The longest run of cuts one piece matches: doubling, then bisection.
      size_t good = k + 1, bad = cuts_n, step = 2;
      while (k + step < cuts_n) {
        if (fits_to(k + step)) {
          good = k + step;
          step *= 2;
        } else {
          bad = k + step;
          break;
        }
      }
      if (bad == cuts_n && good < cuts_n - 1) {
        if (fits_to(cuts_n - 1)) {
          good = cuts_n - 1;
        } else {
          bad = cuts_n - 1;
        }
      }
      while (bad < cuts_n && bad - good > 1) {
        const size_t m = (good + bad) / 2;
        if (fits_to(m)) {
          good = m;
        } else {
          bad = m;
        }
      }
      keep[static_cast<size_t>(cut_index[good])] = true;
      ++report.exact_pieces;
      k = good;
    }
  } else if (n > 1) {
    report.baked.push_back({0.0, times[n - 1] - start});
  }
  return keep;
}

}  // namespace

std::optional<Error> bake_animation(const Performance& performance, const Skeleton& skeleton,
                                          const BakeOptions& o, AnimationBake& out) {
  if (!(o.fps > 0.0 && o.fps <= 1000.0)) return "the frame rate must be in (0, 1000] frames per second";
  const double duration = performance.timeline.duration();
  const double start = o.start;
  const double end = o.end < 0.0 ? duration : o.end;
  if (!(start >= 0.0) || !(end >= start) || !std::isfinite(end)) return "the time range to export is empty or invalid";
  if (!(o.tolerance > 0.0)) return "the tolerance must be > 0";
  auto progress = [&](double f) {
    if (o.progress) o.progress(std::clamp(f, 0.0, 1.0));
  };

  // ---- cuts: the range ends and every key time inside (plus ramps before hold steps)
  std::vector<TimeSpan> steps;  // (ramp start, step time): not checked against the sampler
  const std::vector<double> cuts = bake_cuts(performance, start, end, steps);

  // ---- baked times: the cuts and every frame not too close to one
  const int frames = frame_count(end - start, o.fps);
  if (frames <= 0 || frames > kMaxBakeFrames) {
    return "the range has " + std::to_string(frames) + " frames at this rate; a glTF export bakes at most " +
           std::to_string(kMaxBakeFrames) + " (lower --fps or export part of it with --frames)";
  }
  if (cuts.size() > static_cast<size_t>(kMaxBakeFrames)) {
    return "the range has " + std::to_string(cuts.size()) + " key times; a glTF export takes at most " +
           std::to_string(kMaxBakeFrames);
  }
  const double frame_gap = std::min(kMinCutGap, 0.25 / o.fps);
  std::vector<BakePoint> pts = bake_points(cuts, start, end, o.fps, frames, frame_gap);

  // ---- sample: values at the points and midway, slopes at the points
  BakeSampler sampler(performance, skeleton);
  set_neighbour_cuts(pts, start, end);
  const size_t initial = pts.size();
  for (size_t i = 0; i < pts.size(); ++i) {
    BakePoint& p = pts[i];
    sampler.sample(p.t, p.value, &p.world);
    if (i > 0) align(p.value, pts[i - 1].value);
    // Frames and cuts take the widest stencil their cuts allow (float samples make a
    // narrow one noisy); only refinement narrows it, where the motion bends.
    sampler.slopes(p, 1e300);
    if (i > 0) sampler.sample_mid(pts[i - 1], p);
    if (i % 64 == 0) progress(0.7 * static_cast<double>(i) / static_cast<double>(initial));
  }

  const std::array<double, kCurveCount> tolerance = curve_tolerances(o.tolerance, skeleton);
  // Where the motion bends sharply between two frames (a joint reaching its limit), one
  // Hermite piece per frame misses it: such an interval is split at its midpoint until
  // each piece matches its midpoint (down to kMinCutGap). Linear keys stay at the frames.
  // The shortest piece refinement makes: what float key times can still tell apart.
  const double min_piece = std::max(2e-5, 16.0 * static_cast<double>(std::nextafter(static_cast<float>(end - start), 1e30f) -
                                                                      static_cast<float>(end - start)));
  if (o.interpolation != KeyInterpolation::linear) {
    for (int round = 0; round < 12; ++round) {
      if (!refine_once(pts, sampler, steps, tolerance, start, min_piece)) break;
    }
  }
  progress(0.8);

  const size_t n = pts.size();
  std::vector<double> times(n);
  std::vector<float> ftimes(n);
  std::vector<int> cut_index;
  for (size_t i = 0; i < n; ++i) {
    times[i] = pts[i].t;
    ftimes[i] = static_cast<float>(pts[i].t - start);
    if (pts[i].cut) cut_index.push_back(static_cast<int>(i));
    if (i > 0 && !(ftimes[i] > ftimes[i - 1])) {
      return "the export is too long for its key times to stay distinct as 32-bit floats at this frame rate";
    }
  }

  // ---- key each curve
  out = AnimationBake{};
  out.duration = end - start;
  out.frames = frames;
  for (int c = 0; c < kCurveCount; ++c) {
    AnimCurve curve;
    curve.path = is_rotation(c) ? AnimCurve::Path::rotation : AnimCurve::Path::translation;
    curve.target = c == kPelvisTranslation ? joint::pelvis : (c == kLionTranslation || c == kLionRotation) ? kLionHeadTarget : c - 1;
    // A single key (a range of one instant) cannot be a cubic spline, which needs two.
    curve.cubic = o.interpolation != KeyInterpolation::linear && n > 1;
    CurveReport report;
    const std::vector<bool> keep = keys_to_keep(c, o.interpolation, pts, times, ftimes, cut_index, tolerance, start, report);
    for (size_t i = 0; i < n; ++i) {
      if (!keep[i]) continue;
      curve.times.push_back(ftimes[i]);
      const size_t cc = static_cast<size_t>(c);
      if (curve.cubic) {
        curve.values.push_back(pts[i].left[cc]);
        curve.values.push_back(pts[i].value[cc]);
        curve.values.push_back(pts[i].right[cc]);
      } else {
        curve.values.push_back(pts[i].value[cc]);
      }
    }
    out.curves.push_back(std::move(curve));
    out.reports.push_back(std::move(report));
    progress(0.8 + 0.1 * (c + 1) / kCurveCount);
  }

  // ---- the error of the curves against the sampler, at every check point
  measure_bake_error(skeleton, steps, pts, times, ftimes, start, out);
  progress(1.0);
  return std::nullopt;
}

}  // namespace meihua
