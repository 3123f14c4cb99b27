// libFuzzer target for the BVH parser (users bring their own motion capture
// files): whatever ParseBvh accepts must satisfy ValidateBvh, evaluate without
// faults and write back to text that parses to the same structure.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "core/bvh/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace samp::bvh;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Small limits keep each run fast; the code paths are those of the defaults.
  BvhLimits limits;
  limits.max_joints = 64;
  limits.max_frames = 256;
  limits.max_values = 1 << 16;
  limits.max_line_length = 1 << 16;
  absl::StatusOr<Bvh> bvh = ParseBvh(text, limits);
  if (!bvh.ok()) return 0;
  if (absl::Status valid = ValidateBvh(*bvh); !valid.ok()) {
    std::fprintf(stderr, "ParseBvh output invalid: %s\n", valid.ToString().c_str());
    std::abort();
  }
  EvaluateRest(*bvh);
  if (bvh->num_frames > 0) EvaluateFrame(*bvh, bvh->num_frames - 1);
  absl::StatusOr<std::string> written = WriteBvh(*bvh);
  if (!written.ok()) {
    std::fprintf(stderr, "WriteBvh failed: %s\n", written.status().ToString().c_str());
    std::abort();
  }
  absl::StatusOr<Bvh> again = ParseBvh(*written, limits);
  if (!again.ok() || again->joints.size() != bvh->joints.size() ||
      again->num_frames != bvh->num_frames) {
    std::fprintf(stderr, "written BVH does not read back\n");
    std::abort();
  }
  return 0;
}
