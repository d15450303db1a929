// meihua core: balance. The whole-body centre of mass of a posed performer, from the
// segment masses of a standard anthropometric table, and whether its projection on the
// floor lies inside the support - the pole-top discs the feet stand on.
//
// Segments and their masses (fractions of the body mass) and centre-of-mass positions
// (fractions of the segment's length from its proximal end) follow de Leva (1996), the
// adult male table (docs/references.md). The segments' end points are meihua's joints:
//   head and neck  crown (the skeleton's height above the floor in the bind pose,
//                  carried by the head joint) to the neck joint;
//   trunk          the neck joint to the midpoint of the hips, along the bent spine
//                  (neck, chest, spine, pelvis, the hip midpoint): the trunk's centre of
//                  mass lies at its fraction of that polyline's length;
//   upper arm      shoulder to elbow; forearm elbow to wrist; hand at the palm centre
//                  (ours: the grip point, Skeleton::grip_offset);
//   thigh          hip to knee; shank knee to ankle; foot midway between ankle and toe
//                  (ours: the table's heel and toe-tip points are not joints here).
// A held prop (the lion head) may be added as a point mass at its frame's origin.
//
// Spaces: world (the model space of an animated pose). Units: metres, kilograms.
#pragma once

#include "core/anim/rig.h"

#include <glm/glm.hpp>

#include <span>
#include <string_view>

namespace meihua {

// One row of the segment table.
struct BodySegment {
  std::string_view name;
  float mass_fraction;  // of the body mass; the table's rows sum to 1
  float com_fraction;   // from the proximal end point, of the segment's length
};
// The table, in the order: head and neck, trunk, then per side (left, right) upper arm,
// forearm, hand, thigh, shank, foot.
std::span<const BodySegment> body_segments();

struct CentreOfMass {
  glm::vec3 position{0.0f};  // world, metres
  float mass = 0.0f;         // kilograms: the body and the prop
};

// The centre of mass of a performer posed by `model` (per joint, world space, as
// PoseSample::model or the bind pose's Skeleton::bind_model()) of body mass `body_kg`,
// with a prop of `prop_kg` at `prop_position` (0 kg: none). `model` must hold
// kJointCount matrices; body_kg > 0 and prop_kg >= 0.
CentreOfMass centre_of_mass(const Skeleton& skeleton, std::span<const glm::mat4> model, float body_kg,
                            float prop_kg = 0.0f, glm::vec3 prop_position = glm::vec3(0.0f));

// A disc of support on the floor plane: a pole top's centre (x, z) and radius, metres.
struct SupportDisc {
  glm::vec2 centre{0.0f};
  float radius = 0.0f;
};

// Signed distance, metres, of the floor point `p` (x, z) from the support: the convex
// hull of the discs. Negative inside (minus the depth to the hull's edge), positive
// outside (how far the point would have to move to lie on the edge). Each disc is taken
// as the 64-gon inscribed in it, so the distance is within radius * (1 - cos(pi / 64))
// (about 0.2 mm for a 0.15 m top) of the exact hull's. With no discs: +infinity.
float support_distance(glm::vec2 p, std::span<const SupportDisc> discs);

}  // namespace meihua
