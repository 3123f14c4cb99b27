// The studio's dataset generation (issue 4, `samp-studio generate`): clips
// of characters walking, running, idling, sitting and lying in procedurally
// furnished rooms, turned into the two training datasets of method.md.
//
// Pipeline (each stage a named function below or in the modules it uses):
//   PlanClip (room, clip index -> script) -> Locomote (studio/locomotion.h)
//   -> measure (studio/checks.h, studio/penetration.h) -> EncodeClipFrames
//   (X, Y, I per frame, core/model) -> MotionDatasetWriter;
//   library seats and beds -> GoalSamples -> GoalDatasetWriter.
//
// The split is by object: rooms are drawn either from training items only
// or from the held-out items only (furniture::HeldOutIds); a clip that sits
// or lies carries its object's catalog id, so no held-out object reaches a
// training sequence (the writer enforces it too). Clips without an object
// take their room's split.
//
// Augmentation (the paper's scaled and switched objects, issue 4): an
// interaction clip may get twins, the same script and style re-fitted
// (studio/augment.h) to another object in the original's place, performed,
// measured and encoded in a variant of the room holding that object
// (VariantRoom):
// - a scaled twin, "<sequence id>-scaled": its object scaled along the
//   object's own axes; the original's object id and split;
// - a switched twin, "<sequence id>-switched": another library item of the
//   same category and split that fits the original's footprint
//   (SwitchCandidates), at the same pose; that item's object id, the same
//   split.
// The two are drawn independently; twins come right after their original.
//
// Determinism: everything is a function of the options' seed; clips are
// computed on `threads` workers but written in clip order, so the files are
// the same bytes for any thread count.
#ifndef SAMP_STUDIO_GENERATE_H_
#define SAMP_STUDIO_GENERATE_H_

#include <array>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/clip/clip.h"
#include "core/furniture/seats.h"
#include "core/scene/object_category.h"
#include "studio/checks.h"
#include "studio/locomotion.h"
#include "studio/penetration.h"
#include "studio/rooms.h"

namespace samp::studio {

// Clips per category of furniture on the dataset's contact sheet.
inline constexpr size_t kSheetPerCategory = 6;

struct GenerateOptions {
  std::string out_dir;  // created if missing; the files are listed below
  uint64_t seed = 1;
  // MotionNet frames to generate before augmentation (rooms are added until
  // the originals reach it; their twins come on top, about a third more at
  // the default share).
  uint64_t target_frames = 150'000;  // [Limit: 100 .. 2,000,000]
  int clips_per_room = 6;            // [Limit: 1 .. 100]
  // Every n-th room is drawn from held-out objects: its clips are the test
  // split. [Limit: 2 .. 100]
  int test_room_every = 5;
  int goal_samples_per_object = 400;  // GoalNet [Limit: 1 .. 100,000]
  int threads = 2;                    // [Limit: 1 .. 64]
  // Share of interaction clips (those that sit or lie) that also get an
  // augmented twin on their object scaled. [Limit: 0 .. 1]
  float augment_share = 0.5f;
  // Share of interaction clips that also get a switched twin, on another
  // object of the same category and split; drawn apart from the scaled
  // twin's. A clip for which no library item qualifies gets none
  // (GenerateReport::switch_skipped). [Limit: 0 .. 1]
  float switch_share = 0.25f;
  // Also write every clip (docs/clip-format.md) under out_dir/clips/, with
  // each room's file and each twin's variant room file (docs/studio.md).
  bool write_clips = false;
  RoomOptions room;
};

// Errors: InvalidArgument naming the field ("generate_options.threads: must
// be in [1, 64], got 0").
absl::Status ValidateGenerateOptions(const GenerateOptions& options);

// What was generated, and how good it is.
struct GenerateReport {
  // Files, under out_dir.
  std::string motion_path;  // "motionnet.sampds"
  std::string goal_path;    // "goalnet.sampds"
  // "contact_sheet.png": one frame each of up to kSheetPerCategory clips
  // per category of furniture sat or lain on (studio/contact_sheet.h);
  // "" when no clip sat or lay.
  std::string contact_sheet_path;
  uint64_t rooms = 0;
  uint64_t clips = 0;  // sequences written, twins of both kinds included
  // Of `clips` and `frames`: the scaled twins and their frames, and the
  // switched twins and theirs (the originals are the rest).
  uint64_t augmented_clips = 0, augmented_frames = 0;
  uint64_t switched_clips = 0, switched_frames = 0;
  // Interaction clips drawn for a switched twin that got none: no library
  // item qualified (SwitchCandidates), or none of those tried had its goal
  // there (a lie goal without an edge seat, a stand point moved too far).
  uint64_t switch_skipped = 0;
  uint64_t retaken_clips = 0;  // clips performed more than once
  uint64_t takes = 0;          // performances over all clips
  uint64_t frames = 0, train_frames = 0, test_frames = 0;
  // Frames by their strongest action (idle, walk, run, sit, lie_down).
  std::array<uint64_t, clip::kActionCount> frames_per_action = {};
  // Distinct interactable catalog objects used, by category and split.
  // and the quality of the clips that sat or lay on them (twins included;
  // a clip's every frame counts for its object's category).
  struct CategoryCount {
    scene::ObjectCategory category;
    int train_objects = 0;
    int test_objects = 0;
    uint64_t goal_samples = 0;
    uint64_t clips = 0, frames = 0;
    ClipPenetration penetration;
    GoalReached goals;
    // Over its objects sat or lain on: the seat or mattress heights and the
    // seats' depth ahead of the pelvis (furniture::SeatFrontDistance; 0
    // for a bed). [Units: m]
    float min_surface = 0.0f, max_surface = 0.0f, min_front = 0.0f, max_front = 0.0f;
  };
  std::vector<CategoryCount> categories;
  // Interaction clips (originals) by their final approach (PlannedClip::
  // approach_deg): 0-45, 45-90, 90-135 and 135-180 degrees.
  std::array<uint64_t, 4> approaches = {};
  // Every object sat or lain on, in id order: its clips and their quality
  // (the data report's per-object table).
  struct ObjectCount {
    std::string object_id;
    scene::ObjectCategory category = scene::ObjectCategory::kObstacle;
    bool test = false;
    float surface_height = 0.0f;  // [Units: m] of its first goal
    float seat_front = 0.0f;      // [Units: m] its first sit goal's depth ahead of the pelvis
    uint64_t clips = 0, frames = 0;
    std::array<uint64_t, clip::kActionCount> frames_per_action = {};
    ClipPenetration penetration;
    GoalReached goals;
  };
  std::vector<ObjectCount> objects;
  uint64_t goal_samples = 0, goal_train_samples = 0, goal_test_samples = 0;
  int goal_objects = 0;
  ClipReport quality;           // pooled over all clips
  ClipPenetration penetration;  // pooled over all clips
  // Pooled over all clips: the contact labels as the synthesis placed
  // them, and as written after ConfirmContacts dropped those whose point
  // is on nothing (so `contacts` passes by construction; claimed_contacts
  // is the synthesis' own figure).
  ContactConsistency claimed_contacts;
  ContactConsistency contacts;
  double seconds = 0.0;
};

// Takes: generation performs a clip again in other interaction styles
// (sit posture, hands, legs; lying side) while 2 % of its frames or more
// penetrate the furniture, up to 6 takes, the last in the safest style
// (upright, feet where they stood, hands on the lap, on the back); it keeps
// the first clean take, else the least penetrating one.
//
// The script of clip `clip_index` in `room`: from a free point, either an
// interaction (walk along a navmesh path to one of the room's goals, sit or
// lie in a random style for 2-8 s, get up and walk or run to another free
// point) or, for every third clip, a tour between free points walking and
// running with idle stops. Interactions take the room's pieces in turn
// (the room's n-th interaction tries piece n mod the count first, among
// the pieces to lie on when it lies), so every piece placed is used. `object_id` is set to the
// catalog id of the object sat or lain on ("" for a tour). Deterministic per (room, index, seed).
// Errors: those of the navmesh query and ToInteractionTarget.
struct PlannedClip {
  LocomotionScript script;
  LocomotionStyle style;
  std::string object_id;
  // An interaction's final approach: the angle between the last step of
  // its route and the way into the seat (against the goal's facing, or
  // the edge seat's): 0 straight in from the front, 90 from the side, 180
  // from behind. -1 for a tour. [Units: deg]
  float approach_deg = -1.0f;
};
absl::StatusOr<PlannedClip> PlanClip(const Room& room, uint64_t clip_index, uint64_t seed);

// How a twin's variant room changes one piece: scaled, or another item
// in its place (not both: a switched item is used at catalog size).
struct PieceChange {
  // Scale along the piece's local axes, about its local origin.
  // [Limit: 0.5 .. 2 per axis]
  geometry::Vec3 scale = geometry::Vec3::Ones();
  // The library item put in the piece's place (an index into
  // FurnitureLibrary::items), or none to keep the piece's own.
  std::optional<size_t> item_index;
};

// How far each footprint axis of a piece may grow per side in a twin's
// variant room: rooms keep min(piece_gap, wall_gap) between footprints, and
// a footprint turned by any yaw grows along any direction by at most the
// norm of its per-axis growth, so (min(piece_gap, wall_gap) - 1 cm) /
// sqrt(2), 0 at least (2.8 cm by default). [Units: m]
float MaxTwinGrowth(const RoomOptions& room);

// The scale of an augmented twin's object, drawn per axis of the object's
// frame: y in [0.85, 1.15]; x and z in [0.85, 1.05], the top lowered for a
// large piece so that no side grows by more than MaxTwinGrowth (x <= 1.023
// for a 2.5 m sofa by default). `local_bounds` are the piece's catalog
// bounds in its own frame (scaling is about the local origin).
geometry::Vec3 DrawAugmentScale(const geometry::Aabb& local_bounds, const RoomOptions& room,
                                SeededRandom* random);

// The library items that may replace interactable piece `piece` of a room
// in a switched twin whose original performed `goal` (one of the piece's
// RoomGoals), in library order: items other than the piece's own, of the
// piece's category as built and its split (held_out), with a mesh, whose
// catalog bounds lie within the piece's grown by MaxTwinGrowth per side
// along the local x and z (so, at the piece's pose, they meet no neighbour
// and no wall), and that have a goal of the same action matching it
// (SwitchGoal).
std::vector<size_t> SwitchCandidates(const furniture::FurnitureLibrary& library,
                                     const RoomPiece& piece, const RoomGoal& goal,
                                     const RoomOptions& room);

// The goal of library item `item`, put at the pose of `piece`, that a
// switched twin of a clip aimed at `goal` (a RoomGoal of `piece`) takes:
// of the item's goals of the same action that face within 60 degrees of
// `goal`'s facing (an any-direction seat takes `goal`'s) and, sitting,
// whose stand point (StandDistance with room.thigh_length) lies within
// room.approach_half_size of `goal`'s (in the square rooms keep free
// there), the nearest to `goal` in the object frame. A lie goal's edge
// seats need the variant room's scene and are the caller's to check.
// nullopt when none matches.
std::optional<size_t> SwitchGoal(const furniture::FurnitureItem& item, const RoomPiece& piece,
                                 const RoomGoal& goal, const RoomOptions& room);

// `room` with piece `piece_id` (an interactable or clutter piece) changed:
// - scaled: its RoomPiece::scale multiplied by change.scale and its scene
//   input's vertices scaled component-wise in the local frame (same pose);
//   its goals are copied unchanged (a twin's target comes from
//   ScaleTarget);
// - switched: its scene input's mesh and category and the piece's item,
//   short id, category and split become those of the library item (same
//   pose, same scene id; the category as GenerateRoom builds it); an
//   interactable piece's goals are the item's, placed by PieceGoal in the
//   new scene (any-direction seats facing the item's default forward; lie
//   goals without an edge seat left out, so there may be none; no
//   reachability test: there is no navmesh).
// The scene is rebuilt with options.scene_options; goals are placed with
// `options` (the room's own, for its thigh length and edge seats). Free points and the start are
// copied unchanged and `navmesh` is null: a twin keeps the original's
// route. Errors: InvalidArgument for an unknown piece, a scale outside
// [0.5, 2] per axis (naming "scale"), an item index out of range, an item
// without a mesh or a switched piece that is also scaled (naming
// "change"); errors of Scene::Build and PieceGoal.
absl::StatusOr<Room> VariantRoom(const furniture::FurnitureLibrary& library, const Room& room,
                                 const std::string& piece_id, const PieceChange& change,
                                 const RoomOptions& options = {});

// Runs the whole generation, printing a progress bar to `progress` (may be
// null). Errors: those of the options, the library (no training or no
// held-out interactable item), rooms, locomotion and the dataset writers.
absl::StatusOr<GenerateReport> GenerateDatasets(const furniture::FurnitureLibrary& library,
                                                const GenerateOptions& options,
                                                std::FILE* progress);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_GENERATE_H_
