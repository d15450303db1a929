// meihua core, private to src/core/choreography: the routine -> keys generator's state
// machine (the public entry points are in choreography.h). One Builder generates a
// routine item by item: the frame that runs items, keeps the state between them and
// appends keys (builder.cpp); how an item's time divides among its phases and the
// exaggeration (builder_timing.cpp); stance actions (builder_action.cpp), jumps
// (builder_jump.cpp) and gestures (builder_gesture.cpp).
#pragma once

#include "core/choreography/action_graph.h"
#include "core/choreography/choreography.h"
#include "core/choreography/jump.h"
#include "core/choreography/posers.h"
#include "core/rhythm/rhythm.h"

#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace meihua::choreography_builder {

inline constexpr ChoreographyParam kParams[] = {
    {"heading", 0.0f, -360.0f, 360.0f, "heading at the end of the item, degrees about +Y (default: facing "
                                       "square to the line between the feet)"},
    {"takeoff_extension", 0.95f, 0.5f, 0.97f, "jump: leg extension at take-off (the pelvis there is the arc's start)"},
    {"landing_extension", 0.80f, 0.4f, 0.97f, "jump: leg extension at landing contact (the arc's end)"},
    {"tuck_height", 0.22f, 0.0f, 0.5f, "jump: how far the feet are drawn up under the body at the apex, m"},
    {"anticipate", 0.40f, 0.05f, 3.0f, "jump: time the pelvis takes to lower before the push, s"},
    {"push", 0.22f, 0.05f, 1.0f, "jump: time from the lowest point to take-off, s"},
    {"recover", 0.45f, 0.05f, 3.0f, "jump: time from landing back to standing height, s"},
};

inline constexpr double kEps = 1e-6;

// A choreographer parameter of `params` (kParams), or its default. Precondition
// (MEIHUA_CHECK): `name` is one of kParams.
float choreo_param(const PoserParams& params, std::string_view name);

// Default time from the previous key of an action to this poser's key, seconds.
double poser_duration(Poser p);

inline TrackId foot_track(Side s) { return s == Side::left ? TrackId::left_foot : TrackId::right_foot; }
inline Side other(Side s) { return s == Side::left ? Side::right : Side::left; }

// Heading square to the line from the right sole to the left sole (left on +X of it).
std::optional<float> heading_from_feet(const glm::vec3& left, const glm::vec3& right);

// The graph's actions as "AS1 stand, AS2 step forward, ..." (for an unknown action's message).
std::string known_actions(const ActionGraph& g);

// "pole 3" or "poles 3 and 4".
std::string poles_text(int a, int b);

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
  std::optional<Error> run(Timeline* out, std::vector<ChoreographyState>* states);

  // Items [begin, end) from the state `from` onto `timeline` (which holds the keys
  // before it); the reach check covers the whole result.
  std::optional<Error> resume(size_t begin, const ChoreographyState& from, Timeline timeline, Timeline* out,
                                          std::vector<ChoreographyState>* states);

  // One item, no reach check (the caller checks the interval it cares about).
  std::optional<Error> one(ChoreographyState& state, Timeline& timeline);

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

  std::optional<Error> run_from(size_t begin, Timeline* out, std::vector<ChoreographyState>* states);

  // One item with the exaggeration it asks for; where the rig cannot reach that pose
  // (a poser fails or the item's keys fail the reach check) the factor is clamped to
  // the largest that works, between 1 and the asked one, and the item's report says so.
  bool item(size_t i);

  // Generates item `it` (index i) at exaggeration x; fills reports[i].
  bool item_at(const RoutineItem& it, float x, size_t i);

  // The reach check over the current item's interval: the first limb out of reach, or
  // nullopt when it passes.
  std::optional<Error> item_reach();

  // Back to the generator state `s` saved by save() during this run (keys after it dropped).
  void restore(const ChoreographyState& s);

  // The generator fields a ChoreographyState keeps, and their copies in `s`.
  static auto state_fields(auto& self) {
    return std::tie(self.st_, self.body_t_, self.hand_t_, self.prev_action_, self.prev_gesture_, self.groups_);
  }
  static auto saved_fields(auto& s) { return std::tie(s.pose, s.body_t, s.hand_t, s.prev_action, s.prev_gesture, s.groups); }
  void save(ChoreographyState& s) const;
  void load(const ChoreographyState& s) { state_fields(*this) = saved_fields(s); }

  bool fail(const std::string& what);

  std::optional<Error> check_stage();

  // Appends a key; a still track first gets an anchor at `motion_start` so it moves
  // only between motion_start and the key.
  bool add(TrackId id, Key key, double motion_start);

  void apply(TrackId id, const Key& k);

  bool pose(PoserJob job, double motion_start, TrackId* track_out = nullptr, Key* key_out = nullptr,
            Interp interp = Interp::bezier, int group = -1);

  PoserParams merged(const RoutineItem& item, const GraphNode& node) const;

  bool check_item_params(const RoutineItem& item);

  void start();

  const Pole* pole_or_fail(int id);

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
  bool plan_phases(const RoutineItem& item, double t0, const std::array<double, 3>& n, double flight, Phases* out);

  // ---- exaggeration ------------------------------------------------------------------

  // Scales the node's posers' amplitude parameters in `params` by the item's factor.
  void amplify(const GraphNode& node, PoserParams& params);
  void note(const std::string& what);
  // After a PT2 key: the crouch the legs allowed, when less than the exaggerated depth.
  void check_crouch(const glm::vec3& before, const PoserParams& params, int target_pole);

  // ---- stance actions ------------------------------------------------------------------

  // Which foot an action moves and where, and the heading at its end.
  struct ActionStep {
    Side free = Side::left;        // the foot that moves (AS1: the one that would)
    const Pole* target = nullptr;  // its pole
    float heading = 0.0f;          // at the end of the item, unwrapped to the current yaw
  };
  // The action's feet and poles checked (one foot moves, AS1 none), the support foot
  // set, the heading at the end.
  bool action_step(const RoutineItem& item, const ActionGraph& g, ActionStep& a);
  // The heading at the end: given ("heading"), or square to the line between the final feet.
  float action_heading(const RoutineItem& item, Side free, const Pole& target) const;
  // Each planned node's phase: 0 before the free foot moves (anticipation), 1 up to its
  // contact (action), 2 after (reaction).
  static std::vector<int> action_phase_of_nodes(const ActionGraph& g, const std::vector<int>& nodes);
  // A planned poser's target: the pole, the heading, the pivot of the support foot.
  void aim_action_job(PoserJob& job, const RoutineItem& item, const ActionStep& a, bool last_node, PoserParams& params) const;
  bool action(const RoutineItem& item);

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
  std::optional<glm::vec3> pelvis_over(const std::array<FootState, 2>& feet, float yaw, float ext) const;

  // Step 1: the kind, the landing poles, feet and heading.
  bool jump_landing(const RoutineItem& item, JumpPlan& jp);

  // Step 2: the ballistic arc between the pelvis at take-off and at landing contact.
  bool jump_arc(const RoutineItem& item, JumpPlan& jp);

  // Step 3: the graph plan (three concurrent groups) and the phases' times.
  bool jump_plan(const RoutineItem& item, JumpPlan& jp);

  // Step 4a: one concurrent group (take-off, apex or landing): every poser keyed at once.
  bool jump_group(const RoutineItem& item, const JumpPlan& jp, const GraphNode& node, PoserParams& params,
                  int group_index, double start_t, double key_t);

  bool jump(const RoutineItem& item);

  bool gesture(const RoutineItem& item);
};

}  // namespace meihua::choreography_builder
