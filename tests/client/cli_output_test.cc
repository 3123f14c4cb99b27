// What `samp step` and `samp demo` write, from hand-made streams: BVH that
// core/bvh reads back to the streamed joint positions, the top-view PNG, and
// the grouping of frames into phases.
#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "client/cli/motion.h"
#include "client/cli/motion_bvh.h"
#include "client/cli/top_view.h"
#include "core/bvh/bvh.h"
#include "core/skeleton/skeleton.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::cli {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

client::Vec3 ToClient(const geometry::Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The project's 22-joint skeleton as the server streams it.
client::Skeleton StreamedSkeleton(const skeleton::Skeleton& body) {
  client::Skeleton streamed;
  for (skeleton::Joint joint : skeleton::AllJoints()) {
    streamed.joint_names.emplace_back(skeleton::JointName(joint));
    streamed.parents.push_back(skeleton::Parent(joint));
    streamed.rest_offsets.push_back(ToClient(body.RestOffset(joint)));
  }
  return streamed;
}

// Frame f: every joint bent by a different angle about a different axis,
// the pelvis walking along +x; global positions by forward kinematics.
client::Frame SyntheticFrame(const skeleton::Skeleton& body, int f) {
  skeleton::Pose pose = skeleton::Pose::Rest(body);
  pose.root_position += geometry::Vec3(0.03f * f, 0.01f * std::sin(0.3f * f), 0.0f);
  for (int j = 0; j < skeleton::kJointCount; ++j) {
    const geometry::Vec3 axis =
        geometry::Vec3(std::sin(1.0f + j), std::cos(2.0f * j), 0.5f + 0.1f * j).normalized();
    pose.local_rotations[j] =
        geometry::Quat(Eigen::AngleAxisf(0.4f * std::sin(0.2f * f + j), axis));
  }
  const skeleton::GlobalPose global = skeleton::ForwardKinematics(body, pose);
  client::Frame frame;
  frame.time = (f + 1) / 30.0;
  for (int j = 0; j < skeleton::kJointCount; ++j) {
    const geometry::Quat& q = pose.local_rotations[j];
    frame.local_rotations.push_back({q.x(), q.y(), q.z(), q.w()});
    frame.global_positions.push_back(ToClient(global.positions[j]));
  }
  frame.root_translation = {global.positions[0].x(), 0.0f, global.positions[0].z()};
  frame.phase = f < 10 ? client::Phase::kNavigating : client::Phase::kSeated;
  return frame;
}

TEST(MotionBvhTest, WrittenFileReadsBackToTheStreamedJointPositions) {
  const skeleton::Skeleton body = *skeleton::Skeleton::Create();
  const client::Skeleton streamed = StreamedSkeleton(body);
  std::vector<client::Frame> frames;
  for (int f = 0; f < 25; ++f) frames.push_back(SyntheticFrame(body, f));
  const std::string path = TempPath("motion.bvh");
  ASSERT_TRUE(WriteMotionBvh(streamed, frames, path).ok());

  const absl::StatusOr<bvh::Bvh> read = bvh::ReadBvhFile(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->num_frames, 25);
  EXPECT_NEAR(read->frame_time, 1.0 / 30.0, 1e-9);
  ASSERT_EQ(read->joints.size(), streamed.joint_names.size());
  for (int f = 0; f < read->num_frames; ++f) {
    const bvh::BvhGlobalPose pose = bvh::EvaluateFrame(*read, f);
    for (size_t j = 0; j < streamed.joint_names.size(); ++j) {
      const int index = read->FindJoint(streamed.joint_names[j]);
      ASSERT_GE(index, 0) << streamed.joint_names[j];
      const client::Vec3& want = frames[f].global_positions[j];
      const geometry::Vec3& got = pose.positions[index];
      EXPECT_NEAR(got.x(), want.x, 1e-4f) << "frame " << f << " " << streamed.joint_names[j];
      EXPECT_NEAR(got.y(), want.y, 1e-4f) << "frame " << f << " " << streamed.joint_names[j];
      EXPECT_NEAR(got.z(), want.z, 1e-4f) << "frame " << f << " " << streamed.joint_names[j];
    }
  }
  // Leaves carry an End Site so that viewers draw their bones.
  EXPECT_TRUE(read->joints[read->FindJoint("head")].end_site.has_value());
  EXPECT_FALSE(read->joints[read->FindJoint("pelvis")].end_site.has_value());
}

TEST(MotionBvhTest, RejectsFramesWithoutPositionsAndSkeletonsThatAreNotTrees) {
  const skeleton::Skeleton body = *skeleton::Skeleton::Create();
  const client::Skeleton streamed = StreamedSkeleton(body);
  client::Frame frame = SyntheticFrame(body, 0);
  frame.global_positions.clear();
  const absl::StatusOr<bvh::Bvh> no_positions = MotionToBvh(streamed, {frame});
  EXPECT_EQ(no_positions.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(no_positions.status().message(), HasSubstr("frames[0].global_positions"));

  client::Skeleton cyclic = streamed;
  cyclic.parents[3] = 5;  // a parent after its child
  EXPECT_THAT(MotionToBvh(cyclic, {}).status().message(), HasSubstr("skeleton.parents[3]"));
  client::Skeleton spaced = streamed;
  spaced.joint_names[2] = "left knee";
  EXPECT_THAT(MotionToBvh(spaced, {}).status().message(), HasSubstr("skeleton.joint_names[2]"));

  client::Frame nan = SyntheticFrame(body, 0);
  nan.local_rotations[4].w = NAN;
  EXPECT_THAT(MotionToBvh(streamed, {nan}).status().message(),
              HasSubstr("frames[0].local_rotations[4]"));
}

TEST(GroupPhasesTest, ConsecutiveFramesOfOnePhaseFormOneSpan) {
  const skeleton::Skeleton body = *skeleton::Skeleton::Create();
  std::vector<client::Frame> frames;
  for (int f = 0; f < 25; ++f) frames.push_back(SyntheticFrame(body, f));
  frames[20].phase = client::Phase::kStandingUp;
  const std::vector<PhaseSpan> spans = GroupPhases(frames, 0, frames.size());
  ASSERT_EQ(spans.size(), 4u);
  EXPECT_EQ(spans[0].phase, client::Phase::kNavigating);
  EXPECT_EQ(spans[0].frames, 10u);
  EXPECT_NEAR(spans[0].Seconds(), 10 / 30.0, 1e-12);
  EXPECT_DOUBLE_EQ(spans[0].start_time, frames[0].time);
  EXPECT_DOUBLE_EQ(spans[0].end_time, frames[9].time);
  EXPECT_EQ(spans[1].frames, 10u);
  EXPECT_EQ(spans[2].phase, client::Phase::kStandingUp);
  EXPECT_EQ(spans[3].frames, 4u);
  EXPECT_EQ(GroupPhases(frames, 10, 5).size(), 1u);
}

TEST(PrintRunTest, ListsShortRunsSpanBySpanAndSumsFlickeringOnesPerPhase) {
  CommandRun run;
  run.frames = 90;
  run.phases = {{client::Phase::kNavigating, 60, 0, 2}, {client::Phase::kApproaching, 30, 2, 3}};
  run.summary.end = {client::EndReason::kTaskFailed, "time budget of 3 s exhausted"};
  std::ostringstream out;
  PrintRun(run, "  ", out);
  EXPECT_EQ(out.str(),
            "  phases: navigating 2.00 s, approaching 1.00 s\n"
            "  motion: 90 frames, 3.00 s\n"
            "  outcome: failed: time budget of 3 s exhausted\n");

  CommandRun flicker;
  for (int i = 0; i < 10; ++i) {
    flicker.phases.push_back(
        {i % 2 == 0 ? client::Phase::kSittingDown : client::Phase::kLyingDown, 3, 0, 0});
  }
  flicker.frames = 30;
  flicker.summary.end.reason = client::EndReason::kTaskReached;
  std::ostringstream summed;
  PrintRun(flicker, "", summed);
  EXPECT_THAT(summed.str(),
              HasSubstr("phases: 10 changes, in all sitting_down 0.50 s, lying_down 0.50 s\n"));
  EXPECT_THAT(summed.str(), HasSubstr("outcome: reached\n"));
}

// An axis-aligned box [min, max] as inline triangles (only the vertices
// matter for footprints).
client::TriangleArrays Box(const client::Vec3& min, const client::Vec3& max) {
  client::TriangleArrays box;
  for (int i = 0; i < 8; ++i) {
    box.positions.push_back(i & 1 ? max.x : min.x);
    box.positions.push_back(i & 2 ? max.y : min.y);
    box.positions.push_back(i & 4 ? max.z : min.z);
  }
  box.indices = {0, 1, 2};
  return box;
}

TEST(FootprintsOfTest, PlacesTheVerticesLikeTheServerAndPutsFloorsFirst) {
  client::SceneSpec scene;
  client::ObjectSpec bed;
  bed.id = "bed";
  bed.category = client::ObjectCategory::kBed;
  bed.mesh = Box({-1, 0, -0.5f}, {1, 0.5f, 0.5f});                // 2 m along x, 1 m along z
  bed.rotation = {0, std::sin(M_PI / 4), 0, std::cos(M_PI / 4)};  // 90 deg about +y
  bed.translation = {3, 0, 1};
  scene.objects.push_back(bed);
  client::ObjectSpec floor;
  floor.id = "floor";
  floor.category = client::ObjectCategory::kFloor;
  floor.mesh = Box({-500, -10, -500}, {500, 0, 500});
  floor.unit_scale = 0.01f;  // centimetres
  scene.objects.push_back(floor);
  client::ObjectSpec file;
  file.id = "from_file";
  file.mesh = client::MeshFile{};
  scene.objects.push_back(file);

  const std::vector<Footprint> footprints = FootprintsOf(scene);
  ASSERT_EQ(footprints.size(), 2u);
  EXPECT_EQ(footprints[0].id, "floor");
  EXPECT_EQ(footprints[1].id, "bed");
  const auto extent = [](const Footprint& f) {
    float min_x = 1e9f, max_x = -1e9f, min_z = 1e9f, max_z = -1e9f;
    for (const client::Vec3& p : f.outline) {
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_z = std::min(min_z, p.z), max_z = std::max(max_z, p.z);
    }
    return std::vector<float>{min_x, max_x, min_z, max_z};
  };
  EXPECT_EQ(footprints[0].outline.size(), 4u);
  EXPECT_THAT(extent(footprints[0]),
              ::testing::Pointwise(::testing::FloatNear(1e-4f), std::vector<float>{-5, 5, -5, 5}));
  // Turned by 90 degrees: 1 m along x, 2 m along z, around (3, 1).
  EXPECT_EQ(footprints[1].outline.size(), 4u);
  EXPECT_THAT(extent(footprints[1]), ::testing::Pointwise(::testing::FloatNear(1e-4f),
                                                          std::vector<float>{2.5f, 3.5f, 0, 2}));
}

TopView SyntheticView() {
  TopView view;
  view.title = "test";
  Footprint floor;
  floor.id = "floor";
  floor.category = client::ObjectCategory::kFloor;
  floor.outline = {{-4, 0, -3}, {4, 0, -3}, {4, 0, 3}, {-4, 0, 3}};
  view.objects.push_back(floor);
  Footprint sofa;
  sofa.id = "sofa";
  sofa.category = client::ObjectCategory::kSofa;
  sofa.outline = {{1, 0, 1}, {3, 0, 1}, {3, 0, 2}, {1, 0, 2}};
  view.objects.push_back(sofa);
  view.paths.push_back({{-3, 0, -2}, {0, 0, -2}, {2, 0, 0.5f}});
  view.goals.push_back({{{2, 0.45f, 1.3f}, {0, 0, -1}}, true});
  view.goals.push_back({{{1.5f, 0.45f, 1.3f}, {0.6f, 0, -0.8f}}, false});
  for (int i = 0; i <= 100; ++i) {
    view.trajectory.push_back({-3.0f + 0.05f * i, -2.0f, client::Phase::kSeated});
  }
  return view;
}

TEST(TopViewTest, WritesAPngOfTheRequestedSizeWithTheTrajectoryDrawn) {
  const std::string path = TempPath("top_view.png");
  std::remove(path.c_str());
  TopViewOptions options;
  options.width = 640;
  options.height = 360;
  ASSERT_TRUE(WriteTopViewPng(SyntheticView(), options, path).ok());

  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image), 640);
  EXPECT_EQ(cairo_image_surface_get_height(image), 360);
  // The trajectory is drawn in the seated colour (0.85, 0.1, 0.1) and it is
  // long (5 m): many pixels carry exactly that colour.
  cairo_surface_flush(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  int seated_pixels = 0;
  for (int y = 0; y < 360; ++y) {
    for (int x = 0; x < 640; ++x) {
      const uint32_t pixel = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
      const int r = (pixel >> 16) & 0xff, g = (pixel >> 8) & 0xff, b = pixel & 0xff;
      if (std::abs(r - 217) <= 1 && std::abs(g - 26) <= 1 && std::abs(b - 26) <= 1) {
        ++seated_pixels;
      }
    }
  }
  cairo_surface_destroy(image);
  EXPECT_GT(seated_pixels, 200);
}

TEST(TopViewTest, EmptyViewStillGivesAPicture) {
  const std::string path = TempPath("empty_top_view.png");
  ASSERT_TRUE(WriteTopViewPng(TopView{}, {}, path).ok());
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image), TopViewOptions{}.width);
  cairo_surface_destroy(image);
}

TEST(TopViewTest, RejectsSizesOutsideTheLimitsAndUnwritablePaths) {
  TopViewOptions options;
  options.width = 10;
  const absl::Status small = WriteTopViewPng(SyntheticView(), options, TempPath("x.png"));
  EXPECT_EQ(small.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(small.message(), HasSubstr("options.width"));
  const absl::Status unwritable =
      WriteTopViewPng(SyntheticView(), {}, "/nonexistent-folder/top_view.png");
  EXPECT_EQ(unwritable.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(unwritable.message(), HasSubstr("/nonexistent-folder/top_view.png"));
}

}  // namespace
}  // namespace samp::cli
