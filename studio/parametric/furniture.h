// Parametric furniture: seats and beds whose shape is drawn from a seed,
// with the interaction goals known exactly from the parameters instead of
// searched for in a mesh, so that the studio's data can cover shapes no
// library has (docs/furniture.md, "Parametric furniture"): chairs (with
// and without arms, straight and reclined backs, four legs with or without
// rungs, or a sled base), stools (round or square, with a foot ring on
// high ones), backless benches, upholstered armchairs (deep seats on a
// cushion, wide arms, a thick back, a bulging front), sofas (2-4 seats,
// shallow to deep, loose or fixed cushions, a chaise end), corner sofas,
// and beds (single to king, low to bunk height, headboards, footboards,
// pillows at either end, a duvet) and daybeds.
//
// Frames: object-local like a catalog model (core/furniture/seats.h):
// metres, +Y up, centred on x and z, lowest point at y = 0, the front
// toward +Z and a back toward -Z.
//
// Thread safety: value types and pure functions.
#ifndef SAMP_STUDIO_PARAMETRIC_FURNITURE_H_
#define SAMP_STUDIO_PARAMETRIC_FURNITURE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/furniture/seats.h"
#include "core/scene/mesh.h"
#include "core/scene/object_category.h"

namespace samp::studio::parametric {

enum class PieceKind { kChair, kStool, kBench, kArmchair, kSofa, kCornerSofa, kBed };
inline constexpr int kPieceKindCount = 7;
// "chair", "stool", "bench", "armchair", "sofa", "corner_sofa", "bed".
const char* PieceKindName(PieceKind kind);

enum class ChairBase { kFourLegs, kSled };

// The shape of one piece. Ranges are those DrawParams draws from; a
// field that does not apply to the kind is ignored.
struct PieceParams {
  PieceKind kind = PieceKind::kChair;
  // The top a person rests on: a seat's, or a bed's bedding under the
  // pelvis (the duvet included).
  float seat_height = 0.45f;     // [Units: m] [Limit: 0.35 .. 0.80; beds 0.25 .. 0.75]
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
  // Sofas and corner sofas (seat_height, cushion, arm_width, arm_height,
  // back_height, recline_deg, foot_height and bulge as for armchairs).
  int sofa_seats = 3;             // [Limit: 2 .. 4] along the back (a corner sofa's long run)
  float sofa_seat_width = 0.58f;  // [Units: m] [Limit: 0.50 .. 0.65] per person
  float sofa_depth = 0.60f;       // [Units: m] [Limit: 0.50 .. 0.95] front edge to back cushion
  float back_thickness = 0.20f;   // [Units: m] [Limit: 0.12 .. 0.28]
  bool loose_cushions = true;     // a cushion per seat, with seams between them
  bool chaise = false;            // sofas: the end seat runs forward into a chaise (no arm there)
  float chaise_length = 0.60f;    // [Units: m] [Limit: 0.45 .. 0.80] past the front edge
  // The chaise, a corner sofa's short run, a daybed's head: at -X instead
  // of +X.
  bool mirrored = false;
  int corner_seats = 1;  // [Limit: 1 .. 2] a corner sofa's short run, past the corner
  // Beds (seat_height is the bedding's top; foot_height the legs).
  float mattress_width = 1.4f;       // [Units: m] [Limit: 0.80 .. 2.00]
  float mattress_length = 2.0f;      // [Units: m] [Limit: 1.90 .. 2.10]
  float mattress_thickness = 0.20f;  // [Units: m] [Limit: 0.12 .. 0.30]
  float headboard = 0.50f;           // [Units: m] [Limit: 0 .. 0.70] above the bedding; 0: none
  float footboard = 0.0f;            // [Units: m] [Limit: 0 .. 0.25] above the bedding; 0: none
  int pillows = 1;                   // [Limit: 0 .. 1] per sleeping place
  // Pillows at the +Z end (only without a headboard): the head goes there.
  bool pillows_at_foot = false;
  bool duvet = true;  // a quilt over all but the pillows' end, hanging over the sides
  // A daybed: a narrow bed lengthwise along x, a back along -Z and an end
  // panel at each end (back_height and arm_height above the bedding).
  bool daybed = false;
};

// A piece of `kind` drawn from `seed`: every field uniform in its range
// (a chair is high, 0.55-0.80 m, one time in four; a stool one time in
// two; armchairs and sofas 0.38-0.48 m; beds 0.25-0.75 m, a daybed one
// time in six, 0.80-1.00 m wide), booleans at even odds except a chaise
// (one sofa in four), a bed without headboard (one in four; its pillows
// then at either end), a footboard (one in two), a pillow (85 %) and a
// duvet (70 %). Deterministic per (kind, seed).
PieceParams DrawParams(PieceKind kind, uint64_t seed);

struct ParametricPiece {
  PieceParams params;
  scene::ObjectCategory category = scene::ObjectCategory::kChair;
  scene::TriangleMesh mesh;                       // object-local
  std::vector<furniture::InteractionGoal> goals;  // exact, from the parameters
};

// The mesh and the goals of `params`:
// - a chair's goal has its back (has_back) and, with arms, its armrests
//   (an armchair's always); a stool's faces any way; a bench has one goal
//   per 0.50 m of its length, facing +Z; high seats (0.55 m and up) get
//   the foot rung or ring as the goal's rung;
// - a sofa has a sit goal per seat against the back, facing +Z (no
//   armrests: an end seat has one arm; none on a chaise, where the legs
//   would rest along it), and one lie goal along it when
//   1.8 m or more lie between its ends, head toward +X (-X mirrored);
// - a corner sofa has its long run's seats facing +Z and the short run's
//   facing away from its side back (none in the corner, whose facing is
//   anybody's), and a lie goal along the long run when it is long enough,
//   head into the corner;
// - a bed has a lie goal per sleeping place (two side by side from 1.2 m
//   wide), head toward the pillows (else the headboard, else -Z), 0.9 m
//   from the pelvis to the head end; a daybed one along x.
// Every goal passes furniture::CheckGoal against the mesh. Errors:
// InvalidArgument naming the first field outside its range.
absl::StatusOr<ParametricPiece> BuildPiece(const PieceParams& params);

// The held-out regions of the generator's parameter space: pieces drawn
// there are test objects only, as the library's HeldOutIds are, so that a
// model is measured on shapes it never trained on. Fixed once data exists:
//   chair        back reclined 16 deg or more            (1 in 5)
//   stool        square and high (0.55 m and up)         (1 in 4)
//   bench        1.62 m long or more                     (1 in 5)
//   armchair     arms 0.176 m wide or more               (1 in 5)
//   sofa         seats 0.86 m deep or more               (1 in 5)
//   corner_sofa  two seats past the corner, mirrored     (1 in 4)
//   bed          bedding 0.65 m high or more (bunk beds) (1 in 5)
bool InHeldOutRegion(const PieceParams& params);

// A piece's catalog-style short id, "p-<kind>-<seed>" (e.g. "p-sofa-17"):
// DrawParams(kind, seed) rebuilds it anywhere, so room files and datasets
// name it like a catalog model.
std::string PieceId(PieceKind kind, uint64_t seed);
// The kind and seed of a PieceId; nullopt for any other text (a catalog
// short id, or a seed outside 1 .. 10^9).
struct PieceRef {
  PieceKind kind;
  uint64_t seed;
};
std::optional<PieceRef> ParsePieceId(std::string_view short_id);

}  // namespace samp::studio::parametric

#endif  // SAMP_STUDIO_PARAMETRIC_FURNITURE_H_
