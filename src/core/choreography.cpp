#include "core/choreography.h"

#include "core/action_graph.h"
#include "core/jump.h"
#include "core/posers.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace meihua {
namespace {

constexpr ChoreographyParam kParams[] = {
    {"heading", 0.0f, -360.0f, 360.0f, "heading at the end of the item, degrees about +Y (default: facing "
                                       "square to the line between the feet)"},
    {"takeoff_extension", 0.95f, 0.5f, 0.97f, "jump: leg extension at take-off (the pelvis there is the arc's start)"},
    {"landing_extension", 0.80f, 0.4f, 0.97f, "jump: leg extension at landing contact (the arc's end)"},
    {"tuck_height", 0.22f, 0.0f, 0.5f, "jump: how far the feet are drawn up under the body at the apex, m"},
    {"anticipate", 0.40f, 0.05f, 3.0f, "jump: time the pelvis takes to lower before the push, s"},
    {"push", 0.22f, 0.05f, 1.0f, "jump: time from the lowest point to take-off, s"},
    {"recover", 0.45f, 0.05f, 3.0f, "jump: time from landing back to standing height, s"},
};

constexpr double kEps = 1e-6;

float choreo_param(const PoserParams& params, std::string_view name) {
  for (const ChoreographyParam& p : kParams) {
    if (p.name != name) continue;
    const auto it = params.find(std::string(name));
    return it != params.end() ? it->second : p.value;
  }
  return std::nanf("");
}

// Default time from the previous key of an action to this poser's key, seconds.
double poser_duration(Poser p) {
  switch (p) {
    case Poser::PT1: return 0.35;
    case Poser::PT2: return 0.30;
    case Poser::PT3: return 0.30;
    case Poser::PF1: return 0.25;
    case Poser::PF2: return 0.30;
    case Poser::PF3: return 0.30;
    default: return 0.40;  // hand posers
  }
}

glm::vec2 xz(const glm::vec3& v) { return {v.x, v.z}; }
float lerp_yaw(float a, float b, float f) { return a + std::remainder(b - a, 2.0f * kPi) * f; }
TrackId foot_track(Side s) { return s == Side::left ? TrackId::left_foot : TrackId::right_foot; }
Side other(Side s) { return s == Side::left ? Side::right : Side::left; }

// Heading square to the line from the right sole to the left sole (left on +X of it).
std::optional<float> heading_from_feet(const glm::vec3& left, const glm::vec3& right) {
  const glm::vec2 d = xz(left) - xz(right);
  if (glm::length(d) < 0.2f) return std::nullopt;
  return yaw_of(glm::vec3(-d.y, 0.0f, d.x));
}

std::string poles_text(int a, int b) {
  return a == b ? "pole " + std::to_string(a) : "poles " + std::to_string(a) + " and " + std::to_string(b);
}

class Builder {
 public:
  // `routine` is the items to generate (perf.routine, or one item a planner tries);
  // `first_index` the routine index of routine[0] (for messages and jump spans).
  Builder(const Performance& perf, std::span<const RoutineItem> routine, const Skeleton& sk, int first_index = 0)
      : perf_(perf), routine_(routine), first_index_(first_index), sk_(sk) {}

  // The whole routine from the start stance; `states` (optional) gets the generator's
  // state before every item and at the end.
  std::optional<ChoreographyError> run(Timeline* out, std::vector<ChoreographyState>* states) {
    if (auto e = check_stage()) return e;
    start();
    if (error_) return error_;
    return run_from(0, out, states);
  }

  // Items [begin, end) from the state `from` onto `timeline` (which holds the keys
  // before it); the reach check covers the whole result.
  std::optional<ChoreographyError> resume(size_t begin, const ChoreographyState& from, Timeline timeline, Timeline* out,
                                          std::vector<ChoreographyState>* states) {
    if (auto e = check_stage()) return e;
    load(from);
    tl_ = std::move(timeline);
    return run_from(begin, out, states);
  }

  // One item, no reach check (the caller checks the interval it cares about).
  std::optional<ChoreographyError> one(ChoreographyState& state, Timeline& timeline) {
    load(state);
    tl_ = std::move(timeline);
    const bool ok = item(0);
    timeline = std::move(tl_);
    if (!ok) return error_;
    save(state);
    return std::nullopt;
  }

 private:
  const Performance& perf_;
  std::span<const RoutineItem> routine_;
  int first_index_ = 0;
  const Skeleton& sk_;
  Timeline tl_;
  PoseState st_;
  int index_ = -1;
  int groups_ = 0;
  double body_t_ = 0.0, hand_t_ = 0.0;
  std::string prev_action_ = "AS1", prev_gesture_ = "HA1";
  std::optional<ChoreographyError> error_;

  std::optional<ChoreographyError> run_from(size_t begin, Timeline* out, std::vector<ChoreographyState>* states) {
    if (states) {
      states->resize(routine_.size() + 1);
      save((*states)[begin]);
    }
    for (size_t i = begin; i < routine_.size(); ++i) {
      if (!item(i)) return error_;
      if (states) save((*states)[i + 1]);
    }
    Performance check;
    check.fps = perf_.fps;
    check.g = perf_.g;
    check.timeline = std::move(tl_);
    if (auto bad = check_reach(check, sk_, 1.0 / std::max(perf_.fps, 1.0))) {
      return ChoreographyError{-1, "generated keys fail the reach check: " + *bad};
    }
    *out = std::move(check.timeline);
    return std::nullopt;
  }

  bool item(size_t i) {
    index_ = first_index_ + static_cast<int>(i);
    const RoutineItem& it = routine_[i];
    switch (it.kind) {
      case RoutineItem::Kind::action: return action(it);
      case RoutineItem::Kind::jump: return jump(it);
      case RoutineItem::Kind::gesture: return gesture(it);
    }
    return fail("unknown item kind");
  }

  void save(ChoreographyState& s) const {
    s.pose = st_;
    s.body_t = body_t_;
    s.hand_t = hand_t_;
    s.prev_action = prev_action_;
    s.prev_gesture = prev_gesture_;
    s.groups = groups_;
    for (size_t t = 0; t < s.keys.size(); ++t) s.keys[t] = tl_.tracks[t].keys.size();
    s.jumps = tl_.jumps.size();
  }
  void load(const ChoreographyState& s) {
    st_ = s.pose;
    body_t_ = s.body_t;
    hand_t_ = s.hand_t;
    prev_action_ = s.prev_action;
    prev_gesture_ = s.prev_gesture;
    groups_ = s.groups;
  }

  bool fail(const std::string& what) {
    std::string label = "routine[" + std::to_string(index_) + "]";
    if (index_ >= first_index_ && index_ - first_index_ < static_cast<int>(routine_.size())) {
      const RoutineItem& item = routine_[static_cast<size_t>(index_ - first_index_)];
      label += " (" + std::string(routine_kind_name(item.kind)) + " " + item.name + ")";
    }
    error_ = ChoreographyError{index_, label + ": " + what};
    return false;
  }

  std::optional<ChoreographyError> check_stage() {
    if (!(perf_.fps > 0.0) || !std::isfinite(perf_.fps)) return ChoreographyError{-1, "fps must be > 0"};
    if (!(perf_.g > 0.0) || !std::isfinite(perf_.g)) return ChoreographyError{-1, "g must be > 0"};
    std::set<int> ids;
    for (size_t i = 0; i < perf_.poles.size(); ++i) {
      const Pole& p = perf_.poles[i];
      const std::string where = "poles[" + std::to_string(i) + "] (id " + std::to_string(p.id) + "): ";
      if (p.id < 0 || !ids.insert(p.id).second) return ChoreographyError{-1, where + "ids must be unique and >= 0"};
      if (!std::isfinite(p.ground.x) || !std::isfinite(p.ground.y) || !(p.height > 0.0f) || !(p.radius > 0.0f) ||
          !std::isfinite(p.height) || !std::isfinite(p.radius)) {
        return ChoreographyError{-1, where + "needs a finite ground position and height, radius > 0"};
      }
    }
    for (int id : {perf_.start_left_pole, perf_.start_right_pole}) {
      if (!perf_.find_pole(id)) return ChoreographyError{-1, "start pole " + std::to_string(id) + " is not on the stage"};
    }
    if (!std::isfinite(perf_.start_yaw)) return ChoreographyError{-1, "start_yaw must be finite"};
    return std::nullopt;
  }

  // Appends a key; a still track first gets an anchor at `motion_start` so it moves
  // only between motion_start and the key.
  bool add(TrackId id, Key key, double motion_start) {
    Track& track = tl_.track(id);
    if (!track.keys.empty()) {
      const Key& last = track.keys.back();
      if (key.time <= last.time + kEps) {
        return fail(fmt::format("internal: key at {:.3f} s does not come after {:.3f} s", key.time, last.time) + " on " +
                    std::string(track_name(id)));
      }
      if (motion_start > last.time + kEps && last.interp != Interp::ballistic) {
        Key anchor = last;
        anchor.time = motion_start;
        anchor.group = -1;
        track.keys.push_back(std::move(anchor));
      }
    }
    apply(id, key);
    track.keys.push_back(std::move(key));
    return true;
  }

  void apply(TrackId id, const Key& k) {
    switch (id) {
      case TrackId::pelvis: st_.pelvis = k.position; st_.yaw = k.yaw; break;
      case TrackId::left_foot: st_.feet[0] = {k.position, k.yaw, k.pole}; break;
      case TrackId::right_foot: st_.feet[1] = {k.position, k.yaw, k.pole}; break;
      case TrackId::left_hand: st_.hands[0] = k.position; break;
      case TrackId::right_hand: st_.hands[1] = k.position; break;
      default: break;
    }
  }

  bool pose(PoserJob job, double motion_start, TrackId* track_out = nullptr, Key* key_out = nullptr,
            Interp interp = Interp::bezier, int group = -1) {
    Key key;
    TrackId track{};
    std::string err;
    job.skeleton = &sk_;
    job.poles = perf_.poles;
    job.state = &st_;
    job.key = &key;
    job.track = &track;
    job.error = &err;
    if (!job.run()) return fail(err);
    key.interp = interp;
    key.group = group;
    if (key_out) *key_out = key;
    if (track_out) *track_out = track;
    return add(track, std::move(key), motion_start);
  }

  PoserParams merged(const RoutineItem& item, const GraphNode& node) const {
    PoserParams p;
    for (const auto& [k, v] : item.params) {
      bool choreo = false;
      for (const ChoreographyParam& c : kParams) choreo = choreo || c.name == k;
      if (!choreo) p[k] = v;
    }
    for (const auto& [k, v] : node.params) p[k] = v;
    return p;
  }

  bool check_item_params(const RoutineItem& item) {
    for (const auto& [name, value] : item.params) {
      const ChoreographyParam* c = nullptr;
      for (const ChoreographyParam& cp : kParams) {
        if (cp.name == name) c = &cp;
      }
      if (c) {
        if (!std::isfinite(value) || value < c->min || value > c->max) {
          return fail("parameter " + name + fmt::format(" = {:g} is out of range [{:g}, {:g}]", value, c->min, c->max));
        }
        continue;
      }
      bool known = false;
      for (int q = 0; q < kPoserCount - 1; ++q) {
        PoserParams one{{name, value}};
        if (!check_poser_params(static_cast<Poser>(q), one)) known = true;
        for (const PoserParam& pp : poser_params(static_cast<Poser>(q))) {
          if (pp.name == name && !known) return fail(*check_poser_params(static_cast<Poser>(q), one));
        }
      }
      if (!known) return fail("unknown parameter \"" + name + "\" (see docs/choreography.md)");
    }
    if (!std::isfinite(item.duration) || item.duration < 0.0) return fail("duration must be >= 0 seconds");
    return true;
  }

  void start() {
    const Pole& lp = *perf_.find_pole(perf_.start_left_pole);
    const Pole& rp = *perf_.find_pole(perf_.start_right_pole);
    const float yaw = perf_.start_yaw;
    st_.yaw = yaw;
    const float spacing = poser_param(Poser::PF3, {}, "spacing");
    FootState none;
    st_.feet[0] = {sole_on_pole(lp, Side::left, none, yaw, spacing), yaw, lp.id};
    st_.feet[1] = {sole_on_pole(rp, Side::right, none, yaw, spacing), yaw, rp.id};
    if (lp.id == rp.id) {
      const glm::vec3 left = rotate_yaw(yaw, {spacing * 0.5f, 0.0f, 0.0f});
      st_.feet[0].sole += left;
      st_.feet[1].sole -= left;
    }
    st_.pelvis = glm::vec3(0.5f * (st_.feet[0].sole + st_.feet[1].sole));
    for (Side s : {Side::left, Side::right}) {
      Key k;
      k.poser = Poser::PF3;
      k.position = st_.foot(s).sole;
      k.yaw = yaw;
      k.pole = st_.foot(s).pole;
      for (const PoserParam& d : poser_params(Poser::PF3)) k.params[std::string(d.name)] = d.value;
      tl_.track(foot_track(s)).keys.push_back(k);
    }
    const PoserParams centre{{"shift", 0.0f}};
    PoserJob pelvis;
    pelvis.poser = Poser::PT1;
    pelvis.params = &centre;
    if (!pose(pelvis, 0.0)) {
      error_->message = "start: " + error_->message;
      return;
    }
    for (Side s : {Side::left, Side::right}) {
      PoserJob hand;
      hand.poser = Poser::PH2;
      hand.side = s;
      pose(hand, 0.0, nullptr, nullptr, Interp::bezier, groups_);
    }
    ++groups_;
  }

  const Pole* pole_or_fail(int id) {
    const Pole* p = perf_.find_pole(id);
    if (!p) fail("unknown pole " + std::to_string(id));
    return p;
  }

  // Duration scale so the item lasts item.duration (fixed_time of it is physics).
  bool scale_for(const RoutineItem& item, double natural, double fixed_time, double* scale) {
    *scale = 1.0;
    if (item.duration <= 0.0) return true;
    if (item.duration <= fixed_time + 0.05) {
      return fail(fmt::format("duration {:.2f} s is shorter than the flight ({:.2f} s) plus the other phases", item.duration,
                      fixed_time));
    }
    *scale = (item.duration - fixed_time) / natural;
    return true;
  }

  bool action(const RoutineItem& item) {
    if (!check_item_params(item)) return false;
    const ActionGraph& g = stance_graph();
    if (!g.find_action(item.name)) {
      std::string known;
      for (const GraphAction& a : g.actions) known += (known.empty() ? "" : ", ") + a.id + " " + a.name;
      return fail("unknown stance action (known: " + known + ")");
    }
    for (const auto& [kind, a] : g.jumps) {
      if (a == item.name) return fail("is a jump: write it as a jump item (\"" + kind + "\")");
    }
    const int left = item.left_pole >= 0 ? item.left_pole : st_.feet[0].pole;
    const int right = item.right_pole >= 0 ? item.right_pole : st_.feet[1].pole;
    const Pole* lp = pole_or_fail(left);
    const Pole* rp = lp ? pole_or_fail(right) : nullptr;
    if (!lp || !rp) return false;
    const bool left_moves = left != st_.feet[0].pole, right_moves = right != st_.feet[1].pole;
    if (item.name == "AS1" && (left_moves || right_moves)) return fail("AS1 (stand) keeps both feet where they are");
    if (item.name != "AS1") {
      if (left_moves && right_moves) return fail("moves both feet; use a jump to change both poles");
      if (!left_moves && !right_moves) return fail("needs a new pole for one foot (left_pole or right_pole)");
    }
    const Side free = left_moves ? Side::left : Side::right;
    st_.support = item.name == "AS1" ? st_.support : other(free);
    const Pole& target = *perf_.find_pole(free == Side::left ? left : right);

    // The heading at the end: given, or square to the line between the final feet.
    float heading = st_.yaw;
    if (item.params.count("heading")) {
      heading = deg_to_rad(item.params.at("heading"));
    } else if (item.name != "AS1") {
      FootState sup = st_.foot(st_.support);
      const glm::vec3 goal = sole_on_pole(target, free, sup, st_.yaw, poser_param(Poser::PF3, {}, "spacing"));
      const glm::vec3 l = free == Side::left ? goal : sup.sole, r = free == Side::left ? sup.sole : goal;
      if (auto h = heading_from_feet(l, r)) heading = *h;
    }
    heading = st_.yaw + std::remainder(heading - st_.yaw, 2.0f * kPi);

    std::vector<int> nodes;
    std::string err;
    if (!PlanJob{&g, prev_action_, item.name, &nodes, &err}.run()) return fail(err);
    double natural = 0.0;
    for (int n : nodes) natural += poser_duration(g.nodes[static_cast<size_t>(n)].posers[0].poser);
    double scale = 1.0;
    if (!scale_for(item, natural, 0.0, &scale)) return false;

    double t = body_t_;
    for (size_t i = 0; i < nodes.size(); ++i) {
      const GraphNode& node = g.nodes[static_cast<size_t>(nodes[i])];
      PoserParams params = merged(item, node);
      for (const GraphPoser& gp : node.posers) {
        PoserJob job;
        job.poser = gp.poser;
        job.side = gp.side;
        job.params = &params;
        job.time = t + poser_duration(gp.poser) * scale;
        switch (gp.poser) {
          case Poser::PT1:
            if (i + 1 == nodes.size()) {
              params["shift"] = 0.0f;  // the end: pelvis to the middle of the next start
              job.target_yaw = heading;
            }
            break;
          case Poser::PT2:
          case Poser::PF2:
            if (item.name != "AS1") job.target_pole = target.id;
            break;
          case Poser::PT3:
            job.target_pole = target.id;
            job.target_yaw = heading;
            break;
          case Poser::PF1:
            if (st_.foot(free).pole == target.id) {
              // After the foot is placed: the support foot pivots to the new heading.
              job.side = st_.support;
              job.target = st_.foot(st_.support).sole;
              job.target_yaw = heading;
            } else {
              job.target_pole = target.id;
              job.target_yaw = heading;
            }
            break;
          case Poser::PF3:
            job.target_pole = target.id;
            job.target_yaw = heading;
            break;
          default:
            break;
        }
        if (!pose(job, t)) return false;
        t = job.time;
      }
    }
    body_t_ = t;
    prev_action_ = item.name;
    return true;
  }

  bool jump(const RoutineItem& item) {
    if (!check_item_params(item)) return false;
    const ActionGraph& g = stance_graph();
    const auto kind = g.jumps.find(item.name);
    if (kind == g.jumps.end()) {
      std::string known;
      for (const auto& [k, a] : g.jumps) known += (known.empty() ? "" : ", ") + k;
      return fail("unknown jump kind (known: " + known + ")");
    }
    if (!std::isfinite(item.jump.v0) || !(item.jump.v0 > 0.0f)) return fail("jump v0 must be > 0 m/s");
    const int left = item.left_pole >= 0 ? item.left_pole : st_.feet[0].pole;
    const int right = item.right_pole >= 0 ? item.right_pole : st_.feet[1].pole;
    const Pole* lp = pole_or_fail(left);
    const Pole* rp = lp ? pole_or_fail(right) : nullptr;
    if (!lp || !rp) return false;
    const PoserParams& ip = item.params;

    // Landing feet and heading.
    const float spacing = poser_param(Poser::PF3, {}, "spacing");
    std::array<FootState, 2> land;
    float heading = st_.yaw;
    if (left != right) {
      if (auto h = heading_from_feet(lp->top(), rp->top())) heading = *h;
    }
    if (ip.count("heading")) heading = deg_to_rad(ip.at("heading"));
    heading = st_.yaw + std::remainder(heading - st_.yaw, 2.0f * kPi);
    land[0] = {lp->top(), heading, lp->id};
    land[1] = {rp->top(), heading, rp->id};
    if (left == right) {
      const glm::vec3 off = rotate_yaw(heading, {spacing * 0.5f, 0.0f, 0.0f});
      land[0].sole += off;
      land[1].sole -= off;
    }
    const std::array<FootState, 2> takeoff = st_.feet;

    // The arc: pelvis at take-off and at landing contact.
    auto pelvis_over = [&](const std::array<FootState, 2>& feet, float yaw, float ext) -> std::optional<glm::vec3> {
      const glm::vec2 at = (xz(feet[0].sole) + xz(feet[1].sole)) * 0.5f;
      const auto yl = pelvis_height_for(sk_, at, yaw, Side::left, feet[0], ext);
      const auto yr = pelvis_height_for(sk_, at, yaw, Side::right, feet[1], ext);
      if (!yl || !yr) return std::nullopt;
      return glm::vec3(at.x, std::min(*yl, *yr), at.y);
    };
    const auto p0 = pelvis_over(takeoff, st_.yaw, choreo_param(ip, "takeoff_extension"));
    const auto p1 = pelvis_over(land, heading, choreo_param(ip, "landing_extension"));
    if (!p0) return fail("the take-off feet are too far apart to jump from");
    if (!p1) return fail("the landing " + poles_text(left, right) + " are too far apart to land on");
    const double distance = glm::length(xz(*p1) - xz(*p0));
    const double rise = double(p1->y) - double(p0->y);
    JumpSolution sol;
    JumpJob solve{distance, rise, item.jump.v0, perf_.g, &sol};
    if (!solve.run()) {
      return fail(unreachable_jump_message(poles_text(takeoff[0].pole, takeoff[1].pole),
                                           poles_text(left, right), distance, rise, item.jump.v0, perf_.g));
    }
    const JumpArc& arc = item.jump.high_arc ? sol.high : sol.low;
    const double flight = arc.flight_time;
    if (rise > 0.0 && arc.apex_time >= flight) {
      // Still rising at contact: the feet would come up into the side of the pole.
      return fail(std::string("the ") + (item.jump.high_arc ? "high" : "low") + fmt::format(" arc at v0 {:.2f} m/s", item.jump.v0) +
                  " reaches " + poles_text(left, right) + " while still rising; use the high arc or a lower v0" +
                  fmt::format(" (least v0 {:.2f} m/s)", sol.least_v0));
    }
    double t_mid = arc.apex_time > 0.0 ? arc.apex_time : 0.5 * flight;
    t_mid = std::clamp(t_mid, 0.25 * flight, 0.75 * flight);
    const glm::dvec3 acc(0.0, -perf_.g, 0.0);
    const glm::dvec3 v = (glm::dvec3(*p1) - glm::dvec3(*p0)) / flight - acc * (0.5 * flight);
    const glm::vec3 p_mid = glm::vec3(glm::dvec3(*p0) + v * t_mid + acc * (0.5 * t_mid * t_mid));
    const float u_mid = static_cast<float>(t_mid / flight);

    std::vector<int> nodes;
    std::string err;
    if (!PlanJob{&g, prev_action_, kind->second, &nodes, &err}.run()) return fail(err);
    int group_nodes = 0;
    for (int n : nodes) group_nodes += g.nodes[static_cast<size_t>(n)].posers.size() > 1 ? 1 : 0;
    if (group_nodes != 3) {
      return fail(g.file + ": a jump plan needs 3 concurrent groups (take-off, apex, landing), got " +
                  std::to_string(group_nodes));
    }
    const double anticipate = choreo_param(ip, "anticipate"), recover = choreo_param(ip, "recover");
    const double natural = 2 * poser_duration(Poser::PT1) + anticipate + choreo_param(ip, "push") + recover;
    double scale = 1.0;
    if (!scale_for(item, natural, flight, &scale)) return false;

    double t = body_t_;
    double anticipate_start = t, t_takeoff = 0, t_landing = 0, t_recover = 0;
    int group_index = 0;
    bool after_groups = false;
    for (size_t i = 0; i < nodes.size(); ++i) {
      const GraphNode& node = g.nodes[static_cast<size_t>(nodes[i])];
      PoserParams params = merged(item, node);
      if (node.posers.size() > 1) {
        // One concurrent group: every poser keyed at one time.
        const double key_t = group_index == 0   ? t + choreo_param(ip, "push") * scale
                             : group_index == 1 ? t_takeoff + t_mid
                                                : t_takeoff + flight;
        const double start_t = t;
        const int group = groups_++;
        const Interp interp = group_index < 2 ? Interp::ballistic : Interp::bezier;
        for (const GraphPoser& gp : node.posers) {
          PoserJob job;
          job.poser = gp.poser;
          job.side = gp.side;
          job.params = &params;
          job.time = key_t;
          if (gp.poser == Poser::PT3) {
            job.target = group_index == 0 ? *p0 : group_index == 1 ? p_mid : *p1;
            job.target_yaw = group_index == 0 ? st_.yaw : group_index == 1 ? lerp_yaw(st_.yaw, heading, u_mid) : heading;
          } else if (gp.poser == Poser::PF1 && gp.side) {
            const size_t s = static_cast<size_t>(*gp.side);
            if (group_index == 0) {
              job.target = takeoff[s].sole;
              job.target_yaw = takeoff[s].yaw;
            } else if (group_index == 1) {
              // The leg offsets in the heading frame, blended and turned with the body,
              // so the feet turn with a spinning jump instead of crossing.
              const float yaw0 = st_.yaw, yaw_mid = lerp_yaw(st_.yaw, heading, u_mid);
              const glm::vec3 off0 = rotate_yaw(-yaw0, *p0 - takeoff[s].sole);
              const glm::vec3 off1 = rotate_yaw(-heading, *p1 - land[s].sole);
              job.target = p_mid - rotate_yaw(yaw_mid, off0 + (off1 - off0) * u_mid) +
                           glm::vec3(0.0f, choreo_param(ip, "tuck_height"), 0.0f);
              job.target_yaw = lerp_yaw(takeoff[s].yaw, heading, u_mid);
            } else {
              job.target = land[s].sole;
              job.target_yaw = heading;
            }
          } else {
            return fail(g.file + ": node \"" + node.id + "\": a jump group holds PF1(L), PF1(R) and PT3 only");
          }
          // The pelvis must not be moved before the group keys the feet: key it last.
          if (!pose(job, start_t, nullptr, nullptr, interp, group)) return false;
        }
        if (group_index == 0) t_takeoff = key_t;
        if (group_index == 2) t_landing = key_t;
        t = key_t;
        ++group_index;
        after_groups = group_index == 3;
        continue;
      }
      const Poser p = node.posers[0].poser;
      PoserJob job;
      job.poser = p;
      job.side = node.posers[0].side;
      job.params = &params;
      Interp interp = Interp::bezier;
      if (p == Poser::PT1) {
        params["shift"] = 0.0f;
        job.time = t + poser_duration(p) * scale;
        if (i + 1 == nodes.size()) job.target_yaw = heading;
      } else if (p == Poser::PT2 && group_index == 0) {
        params.try_emplace("depth", 0.14f);
        job.time = t + anticipate * scale;
        anticipate_start = t;
      } else if (p == Poser::PT3 && after_groups) {
        // Recover: back to standing height over the landing feet.
        const auto stand = pelvis_over(land, heading, poser_param(Poser::PT1, {}, "extension"));
        if (!stand) return fail("cannot stand on the landing " + poles_text(left, right));
        job.target = *stand;
        job.target_yaw = heading;
        job.time = t + recover * scale;
      } else {
        job.time = t + poser_duration(p) * scale;
      }
      if (!pose(job, t, nullptr, nullptr, interp)) return false;
      // Push off: accelerate into the take-off rather than stopping at it.
      if (p == Poser::PT2) tl_.track(TrackId::pelvis).keys.back().ease = Ease::ease_in();
      if (p == Poser::PT3 && after_groups) t_recover = job.time;
      t = job.time;
    }
    st_.support = Side::left;
    JumpSpan span;
    span.anticipate_start = anticipate_start;
    span.takeoff = t_takeoff;
    span.landing = t_landing;
    span.recover_end = t_recover;
    span.routine_index = index_;
    span.from_pole = takeoff[0].pole;
    span.to_pole = left;
    tl_.jumps.push_back(span);
    body_t_ = t;
    prev_action_ = kind->second;
    return true;
  }

  bool gesture(const RoutineItem& item) {
    if (!check_item_params(item)) return false;
    const ActionGraph& g = hand_graph();
    if (!g.find_action(item.name)) {
      std::string known;
      for (const GraphAction& a : g.actions) known += (known.empty() ? "" : ", ") + a.id + " " + a.name;
      return fail("unknown gesture (known: " + known + ")");
    }
    std::vector<int> nodes;
    std::string err;
    if (!PlanJob{&g, prev_gesture_, item.name, &nodes, &err}.run()) return fail(err);
    double scale = 1.0;
    double natural = 0.0;
    for (int n : nodes) natural += poser_duration(g.nodes[static_cast<size_t>(n)].posers[0].poser);
    if (!scale_for(item, natural, 0.0, &scale)) return false;
    double t = std::max(hand_t_, body_t_);
    for (int n : nodes) {
      const GraphNode& node = g.nodes[static_cast<size_t>(n)];
      const PoserParams params = merged(item, node);
      for (const GraphPoser& gp : node.posers) {
        const double key_t = t + poser_duration(gp.poser) * scale;
        const int group = groups_++;
        for (Side s : {Side::left, Side::right}) {
          PoserJob job;
          job.poser = gp.poser;
          job.side = gp.side.value_or(s);
          job.params = &params;
          job.time = key_t;
          if (!pose(job, t, nullptr, nullptr, Interp::bezier, group)) return false;
        }
        t = key_t;
      }
    }
    hand_t_ = t;
    prev_gesture_ = item.name;
    return true;
  }
};

}  // namespace

std::span<const ChoreographyParam> choreography_params() { return kParams; }

double default_action_duration(std::string_view prev_action, std::string_view action) {
  const ActionGraph& g = stance_graph();
  std::vector<int> nodes;
  if (!PlanJob{&g, std::string(prev_action), std::string(action), &nodes, nullptr}.run()) return -1.0;
  double natural = 0.0;
  for (int n : nodes) natural += poser_duration(g.nodes[static_cast<size_t>(n)].posers[0].poser);
  return natural;
}

double default_jump_duration(double flight) {
  const PoserParams none;
  return 2 * poser_duration(Poser::PT1) + choreo_param(none, "anticipate") + choreo_param(none, "push") +
         choreo_param(none, "recover") + flight;
}

std::optional<ChoreographyError> generate_timeline(Performance& performance, const Skeleton& skeleton,
                                                   std::vector<ChoreographyState>* states) {
  try {
    Builder b(performance, performance.routine, skeleton);
    Timeline out;
    if (auto e = b.run(&out, states)) return e;
    performance.timeline = std::move(out);
    return std::nullopt;
  } catch (const std::exception& e) {
    // A broken shipped graph file: stance_graph() / hand_graph() throw with its message.
    return ChoreographyError{-1, e.what()};
  }
}

std::optional<ChoreographyError> generate_timeline(Performance& performance, const Skeleton& skeleton) {
  return generate_timeline(performance, skeleton, nullptr);
}

std::optional<ChoreographyError> regenerate_from(Performance& performance, const Skeleton& skeleton, size_t first,
                                                 std::vector<ChoreographyState>* states) {
  if (!states || states->size() != performance.routine.size() + 1 || first > performance.routine.size()) {
    // Nothing to resume from: the whole routine.
    return generate_timeline(performance, skeleton, states);
  }
  if (first == 0) return generate_timeline(performance, skeleton, states);
  const ChoreographyState& from = (*states)[first];
  Timeline kept;
  for (size_t t = 0; t < kept.tracks.size(); ++t) {
    const auto& keys = performance.timeline.tracks[t].keys;
    if (from.keys[t] > keys.size()) return generate_timeline(performance, skeleton, states);
    kept.tracks[t].keys.assign(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(from.keys[t]));
  }
  if (from.jumps > performance.timeline.jumps.size()) return generate_timeline(performance, skeleton, states);
  kept.jumps.assign(performance.timeline.jumps.begin(),
                    performance.timeline.jumps.begin() + static_cast<std::ptrdiff_t>(from.jumps));
  try {
    std::vector<ChoreographyState> fresh(states->begin(), states->end());
    Builder b(performance, performance.routine, skeleton);
    Timeline out;
    if (auto e = b.resume(first, from, std::move(kept), &out, &fresh)) return e;
    performance.timeline = std::move(out);
    *states = std::move(fresh);
    return std::nullopt;
  } catch (const std::exception& e) {
    return ChoreographyError{-1, e.what()};
  }
}

std::optional<ChoreographyError> generate_item(const Performance& stage, const RoutineItem& item, int routine_index,
                                               const Skeleton& skeleton, ChoreographyState& state, Timeline& timeline) {
  try {
    Builder b(stage, std::span<const RoutineItem>(&item, 1), skeleton, routine_index);
    return b.one(state, timeline);
  } catch (const std::exception& e) {
    return ChoreographyError{-1, e.what()};
  }
}

std::optional<ChoreographyState> start_state(const Performance& stage, const Skeleton& skeleton, Timeline* keys) {
  try {
    Performance empty = stage_of(stage);
    std::vector<ChoreographyState> states;
    if (generate_timeline(empty, skeleton, &states)) return std::nullopt;
    if (keys) *keys = std::move(empty.timeline);
    return states.front();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<ChoreographyError> generate_timeline(Performance& performance) {
  static const Skeleton skeleton;
  return generate_timeline(performance, skeleton);
}

std::optional<std::string> check_reach(const Performance& perf, const Skeleton& sk, double step) {
  return check_reach(perf, sk, step, 0.0, perf.timeline.duration());
}

std::optional<std::string> check_reach(const Performance& perf, const Skeleton& sk, double step, double t0, double t1) {
  const Timeline& tl = perf.timeline;
  if (!(step > 0.0)) return "check_reach: step must be > 0";
  std::vector<double> times;
  for (double i = std::max(0.0, std::ceil(t0 / step - 1e-9));; i += 1.0) {
    const double t = i * step;
    if (t > t1 + 1e-9) break;
    times.push_back(t);
  }
  for (const Track& tr : tl.tracks) {
    for (const Key& k : tr.keys) {
      if (k.time >= t0 - 1e-9 && k.time <= t1 + 1e-9) times.push_back(k.time);
    }
  }
  const float leg = leg_length(sk), arm = arm_length(sk);
  const float leg_fold = std::fabs(sk.bone_length(joint::left_knee) - sk.bone_length(joint::left_ankle)) + 0.01f;
  const float arm_fold = std::fabs(sk.bone_length(joint::left_elbow) - sk.bone_length(joint::left_wrist)) + 0.01f;
  const auto& pelvis_keys = tl.track(TrackId::pelvis).keys;
  for (double t : times) {
    if (!pelvis_keys.empty()) {
      const TrackValue pelvis = evaluate_track(pelvis_keys, t, perf.g);
      for (Side s : {Side::left, Side::right}) {
        const auto& keys = tl.track(s == Side::left ? TrackId::left_foot : TrackId::right_foot).keys;
        if (keys.empty()) continue;
        const TrackValue foot = evaluate_track(keys, t, perf.g);
        const float d = leg_distance(sk, pelvis.position, pelvis.yaw, s, foot.position, foot.yaw);
        if (d > 0.97f * leg + 1e-4f || d < leg_fold) {
          return std::string(s == Side::left ? "left" : "right") + fmt::format(" leg at t = {:.3f} s: {:.3f} of its length", t, d / leg);
        }
      }
    }
    for (Side s : {Side::left, Side::right}) {
      const auto& keys = tl.track(s == Side::left ? TrackId::left_hand : TrackId::right_hand).keys;
      if (keys.empty()) continue;
      const glm::vec3 palm = evaluate_track(keys, t, perf.g).position;
      const float d = glm::length(palm - shoulder_in_heading_frame(sk, s));
      const float grip = glm::length(sk.grip_offset(s));
      if (d + grip > 0.97f * arm + 1e-4f || d - grip < arm_fold) {
        return std::string(s == Side::left ? "left" : "right") +
               fmt::format(" arm at t = {:.3f} s: palm {:.3f} m from the shoulder (arm {:.3f} m)", t, d, arm);
      }
    }
  }
  return std::nullopt;
}

}  // namespace meihua
