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
  // MotionNet frames to generate (rooms are added until reached).
  uint64_t target_frames = 150'000;  // [Limit: 100 .. 2,000,000]
  int clips_per_room = 6;            // [Limit: 1 .. 100]
  // Every n-th room is drawn from held-out objects: its clips are the test
  // split. [Limit: 2 .. 100]
  int test_room_every = 5;
  int goal_samples_per_object = 400;  // GoalNet [Limit: 1 .. 100,000]
  int threads = 2;                    // [Limit: 1 .. 64]
  // Also write every clip (docs/clip-format.md) under out_dir/clips/.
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
  uint64_t clips = 0;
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
  ContactConsistency contacts;  // pooled over all clips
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

// Runs the whole generation, printing a progress bar to `progress` (may be
// null). Errors: those of the options, the library (no training or no
// held-out interactable item), rooms, locomotion and the dataset writers.
absl::StatusOr<GenerateReport> GenerateDatasets(const furniture::FurnitureLibrary& library,
                                                const GenerateOptions& options,
                                                std::FILE* progress);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_GENERATE_H_
