// The generator's frame: running the items (with the exaggeration clamped to what the
// rig reaches), the state between items, checking the stage and an item's parameters,
// the start stance, and appending keys.
#include "core/choreography/builder.h"

#include "core/check.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace meihua::choreography_builder {

float choreo_param(const PoserParams& params, std::string_view name) {
  for (const ChoreographyParam& p : kParams) {
    if (p.name != name) continue;
    const auto it = params.find(std::string(name));
    return it != params.end() ? it->second : p.value;
  }
  check_failed("name is one of kParams", __FILE__, __LINE__,
               "choreo_param: \"" + std::string(name) + "\" is not a choreographer parameter; use a name of kParams (builder.h)");
}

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

std::optional<float> heading_from_feet(const glm::vec3& left, const glm::vec3& right) {
  const glm::vec2 d = xz(left) - xz(right);
  if (glm::length(d) < 0.2f) return std::nullopt;
  return yaw_of(glm::vec3(-d.y, 0.0f, d.x));
}

std::string known_actions(const ActionGraph& g) {
  std::string known;
  for (const GraphAction& a : g.actions) known += (known.empty() ? "" : ", ") + a.id + " " + a.name;
  return known;
}

std::string poles_text(int a, int b) {
  return a == b ? "pole " + std::to_string(a) : "poles " + std::to_string(a) + " and " + std::to_string(b);
}

std::optional<Error> Builder::run(Timeline* out, std::vector<ChoreographyState>* states) {
  if (auto e = check_stage()) return e;
  start();
  if (error_) return error_;
  return run_from(0, out, states);
}

std::optional<Error> Builder::resume(size_t begin, const ChoreographyState& from, Timeline timeline, Timeline* out,
                                        std::vector<ChoreographyState>* states) {
  if (auto e = check_stage()) return e;
  load(from);
  tl_ = std::move(timeline);
  return run_from(begin, out, states);
}

std::optional<Error> Builder::one(ChoreographyState& state, Timeline& timeline) {
  load(state);
  tl_ = std::move(timeline);
  const bool ok = item(0);
  timeline = std::move(tl_);
  if (!ok) return error_;
  save(state);
  return std::nullopt;
}

std::optional<Error> Builder::run_from(size_t begin, Timeline* out, std::vector<ChoreographyState>* states) {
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

bool Builder::item(size_t i) {
  index_ = first_index_ + static_cast<int>(i);
  const RoutineItem& it = routine_[i];
  if (reports.size() < routine_.size()) reports.resize(routine_.size());
  const float asked = item_exaggeration(perf_, it);
  if (asked == 1.0f) return item_at(it, 1.0f, i);
  ChoreographyState before;
  save(before);
  std::optional<Error> unreached;
  if (item_at(it, asked, i) && !(unreached = item_reach())) return true;
  std::string why = message_of(unreached);
  if (why.empty() && error_) why = error_->message.substr(error_->message.find(": ") + 2);
  float good = 1.0f, bad = asked;
  for (int step = 0; step < 7; ++step) {
    const float mid = 0.5f * (good + bad);
    restore(before);
    if (item_at(it, mid, i) && !item_reach()) {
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

bool Builder::item_at(const RoutineItem& it, float x, size_t i) {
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

std::optional<Error> Builder::item_reach() {
  Performance check;
  check.fps = perf_.fps;
  check.g = perf_.g;
  check.timeline = std::move(tl_);
  auto bad = check_reach(check, sk_, 1.0 / std::max(perf_.fps, 1.0), cur_.start, cur_.end);
  tl_ = std::move(check.timeline);
  return bad;
}

void Builder::restore(const ChoreographyState& s) {
  for (size_t t = 0; t < s.keys.size(); ++t) tl_.tracks[t].keys.resize(s.keys[t]);
  tl_.jumps.resize(s.jumps);
  load(s);
}

void Builder::save(ChoreographyState& s) const {
  saved_fields(s) = state_fields(*this);
  for (size_t t = 0; t < s.keys.size(); ++t) s.keys[t] = tl_.tracks[t].keys.size();
  s.jumps = tl_.jumps.size();
}

bool Builder::fail(const std::string& what) {
  std::string label = "routine[" + std::to_string(index_) + "]";
  if (index_ >= first_index_ && index_ - first_index_ < static_cast<int>(routine_.size())) {
    const RoutineItem& item = routine_[static_cast<size_t>(index_ - first_index_)];
    label += " (" + std::string(routine_kind_name(item.kind)) + " " + item.name + ")";
  }
  error_ = routine_error(index_, label + ": " + what);
  return false;
}

std::optional<Error> Builder::check_stage() {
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

bool Builder::add(TrackId id, Key key, double motion_start) {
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

void Builder::apply(TrackId id, const Key& k) {
  switch (id) {
    case TrackId::pelvis: st_.pelvis = k.position; st_.yaw = k.yaw; break;
    case TrackId::left_foot: st_.feet[0] = {k.position, k.yaw, k.pole}; break;
    case TrackId::right_foot: st_.feet[1] = {k.position, k.yaw, k.pole}; break;
    case TrackId::left_hand: st_.hands[0] = k.position; break;
    case TrackId::right_hand: st_.hands[1] = k.position; break;
    default: break;
  }
}

bool Builder::pose(PoserJob job, double motion_start, TrackId* track_out, Key* key_out,
          Interp interp, int group) {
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

PoserParams Builder::merged(const RoutineItem& item, const GraphNode& node) const {
  PoserParams p;
  for (const auto& [k, v] : item.params) {
    bool choreo = false;
    for (const ChoreographyParam& c : kParams) choreo = choreo || c.name == k;
    if (!choreo) p[k] = v;
  }
  for (const auto& [k, v] : node.params) p[k] = v;
  return p;
}

bool Builder::check_item_params(const RoutineItem& item) {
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

void Builder::start() {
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

const Pole* Builder::pole_or_fail(int id) {
  const Pole* p = perf_.find_pole(id);
  if (!p) fail("unknown pole " + std::to_string(id));
  return p;
}

}  // namespace meihua::choreography_builder
