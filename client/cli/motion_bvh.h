// Streamed motion (the client library's Skeleton and Frames) as BVH, for
// Blender or any BVH viewer: Y up, metres, facing +Z.
#ifndef SAMP_CLIENT_CLI_MOTION_BVH_H_
#define SAMP_CLIENT_CLI_MOTION_BVH_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/bvh/bvh.h"
#include "samp/client/client.h"

namespace samp::cli {

// A BVH of `frames` on `skeleton` at 30 fps: the joints in a depth-first
// walk from the root (children in index order), named as streamed, OFFSETs
// the rest offsets, the root with X/Y/Z position channels (its streamed
// global position) and every joint with Z/X/Y rotation channels (its
// streamed local rotation; the streamed rest rotations are the identity, so
// the rest pose is the skeleton's). Leaves get an End Site continuing their
// bone by 10 cm so that viewers draw them. Errors: InvalidArgument naming
// the field for a skeleton that is not a tree (one root, parents before
// children, arrays of one size, names without whitespace), a frame whose
// arrays do not match it or that lacks global positions, and non-finite
// values.
absl::StatusOr<bvh::Bvh> MotionToBvh(const client::Skeleton& skeleton,
                                     const std::vector<client::Frame>& frames);

// MotionToBvh, written to `path`. Errors: those, and Internal when the file
// cannot be written.
absl::Status WriteMotionBvh(const client::Skeleton& skeleton,
                            const std::vector<client::Frame>& frames, const std::string& path);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_MOTION_BVH_H_
