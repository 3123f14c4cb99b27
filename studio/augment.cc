#include "studio/augment.h"

#include <string>

#include "absl/strings/str_format.h"

namespace samp::studio {
namespace {

using geometry::Vec3;

// A point scaled about the object's origin in the object's frame.
Vec3 ScalePoint(const geometry::Rigid& object, const Vec3& world, const Vec3& scale) {
  const Vec3 local = object.inverse() * world;
  return object * local.cwiseProduct(scale);
}

// A direction under the same scaling (directions scale inversely with the
// axes' stretch so that "facing away from the back" stays perpendicular to
// a stretched seat's front), kept horizontal and unit.
Vec3 ScaleDirection(const geometry::Rigid& object, const Vec3& world, const Vec3& scale) {
  const Vec3 local = object.linear().transpose() * world;
  Vec3 scaled = object.linear() * local.cwiseQuotient(scale);
  scaled.y() = 0.0f;
  return scaled.norm() > 1e-6f ? Vec3(scaled.normalized()) : world;
}

}  // namespace

absl::StatusOr<InteractionTarget> ScaleTarget(const InteractionTarget& target, const Vec3& scale) {
  if (!scale.allFinite() || scale.minCoeff() < 0.5f || scale.maxCoeff() > 2.0f) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "scale: must be in [0.5, 2] per axis, got (%g, %g, %g)", scale.x(), scale.y(), scale.z()));
  }
  const geometry::Rigid& object = target.object_transform;
  InteractionTarget out = target;
  out.goal_position = ScalePoint(object, target.goal_position, scale);
  out.edge_position = ScalePoint(object, target.edge_position, scale);
  out.goal_forward = ScaleDirection(object, target.goal_forward, scale);
  out.edge_forward = ScaleDirection(object, target.edge_forward, scale);
  // Heights above the object's origin scale with y. The pelvis sits a body
  // measure above the surface, which does not scale: keep that gap.
  const float floor = object.translation().y();
  auto scale_height = [&](float h) { return h > 0.0f ? floor + (h - floor) * scale.y() : h; };
  const float seat_gap = target.goal_position.y() - target.surface_height;
  const float edge_gap = target.edge_position.y() - target.surface_height;
  out.surface_height = scale_height(target.surface_height);
  out.goal_position.y() = out.surface_height + seat_gap;
  out.edge_position.y() = out.surface_height + edge_gap;
  out.armrest_height = scale_height(target.armrest_height);
  out.rung_height = scale_height(target.rung_height);
  out.head_rest_height = scale_height(target.head_rest_height);
  out.armrest_half_width = target.armrest_half_width * scale.x();
  // A length along the facing: stretched as the facing's own axis is.
  const Vec3 facing_local = object.linear().transpose() * target.goal_forward;
  const float along = facing_local.cwiseProduct(scale).norm();
  out.rung_distance = target.rung_distance * along;
  return out;
}

absl::StatusOr<LocomotionScript> Retarget(const LocomotionScript& script, size_t move_index,
                                          const InteractionTarget& target,
                                          std::string_view suffix) {
  if (move_index >= script.moves.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("move_index: %d is out of range (%d moves)",
                                                      move_index, script.moves.size()));
  }
  const Move& old = script.moves[move_index];
  if (old.kind != Move::Kind::kSit && old.kind != Move::Kind::kLie) {
    return absl::InvalidArgumentError(
        absl::StrFormat("move_index: move %d is not a sit or lie move", move_index));
  }
  LocomotionScript out = script;
  Move& m = out.moves[move_index];
  m.target = target;
  out.sequence_id += std::string(suffix);
  return out;
}

}  // namespace samp::studio
