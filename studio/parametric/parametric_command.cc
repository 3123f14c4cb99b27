#include "studio/parametric/parametric_command.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "studio/command_flags.h"
#include "studio/parametric/furniture.h"
#include "studio/parametric/library.h"
#include "studio/picture/picture_sheet.h"

namespace samp::studio::parametric {

const char kParametricUsage[] =
    "usage: samp-studio parametric [--kinds=all|KIND,KIND...] [--seeds=A-B] [--png=PATH]\n"
    "  lists parametric pieces (kinds: chair stool bench armchair sofa corner_sofa bed;\n"
    "  seeds default 1-8, at most 2000 pieces) and draws them with their goals on a sheet\n"
    "  exit: 0 listed, 2 usage error, 1 a piece fails or the picture cannot be written\n";

namespace {

constexpr int kExitPass = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kMaxPieces = 2000;
constexpr int kCellPx = 300;
constexpr int kColumns = 6;

std::optional<PieceKind> KindNamed(std::string_view name) {
  for (int k = 0; k < kPieceKindCount; ++k) {
    if (name == PieceKindName(static_cast<PieceKind>(k))) return static_cast<PieceKind>(k);
  }
  return std::nullopt;
}

int Usage(const std::string& why) {
  std::fprintf(stderr, "samp-studio parametric: %s\n%s", why.c_str(), kParametricUsage);
  return kExitUsage;
}

// The goals, drawn: a sit goal's pelvis and facing in red, a lie goal's
// body line from the feet's end to the head's in blue, an arrow to the head.
void DrawGoals(const std::vector<furniture::InteractionGoal>& goals, picture::PictureSheet* sheet) {
  for (const furniture::InteractionGoal& goal : goals) {
    if (goal.action == furniture::GoalAction::kSit) {
      sheet->AddArrow(goal.position, goal.forward, 0.3, {0.85, 0.1, 0.1});
    } else {
      const picture::Rgb blue = {0.1, 0.3, 0.9};
      sheet->AddSegment(goal.position - goal.foot_room * goal.forward,
                        goal.position + goal.head_room * goal.forward, blue, 1.5);
      sheet->AddArrow(goal.position, goal.forward, 0.5, blue);
    }
  }
}

}  // namespace

int RunParametric(const std::vector<std::string>& args) {
  std::vector<PieceKind> kinds;
  int first = 1, last = 8;
  std::string png;
  for (const std::string& arg : args) {
    if (std::optional<std::string> v = FlagValue(arg, "kinds")) {
      if (*v == "all") continue;
      for (const std::string& name : std::vector<std::string>(absl::StrSplit(*v, ','))) {
        const std::optional<PieceKind> kind = KindNamed(name);
        if (!kind) return Usage(absl::StrCat("--kinds: unknown kind '", name, "'"));
        kinds.push_back(*kind);
      }
    } else if (std::optional<std::string> v = FlagValue(arg, "seeds")) {
      const std::vector<std::string> ends = absl::StrSplit(*v, '-');
      if (ends.size() != 2 || !absl::SimpleAtoi(ends[0], &first) ||
          !absl::SimpleAtoi(ends[1], &last) || first < 1 || last < first) {
        return Usage(absl::StrCat("--seeds: expected A-B with 1 <= A <= B, got '", *v, "'"));
      }
    } else if (std::optional<std::string> v = FlagValue(arg, "png")) {
      png = *v;
    } else {
      return Usage(absl::StrCat("unknown argument ", arg));
    }
  }
  if (kinds.empty()) {
    for (int k = 0; k < kPieceKindCount; ++k) kinds.push_back(static_cast<PieceKind>(k));
  }
  const int64_t pieces = static_cast<int64_t>(kinds.size()) * (last - first + 1);
  if (pieces > kMaxPieces) {
    return Usage(absl::StrCat("--seeds: ", pieces, " pieces, more than ", kMaxPieces));
  }
  std::optional<picture::PictureSheet> sheet;
  if (!png.empty()) {
    const int rows = static_cast<int>((pieces + kColumns - 1) / kColumns);
    absl::StatusOr<picture::PictureSheet> made = picture::PictureSheet::Create(
        kColumns, std::min(rows, 64), kCellPx,
        "Parametric furniture: sit goals red (facing), lie goals blue (toward the head)");
    if (!made.ok()) {
      std::fprintf(stderr, "samp-studio parametric: %s\n", made.status().ToString().c_str());
      return kExitFailure;
    }
    sheet = std::move(*made);
  }
  std::printf("%-18s %-13s %-20s %4s %4s %s\n", "id", "category", "size w x d x h (m)", "sit",
              "lie", "split");
  int cell = 0;
  for (const PieceKind kind : kinds) {
    for (int seed = first; seed <= last; ++seed) {
      const std::string id = PieceId(kind, static_cast<uint64_t>(seed));
      absl::StatusOr<furniture::FurnitureItem> item = ParametricItem(id);
      if (!item.ok()) {
        std::fprintf(stderr, "samp-studio parametric: %s: %s\n", id.c_str(),
                     item.status().ToString().c_str());
        return kExitFailure;
      }
      int sit = 0, lie = 0;
      for (const furniture::InteractionGoal& goal : item->goals) {
        (goal.action == furniture::GoalAction::kSit ? sit : lie) += 1;
      }
      const geometry::Vec3 size = item->bounds.Size();
      std::printf("%-18s %-13s %-20s %4d %4d %s\n", id.c_str(),
                  std::string(scene::CategoryName(item->category)).c_str(),
                  absl::StrFormat("%.2f x %.2f x %.2f", size.x(), size.z(), size.y()).c_str(), sit,
                  lie, item->held_out ? "held out" : "train");
      if (sheet.has_value()) {
        sheet->BeginCell(cell++, item->bounds, 35, 28,
                         absl::StrCat(id, item->held_out ? " (held out)" : ""));
        sheet->AddMesh(item->mesh, {0.78, 0.66, 0.5});
        DrawGoals(item->goals, &*sheet);
      }
    }
  }
  if (sheet.has_value()) {
    if (absl::Status written = sheet->WritePng(png); !written.ok()) {
      std::fprintf(stderr, "samp-studio parametric: %s\n", written.ToString().c_str());
      return kExitFailure;
    }
    std::printf("wrote %s\n", png.c_str());
  }
  return kExitPass;
}

}  // namespace samp::studio::parametric
