// BVH (Biovision Hierarchy) motion files: a strict, bounded parser for
// untrusted bytes, a writer, and evaluation of frames to global transforms.
// Generic over skeletons; retargeting onto the project's 22 joints lives in
// retarget.h and export of our skeleton and clips in export.h.
//
// Conventions of this implementation (BVH has no formal specification):
// - Lengths are in the file's own units (no scaling here); rotations in
//   degrees.
// - A joint's rotation is the product of its rotation channels in the order
//   written: "CHANNELS 3 Zrotation Xrotation Yrotation" means
//   R = Rz(z) * Rx(x) * Ry(y), acting on column vectors.
// - Position channels are the joint's absolute local translation on that axis:
//   they replace the OFFSET component (Blender's and most readers' reading);
//   axes without a position channel keep the OFFSET component.
// - Global transform of a joint = parent global * Translation(local) * R.
#ifndef SAMP_CORE_BVH_BVH_H_
#define SAMP_CORE_BVH_BVH_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"

namespace samp::bvh {

enum class Channel : uint8_t {
  kXposition,
  kYposition,
  kZposition,
  kXrotation,
  kYrotation,
  kZrotation,
};

// The name as written in a file ("Xrotation").
std::string_view ChannelName(Channel channel);

struct BvhJoint {
  std::string name;       // one token, no whitespace
  int parent = -1;        // index into Bvh::joints; -1 only for joint 0 (ROOT)
  geometry::Vec3 offset;  // from the parent, file units
  std::vector<Channel> channels;
  // Offset of the "End Site" (a leaf's tip) if the joint has one; such a joint
  // has no children.
  std::optional<geometry::Vec3> end_site;
};

// A parsed BVH file. Joints are in file order (depth-first), so a parent
// always precedes its children. `motion` holds num_frames * NumChannels()
// values, frame-major, in joint order then channel order.
struct Bvh {
  std::vector<BvhJoint> joints;
  double frame_time = 1.0 / 30.0;  // seconds per frame, > 0
  int num_frames = 0;
  std::vector<float> motion;

  int NumChannels() const;
  // The `channel`-th channel value of frame `frame` across all joints.
  float Value(int frame, int channel) const {
    return motion[static_cast<size_t>(frame) * NumChannels() + channel];
  }
  // Index of the joint named `name`, or -1.
  int FindJoint(std::string_view name) const;
};

// Bounds on untrusted input; every size read from a file is checked against
// these before anything is allocated for it.
struct BvhLimits {
  int max_joints = 1024;                      // ROOT + JOINTs
  int max_channels_per_joint = 6;             // each of the 6 channel kinds at most once
  int max_frames = 1'000'000;                 // "Frames:"
  int64_t max_values = 64'000'000;            // frames * channels (256 MB of floats)
  int max_line_length = 1 << 20;              // bytes; one frame is one line
  double max_frame_time = 10.0;               // seconds
  int64_t max_file_bytes = int64_t{1} << 30;  // [Units: bytes] ReadBvhFile only
};

// Parses a whole file. Errors are InvalidArgument (malformed input, message
// "line N: ...") or ResourceExhausted (a limit). Never crashes on any input.
// Requires exactly one ROOT, one frame per line with exactly NumChannels()
// finite numbers, and exactly "Frames:" lines of motion.
absl::StatusOr<Bvh> ParseBvh(std::string_view text, const BvhLimits& limits = {});

// Reads and parses a file; NotFound if it cannot be read.
absl::StatusOr<Bvh> ReadBvhFile(const std::string& path, const BvhLimits& limits = {});

// Writes `bvh` in the layout ParseBvh reads (tabs, one frame per line).
// Values are written with enough digits (%.9g) to read back bit-exactly as
// floats. InvalidArgument if the structure is inconsistent (parents not
// before children, motion size != num_frames * NumChannels(), bad names).
absl::StatusOr<std::string> WriteBvh(const Bvh& bvh);

// Checks the invariants ParseBvh guarantees (used by WriteBvh).
absl::Status ValidateBvh(const Bvh& bvh);

// Rotation of a sequence of rotation channels with angles in degrees,
// composed in the order given (non-rotation channels are skipped).
geometry::Quat EulerToQuat(const std::vector<Channel>& order, const std::vector<float>& degrees);

// The inverse of EulerToQuat for a rotation order of three distinct axes
// (e.g. Z, X, Y): returns the three angles in degrees, the middle one in
// [-90, 90], the others in (-180, 180]. `order` must hold exactly three
// distinct rotation channels.
std::vector<float> QuatToEuler(const std::vector<Channel>& order, const geometry::Quat& q);

// Global pose of every joint at one frame, file units.
struct BvhGlobalPose {
  std::vector<geometry::Vec3> positions;  // per joint
  std::vector<geometry::Quat> rotations;  // per joint, local-to-world
};

// Evaluates frame `frame` (0 <= frame < num_frames). `bvh` must satisfy
// ValidateBvh (anything ParseBvh returns does). Thread-safe (const).
BvhGlobalPose EvaluateFrame(const Bvh& bvh, int frame);

// Evaluates the rest pose (all channels zero, offsets only).
BvhGlobalPose EvaluateRest(const Bvh& bvh);

}  // namespace samp::bvh

#endif  // SAMP_CORE_BVH_BVH_H_
