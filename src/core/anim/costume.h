// meihua core: the lion costume's cloth chain, simulated so that its state at a time t is
// a function of t alone (docs/design.md §5.8).
//
// The costume's body is driven by a chain of points from the back of the lion head to the
// tail dancer's back and on to the tail. Some points are pinned - the first to the lion
// head, one to where the tail dancer holds and carries the cloth - and the rest move by
// extended position-based dynamics (XPBD: Macklin, Müller and Chentanez 2016, see
// docs/references.md): gravity, distance constraints between neighbours with a small
// compliance, a limit on how sharply two links fold, velocity damping, and capsules (the
// dancers' torsos, heads and arms) that the points are pushed out of, on the side the
// cloth lies on.
//
// Seekable and deterministic. An animation tool must give the same picture at t whether t
// is reached by playing, by seeking, by a scrub backwards or by rendering a range from
// anywhere. CostumeSimulation steps the chain on a fixed grid of substeps from the start of
// the performance (after a settling time in which the cloth comes to rest under the start
// pose) and keeps the state of every grid point it has passed: a query at t steps forward
// from the last state kept when t lies beyond it and otherwise only reads the two kept
// states around t. The steps are always the same steps from the same start, so the state
// at t is the same bits in whatever order the times are asked for, and it is the motion of
// one continuous simulation. A new performance (a new revision) needs a new simulation.
//
// Spaces: world, metres, seconds. Pins and capsules are given as a function of time.
#pragma once

#include <glm/glm.hpp>

#include <functional>
#include <span>
#include <vector>

namespace meihua {

// A capsule: the points within `radius` of the segment a-b. `side` is the unit direction,
// across the axis, of the body's surface the cloth lies on (a dancer's back: up for a back
// bent level, backward for an upright one); a point found inside leaves on that side.
struct Capsule {
  glm::vec3 a{0.0f}, b{0.0f};
  float radius = 0.0f;
  glm::vec3 side{0.0f, 1.0f, 0.0f};
};

// What drives the chain at one time: where each pinned point is and the capsules.
struct CostumeDrive {
  std::vector<glm::vec3> pins;       // one per CostumeChainSpec::pinned entry, same order
  std::vector<Capsule> colliders;
};

struct CostumeChainSpec {
  // Rest length of each link (points - 1 of them), metres, > 0. The chain has
  // rest_lengths.size() + 1 points.
  std::vector<float> rest_lengths;
  // Indices of the pinned points (ascending, each < points); at least one.
  std::vector<int> pinned;
  float gravity = 9.81f;          // m/s², along -Y
  float stretch_compliance = 1e-7f;  // XPBD compliance of the links, m/N (0 = rigid)
  float bend_compliance = 1e-6f;  // of the fold limit below, m/N
  float max_fold = 1.5707963f;    // radians: the sharpest fold between two links (0 = straight)
  float damping = 4.0f;           // 1/s: velocity decays as exp(-damping * t)
  double substep = 1.0 / 240.0;   // seconds, > 0: the fixed grid of the simulation
  int iterations = 8;             // constraint passes per substep, >= 1
  double settle = 2.0;            // seconds the cloth hangs under the start pose before start, >= 0
  int keep_every = 2;             // a state is kept every this many substeps, >= 1
  // Seconds between the times the drive is asked for (on a fixed grid too); the pins and
  // capsules are interpolated linearly in between. > 0.
  double drive_step = 1.0 / 60.0;
};

class CostumeSimulation {
 public:
  // drive_at(s) is asked for at the multiples of spec.drive_step from `start` on (and at
  // `start` for the settling); `start` is the time the simulation begins, the
  // performance's start.
  CostumeSimulation(CostumeChainSpec spec, std::function<CostumeDrive(double)> drive_at, double start = 0.0);

  // The chain's points at time t (spec.rest_lengths.size() + 1 of them, world), into
  // `points` (caller-owned, resized). Before `start`: the state at `start`.
  void at(double t, std::vector<glm::vec3>& points);

  // Seconds simulated so far past `start`, and the memory the kept states take, bytes.
  double simulated() const;
  size_t memory_bytes() const { return states_.capacity() * sizeof(glm::vec3); }

 private:
  void step();
  const CostumeDrive& drive_sample(long long m);  // the drive at start + m * drive_step

  CostumeChainSpec spec_;
  std::function<CostumeDrive(double)> drive_at_;
  double start_;
  size_t n_;                       // points
  long long steps_ = 0;            // substeps taken since start
  std::vector<glm::vec3> x_, v_;   // the current state
  std::vector<glm::vec3> states_;  // n_ points per kept step (every `keep_every` substeps)
  bool settling_ = false;
  CostumeDrive drive0_;            // the drive at start
  CostumeDrive cache_[2];          // two drive samples and their indices (multiples of drive_step)
  long long cache_index_[2] = {-1, -2};
};

// How far `p` lies inside the capsule (> 0: inside, by that much; <= 0: outside).
float capsule_depth(const Capsule& c, glm::vec3 p);

}  // namespace meihua
