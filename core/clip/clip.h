// Motion clips: labelled frames of the 22-joint body as the studio records
// them and the trainer reads them, and their file format (docs/clip-format.md).
//
// Frames: world coordinates of the recording (right-handed, +Y up, metres,
// see core/geometry). Thread safety: value types and pure functions.
#ifndef SAMP_CORE_CLIP_CLIP_H_
#define SAMP_CORE_CLIP_CLIP_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"
#include "core/skeleton/skeleton.h"

namespace samp::clip {

using geometry::Quat;
using geometry::Rigid;
using geometry::Vec3;

// method.md's actions, in this order everywhere (proto: ACTION_IDLE = 1 ...).
enum class Action : int { kIdle = 0, kWalk = 1, kRun = 2, kSit = 3, kLieDown = 4 };
inline constexpr int kActionCount = 5;

// method.md's contact points, in the order of MotionNet's contact block.
enum class ContactPoint : int {
  kPelvis = 0,
  kRightWrist = 1,
  kLeftWrist = 2,
  kRightAnkle = 3,
  kLeftAnkle = 4,
};
inline constexpr int kContactCount = 5;
skeleton::Joint JointOf(ContactPoint point);

// Soft labels, each in [0, 1] (blended over transitions), indexed by
// static_cast<int>(Action) / static_cast<int>(ContactPoint).
using ActionWeights = std::array<float, kActionCount>;
using ContactLabels = std::array<float, kContactCount>;

// MotionNet's goal: while walking the root 1 s ahead; during an approach or
// sit the pelvis pose shortly after first seat contact.
struct Goal {
  Vec3 position = Vec3::Zero();  // world, metres
  Vec3 forward = Vec3::UnitZ();  // world, unit
  ActionWeights action = {1, 0, 0, 0, 0};
};

// The object the character interacts with.
struct TargetObject {
  std::string id;                       // [Limit: 1 .. 256 bytes]
  Rigid transform = Rigid::Identity();  // object -> world, rotation + translation
};

struct Frame {
  skeleton::GlobalPose joints;     // world positions (m) and rotations of all 22 joints
  Rigid root = Rigid::Identity();  // skeleton::RootFrame of `joints`
  ActionWeights actions = {1, 0, 0, 0, 0};
  ContactLabels contacts = {0, 0, 0, 0, 0};
  Goal goal;
  std::optional<TargetObject> target;  // none while no object is targeted
};

inline constexpr float kDefaultFrameRate = 30.0f;
inline constexpr float kMaxFrameRate = 240.0f;
inline constexpr size_t kMaxFrames = 108000;  // one hour at 30 fps
inline constexpr size_t kMaxIdBytes = 256;

struct Clip {
  skeleton::Proportions proportions;     // the body that performed the clip
  float frame_rate = kDefaultFrameRate;  // [Units: Hz] [Limit: (0, 240]]
  std::string sequence_id;               // [Limit: 0 .. 256 bytes] e.g. "walk-seed-42"
  std::vector<Frame> frames;             // [Limit: <= kMaxFrames]
};

// Checks what the file format can hold and the reader would accept:
// proportions (skeleton::ValidateProportions), frame rate, sizes, every value
// finite, rotations unit (within 1e-3), labels in [0, 1], target ids 1..256
// bytes. Errors: InvalidArgument naming the field, e.g.
// "clip.frames[12].contacts[3]: must be in [0, 1], got 1.5".
absl::Status ValidateClip(const Clip& clip);

// The bytes of docs/clip-format.md (version 1). Errors: those of ValidateClip.
absl::StatusOr<std::string> WriteClip(const Clip& clip);
// Parses and validates bytes written by WriteClip. Every length is bounded
// and checked against the bytes present before anything is allocated, and a
// CRC-32 covers the whole file, so truncated or corrupted input returns
// DataLoss / InvalidArgument (never crashes, never allocates more than the
// input's size justifies). Rotations are renormalised.
absl::StatusOr<Clip> ReadClip(std::string_view bytes);

// File variants; errors also NotFound / Internal for I/O with the path.
absl::Status WriteClipFile(const Clip& clip, const std::string& path);
absl::StatusOr<Clip> ReadClipFile(const std::string& path);

}  // namespace samp::clip

#endif  // SAMP_CORE_CLIP_CLIP_H_
