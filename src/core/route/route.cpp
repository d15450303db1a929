#include "core/route/route.h"

#include "core/route/planner.h"

namespace meihua {
using namespace route_detail;
namespace {

// route_performance that also gives the generator's states (one per item and the end).
std::optional<Error> route_performance_states(const RouteRequest& request, const RouteResult& result,
                                                    Performance* out, std::vector<ChoreographyState>* states);

// The first planned move (index among the moves after `prefix` items) during which a
// frame of `perf`, sampled with the joint-limited IK, leaves a limb more than 1 mm short.
// `states`: the generator's states of perf's routine (generate_timeline).
std::optional<size_t> first_short_move(const Performance& perf, const std::vector<ChoreographyState>& states,
                                       size_t prefix) {
  const Skeleton sk;
  if (states.size() <= prefix + 1) return std::nullopt;
  const double start = states[prefix].body_t;
  const int frames = frame_count(perf.timeline.duration(), perf.fps);
  for (int f = 0; f < frames; ++f) {
    const double t = f / perf.fps;
    if (t < start - 1e-9) continue;
    PoseSample sample;
    if (!(SamplePoseJob{&perf, &sk, t, true, &sample}).run()) continue;
    bool short_limb = false;
    for (const IkResult& ik : sample.ik) short_limb = short_limb || ik.shortfall >= 1e-3f;
    if (!short_limb) continue;
    size_t item = prefix;
    while (item + 2 < states.size() && t >= states[item + 1].body_t - 1e-9) ++item;
    return item - prefix;
  }
  return std::nullopt;
}

}  // namespace

namespace {

// One search from `request.from` (after its prefix) through its via poles to its goal.
RouteResult plan_search(const RouteRequest& request) {
  // The search checks each move's keys for reach (check_reach); the whole plan is then
  // regenerated and sampled frame by frame with the joint-limited IK. A move that falls
  // short there is forbidden from the state it left and the search runs again.
  constexpr int kAttempts = 200;
  Planner p(request);
  size_t expanded = 0, again_expanded = 0, generated = 0;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    p.spend(again_expanded);
    RouteResult r = p.run();
    expanded += r.expanded;
    if (attempt > 0) again_expanded += r.expanded;
    r.expanded = expanded;
    generated = std::max(generated, r.generated);  // the planner counts across runs
    r.generated = generated;
    if (p.retry()) continue;
    if (!r.feasible) {
      if (p.banned() > 0) {
        r.error = message_of(r.error) + "; " + std::to_string(p.banned()) +
                   " planned moves were left out: a leg or arm falls short in them (at a key or a sampled frame)";
      }
      return r;
    }
    Performance perf;
    std::vector<ChoreographyState> states;
    if (auto err = route_performance_states(request, r, &perf, &states)) {
      r.feasible = false;
      r.error = "internal: the planned route does not generate: " + err->message;
      return r;
    }
    const auto short_move = first_short_move(perf, states, request.prefix.size());
    if (!short_move) return r;
    p.ban(*short_move);
  }
  RouteResult r;
  r.expanded = expanded;
  r.generated = generated;
  r.error = "no route found whose every move the legs and arms reach (" + std::to_string(p.banned()) +
            " planned moves fell short, at key or sampled frame)";
  return r;
}

double cost_of_moves(const std::vector<RouteMove>& moves, RoutePrefer prefer) {
  double c = 0.0;
  for (const RouteMove& m : moves) {
    const bool jump = m.item.kind == RoutineItem::Kind::jump;
    c += prefer == RoutePrefer::time ? m.duration : prefer == RoutePrefer::steps ? (jump ? 0.0 : 1.0) : (jump ? 1.0 : 0.0);
  }
  return c;
}

// The legs between via poles, one search each (route.h).
RouteResult plan_legs(const RouteRequest& request) {
  RouteResult total;
  RouteRequest leg = request;
  for (size_t i = 0; i <= request.via.size(); ++i) {
    const bool last = i == request.via.size();
    leg.via = last ? std::vector<int>{} : std::vector<int>{request.via[i]};
    RouteResult r = plan_search(leg);
    total.expanded += r.expanded;
    total.generated += r.generated;
    if (!r.feasible) {
      r.expanded = total.expanded;
      r.generated = total.generated;
      if (!r.bad_request && !last) {
        r.error = "leg " + std::to_string(i + 1) + " (to via pole " + std::to_string(request.via[i]) +
                  "): " + message_of(r.error);
      }
      return r;
    }
    // Cut at the first move onto the via pole (none: the leg starts on it).
    size_t keep = r.moves.size();
    if (!last) {
      keep = 0;
      for (size_t k = 0; k < r.moves.size(); ++k) {
        if (r.moves[k].item.left_pole == request.via[i] || r.moves[k].item.right_pole == request.via[i]) {
          keep = k + 1;
          break;
        }
      }
    }
    for (size_t k = 0; k < keep; ++k) {
      total.moves.push_back(r.moves[k]);
      total.duration += r.moves[k].duration;
      leg.prefix.push_back(r.moves[k].item);
    }
  }
  total.cost = cost_of_moves(total.moves, request.prefer);
  // Each leg's plan was sampled with the IK as a whole; the joined plan is once more.
  Performance perf;
  std::vector<ChoreographyState> states;
  if (auto err = route_performance_states(request, total, &perf, &states)) {
    total.error = "internal: the planned route does not generate: " + err->message;
    return total;
  }
  if (const auto short_move = first_short_move(perf, states, request.prefix.size())) {
    total.error = "the via legs' route has a move a leg or arm falls short in (move " + std::to_string(*short_move + 1) + ")";
    return total;
  }
  total.feasible = true;
  return total;
}

}  // namespace

RouteResult plan_route(const RouteRequest& request) {
  if (!request.stage) {
    RouteResult r;
    r.bad_request = true;
    r.error = "no stage";
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  RouteResult r = request.via.empty() ? plan_search(request) : plan_legs(request);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.gave_up && r.error) {
    std::string& m = r.error->message;
    if (const size_t at = m.find(kSecondsMark); at != std::string::npos) {
      m.replace(at, std::string_view(kSecondsMark).size(), fmt::format("{:.1f} s", r.seconds));
    }
  }
  return r;
}

std::optional<Error> route_performance(const RouteRequest& request, const RouteResult& result,
                                             Performance* out) {
  return route_performance_states(request, result, out, nullptr);
}

namespace {
std::optional<Error> route_performance_states(const RouteRequest& request, const RouteResult& result,
                                                    Performance* out, std::vector<ChoreographyState>* states) {
  Performance p;
  p.name = request.stage->name;
  p.fps = request.stage->fps;
  p.g = request.stage->g;
  p.poles = request.stage->poles;
  p.start_left_pole = request.from.left;
  p.start_right_pole = request.from.right;
  if (request.start_yaw) {
    p.start_yaw = *request.start_yaw;
  } else if (request.from.left == request.stage->start_left_pole && request.from.right == request.stage->start_right_pole) {
    p.start_yaw = request.stage->start_yaw;
  } else {
    const Pole* l = request.stage->find_pole(request.from.left);
    const Pole* r = request.stage->find_pole(request.from.right);
    if (!l || !r) return "unknown start pole";
    const glm::vec2 d = l->ground - r->ground;
    p.start_yaw = glm::length(d) >= 0.2f ? yaw_of(glm::vec3(-d.y, 0.0f, d.x)) : request.stage->start_yaw;
  }
  p.tempo = request.stage->tempo;  // the prefix's lengths in beats, and its exaggeration
  p.exaggerate = request.stage->exaggerate;
  p.routine = request.prefix;
  for (const RouteMove& m : result.moves) p.routine.push_back(m.item);
  std::vector<ChoreographyState> own;
  if (auto err = generate_timeline(p, Skeleton(), states ? states : &own)) return err->message;
  *out = std::move(p);
  return std::nullopt;
}
}  // namespace

RouteStance far_corner_stance(const Performance& stage) {
  const Pole* a = stage.find_pole(stage.start_left_pole);
  const Pole* b = stage.find_pole(stage.start_right_pole);
  if (!a || !b || stage.poles.size() < 2) return {};
  const glm::vec2 mid = 0.5f * (a->ground + b->ground);
  const Pole* far = &stage.poles[0];
  for (const Pole& p : stage.poles) {
    if (glm::length(p.ground - mid) > glm::length(far->ground - mid)) far = &p;
  }
  const Pole* partner = nullptr;
  for (const Pole& p : stage.poles) {
    if (&p == far) continue;
    if (!partner || glm::length(p.ground - far->ground) < glm::length(partner->ground - far->ground)) partner = &p;
  }
  if (!partner) return {far->id, far->id};
  return far->ground.x >= partner->ground.x ? RouteStance{far->id, partner->id} : RouteStance{partner->id, far->id};
}

std::vector<RouteCandidate> route_candidates(const RouteRequest& request, const std::vector<RoutineItem>& routine) {
  Planner p(request);
  return p.candidates(routine);
}

RouteStance routine_end_stance(const Performance& performance) {
  Performance p = performance;
  std::vector<ChoreographyState> states;
  if (generate_timeline(p, Skeleton(), &states) || states.empty()) return {};
  return {states.back().pose.feet[0].pole, states.back().pose.feet[1].pole};
}

RouteResult plan_route_after_routine(const Performance& performance, RouteStance to, const RouteRequest& options) {
  RouteRequest rq = options;
  rq.stage = &performance;
  rq.from = {performance.start_left_pole, performance.start_right_pole};
  rq.start_yaw = performance.start_yaw;
  rq.prefix = performance.routine;
  rq.to = to;
  return plan_route(rq);
}

std::vector<glm::vec3> route_path(const Performance& stage, RouteStance from, const RouteResult& result) {
  std::vector<glm::vec3> out;
  auto add = [&](int left, int right) {
    const Pole* l = stage.find_pole(left);
    const Pole* r = stage.find_pole(right);
    if (l && r) out.push_back(0.5f * (l->top() + r->top()));
  };
  add(from.left, from.right);
  for (const RouteMove& m : result.moves) add(m.item.left_pole, m.item.right_pole);
  return out;
}

}  // namespace meihua
