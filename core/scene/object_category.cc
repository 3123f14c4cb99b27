#include "core/scene/object_category.h"

#include <array>
#include <utility>

namespace samp::scene {
namespace {

constexpr std::array<std::pair<ObjectCategory, std::string_view>, 11> kNames = {{
    {ObjectCategory::kFloor, "floor"},
    {ObjectCategory::kWall, "wall"},
    {ObjectCategory::kObstacle, "obstacle"},
    {ObjectCategory::kChair, "chair"},
    {ObjectCategory::kArmchair, "armchair"},
    {ObjectCategory::kStool, "stool"},
    {ObjectCategory::kBench, "bench"},
    {ObjectCategory::kSofa, "sofa"},
    {ObjectCategory::kLShapedSofa, "l_shaped_sofa"},
    {ObjectCategory::kBed, "bed"},
    {ObjectCategory::kTable, "table"},
}};

}  // namespace

bool IsInteractable(ObjectCategory category) {
  switch (category) {
    case ObjectCategory::kChair:
    case ObjectCategory::kArmchair:
    case ObjectCategory::kStool:
    case ObjectCategory::kBench:
    case ObjectCategory::kSofa:
    case ObjectCategory::kLShapedSofa:
    case ObjectCategory::kBed:
      return true;
    case ObjectCategory::kFloor:
    case ObjectCategory::kWall:
    case ObjectCategory::kObstacle:
    case ObjectCategory::kTable:
      return false;
  }
  return false;
}

std::string_view CategoryName(ObjectCategory category) {
  for (const auto& [value, name] : kNames) {
    if (value == category) return name;
  }
  return "";
}

bool ParseCategory(std::string_view name, ObjectCategory* category) {
  for (const auto& [value, text] : kNames) {
    if (text == name) {
      *category = value;
      return true;
    }
  }
  return false;
}

}  // namespace samp::scene
