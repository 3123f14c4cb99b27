// Parametric furniture: seats whose shape is drawn from a seed, with the
// interaction goals known exactly from the parameters instead of searched
// for in a mesh, so that the studio's data can cover shapes no library
// has (docs/furniture.md, "Parametric furniture"). So far: chairs (with and
// without arms, straight and reclined backs, four legs with or without
// rungs, or a sled base), stools (round or square, with a foot ring on
// high ones), backless benches, and upholstered armchairs (deep seats on
// a cushion, wide arms, a thick back, a bulging front).
//
// Frames: object-local like a catalog model (core/furniture/seats.h):
// metres, +Y up, centred on x and z, lowest point at y = 0, the front
// toward +Z and a back toward -Z.
//
// Thread safety: value types and pure functions.
#ifndef SAMP_STUDIO_PARAMETRIC_FURNITURE_H_
#define SAMP_STUDIO_PARAMETRIC_FURNITURE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/furniture/seats.h"
#include "core/scene/mesh.h"
#include "core/scene/object_category.h"

namespace samp::studio::parametric {

enum class SeatKind { kChair, kStool, kBench, kArmchair };
inline constexpr int kSeatKindCount = 4;
// "chair", "stool", "bench", "armchair".
const char* SeatKindName(SeatKind kind);

enum class ChairBase { kFourLegs, kSled };

// The shape of one seat. Ranges are those DrawSeatParams draws from; a
// field that does not apply to the kind is ignored.
struct SeatParams {
  SeatKind kind = SeatKind::kChair;
  float seat_height = 0.45f;     // [Units: m] [Limit: 0.35 .. 0.80] the seat's top
  float seat_depth = 0.45f;      // [Units: m] [Limit: 0.35 .. 0.60] chairs, benches
  float seat_width = 0.46f;      // [Units: m] [Limit: 0.40 .. 0.55] chairs, square stools
  float seat_thickness = 0.05f;  // [Units: m] [Limit: 0.03 .. 0.08]
  float leg_radius = 0.02f;      // [Units: m] [Limit: 0.012 .. 0.03]
  // Chairs.
  float back_height = 0.40f;  // [Units: m] [Limit: 0.30 .. 0.55] above the seat
  float recline_deg = 5.0f;   // [Units: deg] [Limit: 0 .. 20] the back leaning back
  bool arms = false;
  float arm_height = 0.22f;  // [Units: m] [Limit: 0.18 .. 0.28] above the seat
  ChairBase base = ChairBase::kFourLegs;
  bool rungs = false;  // four legs: rungs between them (a foot rung on high seats)
  // Stools.
  bool round = true;
  float stool_radius = 0.19f;  // [Units: m] [Limit: 0.15 .. 0.22] round stools
  // Benches.
  float bench_length = 1.2f;  // [Units: m] [Limit: 0.9 .. 1.8]
  // Armchairs (seat_width is between the arms; back_height, recline_deg
  // and arm_height as for chairs).
  float armchair_depth = 0.58f;  // [Units: m] [Limit: 0.50 .. 0.65] the cushion, front to back
  float arm_width = 0.14f;       // [Units: m] [Limit: 0.08 .. 0.20]
  float cushion = 0.12f;         // [Units: m] [Limit: 0.08 .. 0.16] seat cushion thickness
  float foot_height = 0.05f;     // [Units: m] [Limit: 0 .. 0.12] short legs under the body
  float bulge = 0.8f;            // [Limit: 0.5 .. 1.0] how far the front rounds out
};

// A seat of `kind` drawn from `seed`: every field uniform in its range (a
// chair is high, 0.55-0.80 m, one time in four; a stool one time in two;
// an armchair never),
// booleans at even odds. Deterministic per (kind, seed).
SeatParams DrawSeatParams(SeatKind kind, uint64_t seed);

struct ParametricSeat {
  SeatParams params;
  scene::ObjectCategory category = scene::ObjectCategory::kChair;
  scene::TriangleMesh mesh;                       // object-local
  std::vector<furniture::InteractionGoal> goals;  // exact, from the parameters
};

// The mesh and the goals of `params`: a chair's goal has its back
// (has_back) and, with arms, its armrests (an armchair's always); a stool's
// goal faces any way; a
// bench has one goal per 0.50 m of its length, facing +Z. High seats
// (0.55 m and up) get the foot rung or ring as the goal's rung. Every goal
// passes furniture::CheckGoal against the mesh. Errors: InvalidArgument
// naming the first field outside its range.
absl::StatusOr<ParametricSeat> BuildSeat(const SeatParams& params);

}  // namespace samp::studio::parametric

#endif  // SAMP_STUDIO_PARAMETRIC_FURNITURE_H_
