#include "studio/parametric/library.h"

#include "absl/strings/str_cat.h"

namespace samp::studio::parametric {

absl::StatusOr<furniture::FurnitureItem> ParametricItem(std::string_view short_id) {
  const std::optional<PieceRef> ref = ParsePieceId(short_id);
  if (!ref.has_value()) {
    return absl::NotFoundError(
        absl::StrCat("'", std::string(short_id), "' is not a parametric piece id"));
  }
  const PieceParams params = DrawParams(ref->kind, ref->seed);
  absl::StatusOr<ParametricPiece> piece = BuildPiece(params);
  if (!piece.ok()) return piece.status();
  furniture::FurnitureItem item;
  item.short_id = std::string(short_id);
  item.name = absl::StrCat("Parametric ", PieceKindName(ref->kind), " ", ref->seed);
  item.catalog_category = piece->category;
  item.category = piece->category;
  item.mesh = std::move(piece->mesh);
  item.bounds = item.mesh.Bounds();
  item.goals = std::move(piece->goals);
  item.held_out = InHeldOutRegion(params);
  return item;
}

std::array<int, kPieceKindCount> PiecesPerKind(int total) {
  // In PieceKind order: chair, stool, bench, armchair, sofa, corner sofa, bed.
  constexpr std::array<int, kPieceKindCount> kPercent = {24, 11, 7, 12, 16, 11, 19};
  std::array<int, kPieceKindCount> counts = {};
  int given = 0;
  for (int k = 0; k < kPieceKindCount; ++k) {
    counts[k] = total * kPercent[k] / 100;
    given += counts[k];
  }
  counts[static_cast<int>(PieceKind::kChair)] += total - given;
  return counts;
}

absl::Status AppendParametricItems(int total, furniture::FurnitureLibrary* library) {
  if (total < 0 || total > 10'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("parametric: must be in [0, 10000], got ", total));
  }
  const std::array<int, kPieceKindCount> counts = PiecesPerKind(total);
  for (int k = 0; k < kPieceKindCount; ++k) {
    for (int seed = 1; seed <= counts[k]; ++seed) {
      const std::string id = PieceId(static_cast<PieceKind>(k), static_cast<uint64_t>(seed));
      if (library->Find(id) != nullptr) {
        return absl::AlreadyExistsError(absl::StrCat("parametric: the library has '", id, "'"));
      }
      absl::StatusOr<furniture::FurnitureItem> item = ParametricItem(id);
      if (!item.ok()) return item.status();
      library->items.push_back(*std::move(item));
    }
  }
  return absl::OkStatus();
}

}  // namespace samp::studio::parametric
