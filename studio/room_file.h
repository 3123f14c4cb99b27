// Room files: the scene a generated clip was recorded in, as a short text
// file of placements (docs/studio.md, "Room files"), so that `samp-studio
// check --room` can measure penetration and contacts of clips long after
// `generate` made them, without the generator's options.
//
// Format (UTF-8 text, one record per line, fields separated by single
// spaces, numbers in C locale with 9 significant digits so floats round
// trip exactly):
//   samp-room 1
//   size WIDTH DEPTH
//   box ID CATEGORY MINX MINY MINZ MAXX MAXY MAXZ
//   piece ID CATEGORY SHORT_ID X Y Z YAW [SX SY SZ]
// `box`: generated geometry (floor, walls), an axis-aligned box in world
// coordinates. `piece`: a catalog model at catalog size (Catalog::LoadModel)
// or, for a parametric piece id ("p-sofa-17", studio/parametric), the
// piece the id rebuilds,
// scaled by SX SY SZ along its own axes about its origin (optional, default
// 1 1 1, each finite and in [0.5, 2]; RoomPiece::scale, written only when
// not 1 1 1: the variant rooms of augmented clips), turned by YAW radians
// about +Y and placed at (X, Y, Z). CATEGORY is
// scene::CategoryName's ("chair", "floor", ...). Lines starting with '#' are
// comments. Order is the scene's object order.
//
// Thread safety: pure functions; the catalog is only read (thread-safe).
#ifndef SAMP_STUDIO_ROOM_FILE_H_
#define SAMP_STUDIO_ROOM_FILE_H_

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/furniture/catalog.h"
#include "core/scene/scene.h"
#include "studio/rooms.h"

namespace samp::studio {

// The file's text for `room`. Errors: InvalidArgument when an input is
// neither a shell box (floor, walls) nor one of the room's pieces.
absl::StatusOr<std::string> FormatRoomFile(const Room& room);
absl::Status WriteRoomFile(const Room& room, const std::string& path);

struct RoomFileLimits {
  size_t max_bytes = 1 << 20;  // [Units: bytes]
  size_t max_objects = 4096;
};

// The scene inputs the text describes, catalog pieces loaded from `catalog`.
// Errors: InvalidArgument naming the line and field ("room file line 4:
// category: unknown 'chiar'", "room file line 7: scale: must be in [0.5, 2],
// got 3"); NotFound for a short id the catalog lacks;
// ResourceExhausted over `limits`; errors of Catalog::LoadModel.
absl::StatusOr<std::vector<scene::ObjectInput>> ParseRoomFile(std::string_view text,
                                                              const furniture::Catalog& catalog,
                                                              const RoomFileLimits& limits = {});
// Reads and parses `path`. Errors: NotFound / Internal for an unreadable
// file (naming it), ResourceExhausted for one over limits.max_bytes, and
// those of ParseRoomFile (prefixed with the path).
absl::StatusOr<std::vector<scene::ObjectInput>> ReadRoomFile(const std::string& path,
                                                             const furniture::Catalog& catalog,
                                                             const RoomFileLimits& limits = {});
// ReadRoomFile, then builds the scene (scene::Scene::Build with
// `options`). Errors: those of ReadRoomFile and Scene::Build.
absl::StatusOr<std::unique_ptr<const scene::Scene>> LoadRoomScene(
    const std::string& path, const furniture::Catalog& catalog,
    const scene::SceneBuildOptions& options = {}, const RoomFileLimits& limits = {});

}  // namespace samp::studio

#endif  // SAMP_STUDIO_ROOM_FILE_H_
