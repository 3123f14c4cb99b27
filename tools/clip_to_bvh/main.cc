// samp-clip-to-bvh: writes a clip (docs/clip-format.md) as BVH, so a person
// can open it in Blender or any BVH viewer (File > Import > Motion Capture
// (.bvh); the file is Y up, metres, facing +Z).
//
//   samp-clip-to-bvh [--rotation_order=zxy|xyz] INPUT.sampclip OUTPUT.bvh
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "core/bvh/bvh.h"
#include "core/bvh/export.h"
#include "core/clip/clip.h"

ABSL_FLAG(std::string, rotation_order, "zxy", "Euler order of the rotation channels: zxy or xyz");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "Writes a clip as BVH: samp-clip-to-bvh [flags] INPUT.sampclip OUTPUT.bvh");
  std::vector<char*> args = absl::ParseCommandLine(argc, argv);
  if (args.size() != 3) {
    std::fprintf(stderr, "usage: samp-clip-to-bvh [flags] INPUT.sampclip OUTPUT.bvh\n");
    return 2;
  }
  samp::bvh::ExportOptions options;
  const std::string order = absl::GetFlag(FLAGS_rotation_order);
  if (order == "xyz") {
    options.rotation_order = samp::bvh::RotationOrder::kXYZ;
  } else if (order != "zxy") {
    std::fprintf(stderr, "samp-clip-to-bvh: --rotation_order must be zxy or xyz\n");
    return 2;
  }
  absl::StatusOr<samp::clip::Clip> clip = samp::clip::ReadClipFile(args[1]);
  if (!clip.ok()) {
    std::fprintf(stderr, "samp-clip-to-bvh: %s\n", clip.status().ToString().c_str());
    return 1;
  }
  absl::StatusOr<samp::bvh::Bvh> bvh = samp::bvh::ExportClipBvh(*clip, options);
  if (!bvh.ok()) {
    std::fprintf(stderr, "samp-clip-to-bvh: %s\n", bvh.status().ToString().c_str());
    return 1;
  }
  absl::StatusOr<std::string> text = samp::bvh::WriteBvh(*bvh);
  if (!text.ok()) {
    std::fprintf(stderr, "samp-clip-to-bvh: %s\n", text.status().ToString().c_str());
    return 1;
  }
  std::ofstream out(args[2], std::ios::binary);
  out << *text;
  out.close();
  if (!out) {
    std::fprintf(stderr, "samp-clip-to-bvh: cannot write %s\n", args[2]);
    return 1;
  }
  std::printf("wrote %s: %d frames at %g fps\n", args[2], bvh->num_frames, 1.0 / bvh->frame_time);
  return 0;
}
