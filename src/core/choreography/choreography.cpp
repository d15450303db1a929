#include "core/choreography/choreography.h"

#include "core/choreography/action_graph.h"
#include "core/choreography/jump.h"
#include "core/choreography/posers.h"
#include "core/rhythm/rhythm.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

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
      : perf_(perf), routine_(routine), first_index_(first_index), sk_(sk), tempo_(performance_tempo(perf)) {}

  // What generation gave each item (routine_.size() entries once run).
  std::vector<ItemReport> reports;

  // The whole routine from the start stance; `states` (optional) gets the generator's
  // state before every item and at the end.
  std::optional<Error> run(Timeline* out, std::vector<ChoreographyState>* states) {
    if (auto e = check_stage()) return e;
    start();
    if (error_) return error_;
    return run_from(0, out, states);
  }

  // Items [begin, end) from the state `from` onto `timeline` (which holds the keys
  // before it); the reach check covers the whole result.
  std::optional<Error> resume(size_t begin, const ChoreographyState& from, Timeline timeline, Timeline* out,
                                          std::vector<ChoreographyState>* states) {
    if (auto e = check_stage()) return e;
    load(from);
    tl_ = std::move(timeline);
    return run_from(begin, out, states);
  }

  // One item, no reach check (the caller checks the interval it cares about).
  std::optional<Error> one(ChoreographyState& state, Timeline& timeline) {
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
  std::optional<Error> error_;
  TempoMap tempo_;             // the performance's, or the default tempo
  float x_ = 1.0f;             // the exaggeration the current item is generated with
  std::string clamp_note_;     // what the current item's exaggeration had to clamp
  ItemReport cur_;             // the current item's report

  std::optional<Error> run_from(size_t begin, Timeline* out, std::vector<ChoreographyState>* states) {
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
      return Error("generated keys fail the reach check: " + bad->message);
    }
    *out = std::move(check.timeline);
    return std::nullopt;
  }

  // One item with the exaggeration it asks for; where the rig cannot reach that pose
  // (a poser fails or the item's keys fail the reach check) the factor is clamped to
  // the largest that works, between 1 and the asked one, and the item's report says so.
  bool item(size_t i) {
    index_ = first_index_ + static_cast<int>(i);
    const RoutineItem& it = routine_[i];
    if (reports.size() < routine_.size()) reports.resize(routine_.size());
    const float asked = item_exaggeration(perf_, it);
    if (asked == 1.0f) return item_at(it, 1.0f, i);
    ChoreographyState before;
    save(before);
    std::string why;
    if (item_at(it, asked, i) && (why = item_reach()).empty()) return true;
    if (why.empty() && error_) why = error_->message.substr(error_->message.find(": ") + 2);
    float good = 1.0f, bad = asked;
    for (int step = 0; step < 7; ++step) {
      const float mid = 0.5f * (good + bad);
      restore(before);
      if (item_at(it, mid, i) && item_reach().empty()) {
        good = mid;
      } else {
        bad = mid;
      }
    }
    restore(before);
    error_.reset();
    if (!item_at(it, good, i)) return false;
    ItemReport& r = reports[i];
    r.clamp = fmt::format("exaggeration {:.2f} clamped to {:.2f}: ", asked, good) + why +
              (r.clamp.empty() ? std::string() : "; " + r.clamp);
    return true;
  }

  // Generates item `it` (index i) at exaggeration x; fills reports[i].
  bool item_at(const RoutineItem& it, float x, size_t i) {
    x_ = x;
    clamp_note_.clear();
    cur_ = ItemReport{};
    bool ok = false;
    switch (it.kind) {
      case RoutineItem::Kind::action: ok = action(it); break;
      case RoutineItem::Kind::jump: ok = jump(it); break;
      case RoutineItem::Kind::gesture: ok = gesture(it); break;
      default: return fail("unknown item kind");
    }
    cur_.exaggerate = x;
    cur_.clamp = clamp_note_;
    reports[i] = cur_;
    return ok;
  }

  // The reach check over the current item's interval ("" when it passes).
  std::string item_reach() {
    Performance check;
    check.fps = perf_.fps;
    check.g = perf_.g;
    check.timeline = std::move(tl_);
    auto bad = check_reach(check, sk_, 1.0 / std::max(perf_.fps, 1.0), cur_.start, cur_.end);
    tl_ = std::move(check.timeline);
    return bad ? bad->message : std::string();
  }

  // Back to the generator state `s` saved by save() during this run (keys after it dropped).
  void restore(const ChoreographyState& s) {
    for (size_t t = 0; t < s.keys.size(); ++t) tl_.tracks[t].keys.resize(s.keys[t]);
    tl_.jumps.resize(s.jumps);
    load(s);
  }

  // The generator fields a ChoreographyState keeps, and their copies in `s`.
  static auto state_fields(auto& self) {
    return std::tie(self.st_, self.body_t_, self.hand_t_, self.prev_action_, self.prev_gesture_, self.groups_);
  }
  static auto saved_fields(auto& s) { return std::tie(s.pose, s.body_t, s.hand_t, s.prev_action, s.prev_gesture, s.groups); }
  void save(ChoreographyState& s) const {
    saved_fields(s) = state_fields(*this);
    for (size_t t = 0; t < s.keys.size(); ++t) s.keys[t] = tl_.tracks[t].keys.size();
    s.jumps = tl_.jumps.size();
  }
  void load(const ChoreographyState& s) { state_fields(*this) = saved_fields(s); }

  bool fail(const std::string& what) {
    std::string label = "routine[" + std::to_string(index_) + "]";
    if (index_ >= first_index_ && index_ - first_index_ < static_cast<int>(routine_.size())) {
      const RoutineItem& item = routine_[static_cast<size_t>(index_ - first_index_)];
      label += " (" + std::string(routine_kind_name(item.kind)) + " " + item.name + ")";
    }
    error_ = routine_error(index_, label + ": " + what);
    return false;
  }

  std::optional<Error> check_stage() {
    if (!(perf_.fps > 0.0) || !std::isfinite(perf_.fps)) return Error("fps must be > 0");
    if (!(perf_.g > 0.0) || !std::isfinite(perf_.g)) return Error("g must be > 0");
    std::set<int> ids;
    for (size_t i = 0; i < perf_.poles.size(); ++i) {
      const Pole& p = perf_.poles[i];
      const std::string where = "poles[" + std::to_string(i) + "] (id " + std::to_string(p.id) + "): ";
      if (p.id < 0 || !ids.insert(p.id).second) return Error(where + "ids must be unique and >= 0");
      if (!std::isfinite(p.ground.x) || !std::isfinite(p.ground.y) || !(p.height > 0.0f) || !(p.radius > 0.0f) ||
          !std::isfinite(p.height) || !std::isfinite(p.radius)) {
        return Error(where + "needs a finite ground position and height, radius > 0");
      }
    }
    for (int id : {perf_.start_left_pole, perf_.start_right_pole}) {
      if (!perf_.find_pole(id)) return Error("start pole " + std::to_string(id) + " is not on the stage");
    }
    if (!std::isfinite(perf_.start_yaw)) return Error("start_yaw must be finite");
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
    Error err;
    job.skeleton = &sk_;
    job.poles = perf_.poles;
    job.state = &st_;
    job.key = &key;
    job.track = &track;
    job.error = &err;
    if (!job.run()) return fail(err.message);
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
          if (pp.name == name && !known) return fail(check_poser_params(static_cast<Poser>(q), one)->message);
        }
      }
      if (!known) return fail("unknown parameter \"" + name + "\" (see docs/choreography.md)");
    }
    if (!std::isfinite(item.beats) || item.beats < 0.0) return fail("length must be >= 0 beats");
    if (!std::isfinite(item.exaggerate) || item.exaggerate < 0.0f || item.exaggerate > kMaxExaggeration) {
      return fail(fmt::format("exaggeration {:g} is outside [0, {:g}]", item.exaggerate, kMaxExaggeration));
    }
    const ItemTiming& tm = item.timing;
    for (double w : {tm.anticipation, tm.action, tm.reaction, tm.hold}) {
      if (!std::isfinite(w) || w < 0.0) return fail("timing: phase weights must be >= 0");
    }
    if (!std::isfinite(tm.accent) || !std::isfinite(tm.swing) || std::fabs(tm.swing) > kMaxSwing) {
      return fail(fmt::format("timing: swing {:g} is outside [-{:g}, {:g}] of a beat", tm.swing, kMaxSwing, kMaxSwing));
    }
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

  // ---- rhythm: how an item's time divides among its phases ---------------------------

  // Per phase (anticipation, action, reaction): a key's time from its predecessor is the
  // poser's default times `scale`; `pause` is still time before the phase's first key
  // (all of a phase's time when it has no keys); `hold` still time after the last key.
  struct Phases {
    std::array<double, 3> scale{1.0, 1.0, 1.0};
    std::array<double, 3> pause{0.0, 0.0, 0.0};
    double hold = 0.0;
  };

  // The phases of `item` starting at t0: `n` the design seconds of each phase's keys,
  // `flight` physics seconds at the end of the action phase (a jump's). With the
  // default length and timing every scale is 1 (the posers' defaults).
  bool plan_phases(const RoutineItem& item, double t0, const std::array<double, 3>& n, double flight, Phases* out) {
    *out = Phases{};
    const ItemTiming& tm = item.timing;
    if (item.beats <= 0.0 && tm.is_default()) return true;
    const double natural = n[0] + n[1] + n[2];
    const double total = item.beats > 0.0 ? beats_to_seconds(tempo_, t0, item.beats) : natural + flight;
    if (total <= flight + 0.05) {
      return fail(fmt::format("length {:.2f} beats ({:.2f} s) is shorter than the flight ({:.2f} s) plus the other phases",
                      item.beats, total, flight));
    }
    const double ground = total - flight;
    std::array<double, 4> w = {tm.anticipation, tm.action, tm.reaction, tm.hold};
    const bool weighted = w[0] + w[1] + w[2] + w[3] > 0.0;
    if (!weighted) w = {n[0], n[1], n[2], 0.0};
    std::array<double, 4> s{};
    if (!weighted && tm.accent < 0.0 && tm.swing == 0.0) {
      // The design's proportions: one scale (exactly what a length alone always gave).
      const double scale = ground / natural;
      out->scale = {scale, scale, scale};
      return true;
    }
    auto split = [](double time, double a, double b, double na, double nb, double* sa, double* sb) {
      if (a + b <= 0.0) {
        a = na;
        b = nb;
      }
      if (a + b <= 0.0) {
        a = 0.0;
        b = 1.0;
      }
      *sa = time * a / (a + b);
      *sb = time - *sa;
    };
    if (tm.accent >= 0.0) {
      if (item.beats > 0.0 && tm.accent > item.beats + 1e-9) {
        return fail(fmt::format("timing: the accent at beat {:g} is past the item's end ({:g} beats)", tm.accent, item.beats));
      }
      const double at = tm.accent + tm.swing;
      if (at <= 0.0) return fail(fmt::format("timing: the accent at beat {:g} (swing {:g}) leaves no time before it", tm.accent, tm.swing));
      const double pre = beats_to_seconds(tempo_, t0, at) - flight;
      const double post = total - flight - pre;
      if (pre < 0.05) {
        return fail(fmt::format("timing: the accent at beat {:g} comes {:.2f} s after the start; the flight alone takes {:.2f} s",
                        tm.accent, pre + flight, flight));
      }
      if (post < -1e-9) {
        return fail(fmt::format("timing: the accent at beat {:g} (swing {:g}) is past the item's end", tm.accent, tm.swing));
      }
      split(pre, w[0], w[1], n[0], n[1], &s[0], &s[1]);
      // After the accent: the reaction's keys need time; the rest is hold.
      if (w[2] + w[3] <= 0.0 && n[2] <= 0.0) {
        s[2] = 0.0;
        s[3] = std::max(post, 0.0);
      } else {
        split(std::max(post, 0.0), w[2], w[3], n[2], 0.0, &s[2], &s[3]);
      }
    } else {
      const double sum = w[0] + w[1] + w[2] + w[3];
      for (size_t k = 0; k < 4; ++k) s[k] = ground * w[k] / sum;
      if (tm.swing != 0.0) {
        const double d = tm.swing * 60.0 / tempo_.bpm_at_time(t0);
        const double pre = s[0] + s[1], post = s[2] + s[3];
        if (pre + d < 0.05 || post - d < 0.0) {
          return fail(fmt::format("timing: a swing of {:g} beats leaves no time {} the accent", tm.swing,
                                  d < 0.0 ? "before" : "after"));
        }
        for (size_t k = 0; k < 2; ++k) s[k] *= (pre + d) / pre;
        if (post > 0.0) {
          for (size_t k = 2; k < 4; ++k) s[k] *= (post - d) / post;
        }
      }
    }
    static const char* names[3] = {"anticipation", "action", "reaction"};
    for (size_t k = 0; k < 3; ++k) {
      if (n[k] > 0.0) {
        if (s[k] < 1e-3) return fail(std::string("timing leaves no time for the ") + names[k] + " (its keys need some)");
        out->scale[k] = s[k] / n[k];
      } else {
        out->pause[k] = s[k];
      }
    }
    out->hold = s[3];
    return true;
  }

  // ---- exaggeration ------------------------------------------------------------------

  // Scales the node's posers' amplitude parameters in `params` by the item's factor.
  void amplify(const GraphNode& node, PoserParams& params) {
    if (x_ == 1.0f) return;
    for (const GraphPoser& gp : node.posers) exaggerate_params(gp.poser, params, x_, &clamp_note_);
  }
  void note(const std::string& what) {
    if (clamp_note_.find(what) != std::string::npos) return;
    clamp_note_ += (clamp_note_.empty() ? "" : "; ") + what;
  }
  // After a PT2 key: the crouch the legs allowed, when less than the exaggerated depth.
  void check_crouch(const glm::vec3& before, const PoserParams& params, int target_pole) {
    if (x_ <= 1.0f || target_pole >= 0) return;
    const float asked = poser_param(Poser::PT2, params, "depth");
    const float got = before.y - st_.pelvis.y;
    if (got < asked - 0.005f) {
      note(fmt::format("crouch {:.2f} m reached of the {:.2f} m asked (the legs fold no further)", got, asked));
    }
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
    Error err;
    if (!PlanJob{&g, prev_action_, item.name, &nodes, &err}.run()) return fail(err.message);
    // Phases: before the free foot moves (anticipation), up to its contact (action), after.
    std::vector<int> phase(nodes.size(), 1);
    {
      int contact = -1, first_foot = -1;
      for (size_t i = 0; i < nodes.size(); ++i) {
        const Poser p = g.nodes[static_cast<size_t>(nodes[i])].posers[0].poser;
        if (p == Poser::PF3) contact = static_cast<int>(i);
      }
      for (int i = 0; i < contact; ++i) {
        const Poser p = g.nodes[static_cast<size_t>(nodes[static_cast<size_t>(i)])].posers[0].poser;
        if (first_foot < 0 && (p == Poser::PF1 || p == Poser::PF2)) first_foot = i;
      }
      if (first_foot < 0) first_foot = contact;
      for (int i = 0; i < static_cast<int>(nodes.size()) && contact >= 0; ++i) {
        phase[static_cast<size_t>(i)] = i < first_foot ? 0 : i <= contact ? 1 : 2;
      }
    }
    std::array<double, 3> natural{};
    for (size_t i = 0; i < nodes.size(); ++i) {
      natural[static_cast<size_t>(phase[i])] += poser_duration(g.nodes[static_cast<size_t>(nodes[i])].posers[0].poser);
    }
    Phases ph;
    if (!plan_phases(item, body_t_, natural, 0.0, &ph)) return false;

    double t = body_t_;
    cur_.start = t;
    int last_phase = -1;
    for (size_t i = 0; i < nodes.size(); ++i) {
      const GraphNode& node = g.nodes[static_cast<size_t>(nodes[i])];
      PoserParams params = merged(item, node);
      amplify(node, params);
      const size_t k = static_cast<size_t>(phase[i]);
      for (int skipped = last_phase + 1; skipped <= phase[i]; ++skipped) t += ph.pause[static_cast<size_t>(skipped)];
      last_phase = phase[i];
      for (const GraphPoser& gp : node.posers) {
        PoserJob job;
        job.poser = gp.poser;
        job.side = gp.side;
        job.params = &params;
        job.time = t + poser_duration(gp.poser) * ph.scale[k];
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
        const glm::vec3 pelvis_before = st_.pelvis;
        if (!pose(job, t)) return false;
        if (gp.poser == Poser::PT2) check_crouch(pelvis_before, params, job.target_pole);
        if (gp.poser == Poser::PF3) {
          cur_.accent = job.time;
          cur_.contacts.push_back(job.time);
        }
        t = job.time;
      }
    }
    for (int skipped = last_phase + 1; skipped <= 2; ++skipped) t += ph.pause[static_cast<size_t>(skipped)];
    t += ph.hold;
    body_t_ = t;
    cur_.end = t;
    prev_action_ = item.name;
    return true;
  }

  // ---- jumps: landing feet, the arc, the plan, then the keys ----------------------------

  // What one jump item needs once its landing and arc are known.
  struct JumpPlan {
    const ActionGraph* graph = nullptr;
    std::string action;                 // the graph action the jump kind plans
    int left = -1, right = -1;          // landing poles
    float heading = 0.0f;               // heading at landing
    std::array<FootState, 2> takeoff{}, land{};
    glm::vec3 p0{0.0f}, p1{0.0f};       // pelvis at take-off and at landing contact
    glm::vec3 p_mid{0.0f};              // pelvis at the apex group
    double flight = 0.0, t_mid = 0.0;   // flight seconds; apex group time after take-off
    float u_mid = 0.5f;                 // t_mid / flight
    std::vector<int> nodes;             // the planned graph nodes
    Phases phases;
  };

  // The pelvis above the middle of `feet` with the legs at `ext` of their length.
  std::optional<glm::vec3> pelvis_over(const std::array<FootState, 2>& feet, float yaw, float ext) const {
    return pelvis_over_feet(sk_, feet, yaw, ext);
  }

  // Step 1: the kind, the landing poles, feet and heading.
  bool jump_landing(const RoutineItem& item, JumpPlan& jp) {
    const ActionGraph& g = stance_graph();
    jp.graph = &g;
    const auto kind = g.jumps.find(item.name);
    if (kind == g.jumps.end()) {
      std::string known;
      for (const auto& [k, a] : g.jumps) known += (known.empty() ? "" : ", ") + k;
      return fail("unknown jump kind (known: " + known + ")");
    }
    jp.action = kind->second;
    if (!std::isfinite(item.jump.v0) || !(item.jump.v0 > 0.0f)) return fail("jump v0 must be > 0 m/s");
    jp.left = item.left_pole >= 0 ? item.left_pole : st_.feet[0].pole;
    jp.right = item.right_pole >= 0 ? item.right_pole : st_.feet[1].pole;
    const Pole* lp = pole_or_fail(jp.left);
    const Pole* rp = lp ? pole_or_fail(jp.right) : nullptr;
    if (!lp || !rp) return false;
    const PoserParams& ip = item.params;
    const float spacing = poser_param(Poser::PF3, {}, "spacing");
    float heading = st_.yaw;
    if (jp.left != jp.right) {
      if (auto h = heading_from_feet(lp->top(), rp->top())) heading = *h;
    }
    if (ip.count("heading")) heading = deg_to_rad(ip.at("heading"));
    jp.heading = st_.yaw + std::remainder(heading - st_.yaw, 2.0f * kPi);
    jp.land[0] = {lp->top(), jp.heading, lp->id};
    jp.land[1] = {rp->top(), jp.heading, rp->id};
    if (jp.left == jp.right) {
      const glm::vec3 off = rotate_yaw(jp.heading, {spacing * 0.5f, 0.0f, 0.0f});
      jp.land[0].sole += off;
      jp.land[1].sole -= off;
    }
    jp.takeoff = st_.feet;
    return true;
  }

  // Step 2: the ballistic arc between the pelvis at take-off and at landing contact.
  bool jump_arc(const RoutineItem& item, JumpPlan& jp) {
    const PoserParams& ip = item.params;
    const auto p0 = pelvis_over(jp.takeoff, st_.yaw, choreo_param(ip, "takeoff_extension"));
    const auto p1 = pelvis_over(jp.land, jp.heading, choreo_param(ip, "landing_extension"));
    if (!p0) return fail("the take-off feet are too far apart to jump from");
    if (!p1) return fail("the landing " + poles_text(jp.left, jp.right) + " are too far apart to land on");
    jp.p0 = *p0;
    jp.p1 = *p1;
    const double distance = glm::length(xz(*p1) - xz(*p0));
    const double rise = double(p1->y) - double(p0->y);
    JumpSolution sol;
    JumpJob solve{distance, rise, item.jump.v0, perf_.g, &sol};
    if (!solve.run()) {
      return fail(unreachable_jump_message(poles_text(jp.takeoff[0].pole, jp.takeoff[1].pole),
                                           poles_text(jp.left, jp.right), distance, rise, item.jump.v0, perf_.g));
    }
    const JumpArc& arc = item.jump.high_arc ? sol.high : sol.low;
    jp.flight = arc.flight_time;
    if (rise > 0.0 && arc.apex_time >= jp.flight) {
      // Still rising at contact: the feet would come up into the side of the pole.
      return fail(std::string("the ") + (item.jump.high_arc ? "high" : "low") + fmt::format(" arc at v0 {:.2f} m/s", item.jump.v0) +
                  " reaches " + poles_text(jp.left, jp.right) + " while still rising; use the high arc or a lower v0" +
                  fmt::format(" (least v0 {:.2f} m/s)", sol.least_v0));
    }
    double t_mid = arc.apex_time > 0.0 ? arc.apex_time : 0.5 * jp.flight;
    t_mid = std::clamp(t_mid, 0.25 * jp.flight, 0.75 * jp.flight);
    const glm::dvec3 acc(0.0, -perf_.g, 0.0);
    const glm::dvec3 v = (glm::dvec3(*p1) - glm::dvec3(*p0)) / jp.flight - acc * (0.5 * jp.flight);
    jp.p_mid = glm::vec3(glm::dvec3(*p0) + v * t_mid + acc * (0.5 * t_mid * t_mid));
    jp.t_mid = t_mid;
    jp.u_mid = static_cast<float>(t_mid / jp.flight);
    return true;
  }

  // Step 3: the graph plan (three concurrent groups) and the phases' times.
  bool jump_plan(const RoutineItem& item, JumpPlan& jp) {
    const ActionGraph& g = *jp.graph;
    Error err;
    if (!PlanJob{&g, prev_action_, jp.action, &jp.nodes, &err}.run()) return fail(err.message);
    int group_nodes = 0;
    for (int n : jp.nodes) group_nodes += g.nodes[static_cast<size_t>(n)].posers.size() > 1 ? 1 : 0;
    if (group_nodes != 3) {
      return fail(g.file + ": a jump plan needs 3 concurrent groups (take-off, apex, landing), got " +
                  std::to_string(group_nodes));
    }
    const PoserParams& ip = item.params;
    // Anticipation: the first shift and the lowering; action: the push (then the
    // flight, physics); reaction: the recovery and the last shift.
    const std::array<double, 3> natural = {poser_duration(Poser::PT1) + choreo_param(ip, "anticipate"),
                                           choreo_param(ip, "push"),
                                           choreo_param(ip, "recover") + poser_duration(Poser::PT1)};
    return plan_phases(item, body_t_, natural, jp.flight, &jp.phases);
  }

  // Step 4a: one concurrent group (take-off, apex or landing): every poser keyed at once.
  bool jump_group(const RoutineItem& item, const JumpPlan& jp, const GraphNode& node, PoserParams& params,
                  int group_index, double start_t, double key_t) {
    const int group = groups_++;
    const Interp interp = group_index < 2 ? Interp::ballistic : Interp::bezier;
    const float tuck = std::clamp(choreo_param(item.params, "tuck_height") * x_, 0.0f, 0.5f);
    if (x_ != 1.0f && choreo_param(item.params, "tuck_height") * x_ > 0.5f) note("jump tuck_height kept at 0.5 m");
    for (const GraphPoser& gp : node.posers) {
      PoserJob job;
      job.poser = gp.poser;
      job.side = gp.side;
      job.params = &params;
      job.time = key_t;
      if (gp.poser == Poser::PT3) {
        job.target = group_index == 0 ? jp.p0 : group_index == 1 ? jp.p_mid : jp.p1;
        job.target_yaw = group_index == 0   ? st_.yaw
                         : group_index == 1 ? lerp_yaw(st_.yaw, jp.heading, jp.u_mid)
                                            : jp.heading;
      } else if (gp.poser == Poser::PF1 && gp.side) {
        const size_t s = static_cast<size_t>(*gp.side);
        if (group_index == 0) {
          job.target = jp.takeoff[s].sole;
          job.target_yaw = jp.takeoff[s].yaw;
        } else if (group_index == 1) {
          // The leg offsets in the heading frame, blended and turned with the body,
          // so the feet turn with a spinning jump instead of crossing.
          const float yaw0 = st_.yaw, yaw_mid = lerp_yaw(st_.yaw, jp.heading, jp.u_mid);
          const glm::vec3 off0 = rotate_yaw(-yaw0, jp.p0 - jp.takeoff[s].sole);
          const glm::vec3 off1 = rotate_yaw(-jp.heading, jp.p1 - jp.land[s].sole);
          job.target = jp.p_mid - rotate_yaw(yaw_mid, off0 + (off1 - off0) * jp.u_mid) + glm::vec3(0.0f, tuck, 0.0f);
          job.target_yaw = lerp_yaw(jp.takeoff[s].yaw, jp.heading, jp.u_mid);
        } else {
          job.target = jp.land[s].sole;
          job.target_yaw = jp.heading;
        }
      } else {
        return fail(jp.graph->file + ": node \"" + node.id + "\": a jump group holds PF1(L), PF1(R) and PT3 only");
      }
      // The pelvis must not be moved before the group keys the feet: key it last.
      if (!pose(job, start_t, nullptr, nullptr, interp, group)) return false;
    }
    return true;
  }

  bool jump(const RoutineItem& item) {
    if (!check_item_params(item)) return false;
    JumpPlan jp;
    if (!jump_landing(item, jp) || !jump_arc(item, jp) || !jump_plan(item, jp)) return false;
    const ActionGraph& g = *jp.graph;
    const PoserParams& ip = item.params;
    const Phases& ph = jp.phases;
    const double anticipate = choreo_param(ip, "anticipate"), recover = choreo_param(ip, "recover");

    // Step 4: the keys, node by node.
    double t = body_t_ + ph.pause[0];
    cur_.start = body_t_;
    cur_.flight = jp.flight;
    double anticipate_start = t, t_takeoff = 0, t_landing = 0, t_recover = 0;
    int group_index = 0;
    bool after_groups = false;
    for (size_t i = 0; i < jp.nodes.size(); ++i) {
      const GraphNode& node = g.nodes[static_cast<size_t>(jp.nodes[i])];
      PoserParams params = merged(item, node);
      if (node.posers.size() > 1) {
        amplify(node, params);
        if (group_index == 0) t += ph.pause[1];
        const double key_t = group_index == 0   ? t + choreo_param(ip, "push") * ph.scale[1]
                             : group_index == 1 ? t_takeoff + jp.t_mid
                                                : t_takeoff + jp.flight;
        if (!jump_group(item, jp, node, params, group_index, t, key_t)) return false;
        if (group_index == 0) t_takeoff = key_t;
        if (group_index == 2) t_landing = key_t;
        t = key_t;
        ++group_index;
        after_groups = group_index == 3;
        if (after_groups) t += ph.pause[2];
        continue;
      }
      const Poser p = node.posers[0].poser;
      PoserJob job;
      job.poser = p;
      job.side = node.posers[0].side;
      job.params = &params;
      const double scale = ph.scale[after_groups ? 2 : 0];
      if (p == Poser::PT1) {
        params["shift"] = 0.0f;
        job.time = t + poser_duration(p) * scale;
        if (i + 1 == jp.nodes.size()) job.target_yaw = jp.heading;
      } else if (p == Poser::PT2 && group_index == 0) {
        params.try_emplace("depth", 0.14f);  // the anticipation dip
        job.time = t + anticipate * scale;
        anticipate_start = t;
      } else if (p == Poser::PT3 && after_groups) {
        // Recover: back to standing height over the landing feet.
        const auto stand = pelvis_over(jp.land, jp.heading, poser_param(Poser::PT1, {}, "extension"));
        if (!stand) return fail("cannot stand on the landing " + poles_text(jp.left, jp.right));
        job.target = *stand;
        job.target_yaw = jp.heading;
        job.time = t + recover * scale;
      } else {
        job.time = t + poser_duration(p) * scale;
      }
      amplify(node, params);
      const glm::vec3 pelvis_before = st_.pelvis;
      if (!pose(job, t, nullptr, nullptr, Interp::bezier)) return false;
      if (p == Poser::PT2) check_crouch(pelvis_before, params, job.target_pole);
      // Push off: accelerate into the take-off rather than stopping at it.
      if (p == Poser::PT2) tl_.track(TrackId::pelvis).keys.back().ease = Ease::ease_in();
      if (p == Poser::PT3 && after_groups) t_recover = job.time;
      t = job.time;
    }
    st_.support = Side::left;
    tl_.jumps.push_back(JumpSpan{.anticipate_start = anticipate_start, .takeoff = t_takeoff, .landing = t_landing,
                                 .recover_end = t_recover, .routine_index = index_, .from_pole = jp.takeoff[0].pole,
                                 .to_pole = jp.left});
    t += ph.hold;
    body_t_ = t;
    cur_.end = t;
    cur_.accent = t_landing;
    cur_.contacts.push_back(t_landing);
    prev_action_ = jp.action;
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
    Error err;
    if (!PlanJob{&g, prev_gesture_, item.name, &nodes, &err}.run()) return fail(err.message);
    // Phases by key: the first anticipates, the last reacts, those between act (the
    // accent: the last of the action); one key is all action, two: anticipation, action.
    std::vector<std::pair<int, const GraphPoser*>> keys;  // node, poser
    for (int n : nodes) {
      for (const GraphPoser& gp : g.nodes[static_cast<size_t>(n)].posers) keys.push_back({n, &gp});
    }
    auto phase_of = [&](size_t k) -> size_t {
      if (keys.size() <= 1) return 1;
      if (k == 0) return 0;
      if (keys.size() >= 3 && k + 1 == keys.size()) return 2;
      return 1;
    };
    std::array<double, 3> natural{};
    for (size_t k = 0; k < keys.size(); ++k) natural[phase_of(k)] += poser_duration(keys[k].second->poser);
    double t = std::max(hand_t_, body_t_);
    Phases ph;
    if (!plan_phases(item, t, natural, 0.0, &ph)) return false;
    cur_.start = t;
    size_t last_phase = 0;
    t += ph.pause[0];
    for (size_t k = 0; k < keys.size(); ++k) {
      const GraphNode& node = g.nodes[static_cast<size_t>(keys[k].first)];
      const GraphPoser& gp = *keys[k].second;
      PoserParams params = merged(item, node);
      amplify(node, params);
      const size_t phase = phase_of(k);
      for (size_t s = last_phase + 1; s <= phase; ++s) t += ph.pause[s];
      last_phase = std::max(last_phase, phase);
      const double key_t = t + poser_duration(gp.poser) * ph.scale[phase];
      const int group = groups_++;
      for (Side s : {Side::left, Side::right}) {
        PoserJob job;
        job.poser = gp.poser;
        job.side = gp.side.value_or(s);
        job.params = &params;
        job.time = key_t;
        if (!pose(job, t, nullptr, nullptr, Interp::bezier, group)) return false;
      }
      if (phase == 1) cur_.accent = key_t;
      t = key_t;
    }
    for (size_t s = last_phase + 1; s <= 2; ++s) t += ph.pause[s];
    t += ph.hold;
    hand_t_ = t;
    cur_.end = t;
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

std::optional<Error> generate_timeline(Performance& performance, const Skeleton& skeleton,
                                                   std::vector<ChoreographyState>* states) {
  try {
    Builder b(performance, performance.routine, skeleton);
    Timeline out;
    if (auto e = b.run(&out, states)) return e;
    performance.timeline = std::move(out);
    performance.reports = std::move(b.reports);
    performance.reports.resize(performance.routine.size());
    return std::nullopt;
  } catch (const std::exception& e) {
    // A broken shipped graph file: stance_graph() / hand_graph() throw with its message.
    return Error(e.what());
  }
}

std::optional<Error> generate_timeline(Performance& performance, const Skeleton& skeleton) {
  return generate_timeline(performance, skeleton, nullptr);
}

std::optional<Error> regenerate_from(Performance& performance, const Skeleton& skeleton, size_t first,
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
    std::vector<ItemReport> reports = std::move(b.reports);
    reports.resize(performance.routine.size());
    for (size_t i = 0; i < first && i < performance.reports.size(); ++i) reports[i] = performance.reports[i];
    performance.reports = std::move(reports);
    *states = std::move(fresh);
    return std::nullopt;
  } catch (const std::exception& e) {
    return Error(e.what());
  }
}

std::optional<Error> generate_item(const Performance& stage, const RoutineItem& item, int routine_index,
                                               const Skeleton& skeleton, ChoreographyState& state, Timeline& timeline) {
  try {
    Builder b(stage, std::span<const RoutineItem>(&item, 1), skeleton, routine_index);
    return b.one(state, timeline);
  } catch (const std::exception& e) {
    return Error(e.what());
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

std::optional<Error> generate_timeline(Performance& performance) {
  static const Skeleton skeleton;
  return generate_timeline(performance, skeleton);
}

std::optional<Error> check_reach(const Performance& perf, const Skeleton& sk, double step) {
  return check_reach(perf, sk, step, 0.0, perf.timeline.duration());
}

std::optional<Error> check_reach(const Performance& perf, const Skeleton& sk, double step, double t0, double t1) {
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
