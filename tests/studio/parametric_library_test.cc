// Parametric pieces as library items: ids that round-trip, items that are
// the pieces, held-out regions of the documented size, and the library's
// counts per kind.
#include <cmath>
#include <string>

#include "gtest/gtest.h"
#include "studio/parametric/furniture.h"
#include "studio/parametric/library.h"

namespace samp::studio::parametric {
namespace {

TEST(ParametricLibraryTest, PieceIdsRoundTrip) {
  for (int k = 0; k < kPieceKindCount; ++k) {
    const auto kind = static_cast<PieceKind>(k);
    const std::optional<PieceRef> ref = ParsePieceId(PieceId(kind, 417));
    ASSERT_TRUE(ref.has_value()) << PieceKindName(kind);
    EXPECT_EQ(ref->kind, kind);
    EXPECT_EQ(ref->seed, 417u);
  }
  EXPECT_EQ(PieceId(PieceKind::kCornerSofa, 3), "p-corner_sofa-3");
  for (const char* text : {"sofa2", "p-sofa", "p-sofa-", "p-sofa-0", "p-sofa-x", "p-table-3",
                           "p-sofa-3a", "p-sofa-99999999999", "q-sofa-3", ""}) {
    EXPECT_FALSE(ParsePieceId(text).has_value()) << text;
  }
}

TEST(ParametricLibraryTest, AnItemIsItsPiece) {
  absl::StatusOr<furniture::FurnitureItem> item = ParametricItem("p-bed-5");
  ASSERT_TRUE(item.ok()) << item.status();
  absl::StatusOr<ParametricPiece> piece = BuildPiece(DrawParams(PieceKind::kBed, 5));
  ASSERT_TRUE(piece.ok());
  EXPECT_EQ(item->short_id, "p-bed-5");
  EXPECT_EQ(item->category, scene::ObjectCategory::kBed);
  EXPECT_EQ(item->catalog_category, scene::ObjectCategory::kBed);
  EXPECT_EQ(item->mesh.vertices, piece->mesh.vertices);
  EXPECT_EQ(item->goals.size(), piece->goals.size());
  EXPECT_EQ(item->held_out, InHeldOutRegion(piece->params));
  EXPECT_TRUE(item->bounds.max.isApprox(piece->mesh.Bounds().max));
  EXPECT_TRUE(absl::IsNotFound(ParametricItem("sofa2").status()));
}

// The regions hold out about the share docs/furniture.md gives, and
// every kind has pieces on both sides within its first 60 seeds.
TEST(ParametricLibraryTest, HeldOutRegionsHoldOutTheirShare) {
  // chair, stool, bench, armchair, sofa, corner sofa, bed.
  constexpr double kShare[kPieceKindCount] = {0.2, 0.25, 0.2, 0.2, 0.2, 0.25, 0.2};
  constexpr int kDraws = 1000;
  for (int k = 0; k < kPieceKindCount; ++k) {
    const auto kind = static_cast<PieceKind>(k);
    int held = 0, held_early = 0;
    for (uint64_t seed = 1; seed <= kDraws; ++seed) {
      const bool out = InHeldOutRegion(DrawParams(kind, seed));
      held += out;
      if (seed <= 60) held_early += out;
    }
    EXPECT_NEAR(static_cast<double>(held) / kDraws, kShare[k], 0.05) << PieceKindName(kind);
    EXPECT_GT(held_early, 0) << PieceKindName(kind);
    EXPECT_LT(held_early, 60) << PieceKindName(kind);
  }
}

TEST(ParametricLibraryTest, AppendsEveryKindInItsShare) {
  const std::array<int, kPieceKindCount> counts = PiecesPerKind(100);
  int sum = 0;
  for (int c : counts) sum += c;
  EXPECT_EQ(sum, 100);
  EXPECT_EQ(counts[static_cast<int>(PieceKind::kBed)], 19);
  EXPECT_EQ(counts[static_cast<int>(PieceKind::kChair)], 24);

  furniture::FurnitureLibrary library;
  ASSERT_TRUE(AppendParametricItems(30, &library).ok());
  ASSERT_EQ(library.items.size(), 30u);
  int per_category[16] = {};
  for (const furniture::FurnitureItem& item : library.items) {
    EXPECT_FALSE(item.goals.empty()) << item.short_id;
    ++per_category[static_cast<int>(item.category)];
  }
  EXPECT_EQ(per_category[static_cast<int>(scene::ObjectCategory::kBed)], 5);
  EXPECT_NE(library.Find("p-chair-1"), nullptr);
  EXPECT_TRUE(absl::IsAlreadyExists(AppendParametricItems(30, &library)));
  const absl::Status negative = AppendParametricItems(-1, &library);
  EXPECT_TRUE(absl::IsInvalidArgument(negative));
  EXPECT_NE(negative.message().find("parametric"), std::string::npos);
}

}  // namespace
}  // namespace samp::studio::parametric
