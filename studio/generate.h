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
// Augmentation (the paper's scaled objects, issue 4): an interaction clip
// may get a twin, the same script and style re-fitted (studio/augment.h) to
// its object scaled along the object's own axes, performed, measured and
// encoded in a variant of the room whose piece is scaled alike
// (ScaledRoom). The twin is its own sequence, "<sequence id>-scaled", with
// the original's object id and split.
//
// Determinism: everything is a function of the options' seed; clips are
// computed on `threads` workers but written in clip order, so the files are
// the same bytes for any thread count.
#ifndef SAMP_STUDIO_GENERATE_H_
#define SAMP_STUDIO_GENERATE_H_

#include <array>
#include <cstdint>
#include <cstdio>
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
  // augmented twin. [Limit: 0 .. 1]
  float augment_share = 0.5f;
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
  uint64_t rooms = 0;
  uint64_t clips = 0;  // sequences written, augmented twins included
  // Of `clips` and `frames`: the augmented twins and their frames.
  uint64_t augmented_clips = 0, augmented_frames = 0;
  uint64_t retaken_clips = 0;  // clips performed more than once
  uint64_t takes = 0;          // performances over all clips
  uint64_t frames = 0, train_frames = 0, test_frames = 0;
  // Frames by their strongest action (idle, walk, run, sit, lie_down).
  std::array<uint64_t, clip::kActionCount> frames_per_action = {};
  // Distinct interactable catalog objects used, by category and split.
  struct CategoryCount {
    scene::ObjectCategory category;
    int train_objects = 0;
    int test_objects = 0;
    uint64_t goal_samples = 0;
  };
  std::vector<CategoryCount> categories;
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
// point) or, for one clip in four, a tour between free points walking and
// running with idle stops. `object_id` is set to the catalog id of the
// object sat or lain on ("" for a tour). Deterministic per (room, index,
// seed). Errors: those of the navmesh query and ToInteractionTarget.
struct PlannedClip {
  LocomotionScript script;
  LocomotionStyle style;
  std::string object_id;
};
absl::StatusOr<PlannedClip> PlanClip(const Room& room, uint64_t clip_index, uint64_t seed);

// The scale of an augmented twin's object, drawn per axis of the object's
// frame: y in [0.85, 1.15]; x and z in [0.85, 1.05], the top lowered for a
// large piece so that it cannot grow into a neighbour or a wall: rooms keep
// min(piece_gap, wall_gap) between footprints (5 cm at the walls by
// default), and a footprint turned by any yaw grows by at most the norm of
// its per-axis growth, so each axis grows by at most
// (min(piece_gap, wall_gap) - 1 cm) / sqrt(2) per side (2.8 cm by
// default: x <= 1.023 for a 2.5 m sofa). `local_bounds` are the piece's
// catalog bounds in its own frame (scaling is about the local origin).
geometry::Vec3 DrawAugmentScale(const geometry::Aabb& local_bounds, const RoomOptions& room,
                                SeededRandom* random);

// `room` with piece `piece_id` (an interactable or clutter piece) scaled by
// `scale` along its local axes: its RoomPiece::scale set, its scene input's
// vertices scaled component-wise in the local frame (same pose), the scene
// rebuilt with `options`. Goals, free points and the start are copied
// unchanged and `navmesh` is null: a twin keeps the original's route.
// Errors: InvalidArgument for an unknown piece or a scale outside [0.5, 2]
// per axis (naming "scale"); errors of Scene::Build.
absl::StatusOr<Room> ScaledRoom(const Room& room, const std::string& piece_id,
                                const geometry::Vec3& scale,
                                const scene::SceneBuildOptions& options = {});

// Runs the whole generation, printing a progress bar to `progress` (may be
// null). Errors: those of the options, the library (no training or no
// held-out interactable item), rooms, locomotion and the dataset writers.
absl::StatusOr<GenerateReport> GenerateDatasets(const furniture::FurnitureLibrary& library,
                                                const GenerateOptions& options,
                                                std::FILE* progress);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_GENERATE_H_
