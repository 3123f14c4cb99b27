// Room files (studio/room_file.h): a generated room written and read back
// gives the same scene, and `samp-studio check --room` measures clips
// against it. Real rooms of Debian's CC0 library.
#include "studio/room_file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "core/furniture/catalog.h"
#include "core/furniture/seats.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "studio/generate.h"
#include "studio/locomotion.h"
#include "studio/penetration.h"
#include "tests/studio/cc0_library.h"
#include "tests/studio/run_studio.h"

namespace samp::studio {
namespace {

using ::testing::HasSubstr;

class RoomFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const testing::Cc0Library* cc0 = testing::LoadCc0Library();
    if (cc0 == nullptr) GTEST_SKIP() << "sweethome3d-furniture is not installed";
    catalog_ = cc0->catalog.get();
    library_ = &cc0->library;
  }
  Room MakeRoom(uint64_t seed) const {
    absl::StatusOr<Room> room = GenerateRoom(*library_, seed);
    EXPECT_TRUE(room.ok()) << room.status();
    return *std::move(room);
  }
  std::string Parse(const std::string& text) const {
    return std::string(ParseRoomFile(text, *catalog_).status().message());
  }

  const furniture::Catalog* catalog_ = nullptr;
  const furniture::FurnitureLibrary* library_ = nullptr;
};

TEST_F(RoomFileTest, RoundTripGivesTheSameObjectsInWorldSpace) {
  const Room room = MakeRoom(3);
  absl::StatusOr<std::string> text = FormatRoomFile(room);
  ASSERT_TRUE(text.ok()) << text.status();
  absl::StatusOr<std::vector<scene::ObjectInput>> inputs = ParseRoomFile(*text, *catalog_);
  ASSERT_TRUE(inputs.ok()) << inputs.status();
  ASSERT_EQ(inputs->size(), room.inputs.size());
  for (size_t i = 0; i < inputs->size(); ++i) {
    const scene::ObjectInput& a = room.inputs[i];
    const scene::ObjectInput& b = (*inputs)[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.category, b.category) << a.id;
    // Shell boxes may list their corners in another order; compare bounds
    // and, for catalog pieces, every vertex.
    geometry::Aabb box_a, box_b;
    for (const geometry::Vec3& v : a.local_mesh.vertices) box_a.Extend(a.pose * v);
    for (const geometry::Vec3& v : b.local_mesh.vertices) box_b.Extend(b.pose * v);
    EXPECT_LT((box_a.min - box_b.min).norm(), 1e-5f) << a.id;
    EXPECT_LT((box_a.max - box_b.max).norm(), 1e-5f) << a.id;
    if (a.local_mesh.vertices.size() != 8) {
      ASSERT_EQ(a.local_mesh.vertices.size(), b.local_mesh.vertices.size()) << a.id;
      for (size_t v = 0; v < a.local_mesh.vertices.size(); ++v) {
        ASSERT_LT((a.pose * a.local_mesh.vertices[v] - b.pose * b.local_mesh.vertices[v]).norm(),
                  1e-5f)
            << a.id << " vertex " << v;
      }
    }
  }
}

// A variant room with a scaled piece (an augmented twin's) writes the
// scale on that piece's record only, and reads back the scaled mesh.
TEST_F(RoomFileTest, RoundTripKeepsAPiecesScale) {
  const Room room = MakeRoom(3);
  ASSERT_FALSE(room.interactables.empty());
  const std::string id = room.interactables.front().id;
  const geometry::Vec3 scale(1.04f, 0.9f, 0.875f);
  PieceChange change;
  change.scale = scale;
  absl::StatusOr<Room> variant = VariantRoom(*library_, room, id, change);
  ASSERT_TRUE(variant.ok()) << variant.status();
  EXPECT_EQ(variant->interactables.front().scale, scale);
  absl::StatusOr<std::string> text = FormatRoomFile(*variant);
  ASSERT_TRUE(text.ok()) << text.status();
  int scaled_records = 0;
  for (absl::string_view line : absl::StrSplit(*text, '\n')) {
    if (!absl::StartsWith(line, "piece ")) continue;
    const std::vector<absl::string_view> fields = absl::StrSplit(line, ' ');
    const bool is_scaled = fields[1] == id;
    EXPECT_EQ(fields.size(), is_scaled ? 11u : 8u) << line;
    scaled_records += is_scaled;
  }
  EXPECT_EQ(scaled_records, 1);
  absl::StatusOr<std::vector<scene::ObjectInput>> inputs = ParseRoomFile(*text, *catalog_);
  ASSERT_TRUE(inputs.ok()) << inputs.status();
  ASSERT_EQ(inputs->size(), variant->inputs.size());
  bool compared = false;
  for (size_t i = 0; i < inputs->size(); ++i) {
    const scene::ObjectInput& a = variant->inputs[i];
    const scene::ObjectInput& b = (*inputs)[i];
    if (a.id != id) continue;
    compared = true;
    const scene::ObjectInput& unscaled = room.inputs[i];
    ASSERT_EQ(a.local_mesh.vertices.size(), b.local_mesh.vertices.size());
    for (size_t v = 0; v < a.local_mesh.vertices.size(); ++v) {
      ASSERT_LT((a.pose * a.local_mesh.vertices[v] - b.pose * b.local_mesh.vertices[v]).norm(),
                1e-5f);
      ASSERT_LT(
          (a.local_mesh.vertices[v] - unscaled.local_mesh.vertices[v].cwiseProduct(scale)).norm(),
          1e-6f);
    }
  }
  EXPECT_TRUE(compared);
  // The variant's scene holds the scaled piece, its grid included.
  const scene::SceneObject* object = variant->scene->FindObject(id);
  const scene::SceneObject* before = room.scene->FindObject(id);
  ASSERT_TRUE(object != nullptr && before != nullptr);
  ASSERT_TRUE(object->grid.has_value() && before->grid.has_value());
  EXPECT_FALSE(object->grid->half_extents().isApprox(before->grid->half_extents(), 1e-3f));
  EXPECT_EQ(variant->navmesh, nullptr);

  EXPECT_THAT(std::string(VariantRoom(*library_, room, "no_such_piece", change).status().message()),
              HasSubstr("piece_id: 'no_such_piece'"));
  change.scale = geometry::Vec3(1, 3, 1);
  EXPECT_THAT(std::string(VariantRoom(*library_, room, id, change).status().message()),
              HasSubstr("scale: must be in [0.5, 2]"));
}

// A variant room with a switched piece (a switched twin's) writes the new
// item's short id on that piece's record, at the same pose and without a
// scale, and reads back the new item's mesh; the piece's goals are the new
// item's, placed where it stands.
TEST_F(RoomFileTest, RoundTripKeepsASwitchedPiece) {
  const Room room = MakeRoom(3);
  ASSERT_FALSE(room.interactables.empty());
  const RoomPiece& piece = room.interactables.front();
  size_t other = library_->items.size();
  for (size_t i = 0; i < library_->items.size(); ++i) {
    const furniture::FurnitureItem& item = library_->items[i];
    if (i != piece.item_index && item.category == piece.category && !item.goals.empty()) other = i;
  }
  ASSERT_LT(other, library_->items.size()) << "no other item of the category";
  const furniture::FurnitureItem& item = library_->items[other];
  PieceChange change;
  change.item_index = other;
  absl::StatusOr<Room> variant = VariantRoom(*library_, room, piece.id, change);
  ASSERT_TRUE(variant.ok()) << variant.status();
  const RoomPiece& switched = variant->interactables.front();
  EXPECT_EQ(switched.id, piece.id);
  EXPECT_EQ(switched.short_id, item.short_id);
  EXPECT_EQ(switched.item_index, other);
  EXPECT_EQ(switched.held_out, item.held_out);
  EXPECT_TRUE(switched.pose.isApprox(piece.pose));
  EXPECT_EQ(switched.scale, geometry::Vec3::Ones());
  EXPECT_FALSE(switched.goals.empty());
  for (const RoomGoal& g : switched.goals) {
    ASSERT_LT(g.goal_index, item.goals.size());
    EXPECT_LT((g.position - piece.pose * item.goals[g.goal_index].position).norm(), 1e-5f);
  }

  absl::StatusOr<std::string> text = FormatRoomFile(*variant);
  ASSERT_TRUE(text.ok()) << text.status();
  bool listed = false;
  for (absl::string_view line : absl::StrSplit(*text, '\n')) {
    const std::vector<absl::string_view> fields = absl::StrSplit(line, ' ');
    if (fields.size() < 4 || fields[0] != "piece" || fields[1] != piece.id) continue;
    listed = true;
    EXPECT_EQ(fields[3], item.short_id) << line;
    EXPECT_EQ(fields.size(), 8u) << line;  // no scale
  }
  EXPECT_TRUE(listed);
  absl::StatusOr<std::vector<scene::ObjectInput>> inputs = ParseRoomFile(*text, *catalog_);
  ASSERT_TRUE(inputs.ok()) << inputs.status();
  ASSERT_EQ(inputs->size(), variant->inputs.size());
  for (size_t i = 0; i < inputs->size(); ++i) {
    const scene::ObjectInput& a = variant->inputs[i];
    const scene::ObjectInput& b = (*inputs)[i];
    if (a.id != piece.id) continue;
    EXPECT_EQ(a.category, b.category);
    ASSERT_EQ(a.local_mesh.vertices.size(), item.mesh.vertices.size());
    ASSERT_EQ(b.local_mesh.vertices.size(), item.mesh.vertices.size());
    for (size_t v = 0; v < a.local_mesh.vertices.size(); ++v) {
      ASSERT_LT((a.pose * a.local_mesh.vertices[v] - b.pose * b.local_mesh.vertices[v]).norm(),
                1e-5f);
    }
  }
  const scene::SceneObject* object = variant->scene->FindObject(piece.id);
  ASSERT_TRUE(object != nullptr && object->grid.has_value());
  EXPECT_EQ(variant->navmesh, nullptr);

  change.scale = geometry::Vec3(1.0f, 1.1f, 1.0f);
  EXPECT_THAT(std::string(VariantRoom(*library_, room, piece.id, change).status().message()),
              HasSubstr("change: a switched piece"));
  change.scale = geometry::Vec3::Ones();
  change.item_index = library_->items.size();
  EXPECT_THAT(std::string(VariantRoom(*library_, room, piece.id, change).status().message()),
              HasSubstr("change.item_index"));
}

TEST_F(RoomFileTest, ClipPenetratesTheRebuiltSceneExactlyAsTheOriginal) {
  const Room room = MakeRoom(4);
  absl::StatusOr<PlannedClip> plan = PlanClip(room, 0, 9);
  ASSERT_TRUE(plan.ok()) << plan.status();
  absl::StatusOr<clip::Clip> clip = Locomote(plan->script, plan->style);
  ASSERT_TRUE(clip.ok()) << clip.status();
  const std::string path = ::testing::TempDir() + "/room_file_test.room";
  ASSERT_TRUE(WriteRoomFile(room, path).ok());
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene = LoadRoomScene(path, *catalog_);
  ASSERT_TRUE(scene.ok()) << scene.status();
  PenetrationOptions strict;  // contacts get no allowance: every touch counts
  strict.allow_contacts = false;
  absl::StatusOr<ClipPenetration> original = MeasurePenetration(*clip, *room.scene, strict);
  absl::StatusOr<ClipPenetration> rebuilt = MeasurePenetration(*clip, **scene, strict);
  ASSERT_TRUE(original.ok() && rebuilt.ok());
  EXPECT_GT(original->penetrating_frames, 0u) << "the clip should touch something";
  EXPECT_EQ(original->penetrating_frames, rebuilt->penetrating_frames);
  EXPECT_EQ(original->frames_per_capsule, rebuilt->frames_per_capsule);
  const ContactConsistency a = MeasureContactConsistency(*clip, *room.scene);
  const ContactConsistency b = MeasureContactConsistency(*clip, **scene);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.consistent, b.consistent);
}

TEST_F(RoomFileTest, BadFilesAreErrorsNamingLineAndField) {
  EXPECT_THAT(Parse("not a room\n"), HasSubstr("line 1: header"));
  EXPECT_THAT(Parse(""), HasSubstr("header"));
  EXPECT_THAT(Parse("samp-room 1\nbox floor floor 0 0 0 1 1 1\n"), HasSubstr("no size record"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\nbox floor flor 0 0 0 1 1 1\n"),
              HasSubstr("line 3: category: unknown 'flor'"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\nbox floor floor 0 0 0 1 x 1\n"),
              HasSubstr("line 3: box: not a finite number: 'x'"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\nbox floor floor 0 0 0 1 nan 1\n"),
              HasSubstr("not a finite number"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\nbox floor floor 0 0 0 1 0 1\n"),
              HasSubstr("min must be below max"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\nbox floor floor 0 0 0\n"), HasSubstr("box: needs"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\npiece p0 chair noSuchChair 0 0 0 0\n"),
              HasSubstr("short_id: 'noSuchChair' is not in the catalog"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\ntable t chair\n"),
              HasSubstr("line 3: record: unknown 'table'"));
  // The optional scale of a piece: three finite factors in [0.5, 2].
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\npiece p0 chair chair 0 0 0 0 1 1 3\n"),
              HasSubstr("line 3: scale: must be in [0.5, 2], got 3"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\npiece p0 chair chair 0 0 0 0 0.4 1 1\n"),
              HasSubstr("line 3: scale: must be in [0.5, 2], got 0.4"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\n# a comment\npiece p0 chair chair 0 0 0 0 1 inf 1\n"),
              HasSubstr("line 4: scale: not a finite number: 'inf'"));
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\npiece p0 chair chair 0 0 0 0 1 1\n"),
              HasSubstr("line 3: piece: needs ID CATEGORY SHORT_ID X Y Z YAW [SX SY SZ]"));
  EXPECT_TRUE(
      ParseRoomFile("samp-room 1\nsize 4 4\npiece p0 chair chair 0 0 0 0 0.5 2 1\n", *catalog_)
          .ok());
  // A parametric piece is rebuilt from its id, scaled like a catalog one.
  absl::StatusOr<std::vector<scene::ObjectInput>> parametric =
      ParseRoomFile("samp-room 1\nsize 4 4\npiece p0 bed p-bed-3 1 0 0 0 1 2 1\n", *catalog_);
  ASSERT_TRUE(parametric.ok()) << parametric.status();
  ASSERT_EQ(parametric->size(), 1u);
  EXPECT_GT((*parametric)[0].local_mesh.Bounds().Size().y(), 1.0f);  // a bed's height, doubled
  EXPECT_THAT(Parse("samp-room 1\nsize 4 4\npiece p0 bed p-bed-0 0 0 0 0\n"),
              HasSubstr("short_id: 'p-bed-0' is not in the catalog"));
  std::string many = "samp-room 1\nsize 4 4\n";
  for (int i = 0; i < 5; ++i) many += "box b wall 0 0 0 1 1 1\n";
  RoomFileLimits limits;
  limits.max_objects = 4;
  EXPECT_THAT(std::string(ParseRoomFile(many, *catalog_, limits).status().message()),
              HasSubstr("more than 4 objects"));
  limits.max_bytes = 10;
  EXPECT_TRUE(absl::IsResourceExhausted(ParseRoomFile(many, *catalog_, limits).status()));
  EXPECT_TRUE(absl::IsNotFound(LoadRoomScene("/nonexistent/x.room", *catalog_).status()));
}

TEST_F(RoomFileTest, FormatRefusesAnObjectThatIsNeitherPieceNorBox) {
  Room room = MakeRoom(3);
  room.inputs.back().id = "stray";  // a catalog mesh the room does not list
  EXPECT_THAT(std::string(FormatRoomFile(room).status().message()),
              HasSubstr("'stray': neither a catalog piece of the room nor a box"));
}

// The command: generate writes rooms next to clips; check --room=auto finds
// them and prints the scene figures; a missing room is an error naming it.
TEST_F(RoomFileTest, CheckMeasuresGeneratedClipsAgainstTheirRooms) {
  const std::string dir = ::testing::TempDir() + "/room_file_check";
  std::filesystem::remove_all(dir);
  // Seed 5: its mini rooms hold a piece another item may replace.
  testing::CommandRun generated = testing::RunStudio(
      "generate --mini --quiet --write_clips --augment_share=1 "
      "--switch_share=1 --seed=5 --out=" +
      dir);
  ASSERT_TRUE(generated.exit_status == 0 || generated.exit_status == 3) << generated.output;
  std::string clip;
  int rooms = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/clips")) {
    if (entry.path().extension() == ".room") ++rooms;
    if (entry.path().extension() == ".sampclip" && clip.empty()) clip = entry.path().string();
  }
  ASSERT_GT(rooms, 0);
  ASSERT_FALSE(clip.empty());
  testing::CommandRun checked = testing::RunStudio("check --room=auto " + clip);
  EXPECT_TRUE(checked.exit_status == 0 || checked.exit_status == 3) << checked.output;
  EXPECT_THAT(checked.output, HasSubstr("penetration"));
  EXPECT_THAT(checked.output, HasSubstr("contacts on geometry"));
  EXPECT_THAT(checked.output, HasSubstr("goal reached"));

  // An augmented twin is measured in its own variant room, not its room's.
  std::string twin;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/clips")) {
    if (absl::EndsWith(entry.path().string(), "-scaled.sampclip")) twin = entry.path().string();
  }
  ASSERT_FALSE(twin.empty()) << "the mini set has no augmented twin";
  const std::string variant =
      twin.substr(0, twin.size() - std::string(".sampclip").size()) + ".room";
  ASSERT_TRUE(std::filesystem::exists(variant)) << variant;
  const testing::CommandRun automatic = testing::RunStudio("check --room=auto " + twin);
  const testing::CommandRun named = testing::RunStudio("check --room=" + variant + " " + twin);
  EXPECT_TRUE(automatic.exit_status == 0 || automatic.exit_status == 3) << automatic.output;
  EXPECT_EQ(automatic.output, named.output);

  // So is a switched twin, in the room holding the new object.
  std::string switched;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/clips")) {
    if (absl::EndsWith(entry.path().string(), "-switched.sampclip")) {
      switched = entry.path().string();
    }
  }
  ASSERT_FALSE(switched.empty()) << "the mini set has no switched twin";
  const std::string switched_room =
      switched.substr(0, switched.size() - std::string(".sampclip").size()) + ".room";
  ASSERT_TRUE(std::filesystem::exists(switched_room)) << switched_room;
  const testing::CommandRun switched_auto = testing::RunStudio("check --room=auto " + switched);
  const testing::CommandRun switched_named =
      testing::RunStudio("check --room=" + switched_room + " " + switched);
  EXPECT_TRUE(switched_auto.exit_status == 0 || switched_auto.exit_status == 3)
      << switched_auto.output;
  EXPECT_THAT(switched_auto.output, HasSubstr("penetration"));
  EXPECT_THAT(switched_auto.output, HasSubstr("contacts on geometry"));
  EXPECT_THAT(switched_auto.output, HasSubstr("goal reached"));
  EXPECT_EQ(switched_auto.output, switched_named.output);

  const std::string orphan = dir + "/gen-s1-r5-c0.sampclip";
  std::filesystem::copy_file(clip, orphan);
  checked = testing::RunStudio("check --room=auto " + orphan);
  EXPECT_EQ(checked.exit_status, 1) << checked.output;
  EXPECT_THAT(checked.output, HasSubstr("gen-s1-r5.room"));
  checked = testing::RunStudio("check --room= " + clip);
  EXPECT_EQ(checked.exit_status, 2) << checked.output;
}

}  // namespace
}  // namespace samp::studio
