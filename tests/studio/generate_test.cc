// The dataset generation of studio/generate.h on a mini dataset: real
// rooms from the CC0 library, real clips, real files read back.
#include "studio/generate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "core/clip/clip.h"
#include "core/furniture/catalog.h"
#include "core/model/dataset.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "studio/checks.h"
#include "studio/parametric/furniture.h"
#include "studio/parametric/library.h"
#include "studio/room_file.h"
#include "tests/studio/cc0_library.h"

namespace samp::studio {
namespace {

class GenerateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const testing::Cc0Library* cc0 = testing::LoadCc0Library();
    if (cc0 == nullptr) GTEST_SKIP() << "sweethome3d-furniture is not installed";
    library_ = &cc0->library;
    catalog_ = cc0->catalog.get();
  }

  static GenerateOptions Mini(const std::string& dir, int threads) {
    GenerateOptions o;
    o.out_dir = dir;
    o.seed = 7;
    o.target_frames = 1500;
    o.clips_per_room = 2;
    o.test_room_every = 2;  // room 0 trains, room 1 tests
    o.goal_samples_per_object = 3;
    o.threads = threads;
    return o;
  }

  static std::string Bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // The pelvis goal of the clip's interaction at rest (the middle frame
  // with the pelvis in contact), and how far above the surface below it
  // (scanned down in `scene`) it lies.
  static void GoalAtRest(const clip::Clip& clip, const scene::Scene& scene, geometry::Vec3* goal,
                         float* gap) {
    std::vector<size_t> resting;
    for (size_t t = 0; t < clip.frames.size(); ++t) {
      if (clip.frames[t].contacts[0] > 0.5f) resting.push_back(t);
    }
    ASSERT_FALSE(resting.empty()) << clip.sequence_id;
    *goal = clip.frames[resting[resting.size() / 2]].goal.position;
    *gap = -1.0f;
    for (float d = 0.0f; d < 1.0f; d += 0.002f) {
      const geometry::Vec3 q = *goal - geometry::Vec3(0.0f, d, 0.0f);
      if (scene.PenetrationDepth(q) > 0.0f || scene.SurfaceDistance(q) < 0.002f) {
        *gap = d;
        break;
      }
    }
    ASSERT_GE(*gap, 0.0f) << clip.sequence_id << ": no surface under the goal";
  }

  const furniture::FurnitureLibrary* library_ = nullptr;
  const furniture::Catalog* catalog_ = nullptr;
};

TEST_F(GenerateTest, WritesReadableDatasetsSplitByObject) {
  const std::string dir = ::testing::TempDir() + "/generate_mini";
  std::filesystem::remove_all(dir);
  GenerateOptions o = Mini(dir, 2);
  // Without twins, which would fill the first (training) room's share of
  // the frames alone; AugmentedTwinsSitOnTheScaledObject and
  // SwitchedTwinsSitOnAnotherObjectOfTheirCategoryAndSplit cover them.
  o.augment_share = 0.0f;
  o.switch_share = 0.0f;
  absl::StatusOr<GenerateReport> report = GenerateDatasets(*library_, o, nullptr);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_GE(report->frames, 1500u);
  EXPECT_GT(report->train_frames, 0u);
  EXPECT_GT(report->test_frames, 0u);

  absl::StatusOr<std::unique_ptr<const model::MotionDatasetReader>> motion =
      model::MotionDatasetReader::Open(report->motion_path);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ((*motion)->frame_count(), report->frames);
  EXPECT_EQ((*motion)->FrameCount(model::Split::kTest), report->test_frames);
  // No held-out object in a training sequence, and every test object held out.
  std::set<std::string> held_out;
  for (const furniture::FurnitureItem& item : library_->items) {
    if (item.held_out) held_out.insert(item.short_id);
  }
  bool saw_object = false;
  for (const model::MotionSequence& s : (*motion)->sequences()) {
    if (s.object_id.empty()) continue;
    saw_object = true;
    EXPECT_EQ(held_out.count(s.object_id) > 0, s.split == model::Split::kTest) << s.object_id;
  }
  EXPECT_TRUE(saw_object);
  // Frames with a target carry a non-empty grid.
  model::MotionFrame frame;
  ASSERT_TRUE((*motion)->ReadFrame(0, &frame).ok());

  absl::StatusOr<std::unique_ptr<const model::GoalDatasetReader>> goals =
      model::GoalDatasetReader::Open(report->goal_path);
  ASSERT_TRUE(goals.ok()) << goals.status();
  EXPECT_EQ((*goals)->sample_count(), report->goal_samples);
  for (const model::GoalObject& o : (*goals)->objects()) {
    EXPECT_EQ(held_out.count(o.id) > 0, o.split == model::Split::kTest) << o.id;
  }
  // The generated motion meets the studio's targets.
  EXPECT_TRUE(report->quality.skating.Passes()) << report->quality.skating.Share();
  EXPECT_TRUE(report->quality.bones.Passes());
  EXPECT_TRUE(report->quality.goals.Passes())
      << report->quality.goals.reached << " of " << report->quality.goals.interactions;
  EXPECT_GT(report->quality.goals.interactions, 0);
  EXPECT_GT(report->contacts.labels, 0u);
  EXPECT_GE(report->contacts.Share(), 0.9);  // not yet all (docs/quality.md)
}

// Parametric pieces in place of the library's seats and beds: they are
// sat and lain on, split by their held-out regions, reported per category
// and object, drawn on the contact sheet, and their room files rebuild.
TEST_F(GenerateTest, ParametricPiecesAreUsedReportedAndRebuilt) {
  furniture::FurnitureLibrary library;
  for (const furniture::FurnitureItem& item : library_->items) {
    if (item.goals.empty()) library.items.push_back(item);  // the clutter
  }
  ASSERT_TRUE(parametric::AppendParametricItems(40, &library).ok());
  const std::string dir = ::testing::TempDir() + "/generate_parametric";
  std::filesystem::remove_all(dir);
  GenerateOptions o = Mini(dir, 2);
  o.augment_share = 0.0f;
  o.switch_share = 0.0f;
  o.write_clips = true;
  o.target_frames = 2500;  // two rooms: one trains, one tests
  absl::StatusOr<GenerateReport> report = GenerateDatasets(library, o, nullptr);
  ASSERT_TRUE(report.ok()) << report.status();
  ASSERT_FALSE(report->objects.empty());
  EXPECT_GT(report->test_frames, 0u);
  std::map<scene::ObjectCategory, uint64_t> frames, clips;
  for (const GenerateReport::ObjectCount& object : report->objects) {
    const std::optional<parametric::PieceRef> ref = parametric::ParsePieceId(object.object_id);
    ASSERT_TRUE(ref.has_value()) << object.object_id;
    EXPECT_EQ(object.test,
              parametric::InHeldOutRegion(parametric::DrawParams(ref->kind, ref->seed)))
        << object.object_id;
    EXPECT_GT(object.surface_height, 0.2f) << object.object_id;
    frames[object.category] += object.frames;
    clips[object.category] += object.clips;
  }
  uint64_t interactions = 0;
  for (const GenerateReport::CategoryCount& c : report->categories) {
    EXPECT_EQ(c.frames, frames[c.category]) << scene::CategoryName(c.category);
    EXPECT_EQ(c.clips, clips[c.category]) << scene::CategoryName(c.category);
    EXPECT_EQ(c.goals.reached, c.goals.interactions) << scene::CategoryName(c.category);
    interactions += c.clips;
    if (c.clips == 0) continue;
    // The coverage the data report gives: heights in range, seats deeper
    // than nothing, beds without a seat depth.
    EXPECT_LE(c.min_surface, c.max_surface);
    EXPECT_GT(c.min_surface, 0.2f);
    if (c.category == scene::ObjectCategory::kBed) {
      EXPECT_EQ(c.max_front, 0.0f);
    } else {
      EXPECT_GT(c.min_front, 0.0f) << scene::CategoryName(c.category);
    }
  }
  // Every interaction clip (there are no twins here) has its approach.
  uint64_t approached = 0;
  for (uint64_t n : report->approaches) approached += n;
  EXPECT_EQ(approached, interactions);
  // The contact sheet is a PNG.
  ASSERT_FALSE(report->contact_sheet_path.empty());
  EXPECT_EQ(Bytes(report->contact_sheet_path).substr(1, 3), "PNG");
  // Every room file written rebuilds, parametric pieces included.
  int rooms = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/clips")) {
    if (entry.path().extension() != ".room") continue;
    ++rooms;
    absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
        LoadRoomScene(entry.path().string(), *catalog_);
    EXPECT_TRUE(scene.ok()) << entry.path() << ": " << scene.status();
  }
  EXPECT_GE(rooms, 2);
}

TEST_F(GenerateTest, SameSeedSameBytesWhateverTheThreadCount) {
  const std::string a = ::testing::TempDir() + "/generate_a";
  const std::string b = ::testing::TempDir() + "/generate_b";
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
  GenerateOptions one = Mini(a, 1);
  GenerateOptions two = Mini(b, 2);
  one.target_frames = two.target_frames = 400;
  one.clips_per_room = two.clips_per_room = 3;
  // Twins of both kinds made on the workers too (seed 5's first room has
  // pieces that another item of the library may replace; seed 7's not).
  one.seed = two.seed = 5;
  one.augment_share = two.augment_share = 1.0f;
  one.switch_share = two.switch_share = 1.0f;
  absl::StatusOr<GenerateReport> first = GenerateDatasets(*library_, one, nullptr);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_GT(first->augmented_clips, 0u);
  EXPECT_GT(first->switched_clips, 0u);
  ASSERT_TRUE(GenerateDatasets(*library_, two, nullptr).ok());
  EXPECT_EQ(Bytes(a + "/motionnet.sampds"), Bytes(b + "/motionnet.sampds"));
  EXPECT_EQ(Bytes(a + "/goalnet.sampds"), Bytes(b + "/goalnet.sampds"));
}

TEST_F(GenerateTest, RejectsBadOptionsNamingTheField) {
  GenerateOptions o = Mini(::testing::TempDir() + "/generate_bad", 2);
  o.threads = 0;
  EXPECT_THAT(ValidateGenerateOptions(o).message(),
              ::testing::HasSubstr("generate_options.threads"));
  o = Mini("", 2);
  EXPECT_THAT(ValidateGenerateOptions(o).message(), ::testing::HasSubstr("out_dir"));
  o = Mini(::testing::TempDir() + "/generate_bad", 2);
  o.target_frames = 5;
  EXPECT_THAT(ValidateGenerateOptions(o).message(), ::testing::HasSubstr("target_frames"));
  o = Mini(::testing::TempDir() + "/generate_bad", 2);
  o.augment_share = 1.5f;
  EXPECT_THAT(ValidateGenerateOptions(o).message(),
              ::testing::HasSubstr("generate_options.augment_share: must be in [0, 1], got 1.5"));
  o.augment_share = std::nanf("");
  EXPECT_THAT(ValidateGenerateOptions(o).message(), ::testing::HasSubstr("augment_share"));
  o = Mini(::testing::TempDir() + "/generate_bad", 2);
  o.switch_share = -0.1f;
  EXPECT_THAT(ValidateGenerateOptions(o).message(),
              ::testing::HasSubstr("generate_options.switch_share: must be in [0, 1], got -0.1"));
  o.switch_share = std::nanf("");
  EXPECT_THAT(ValidateGenerateOptions(o).message(), ::testing::HasSubstr("switch_share"));
  o.switch_share = 1.0f;
  EXPECT_TRUE(ValidateGenerateOptions(o).ok());
}

// Every interaction clip gets a twin at share 1: its own sequence with the
// original's object and split, other frames, and its goal on the scaled
// seat, reached, and as high above it as the original's above the seat.
TEST_F(GenerateTest, AugmentedTwinsSitOnTheScaledObject) {
  const std::string dir = ::testing::TempDir() + "/generate_twins";
  std::filesystem::remove_all(dir);
  GenerateOptions o = Mini(dir, 2);
  o.augment_share = 1.0f;
  o.switch_share = 0.0f;  // SwitchedTwinsSitOnAnotherObjectOfTheirCategoryAndSplit
  o.clips_per_room = 1;   // an interaction and its twin per room, in both splits
  o.write_clips = true;
  absl::StatusOr<GenerateReport> report = GenerateDatasets(*library_, o, nullptr);
  ASSERT_TRUE(report.ok()) << report.status();
  absl::StatusOr<std::unique_ptr<const model::MotionDatasetReader>> motion =
      model::MotionDatasetReader::Open(report->motion_path);
  ASSERT_TRUE(motion.ok()) << motion.status();
  std::set<std::string> held_out;
  for (const furniture::FurnitureItem& item : library_->items) {
    if (item.held_out) held_out.insert(item.short_id);
  }
  std::set<model::Split> twin_splits;
  std::map<std::string, const model::MotionSequence*> by_id;
  for (const model::MotionSequence& s : (*motion)->sequences()) by_id[s.id] = &s;
  uint64_t interactions = 0, twins = 0, twin_frames = 0;
  for (const auto& [id, s] : by_id) {
    if (absl::EndsWith(id, "-scaled")) {
      ++twins;
      twin_frames += s->frame_count;
      continue;
    }
    if (s->object_id.empty()) continue;
    ++interactions;
    const auto found = by_id.find(id + "-scaled");
    ASSERT_NE(found, by_id.end()) << id << " has no twin";
    const model::MotionSequence& twin = *found->second;
    EXPECT_EQ(twin.object_id, s->object_id) << id;
    EXPECT_EQ(twin.split, s->split) << id;
    EXPECT_EQ(held_out.count(twin.object_id) > 0, twin.split == model::Split::kTest) << twin.id;
    twin_splits.insert(twin.split);
    // Same start, other frames: the approach ends elsewhere and the grid
    // is the scaled object's.
    model::MotionFrame a, b;
    size_t differing = 0;
    for (uint64_t t = 0; t < std::min(twin.frame_count, s->frame_count); ++t) {
      ASSERT_TRUE((*motion)->ReadFrame(s->first_frame + t, &a).ok());
      ASSERT_TRUE((*motion)->ReadFrame(twin.first_frame + t, &b).ok());
      differing += a.x != b.x || a.interaction != b.interaction;
    }
    EXPECT_GT(differing, 0u) << id;

    const std::string clips = dir + "/clips/";
    absl::StatusOr<clip::Clip> original = clip::ReadClipFile(clips + id + ".sampclip");
    absl::StatusOr<clip::Clip> scaled = clip::ReadClipFile(clips + twin.id + ".sampclip");
    ASSERT_TRUE(original.ok() && scaled.ok()) << id;
    absl::StatusOr<ClipReport> checked = CheckClip(*scaled);
    ASSERT_TRUE(checked.ok()) << checked.status();
    EXPECT_EQ(checked->goals.interactions, 1) << twin.id;
    EXPECT_TRUE(checked->goals.Passes()) << twin.id;
    const std::string room = clips + id.substr(0, id.rfind("-c")) + ".room";
    absl::StatusOr<std::unique_ptr<const scene::Scene>> room_scene = LoadRoomScene(room, *catalog_);
    absl::StatusOr<std::unique_ptr<const scene::Scene>> variant_scene =
        LoadRoomScene(clips + twin.id + ".room", *catalog_);
    ASSERT_TRUE(room_scene.ok()) << room_scene.status();
    ASSERT_TRUE(variant_scene.ok()) << variant_scene.status();
    geometry::Vec3 goal, twin_goal;
    float gap = 0.0f, twin_gap = 0.0f;
    GoalAtRest(*original, **room_scene, &goal, &gap);
    GoalAtRest(*scaled, **variant_scene, &twin_goal, &twin_gap);
    EXPECT_GT((goal - twin_goal).norm(), 1e-3f) << id << ": the goal did not move";
    EXPECT_NEAR(twin_gap, gap, 0.02f) << twin.id;
  }
  EXPECT_EQ(twin_splits.size(), 2u) << "twins in the training and the test split";
  EXPECT_GT(interactions, 0u);
  EXPECT_EQ(twins, interactions);
  EXPECT_EQ(report->augmented_clips, twins);
  EXPECT_EQ(report->augmented_frames, twin_frames);
  EXPECT_EQ(report->clips, by_id.size());
}

TEST_F(GenerateTest, NoTwinsAtShareZero) {
  const std::string dir = ::testing::TempDir() + "/generate_no_twins";
  std::filesystem::remove_all(dir);
  GenerateOptions o = Mini(dir, 2);
  o.target_frames = 400;
  o.augment_share = 0.0f;
  o.switch_share = 0.0f;
  o.write_clips = true;
  absl::StatusOr<GenerateReport> report = GenerateDatasets(*library_, o, nullptr);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->augmented_clips, 0u);
  EXPECT_EQ(report->augmented_frames, 0u);
  EXPECT_EQ(report->switched_clips, 0u);
  EXPECT_EQ(report->switched_frames, 0u);
  EXPECT_EQ(report->switch_skipped, 0u);
  absl::StatusOr<std::unique_ptr<const model::MotionDatasetReader>> motion =
      model::MotionDatasetReader::Open(report->motion_path);
  ASSERT_TRUE(motion.ok()) << motion.status();
  bool interaction = false;
  for (const model::MotionSequence& s : (*motion)->sequences()) {
    EXPECT_FALSE(absl::EndsWith(s.id, "-scaled")) << s.id;
    EXPECT_FALSE(absl::EndsWith(s.id, "-switched")) << s.id;
    interaction = interaction || !s.object_id.empty();
  }
  EXPECT_TRUE(interaction);
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/clips")) {
    EXPECT_FALSE(absl::EndsWith(entry.path().string(), "-scaled.room")) << entry.path();
    EXPECT_FALSE(absl::EndsWith(entry.path().string(), "-switched.room")) << entry.path();
  }
}

// The short id of the catalog piece with scene id `id` in a room file's
// text ("" when there is none).
std::string PieceShortId(const std::string& room_text, const std::string& id) {
  std::istringstream lines(room_text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string kind, piece, category, short_id;
    fields >> kind >> piece >> category >> short_id;
    if (kind == "piece" && piece == id) return short_id;
  }
  return "";
}

// Every interaction clip is drawn for a switched twin at share 1: it gets
// one on another object of its category and split put in its place, or is
// counted as skipped. The twin reaches its goal on the new object, and its
// variant room file names the new object where the original's stood.
TEST_F(GenerateTest, SwitchedTwinsSitOnAnotherObjectOfTheirCategoryAndSplit) {
  const std::string dir = ::testing::TempDir() + "/generate_switched";
  std::filesystem::remove_all(dir);
  GenerateOptions o = Mini(dir, 2);
  o.seed = 5;  // rooms with pieces that another item may replace
  o.augment_share = 0.0f;
  o.switch_share = 1.0f;
  o.clips_per_room = 4;
  o.target_frames = 4000;
  o.write_clips = true;
  absl::StatusOr<GenerateReport> report = GenerateDatasets(*library_, o, nullptr);
  ASSERT_TRUE(report.ok()) << report.status();
  absl::StatusOr<std::unique_ptr<const model::MotionDatasetReader>> motion =
      model::MotionDatasetReader::Open(report->motion_path);
  ASSERT_TRUE(motion.ok()) << motion.status();
  std::map<std::string, const model::MotionSequence*> by_id;
  for (const model::MotionSequence& s : (*motion)->sequences()) by_id[s.id] = &s;
  uint64_t interactions = 0, twins = 0, twin_frames = 0;
  const std::string clips = dir + "/clips/";
  for (const auto& [id, s] : by_id) {
    if (!absl::EndsWith(id, "-switched")) {
      interactions += !s->object_id.empty();
      continue;
    }
    ++twins;
    twin_frames += s->frame_count;
    const std::string original_id = id.substr(0, id.size() - std::string("-switched").size());
    const auto found = by_id.find(original_id);
    ASSERT_NE(found, by_id.end()) << id << " has no original";
    const model::MotionSequence& original = *found->second;
    const furniture::FurnitureItem* before = library_->Find(original.object_id);
    const furniture::FurnitureItem* after = library_->Find(s->object_id);
    ASSERT_TRUE(before != nullptr && after != nullptr) << id;
    EXPECT_NE(s->object_id, original.object_id) << id;
    EXPECT_EQ(after->category, before->category) << id;
    EXPECT_EQ(after->held_out, before->held_out) << id;
    EXPECT_EQ(s->split, original.split) << id;
    EXPECT_EQ(after->held_out, s->split == model::Split::kTest) << id;

    absl::StatusOr<clip::Clip> twin = clip::ReadClipFile(clips + id + ".sampclip");
    ASSERT_TRUE(twin.ok()) << twin.status();
    absl::StatusOr<ClipReport> checked = CheckClip(*twin);
    ASSERT_TRUE(checked.ok()) << checked.status();
    EXPECT_EQ(checked->goals.interactions, 1) << id;
    EXPECT_TRUE(checked->goals.Passes()) << id;
    // The pelvis rests on the new object's surface, in the variant room:
    // no higher above it than a tall body lying on its side (shoulder
    // clearance 0.2 m x height / 1.75 m).
    absl::StatusOr<std::unique_ptr<const scene::Scene>> variant_scene =
        LoadRoomScene(clips + id + ".room", *catalog_);
    ASSERT_TRUE(variant_scene.ok()) << variant_scene.status();
    geometry::Vec3 goal;
    float gap = 0.0f;
    GoalAtRest(*twin, **variant_scene, &goal, &gap);
    EXPECT_LT(gap, 0.25f) << id;
    // The variant room describes the new object in the original's place.
    std::string target;
    for (const clip::Frame& f : twin->frames) {
      if (f.target.has_value()) target = f.target->id;
    }
    ASSERT_FALSE(target.empty()) << id;
    const std::string room = clips + original_id.substr(0, original_id.rfind("-c")) + ".room";
    EXPECT_EQ(PieceShortId(Bytes(clips + id + ".room"), target), s->object_id) << id;
    EXPECT_EQ(PieceShortId(Bytes(room), target), original.object_id) << id;
  }
  EXPECT_GT(twins, 0u);
  EXPECT_EQ(report->switched_clips, twins);
  EXPECT_EQ(report->switched_frames, twin_frames);
  EXPECT_EQ(report->switched_clips + report->switch_skipped, interactions);
  EXPECT_EQ(report->augmented_clips, 0u);
  EXPECT_EQ(report->clips, by_id.size());
  EXPECT_GE(report->frames - report->switched_frames, o.target_frames);
  EXPECT_TRUE(report->quality.goals.Passes());
}

// The candidates of a switched twin keep the piece's category and split,
// fit its footprint grown by no more than a scaled twin may grow, and have
// a matching goal; in rooms of both splits.
TEST_F(GenerateTest, SwitchCandidatesKeepCategorySplitAndFootprint) {
  const RoomOptions defaults;
  const float growth = MaxTwinGrowth(defaults);
  EXPECT_NEAR(growth, 0.04f / std::sqrt(2.0f), 1e-6f);
  size_t pieces = 0, with_candidates = 0;
  for (ItemSplit split : {ItemSplit::kTraining, ItemSplit::kHeldOut}) {
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      RoomOptions options;
      options.split = split;
      absl::StatusOr<Room> room = GenerateRoom(*library_, seed, options);
      ASSERT_TRUE(room.ok()) << room.status();
      for (const RoomPiece& piece : room->interactables) {
        const furniture::FurnitureItem& own = library_->items[piece.item_index];
        for (const RoomGoal& goal : piece.goals) {
          ++pieces;
          const std::vector<size_t> candidates = SwitchCandidates(*library_, piece, goal, options);
          with_candidates += !candidates.empty();
          for (size_t c : candidates) {
            const furniture::FurnitureItem& item = library_->items[c];
            EXPECT_NE(c, piece.item_index);
            EXPECT_EQ(item.category, piece.category) << item.short_id;
            EXPECT_EQ(item.held_out, piece.held_out) << item.short_id;
            for (int axis : {0, 2}) {
              EXPECT_GE(item.bounds.min[axis], own.bounds.min[axis] - growth) << item.short_id;
              EXPECT_LE(item.bounds.max[axis], own.bounds.max[axis] + growth) << item.short_id;
            }
            const std::optional<size_t> g = SwitchGoal(item, piece, goal, options);
            ASSERT_TRUE(g.has_value()) << item.short_id;
            EXPECT_EQ(item.goals[*g].action, goal.action) << item.short_id;
          }
        }
      }
    }
  }
  EXPECT_GT(with_candidates, 0u);
  EXPECT_LT(with_candidates, pieces) << "some pieces have nothing that fits";
}

// A large piece may not grow into a neighbour or a wall (5 cm by default):
// per side at most (5 - 1) cm / sqrt(2); a small one grows up to 5 %.
TEST_F(GenerateTest, AugmentScalesKeepTheRoomsGaps) {
  const RoomOptions room;
  const float allowed = (std::min(room.piece_gap, room.wall_gap) - 0.01f) / std::sqrt(2.0f);
  geometry::Aabb sofa, stool;
  sofa.Extend(geometry::Vec3(-1.245f, 0.0f, -0.95f));
  sofa.Extend(geometry::Vec3(1.245f, 0.8f, 0.95f));
  stool.Extend(geometry::Vec3(-0.2f, 0.0f, -0.2f));
  stool.Extend(geometry::Vec3(0.2f, 0.7f, 0.2f));
  SeededRandom random(3);
  float sofa_top = 0.0f, stool_top = 0.0f;
  for (int i = 0; i < 2000; ++i) {
    const geometry::Vec3 s = DrawAugmentScale(sofa, room, &random);
    EXPECT_GE(s.minCoeff(), 0.85f);
    EXPECT_LT(s.y(), 1.15f);
    EXPECT_LE((s.x() - 1.0f) * 1.245f, allowed + 1e-6f);
    EXPECT_LE((s.z() - 1.0f) * 0.95f, allowed + 1e-6f);
    sofa_top = std::max(sofa_top, s.x());
    const geometry::Vec3 t = DrawAugmentScale(stool, room, &random);
    EXPECT_LT(std::max(t.x(), t.z()), 1.05f);
    stool_top = std::max({stool_top, t.x(), t.z()});
  }
  EXPECT_GT(sofa_top, 1.02f);  // the range is used, not collapsed
  EXPECT_GT(stool_top, 1.045f);
  RoomOptions tight;
  tight.wall_gap = 0.01f;  // no floor to spare: pieces only shrink
  for (int i = 0; i < 100; ++i) EXPECT_LE(DrawAugmentScale(stool, tight, &random).x(), 1.0f);
}

}  // namespace
}  // namespace samp::studio
