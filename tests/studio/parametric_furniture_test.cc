// Parametric pieces: every drawn shape is a valid mesh standing like a
// catalog model, its exact goals pass the library's independent check
// (furniture::CheckGoal), and the library's goal search (FindGoals) finds
// the same goals in the mesh alone.
#include <cmath>
#include <cstdio>
#include <string>

#include "gtest/gtest.h"
#include "studio/parametric/furniture.h"

namespace samp::studio::parametric {
namespace {

using furniture::InteractionGoal;
using geometry::Vec3;

constexpr int kSeeds = 60;

TEST(ParametricFurnitureTest, EveryDrawnSeatStandsLikeACatalogModel) {
  for (int k = 0; k < kPieceKindCount; ++k) {
    const auto kind = static_cast<PieceKind>(k);
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const std::string what = std::string(PieceKindName(kind)) + " " + std::to_string(seed);
      absl::StatusOr<ParametricPiece> seat = BuildPiece(DrawParams(kind, seed));
      ASSERT_TRUE(seat.ok()) << what << ": " << seat.status();
      ASSERT_TRUE(scene::ValidateMesh(seat->mesh).ok()) << what;
      const geometry::Aabb bounds = seat->mesh.Bounds();
      EXPECT_NEAR(bounds.min.y(), 0.0f, 1e-5f) << what;
      EXPECT_NEAR(bounds.min.x() + bounds.max.x(), 0.0f, 1e-4f) << what;
      EXPECT_NEAR(bounds.min.z() + bounds.max.z(), 0.0f, 1e-4f) << what;
      ASSERT_FALSE(seat->goals.empty()) << what;
      for (const InteractionGoal& goal : seat->goals) {
        EXPECT_NEAR(goal.surface_height, seat->params.seat_height, 1e-4f) << what;
        const absl::Status checked = furniture::CheckGoal(seat->mesh, seat->category, goal);
        EXPECT_TRUE(checked.ok()) << what << ": " << checked;
      }
    }
  }
}

// The search is a heuristic over the mesh; it may turn or miss a goal that
// CheckGoal accepts (a deep armless chair, seed 39, reads its front
// 35 deg askew), so 95 % must agree, and the others are listed.
TEST(ParametricFurnitureTest, TheLibrarysSearchFindsTheExactGoals) {
  int compared = 0, agreed = 0;
  for (int k = 0; k <= static_cast<int>(PieceKind::kArmchair); ++k) {
    const auto kind = static_cast<PieceKind>(k);
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      std::string what = std::string(PieceKindName(kind)) + " " + std::to_string(seed);
      absl::StatusOr<ParametricPiece> seat = BuildPiece(DrawParams(kind, seed));
      ASSERT_TRUE(seat.ok()) << what;
      const PieceParams& p = seat->params;
      what += " (seat " + std::to_string(p.seat_height) + " m high, " +
              std::to_string(p.seat_depth) + " deep, back reclined " +
              std::to_string(p.recline_deg) + " deg, arms " + std::to_string(p.arms) + ")";
      absl::StatusOr<std::vector<InteractionGoal>> found =
          furniture::FindGoals(seat->mesh, seat->category);
      ASSERT_TRUE(found.ok()) << what << ": " << found.status();
      EXPECT_LE(std::abs(static_cast<int>(found->size()) - static_cast<int>(seat->goals.size())),
                kind == PieceKind::kBench ? 1 : 0)
          << what;
      for (const InteractionGoal& goal : seat->goals) {
        ++compared;
        bool matched = false;
        for (const InteractionGoal& g : *found) {
          // The search sits the pelvis up to 0.20 m in front of a back,
          // as far forward as the thighs fit: on deep seats up to 8 cm
          // further forward than the exact goal, which sits back against
          // the backrest. A bench's goals are its length split in 0.5 m
          // seats, which the search measures to a few centimetres: a
          // length near a multiple of 0.5 m may split into one seat more
          // or less, each within half a seat of the exact ones.
          const Vec3 d = g.position - goal.position;
          const float along = d.dot(goal.forward);
          const float across = (d - along * goal.forward).norm();
          const bool bench = kind == PieceKind::kBench;
          if (across > (bench ? 0.26f : 0.05f) || along < -0.05f || along > 0.10f) continue;
          if (!goal.any_direction && g.forward.dot(goal.forward) < std::cos(0.26f)) continue;
          matched = true;
          // What the search sees beside and under the seat agrees too (a
          // stool's ring it may miss: CheckGoal above accepts the exact one).
          EXPECT_EQ(g.has_back, goal.has_back) << what;
          EXPECT_EQ(g.armrest_height > 0, goal.armrest_height > 0) << what;
          if (goal.armrest_height > 0) {
            EXPECT_NEAR(g.armrest_height, goal.armrest_height, 0.02f) << what;
          }
          if (kind == PieceKind::kChair) {
            EXPECT_EQ(g.rung_height > 0, goal.rung_height > 0) << what;
          }
          if (goal.rung_height > 0 && g.rung_height > 0) {
            EXPECT_NEAR(g.rung_height, goal.rung_height, 0.02f) << what;
          }
        }
        std::string seen;
        for (const InteractionGoal& g : *found) {
          seen += " (" + std::to_string(g.position.x()) + " " + std::to_string(g.position.y()) +
                  " " + std::to_string(g.position.z()) + " facing " +
                  std::to_string(g.forward.x()) + " " + std::to_string(g.forward.z()) + ")";
        }
        if (matched) {
          ++agreed;
        } else {
          std::printf("%s: no goal found near (%.3f %.3f %.3f); found%s\n", what.c_str(),
                      goal.position.x(), goal.position.y(), goal.position.z(), seen.c_str());
        }
      }
    }
  }
  std::printf("the search agrees on %d of %d exact goals\n", agreed, compared);
  EXPECT_GE(compared, 3 * kSeeds);
  EXPECT_GE(agreed, 0.95 * compared) << agreed << " of " << compared;
}

// Sofas, corner sofas and beds: the search slices a sofa's seat into
// places its own way (one per 0.5 m of row) and puts a lie lane where the
// surface is widest, so its goals are compared loosely: a sit goal within
// half a seat across and 0.12 m along the facing, a lie goal within
// 0.35 m facing the same way. Most must agree; the others are listed.
TEST(ParametricFurnitureTest, TheLibrarysSearchFindsSofaAndBedGoals) {
  for (const PieceKind kind : {PieceKind::kSofa, PieceKind::kCornerSofa, PieceKind::kBed}) {
    int compared = 0, agreed = 0, searched = 0;
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const std::string what = std::string(PieceKindName(kind)) + " " + std::to_string(seed);
      absl::StatusOr<ParametricPiece> piece = BuildPiece(DrawParams(kind, seed));
      ASSERT_TRUE(piece.ok()) << what;
      absl::StatusOr<std::vector<InteractionGoal>> found =
          furniture::FindGoals(piece->mesh, piece->category);
      if (!found.ok()) {
        std::printf("%s: the search finds no goal: %s\n", what.c_str(),
                    std::string(found.status().message()).c_str());
        compared += static_cast<int>(piece->goals.size());
        continue;
      }
      ++searched;
      for (const InteractionGoal& goal : piece->goals) {
        ++compared;
        bool matched = false;
        for (const InteractionGoal& g : *found) {
          if (g.action != goal.action || g.forward.dot(goal.forward) < std::cos(0.5f)) continue;
          const Vec3 d = g.position - goal.position;
          const float along = d.dot(goal.forward);
          const float across = (d - along * goal.forward).norm();
          if (goal.action == furniture::GoalAction::kSit
                  ? (across <= 0.33f && along >= -0.05f && along <= 0.12f)
                  : d.norm() <= 0.35f) {
            matched = true;
          }
        }
        if (matched) {
          ++agreed;
        } else {
          std::printf("%s: no %s goal found near (%.3f %.3f %.3f) facing (%.2f %.2f)\n",
                      what.c_str(), goal.action == furniture::GoalAction::kSit ? "sit" : "lie",
                      goal.position.x(), goal.position.y(), goal.position.z(), goal.forward.x(),
                      goal.forward.z());
        }
      }
    }
    std::printf("%s: the search agrees on %d of %d exact goals (%d of %d pieces searched)\n",
                PieceKindName(kind), agreed, compared, searched, kSeeds);
    EXPECT_GE(agreed, 0.8 * compared) << PieceKindName(kind);
  }
}

TEST(ParametricFurnitureTest, SameSeedSameSeatOtherSeedOtherSeat) {
  const absl::StatusOr<ParametricPiece> a = BuildPiece(DrawParams(PieceKind::kChair, 7));
  const absl::StatusOr<ParametricPiece> b = BuildPiece(DrawParams(PieceKind::kChair, 7));
  const absl::StatusOr<ParametricPiece> c = BuildPiece(DrawParams(PieceKind::kChair, 8));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->mesh.vertices, b->mesh.vertices);
  EXPECT_NE(a->params.seat_depth, c->params.seat_depth);
}

TEST(ParametricFurnitureTest, AFieldOutsideItsRangeIsNamed) {
  PieceParams p = DrawParams(PieceKind::kChair, 1);
  p.seat_height = 0.95f;
  absl::StatusOr<ParametricPiece> seat = BuildPiece(p);
  ASSERT_FALSE(seat.ok());
  EXPECT_TRUE(absl::IsInvalidArgument(seat.status()));
  EXPECT_NE(seat.status().message().find("params.seat_height"), std::string::npos);
  p = DrawParams(PieceKind::kBench, 1);
  p.bench_length = std::nanf("");
  EXPECT_NE(BuildPiece(p).status().message().find("params.bench_length"), std::string::npos);
}

}  // namespace
}  // namespace samp::studio::parametric
