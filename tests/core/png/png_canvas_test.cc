// PngCanvas: a white image of the asked size, written whole (no partial
// file left behind), and errors that name the file.
#include "core/png/png_canvas.h"

#include <cstdint>
#include <filesystem>
#include <string>

#include "gtest/gtest.h"

namespace samp::png {
namespace {

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("png_canvas_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(PngCanvasTest, WritesAWhiteImageOfTheSizeAskedAndNoPartialFile) {
  absl::StatusOr<PngCanvas> canvas = PngCanvas::Create(40, 30, /*with_alpha=*/true);
  ASSERT_TRUE(canvas.ok()) << canvas.status();
  cairo_set_source_rgb(canvas->cr(), 1, 0, 0);
  cairo_rectangle(canvas->cr(), 0, 0, 10, 10);
  cairo_fill(canvas->cr());
  const std::string path = TempPath("drawn.png");
  ASSERT_TRUE(canvas->WritePng(path).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));

  cairo_surface_t* read = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(read), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(read), 40);
  EXPECT_EQ(cairo_image_surface_get_height(read), 30);
  cairo_surface_flush(read);
  const unsigned char* data = cairo_image_surface_get_data(read);
  const int stride = cairo_image_surface_get_stride(read);
  auto pixel = [&](int x, int y) {
    return *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
  };
  EXPECT_EQ(pixel(5, 5), 0xffff0000u);    // the red square
  EXPECT_EQ(pixel(30, 20), 0xffffffffu);  // the white ground
  cairo_surface_destroy(read);
}

TEST(PngCanvasTest, WithoutAlphaTheGroundIsWhiteToo) {
  absl::StatusOr<PngCanvas> canvas = PngCanvas::Create(8, 8, /*with_alpha=*/false);
  ASSERT_TRUE(canvas.ok()) << canvas.status();
  const std::string path = TempPath("plain.png");
  ASSERT_TRUE(canvas->WritePng(path).ok());
  cairo_surface_t* read = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(read), CAIRO_STATUS_SUCCESS);
  const uint32_t first = *reinterpret_cast<const uint32_t*>(cairo_image_surface_get_data(read));
  EXPECT_EQ(first & 0x00ffffffu, 0x00ffffffu);
  cairo_surface_destroy(read);
}

TEST(PngCanvasTest, AnUnwritableFolderIsAnErrorNamingTheFile) {
  absl::StatusOr<PngCanvas> canvas = PngCanvas::Create(4, 4, /*with_alpha=*/true);
  ASSERT_TRUE(canvas.ok());
  const std::string path = TempPath("no_such_folder/x.png");
  const absl::Status status = canvas->WritePng(path);
  EXPECT_TRUE(absl::IsInternal(status)) << status;
  EXPECT_NE(status.message().find("x.png.partial"), std::string::npos) << status;
}

TEST(PngCanvasTest, ASizeCairoCannotMakeIsAnError) {
  EXPECT_TRUE(absl::IsInternal(PngCanvas::Create(-1, 10, true).status()));
}

TEST(PngCanvasTest, MovingKeepsOneOwner) {
  absl::StatusOr<PngCanvas> made = PngCanvas::Create(4, 4, true);
  ASSERT_TRUE(made.ok());
  PngCanvas moved = *std::move(made);
  ASSERT_NE(moved.cr(), nullptr);
  EXPECT_TRUE(moved.WritePng(TempPath("moved.png")).ok());
}

}  // namespace
}  // namespace samp::png
