// Picture sheets: what is drawn lands where the view puts it, and bad
// sizes are refused.
#include "studio/picture/picture_sheet.h"

#include <cairo.h>

#include <filesystem>
#include <string>

#include "gtest/gtest.h"

namespace samp::studio::picture {
namespace {

using geometry::Vec3;

// The pixel at (x, y) of a PNG as 0xRRGGBB.
uint32_t PixelAt(const std::string& path, int x, int y) {
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  const uint32_t pixel = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x) & 0xffffff;
  cairo_surface_destroy(image);
  return pixel;
}

TEST(PictureSheetTest, DrawsAMeshInItsCell) {
  absl::StatusOr<PictureSheet> sheet = PictureSheet::Create(2, 1, 200, "test");
  ASSERT_TRUE(sheet.ok()) << sheet.status();
  geometry::Aabb bounds;
  bounds.Extend(Vec3(-1, 0, -1));
  bounds.Extend(Vec3(1, 1, 1));
  // Cell 1 (the right one) holds a red box filling the view; cell 0 is
  // left empty.
  sheet->BeginCell(1, bounds, 30, 20, "a box");
  sheet->AddMesh(scene::BoxMesh(Vec3(-1, 0, -1), Vec3(1, 1, 1)), {1.0, 0.0, 0.0});
  sheet->AddDot(Vec3(0, 0.5, 0), {0, 0, 1}, 3);
  const std::string path =
      (std::filesystem::temp_directory_path() / "picture_sheet_test.png").string();
  ASSERT_TRUE(sheet->WritePng(path).ok());
  // The title line is 30 px; the right cell's middle is at x = 300.
  const uint32_t middle = PixelAt(path, 300, 30 + 95);
  EXPECT_GT(middle >> 16, 0x40u) << std::hex << middle;  // red, shaded
  EXPECT_LT(middle & 0xff, 0x20u) << std::hex << middle;
  EXPECT_EQ(PixelAt(path, 100, 30 + 95), 0xffffffu);  // the empty cell stays white
  std::filesystem::remove(path);
}

TEST(PictureSheetTest, RefusesSizesOutsideItsLimits) {
  EXPECT_TRUE(absl::IsInvalidArgument(PictureSheet::Create(0, 1, 200, "").status()));
  EXPECT_TRUE(absl::IsInvalidArgument(PictureSheet::Create(1, 65, 200, "").status()));
  EXPECT_TRUE(absl::IsInvalidArgument(PictureSheet::Create(1, 1, 31, "").status()));
}

}  // namespace
}  // namespace samp::studio::picture
