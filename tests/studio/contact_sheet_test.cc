// The dataset's contact sheet: the frame it shows, the furniture it keeps
// around the body, and the picture it writes.
#include "studio/contact_sheet.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "gtest/gtest.h"

namespace samp::studio {
namespace {

using geometry::Vec3;

clip::Clip ClipWithSitting(size_t frames, size_t sit_from, size_t sit_to) {
  clip::Clip clip;
  clip.frames.resize(frames);
  for (size_t t = 0; t < frames; ++t) {
    clip::Frame& f = clip.frames[t];
    for (size_t j = 0; j < f.joints.positions.size(); ++j) {
      f.joints.positions[j] = Vec3(0.0f, 0.05f * static_cast<float>(j), 0.0f);
    }
    if (t >= sit_from && t < sit_to) f.actions = {0, 0, 0, 1, 0};
  }
  return clip;
}

TEST(ContactSheetTest, ShowsTheMiddleOfTheLongestInteraction) {
  clip::Clip clip = ClipWithSitting(100, 40, 80);
  // A shorter sitting run earlier does not win.
  for (size_t t = 5; t < 10; ++t) clip.frames[t].actions = {0, 0, 0, 1, 0};
  EXPECT_EQ(InteractionFrame(clip), 60u);
  EXPECT_EQ(InteractionFrame(ClipWithSitting(50, 0, 0)), 25u);    // no interaction: the middle
  EXPECT_EQ(InteractionFrame(ClipWithSitting(50, 30, 50)), 40u);  // running to the end
}

TEST(ContactSheetTest, KeepsNearbyFurnitureNotWallsAndWritesAPng) {
  const clip::Clip clip = ClipWithSitting(10, 0, 10);
  std::vector<scene::ObjectInput> inputs(3);
  inputs[0].id = "wall";
  inputs[0].category = scene::ObjectCategory::kWall;
  inputs[0].local_mesh = scene::BoxMesh(Vec3(-2, 0, -2), Vec3(2, 2, -1.9f));
  inputs[1].id = "chair";
  inputs[1].category = scene::ObjectCategory::kChair;
  inputs[1].local_mesh = scene::BoxMesh(Vec3(-0.2f, 0, -0.2f), Vec3(0.2f, 0.45f, 0.2f));
  inputs[2].id = "far table";
  inputs[2].category = scene::ObjectCategory::kTable;
  inputs[2].local_mesh = scene::BoxMesh(Vec3(-0.5f, 0, -0.5f), Vec3(0.5f, 0.7f, 0.5f));
  inputs[2].pose = geometry::YawTranslation(0.0f, Vec3(4, 0, 0));
  const SheetFrame frame = MakeSheetFrame(clip, 5, inputs, "a chair");
  ASSERT_EQ(frame.furniture.size(), 1u);  // the chair only
  EXPECT_NEAR(frame.furniture[0].Bounds().max.y(), 0.45f, 1e-5f);
  const std::string path =
      (std::filesystem::temp_directory_path() / "contact_sheet_test.png").string();
  ASSERT_TRUE(WriteContactSheet({frame, frame}, "test", path).ok());
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::filesystem::remove(path);
  EXPECT_TRUE(absl::IsInvalidArgument(WriteContactSheet({}, "none", path)));
}

}  // namespace
}  // namespace samp::studio
