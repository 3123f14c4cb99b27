// samp-clip-picture: draws a motion clip as an SVG (top-down root path and a
// strip of side-view stick figures), so a person can see it without a 3D
// viewer. Reads a clip file (docs/clip-format.md, recognised by its
// "SAMPCLIP" magic) or BVH: our own export (joint names "pelvis", ...,
// metres) or the CMU cgspeed conversion ("Hips", ..., CMU units), retargeted
// onto our 22 joints at 30 fps.
//
//   samp-clip-picture [--figures=12] [--mapping=auto|cmu|samp]
//                     [--metres_per_unit=X] [--up=y|z] [--title=T] INPUT OUTPUT.svg
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "core/bvh/bvh.h"
#include "core/bvh/retarget.h"
#include "core/clip/clip.h"
#include "core/clip_picture/clip_picture.h"
#include "core/skeleton/skeleton.h"

ABSL_FLAG(int, figures, 12, "number of stick figures in the strip (1..200)");
ABSL_FLAG(std::string, mapping, "auto",
          "joint names of the BVH: cmu (cgspeed), samp (our export) or auto (by the root's name)");
ABSL_FLAG(double, metres_per_unit, 0.0,
          "length unit of the BVH in metres; 0 = 0.056444 for cmu, 1 for samp");
ABSL_FLAG(std::string, up, "y", "up axis of the BVH: y, or z (Z up, facing -Y)");
ABSL_FLAG(std::string, title, "", "title line (default: the input path)");

namespace {

struct Motion {
  std::vector<samp::skeleton::GlobalPose> frames;
  double frame_rate = 30.0;
};

bool IsClipFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof(magic));
  return in.gcount() == 8 && std::string(magic, 8) == "SAMPCLIP";
}

absl::StatusOr<Motion> LoadMotion(const std::string& input) {
  Motion motion;
  if (IsClipFile(input)) {
    absl::StatusOr<samp::clip::Clip> clip = samp::clip::ReadClipFile(input);
    if (!clip.ok()) return clip.status();
    for (const samp::clip::Frame& frame : clip->frames) motion.frames.push_back(frame.joints);
    motion.frame_rate = clip->frame_rate;
    return motion;
  }
  absl::StatusOr<samp::bvh::Bvh> bvh = samp::bvh::ReadBvhFile(input);
  if (!bvh.ok()) return bvh.status();
  std::string mapping_name = absl::GetFlag(FLAGS_mapping);
  if (mapping_name == "auto") {
    mapping_name = bvh->joints[0].name == "pelvis" ? "samp" : "cmu";
  }
  if (mapping_name != "cmu" && mapping_name != "samp") {
    return absl::InvalidArgumentError("--mapping: must be auto, cmu or samp");
  }
  const bool cmu = mapping_name == "cmu";
  samp::bvh::RetargetOptions options =
      cmu ? samp::bvh::CmuRetargetOptions() : samp::bvh::RetargetOptions();
  const std::string up = absl::GetFlag(FLAGS_up);
  if (up == "z") {
    options.up_axis = samp::geometry::UpAxis::kZ;
  } else if (up != "y") {
    return absl::InvalidArgumentError("--up: must be y or z");
  }
  const double unit = absl::GetFlag(FLAGS_metres_per_unit);
  if (unit > 0.0) options.metres_per_unit = static_cast<float>(unit);
  absl::StatusOr<samp::skeleton::Skeleton> skeleton = samp::skeleton::Skeleton::Create();
  if (!skeleton.ok()) return skeleton.status();
  absl::StatusOr<samp::bvh::RetargetedMotion> retargeted = samp::bvh::Retarget(
      *bvh, cmu ? samp::bvh::CmuMapping() : samp::bvh::SampMapping(), *skeleton, options);
  if (!retargeted.ok()) return retargeted.status();
  motion.frames = std::move(retargeted->frames);
  motion.frame_rate = retargeted->frame_rate;
  return motion;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "Draws a BVH clip as SVG: samp-clip-picture [flags] INPUT OUTPUT.svg");
  std::vector<char*> args = absl::ParseCommandLine(argc, argv);
  if (args.size() != 3) {
    std::fprintf(stderr, "usage: samp-clip-picture [flags] INPUT OUTPUT.svg\n");
    return 2;
  }
  const std::string input = args[1], output = args[2];

  absl::StatusOr<Motion> motion = LoadMotion(input);
  if (!motion.ok()) {
    std::fprintf(stderr, "samp-clip-picture: %s\n", motion.status().ToString().c_str());
    return 1;
  }
  samp::clip_picture::PictureOptions picture;
  picture.figure_count = absl::GetFlag(FLAGS_figures);
  picture.title = absl::GetFlag(FLAGS_title).empty() ? input : absl::GetFlag(FLAGS_title);
  absl::StatusOr<std::string> svg =
      samp::clip_picture::ClipPictureSvg(motion->frames, motion->frame_rate, picture);
  if (!svg.ok()) {
    std::fprintf(stderr, "samp-clip-picture: %s\n", svg.status().ToString().c_str());
    return 1;
  }
  std::ofstream out(output, std::ios::binary);
  out << *svg;
  out.close();
  if (!out) {
    std::fprintf(stderr, "samp-clip-picture: cannot write %s\n", output.c_str());
    return 1;
  }
  std::printf("wrote %s: %zu frames at %g fps, %d figures\n", output.c_str(), motion->frames.size(),
              motion->frame_rate,
              std::min<int>(picture.figure_count, static_cast<int>(motion->frames.size())));
  return 0;
}
