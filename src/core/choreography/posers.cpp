#include "core/choreography/posers.h"

#include "core/check.h"
#include "core/embedded.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

namespace meihua {
namespace {

// The parameter table, data/poser_params.json (embedded): read once, on first use. The
// views in `rows` point into `strings`, which never changes after loading.
struct ParamTable {
  std::deque<std::string> strings;
  std::vector<PoserParam> rows;  // each poser's together
  std::array<std::span<const PoserParam>, kPoserCount> by_poser{};
};

// A broken table is a build defect (the posers tests load it), never a user's input: a
// failed check, not an Error.
[[noreturn]] void bad_table(const std::string& what) {
  check_failed("the embedded poser parameter table is valid", __FILE__, __LINE__,
               "data/poser_params.json: " + what + "; the file is embedded at build time: fix it and rebuild");
}

ParamTable load_param_table_unguarded() {
  const nlohmann::json doc = nlohmann::json::parse(embedded_file("poser_params.json"), nullptr, false);
  if (!doc.is_object()) bad_table("not a JSON object");
  ParamTable table;
  std::array<std::pair<size_t, size_t>, kPoserCount> ranges{};
  for (const auto& [key, list] : doc.items()) {
    if (key == "about") continue;
    const std::optional<Poser> poser = parse_poser(key);
    if (!poser || *poser == Poser::manual || !list.is_array()) bad_table("\"" + key + "\" is not a poser's list");
    ranges[static_cast<size_t>(*poser)] = {table.rows.size(), list.size()};
    for (const nlohmann::json& row : list) {
      const auto number = [&](const char* field) { return row.at(field).get<float>(); };
      table.strings.push_back(row.at("name").get<std::string>());
      const std::string_view name = table.strings.back();
      table.strings.push_back(row.at("doc").get<std::string>());
      const PoserParam p{name, number("default"), number("min"), number("max"), table.strings.back()};
      if (!(p.min <= p.value && p.value <= p.max)) bad_table(key + "." + std::string(name) + ": default outside [min, max]");
      table.rows.push_back(p);
    }
  }
  for (size_t i = 0; i < ranges.size(); ++i) {
    table.by_poser[i] = std::span<const PoserParam>(table.rows).subspan(ranges[i].first, ranges[i].second);
  }
  return table;
}

ParamTable load_param_table() {
  try {
    return load_param_table_unguarded();
  } catch (const nlohmann::json::exception& e) {  // a row without a field, or a field of the wrong type
    bad_table(e.what());
  }
}

const ParamTable& param_table() {
  static const ParamTable table = load_param_table();
  return table;
}

constexpr float kMinLimbMargin = 0.02f;  // metres beyond |L1 - L2| a limb keeps folded

const char* side_name(Side s) { return s == Side::left ? "left" : "right"; }



const Pole* find(std::span<const Pole> poles, int id) {
  for (const Pole& p : poles) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

// The lowest pelvis y keeping the leg at least `extension` long (pelvis above the ankle).
float pelvis_floor_for(const Skeleton& sk, const glm::vec2& pelvis_xz, float yaw, Side side, const FootState& foot,
                       float extension) {
  const glm::vec3 hip = hip_position(sk, glm::vec3(pelvis_xz.x, 0.0f, pelvis_xz.y), yaw, side);
  const glm::vec3 ankle = ankle_position(sk, foot.sole, foot.yaw);
  const float r = extension * leg_length(sk);
  const glm::vec2 d = xz(hip) - xz(ankle);
  const float h2 = r * r - glm::dot(d, d);
  return ankle.y - hip.y + (h2 > 0.0f ? std::sqrt(h2) : 0.0f);
}

}  // namespace

std::span<const PoserParam> poser_params(Poser poser) {
  const auto i = static_cast<size_t>(poser);
  const ParamTable& table = param_table();
  return i < table.by_poser.size() ? table.by_poser[i] : std::span<const PoserParam>();
}

float poser_param(Poser poser, const PoserParams& params, std::string_view name) {
  for (const PoserParam& p : poser_params(poser)) {
    if (p.name != name) continue;
    const auto it = params.find(std::string(name));
    return it != params.end() ? it->second : p.value;
  }
  check_failed("name is one of poser_params(poser)", __FILE__, __LINE__,
               fmt::format("poser_param: \"{}\" is not a parameter of {}; use a name of data/poser_params.json's \"{}\" list",
                           name, poser_name(poser), poser_name(poser)));
}

std::optional<Error> check_poser_params(Poser poser, const PoserParams& params, bool allow_foreign) {
  const auto list = poser_params(poser);
  for (const auto& [name, value] : params) {
    const PoserParam* found = nullptr;
    for (const PoserParam& p : list) {
      if (p.name == name) found = &p;
    }
    if (!found) {
      if (allow_foreign) {
        bool anywhere = false;
        for (int q = 0; q < kPoserCount - 1 && !anywhere; ++q) {
          for (const PoserParam& p : poser_params(static_cast<Poser>(q))) anywhere = anywhere || p.name == name;
        }
        if (anywhere) continue;
      }
      std::string known;
      for (const PoserParam& p : list) known += (known.empty() ? "" : ", ") + std::string(p.name);
      return std::string(poser_name(poser)) + ": unknown parameter \"" + name + "\" (known: " + known + ")";
    }
    if (!std::isfinite(value) || value < found->min || value > found->max) {
      return std::string(poser_name(poser)) + ": parameter " + name + " = " + fmt::format("{:g}", static_cast<double>(value)) +
             " is out of range " + fmt::format("[{:g}, {:g}]", static_cast<double>(found->min), static_cast<double>(found->max));
    }
  }
  return std::nullopt;
}

glm::vec3 rotate_yaw(float yaw, const glm::vec3& v) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

float yaw_of(const glm::vec3& forward) { return std::atan2(forward.x, forward.z); }

float leg_length(const Skeleton& sk) { return sk.bone_length(joint::left_knee) + sk.bone_length(joint::left_ankle); }
float arm_length(const Skeleton& sk) { return sk.bone_length(joint::left_elbow) + sk.bone_length(joint::left_wrist); }

glm::vec3 hip_position(const Skeleton& sk, const glm::vec3& pelvis, float yaw, Side side) {
  const int hip = side == Side::left ? joint::left_hip : joint::right_hip;
  return pelvis + rotate_yaw(yaw, sk.bind_position(hip) - sk.bind_position(joint::pelvis));
}

glm::vec3 ankle_position(const Skeleton& sk, const glm::vec3& sole, float yaw) {
  return sole - rotate_yaw(yaw, sk.sole_offset());
}

float leg_distance(const Skeleton& sk, const glm::vec3& pelvis, float pelvis_yaw, Side side, const glm::vec3& sole,
                   float foot_yaw) {
  return glm::length(hip_position(sk, pelvis, pelvis_yaw, side) - ankle_position(sk, sole, foot_yaw));
}

glm::vec3 shoulder_in_heading_frame(const Skeleton& sk, Side side) {
  const int j = side == Side::left ? joint::left_shoulder : joint::right_shoulder;
  return sk.bind_position(j) - sk.bind_position(joint::pelvis);
}

std::optional<float> pelvis_height_for(const Skeleton& sk, const glm::vec2& pelvis_xz, float yaw, Side side,
                                       const FootState& foot, float extension) {
  const glm::vec3 hip = hip_position(sk, glm::vec3(pelvis_xz.x, 0.0f, pelvis_xz.y), yaw, side);
  const glm::vec3 ankle = ankle_position(sk, foot.sole, foot.yaw);
  const float r = extension * leg_length(sk);
  const glm::vec2 d = xz(hip) - xz(ankle);
  const float h2 = r * r - glm::dot(d, d);
  if (h2 <= 0.0f) return std::nullopt;
  return ankle.y - hip.y + std::sqrt(h2);
}

std::optional<glm::vec3> pelvis_over_feet(const Skeleton& skeleton, const std::array<FootState, 2>& feet, float yaw,
                                          float extension) {
  const glm::vec2 at = (glm::vec2(feet[0].sole.x, feet[0].sole.z) + glm::vec2(feet[1].sole.x, feet[1].sole.z)) * 0.5f;
  const auto yl = pelvis_height_for(skeleton, at, yaw, Side::left, feet[0], extension);
  const auto yr = pelvis_height_for(skeleton, at, yaw, Side::right, feet[1], extension);
  if (!yl || !yr) return std::nullopt;
  return glm::vec3(at.x, std::min(*yl, *yr), at.y);
}

glm::vec3 sole_on_pole(const Pole& pole, Side side, const FootState& other, float yaw, float spacing) {
  glm::vec3 sole = pole.top();
  if (other.pole != pole.id) return sole;
  const glm::vec3 left = rotate_yaw(yaw, {1.0f, 0.0f, 0.0f});
  glm::vec3 p = other.sole + left * (side == Side::left ? spacing : -spacing);
  glm::vec2 d = xz(p) - pole.ground;
  const float inside = std::max(0.0f, pole.radius - 0.02f);
  if (glm::length(d) > inside) d *= inside / glm::length(d);
  return {pole.ground.x + d.x, pole.height, pole.ground.y + d.y};
}

bool on_pole_top(const Pole& pole, const glm::vec3& sole) {
  if (std::fabs(sole.y - pole.height) > 1e-3f) return false;
  const glm::vec2 d = xz(sole) - pole.ground;
  return glm::dot(d, d) <= pole.radius * pole.radius;
}

bool PoserJob::validate() const {
  auto fail = [&](const std::string& why) {
    if (error) *error = std::string(poser_name(poser)) + ": " + why;
    return false;
  };
  if (skeleton == nullptr || state == nullptr || key == nullptr || track == nullptr) {
    return fail("missing skeleton, state or output");
  }
  if (poser == Poser::manual || static_cast<int>(poser) >= kPoserCount) return fail("not a poser");
  const bool hand = poser >= Poser::PH1;
  if (hand && !side) return fail("a hand poser needs the hand (side)");
  if (params) {
    if (auto bad = check_poser_params(poser, *params, true)) {
      if (error) *error = bad->message;
      return false;
    }
  }
  const bool needs_pole = poser == Poser::PF3;
  if (needs_pole && target_pole < 0) return fail("needs a target pole");
  if (target_pole >= 0 && !find(poles, target_pole)) return fail("unknown pole " + std::to_string(target_pole));
  if (!is_finite(state->pelvis) || !std::isfinite(state->yaw) || !std::isfinite(time)) return fail("non-finite state");
  for (const FootState& f : state->feet) {
    if (!is_finite(f.sole) || !std::isfinite(f.yaw)) return fail("non-finite foot state");
  }
  if (target && !is_finite(*target)) return fail("non-finite target");
  if (target_yaw && !std::isfinite(*target_yaw)) return fail("non-finite target heading");
  return true;
}

namespace {

// What every poser reads: the job, and what run() derives from it once.
struct PoserContext {
  const PoserJob& job;
  const Skeleton& sk;
  const PoseState& s;
  const PoserParams& params;
  float L;                  // leg length L1 + L2, metres
  float new_yaw;            // the heading the key turns to
  Side foot_side, support;  // the foot the poser moves (default the free foot) and the other
  const FootState& foot;
  const FootState& other;
  const Pole* target_p;     // the target pole, or nullptr

  float param(std::string_view name) const { return poser_param(job.poser, params, name); }
  bool fail(const std::string& why) const {
    if (job.error) *job.error = std::string(poser_name(job.poser)) + ": " + why;
    return false;
  }
};

TrackId track_of_foot(Side sd) { return sd == Side::left ? TrackId::left_foot : TrackId::right_foot; }

// PF1 ShiftFree: a foot directly to `target`, or the free foot to a clearance point.
bool pose_pf1(const PoserContext& c, Key& k, TrackId& track) {
  track = track_of_foot(c.foot_side);
  if (c.job.target) {
    k.position = *c.job.target;
    k.yaw = c.job.target_yaw.value_or(c.foot.yaw);
    for (const Pole& pole : c.job.poles) {
      if (on_pole_top(pole, *c.job.target)) k.pole = pole.id;
    }
    return true;
  }
  const glm::vec3 goal = c.target_p ? sole_on_pole(*c.target_p, c.foot_side, c.other, c.new_yaw, 0.13f) : c.foot.sole;
  glm::vec2 mid = (xz(c.foot.sole) + xz(goal)) * 0.5f;
  const glm::vec2 from_support = mid - xz(c.other.sole);
  const float clearance = c.param("clearance");
  if (glm::length(from_support) < clearance) {
    glm::vec2 dir = glm::length(from_support) > 1e-4f
                        ? glm::normalize(from_support)
                        : xz(rotate_yaw(c.s.yaw, {c.foot_side == Side::left ? 1.0f : -1.0f, 0.0f, 0.0f}));
    mid = xz(c.other.sole) + dir * clearance;
  }
  glm::vec3 sole(mid.x, std::max(c.foot.sole.y, goal.y + c.param("height")), mid.y);
  k.yaw = lerp_yaw(c.foot.yaw, c.new_yaw, 0.5f);
  // Draw the foot in along the hip->ankle line if the leg would over-reach.
  const glm::vec3 hip = hip_position(c.sk, c.s.pelvis, c.s.yaw, c.foot_side);
  glm::vec3 ankle = ankle_position(c.sk, sole, k.yaw);
  const float d = glm::length(ankle - hip);
  const float dmax = c.param("max_extension") * c.L;
  const float dmin = std::fabs(c.sk.bone_length(joint::left_knee) - c.sk.bone_length(joint::left_ankle)) + 0.25f * c.L;
  if (d > dmax || d < dmin) {
    const glm::vec3 dir = d > 1e-5f ? (ankle - hip) / d : glm::vec3(0.0f, -1.0f, 0.0f);
    ankle = hip + dir * std::clamp(d, dmin, dmax);
    sole = ankle + rotate_yaw(k.yaw, c.sk.sole_offset());
  }
  k.position = sole;
  return true;
}

// PF2 LiftFoot: the free foot straight up, drawn in under its hip.
bool pose_pf2(const PoserContext& c, Key& k, TrackId& track) {
  track = track_of_foot(c.foot_side);
  const glm::vec3 hip = hip_position(c.sk, c.s.pelvis, c.s.yaw, c.foot_side);
  const glm::vec2 under = xz(hip) + xz(rotate_yaw(c.foot.yaw, c.sk.sole_offset()));
  const float min_d = c.param("min_extension") * c.L;
  // Lifted above the higher of the foot and the target top, so the foot never
  // swings into the side of a taller target pole. If the leg would fold below
  // min_extension, first lift less (never below 5 cm over the target top), then draw
  // the foot in less.
  const float base = c.target_p ? std::max(c.foot.sole.y, c.target_p->height) : c.foot.sole.y;
  const float least_lift = c.target_p ? std::max(0.0f, base + 0.05f - c.foot.sole.y) : 0.0f;
  float lift = base - c.foot.sole.y + c.param("lift");
  float tuck = c.param("tuck");
  auto sole_at = [&](float lf, float tk) {
    const glm::vec2 pulled = xz(c.foot.sole) + (under - xz(c.foot.sole)) * tk;
    return glm::vec3(pulled.x, c.foot.sole.y + lf, pulled.y);
  };
  for (int i = 0; i < 60; ++i) {
    if (glm::length(hip - ankle_position(c.sk, sole_at(lift, tuck), c.foot.yaw)) >= min_d) break;
    if (lift > least_lift) {
      lift = std::max(least_lift, lift * 0.9f);
    } else if (tuck > 0.0f) {
      tuck = std::max(0.0f, tuck - 0.05f);
    } else {
      break;
    }
  }
  k.position = sole_at(lift, tuck);
  k.yaw = c.foot.yaw;
  return true;
}

// PF3 PlaceFoot: the free foot onto the target pole top.
bool pose_pf3(const PoserContext& c, Key& k, TrackId& track) {
  track = track_of_foot(c.foot_side);
  k.yaw = c.new_yaw;
  k.position = sole_on_pole(*c.target_p, c.foot_side, c.other, c.new_yaw, c.param("spacing"));
  k.pole = c.target_p->id;
  const float d = leg_distance(c.sk, c.s.pelvis, c.s.yaw, c.foot_side, k.position, k.yaw);
  if (d > c.param("max_extension") * c.L) {
    return c.fail(std::string("pole ") + std::to_string(c.target_p->id) + " is out of reach of the " +
                side_name(c.foot_side) + fmt::format(" leg (hip to ankle {:.2f} m, the leg reaches {:.2f} m at extension {:.2f})", d,
                                           c.param("max_extension") * c.L, c.param("max_extension")));
  }
  return true;
}

// PT1 ShiftWeight: the pelvis over towards the support foot.
bool pose_pt1(const PoserContext& c, Key& k, TrackId& track) {
  track = TrackId::pelvis;
  const FootState& sup = c.s.foot(c.s.support);
  const FootState& fr = c.s.foot(c.s.free_side());
  const glm::vec2 mid = (xz(sup.sole) + xz(fr.sole)) * 0.5f;
  // Shift as far as asked, but not so far that the far leg pulls the pelvis down
  // until the support leg folds below `min_extension`.
  std::optional<glm::vec3> best;
  for (int i = 0; i <= 10 && !best; ++i) {
    const float shift = c.param("shift") * (1.0f - static_cast<float>(i) / 10.0f);
    const glm::vec2 at = mid + (xz(sup.sole) - mid) * shift;
    const auto y1 = pelvis_height_for(c.sk, at, c.new_yaw, c.s.support, sup, c.param("extension"));
    const auto y2 = pelvis_height_for(c.sk, at, c.new_yaw, c.s.free_side(), fr, c.param("free_extension"));
    if (!y1 || !y2) continue;
    const float y = std::min(*y1, *y2);
    if (i < 10 && y < pelvis_floor_for(c.sk, at, c.new_yaw, c.s.support, sup, c.param("min_extension"))) continue;
    best = glm::vec3(at.x, y, at.y);
  }
  if (!best) {
    return c.fail(fmt::format("the feet are too far apart to stand on (soles {:.2f} m apart)",
                    glm::length(xz(sup.sole) - xz(fr.sole))) +
                " between pole " + std::to_string(sup.pole) + " and pole " + std::to_string(fr.pole));
  }
  k.position = *best;
  k.yaw = c.new_yaw;
  return true;
}

// PT2 Lower: the pelvis down, low enough for the free leg to reach the target.
bool pose_pt2(const PoserContext& c, Key& k, TrackId& track) {
  track = TrackId::pelvis;
  const float lowered = c.s.pelvis.y - c.param("depth");
  auto floor_at = [&](const glm::vec2& at) {
    float f = -1e9f;
    for (Side sd : {Side::left, Side::right}) {
      f = std::max(f, pelvis_floor_for(c.sk, at, c.s.yaw, sd, c.s.foot(sd), c.param("min_extension")));
    }
    return f;
  };
  glm::vec2 at = xz(c.s.pelvis);
  float y = std::max(lowered, floor_at(at));
  if (c.target_p) {
    // Low enough for the free leg to reach the target pole, sliding the pelvis
    // towards it (at most to the middle of the support sole and the target) if the
    // support leg would fold too far.
    const FootState goal{sole_on_pole(*c.target_p, c.s.free_side(), c.s.foot(c.s.support), c.new_yaw, 0.13f), c.new_yaw, -1};
    const glm::vec2 mid = (xz(c.s.foot(c.s.support).sole) + xz(goal.sole)) * 0.5f;
    for (int i = 0; i <= 20; ++i) {
      const glm::vec2 a = xz(c.s.pelvis) + (mid - xz(c.s.pelvis)) * (static_cast<float>(i) / 20.0f);
      const auto reach_y = pelvis_height_for(c.sk, a, c.s.yaw, c.s.free_side(), goal, c.param("reach_extension"));
      const auto support_y = pelvis_height_for(c.sk, a, c.s.yaw, c.s.support, c.s.foot(c.s.support), 0.95f);
      const auto free_y = pelvis_height_for(c.sk, a, c.s.yaw, c.s.free_side(), c.s.foot(c.s.free_side()), 0.95f);
      if (!reach_y || !support_y || !free_y) continue;
      const float ya = std::min({lowered, *reach_y, *support_y, *free_y});
      if (ya >= floor_at(a)) {
        at = a;
        y = ya;
        break;
      }
    }
  }
  // Lowering never raises the pelvis (a leg already folded stays as it is).
  k.position = glm::vec3(at.x, std::min(y, c.s.pelvis.y), at.y);
  k.yaw = c.new_yaw;
  return true;
}

// PT3 LiftUp: the pelvis directly to `target`, or risen on the support leg.
bool pose_pt3(const PoserContext& c, Key& k, TrackId& track) {
  track = TrackId::pelvis;
  if (c.job.target) {
    k.position = *c.job.target;
    k.yaw = c.new_yaw;
    return true;
  }
  k.yaw = lerp_yaw(c.s.yaw, c.new_yaw, c.param("turn"));
  const Side sup_side = c.s.support;
  const FootState& sup = c.s.foot(sup_side);
  const FootState& fr = c.s.foot(c.s.free_side());
  FootState goal = fr;
  if (c.target_p) {
    goal.sole = sole_on_pole(*c.target_p, c.s.free_side(), sup, c.new_yaw, 0.13f);
    goal.yaw = c.new_yaw;
  }
  // Lean as far as asked towards the target while every leg stays in reach; try the
  // leans nearest the requested one first.
  const float lean = c.param("lean");
  std::optional<glm::vec3> best;
  for (int i = 0; i <= 40 && !best; ++i) {
    const float offset = 0.025f * static_cast<float>((i + 1) / 2) * (i % 2 ? -1.0f : 1.0f);
    const float f = lean + offset;
    if (f < 0.0f || f > 1.0f) continue;
    const glm::vec2 at = xz(sup.sole) + (xz(goal.sole) - xz(sup.sole)) * f;
    const auto ys = pelvis_height_for(c.sk, at, k.yaw, sup_side, sup, c.param("extension"));
    const auto yg = pelvis_height_for(c.sk, at, k.yaw, c.s.free_side(), goal, c.param("max_extension"));
    const auto yf = pelvis_height_for(c.sk, at, k.yaw, c.s.free_side(), fr, c.param("max_extension"));
    if (!ys || !yg || !yf) continue;
    const float y = std::min({*ys, *yg, *yf});
    const float y_floor = std::max(pelvis_floor_for(c.sk, at, k.yaw, sup_side, sup, 0.5f),
                                   pelvis_floor_for(c.sk, at, k.yaw, c.s.free_side(), fr, 0.3f));
    if (y < y_floor) continue;
    best = glm::vec3(at.x, y, at.y);
  }
  if (!best) {
    return c.fail(fmt::format("cannot rise with the support foot and the target in reach ({:.2f} m apart)",
                    glm::length(xz(goal.sole) - xz(sup.sole))) +
                (c.target_p ? " (target pole " + std::to_string(c.target_p->id) + ")" : std::string()));
  }
  k.position = *best;
  return true;
}

// PH1-PH4 the hand posers: one palm centre in the heading frame.
bool pose_ph(const PoserContext& c, Key& k, TrackId& track) {
  const Side hs = *c.job.side;
  track = hs == Side::left ? TrackId::left_hand : TrackId::right_hand;
  const float sx = hs == Side::left ? 1.0f : -1.0f;
  glm::vec3 palm;
  if (c.job.poser == Poser::PH1) palm = {sx * c.param("width"), c.param("height"), c.param("forward")};
  if (c.job.poser == Poser::PH2) palm = {sx * c.param("width"), c.param("height") - c.param("drop"), c.param("forward")};
  if (c.job.poser == Poser::PH3) {
    palm = {sx * c.param("width") + c.param("direction") * c.param("swing"), c.param("height"), c.param("forward")};
  }
  if (c.job.poser == Poser::PH4) palm = {sx * c.param("width"), c.param("height"), c.param("reach")};
  const float d = glm::length(palm - shoulder_in_heading_frame(c.sk, hs));
  const float grip = glm::length(c.sk.grip_offset(hs));
  const float reach = 0.97f * arm_length(c.sk) - grip;
  const float fold = std::fabs(c.sk.bone_length(joint::left_elbow) - c.sk.bone_length(joint::left_wrist)) + grip +
                     kMinLimbMargin;
  if (d > reach || d < fold) {
    return c.fail(std::string("the ") + side_name(hs) +
                fmt::format(" palm is {:.2f} m from its shoulder; the arm holds {:.2f} to {:.2f} m (change the parameters)", d,
                    fold, reach));
  }
  k.position = palm;
  return true;
}

}  // namespace

bool PoserJob::run() const {
  if (!validate()) return false;
  static const PoserParams kNone;
  const PoserParams& p = params ? *params : kNone;
  const PoseState& s = *state;
  const Side foot_side = side.value_or(s.free_side());
  const Side support = foot_side == Side::left ? Side::right : Side::left;
  const PoserContext c{*this, *skeleton, s, p, leg_length(*skeleton), target_yaw.value_or(s.yaw), foot_side, support,
                       s.foot(foot_side), s.foot(support), target_pole >= 0 ? find(poles, target_pole) : nullptr};

  Key k;
  k.time = time;
  k.poser = poser;
  k.params = p;
  for (const PoserParam& d : poser_params(poser)) k.params.try_emplace(std::string(d.name), d.value);
  // Keep only this poser's parameters on the key.
  for (auto it = k.params.begin(); it != k.params.end();) {
    bool mine = false;
    for (const PoserParam& d : poser_params(poser)) mine = mine || d.name == it->first;
    it = mine ? std::next(it) : k.params.erase(it);
  }

  TrackId out_track = TrackId::pelvis;
  bool ok = false;
  switch (poser) {
    case Poser::PF1: ok = pose_pf1(c, k, out_track); break;
    case Poser::PF2: ok = pose_pf2(c, k, out_track); break;
    case Poser::PF3: ok = pose_pf3(c, k, out_track); break;
    case Poser::PT1: ok = pose_pt1(c, k, out_track); break;
    case Poser::PT2: ok = pose_pt2(c, k, out_track); break;
    case Poser::PT3: ok = pose_pt3(c, k, out_track); break;
    case Poser::PH1:
    case Poser::PH2:
    case Poser::PH3:
    case Poser::PH4: ok = pose_ph(c, k, out_track); break;
    case Poser::manual: return c.fail("not a poser");
  }
  if (!ok) return false;
  if (!is_finite(k.position) || !std::isfinite(k.yaw)) return c.fail("produced a non-finite key");
  *track = out_track;
  *key = std::move(k);
  return true;
}

}  // namespace meihua
