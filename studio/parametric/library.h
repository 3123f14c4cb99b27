// The parametric pieces (furniture.h) as items of the studio's furniture
// library, so that rooms, clips, room files and the GoalNet data use them
// exactly as they use catalog models (docs/furniture.md, "Parametric
// furniture").
//
// An item's short id is its PieceId ("p-sofa-17"): the piece is rebuilt
// from it wherever it is named. Its held_out flag is InHeldOutRegion's.
//
// Thread safety: pure functions.
#ifndef SAMP_STUDIO_PARAMETRIC_LIBRARY_H_
#define SAMP_STUDIO_PARAMETRIC_LIBRARY_H_

#include <array>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/furniture/seats.h"
#include "studio/parametric/furniture.h"

namespace samp::studio::parametric {

// The library item of a PieceId: its mesh and bounds, category, exact
// goals and split. Errors: NotFound for text that is not a PieceId;
// errors of BuildPiece.
absl::StatusOr<furniture::FurnitureItem> ParametricItem(std::string_view short_id);

// How many pieces of each kind `total` parametric pieces are: fixed shares
// of it (chairs 24 %, stools 11 %, benches 7 %, armchairs 12 %, sofas
// 16 %, corner sofas 11 %, beds 19 %, rounded down, then the rest to
// chairs), about the mix of a home's seats and beds.
std::array<int, kPieceKindCount> PiecesPerKind(int total);

// Appends seeds 1 .. PiecesPerKind(total)[kind] of every kind, kind by
// kind, to `library`. Errors: InvalidArgument for a total outside
// [0, 10,000] (naming "parametric"), AlreadyExists for a short id the
// library has, errors of BuildPiece.
absl::Status AppendParametricItems(int total, furniture::FurnitureLibrary* library);

}  // namespace samp::studio::parametric

#endif  // SAMP_STUDIO_PARAMETRIC_LIBRARY_H_
