// A jump: the landing feet, the ballistic arc, the graph plan with its phases, then the
// keys (three concurrent groups: take-off, apex, landing).
#include "core/choreography/builder.h"

#include <fmt/format.h>

#include <algorithm>

namespace meihua::choreography_builder {

std::optional<glm::vec3> Builder::pelvis_over(const std::array<FootState, 2>& feet, float yaw, float ext) const {
  return pelvis_over_feet(sk_, feet, yaw, ext);
}

bool Builder::jump_landing(const RoutineItem& item, JumpPlan& jp) {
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
  jp.heading = st_.yaw + remainder_turn(heading - st_.yaw);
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

bool Builder::jump_arc(const RoutineItem& item, JumpPlan& jp) {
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

bool Builder::jump_plan(const RoutineItem& item, JumpPlan& jp) {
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

bool Builder::jump_group(const RoutineItem& item, const JumpPlan& jp, const GraphNode& node, PoserParams& params,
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

bool Builder::jump(const RoutineItem& item) {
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

}  // namespace meihua::choreography_builder
