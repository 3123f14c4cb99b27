// Writes a small clip file for the command tests: two seconds of the rest
// pose walking forward with swinging legs (not studio motion; only the file
// path through the commands is under test).
#include <cmath>
#include <cstdio>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_test_clip OUTPUT.sampclip\n");
    return 2;
  }
  using samp::skeleton::Joint;
  const samp::skeleton::Skeleton skeleton = *samp::skeleton::Skeleton::Create();
  samp::clip::Clip clip;
  clip.sequence_id = "command-test";
  for (int f = 0; f < 60; ++f) {
    samp::skeleton::Pose pose = samp::skeleton::Pose::Rest(skeleton);
    pose.root_position.z() += 0.04f * f;
    const float swing = 0.4f * std::sin(f * 0.3f);
    pose.local_rotations[samp::skeleton::Index(Joint::kLeftHip)] =
        samp::geometry::Quat(Eigen::AngleAxisf(-swing, samp::geometry::Vec3::UnitX()));
    pose.local_rotations[samp::skeleton::Index(Joint::kRightHip)] =
        samp::geometry::Quat(Eigen::AngleAxisf(swing, samp::geometry::Vec3::UnitX()));
    samp::clip::Frame frame;
    frame.joints = samp::skeleton::ForwardKinematics(skeleton, pose);
    frame.root = samp::skeleton::RootFrame(frame.joints, 0.0f);
    clip.frames.push_back(frame);
  }
  const absl::Status written = samp::clip::WriteClipFile(clip, argv[1]);
  if (!written.ok()) {
    std::fprintf(stderr, "make_test_clip: %s\n", written.ToString().c_str());
    return 1;
  }
  return 0;
}
