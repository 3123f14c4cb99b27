// The closed set of object categories, mirrored by samp.v1.ObjectCategory.
#ifndef SAMP_CORE_SCENE_OBJECT_CATEGORY_H_
#define SAMP_CORE_SCENE_OBJECT_CATEGORY_H_

#include <string_view>

namespace samp::scene {

enum class ObjectCategory {
  kFloor,  // the walkable surface
  kWall,
  kObstacle,  // anything else that blocks walking
  kChair,
  kArmchair,
  kStool,
  kBench,
  kSofa,
  kLShapedSofa,
  kBed,
  kTable,
};

// Seats and beds: a character can sit or lie on them, so they get an
// interaction grid.
bool IsInteractable(ObjectCategory category);

// Lower-case name ("l_shaped_sofa"), for logs and the CLI; "" for a value
// outside the enum (e.g. an unchecked cast from a wire integer).
std::string_view CategoryName(ObjectCategory category);

// Inverse of CategoryName; false if `name` is not a category.
bool ParseCategory(std::string_view name, ObjectCategory* category);

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_OBJECT_CATEGORY_H_
