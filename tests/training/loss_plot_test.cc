#include "training/loss_plot.h"

#include <cairo.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/training/training_test_support.h"

namespace samp::training {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) { return testing::TempPath("loss_plot_test", name); }

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteFile("loss_plot_test", name, text);
}

// A GoalNet-like run: falling losses, a KL that collapses then recovers.
std::string GoalCsv(int epochs) {
  std::string text =
      "epoch,train_recon,train_kl,test_recon,test_position_cm,test_angle_deg,seconds\n";
  for (int e = 1; e <= epochs; ++e) {
    text +=
        absl::StrFormat("%d,%.6g,%.6g,%.6g,%.4f,%.4f,1.8\n", e, 0.5 * std::exp(-0.04 * e),
                        e < 20 ? 0.003 / e : 0.2, 0.45 - 0.001 * e, 20 - 0.06 * e, 9 - 0.02 * e);
  }
  return text;
}

struct Image {
  cairo_surface_t* surface = nullptr;
  ~Image() {
    if (surface != nullptr) cairo_surface_destroy(surface);
  }
  int width() const { return cairo_image_surface_get_width(surface); }
  int height() const { return cairo_image_surface_get_height(surface); }
  // Pixels of exactly `color` (opaque) within the rows [top, bottom).
  int CountColor(Rgb color, int top, int bottom) const {
    cairo_surface_flush(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const uint32_t want =
        0xff000000u | (uint32_t{color.r} << 16) | (uint32_t{color.g} << 8) | uint32_t{color.b};
    int count = 0;
    for (int y = top; y < bottom; ++y) {
      const auto* row = reinterpret_cast<const uint32_t*>(data + y * stride);
      for (int x = 0; x < width(); ++x) count += row[x] == want;
    }
    return count;
  }
};

TEST(LossPlotTest, WritesAPngWithTheCurvesInTheirPanels) {
  const std::string csv = WriteFile("goal.csv", GoalCsv(100));
  const std::string png = TempPath("goal.png");
  const LossPlotOptions options = GoalNetLossPlot();
  ASSERT_TRUE(WriteLossPlot(csv, png, options).ok());
  EXPECT_FALSE(std::filesystem::exists(png + ".partial"));

  // The PNG signature, then the image read back at the promised size.
  std::ifstream in(png, std::ios::binary);
  char signature[8] = {};
  in.read(signature, 8);
  EXPECT_EQ(std::string(signature, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  Image image;
  image.surface = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(image.surface), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(image.width(), options.width);
  EXPECT_EQ(image.height(), options.Height());
  EXPECT_EQ(options.Height(), 52 + 3 * options.panel_height);

  // Panel 0 draws three curves (colours 0, 1, 2); panels 1 and 2 one each,
  // in colour 0. So colour 1 appears in the first panel's band only.
  const int top0 = 44, top1 = 44 + options.panel_height, top2 = 44 + 2 * options.panel_height;
  for (int n = 0; n < 3; ++n) {
    EXPECT_GT(image.CountColor(LossPlotColor(n), top0, top1), 50) << "colour " << n;
  }
  EXPECT_GT(image.CountColor(LossPlotColor(0), top1, top2), 50);
  EXPECT_GT(image.CountColor(LossPlotColor(0), top2, image.height()), 50);
  EXPECT_EQ(image.CountColor(LossPlotColor(1), top1, image.height()), 0);
  // Dark text and axes exist (the title, ticks, labels).
  EXPECT_GT(image.CountColor({64, 64, 64}, 0, image.height()), 100);
}

TEST(LossPlotTest, DrawsAMotionNetRunInEveryPanel) {
  std::string text =
      "epoch,train_recon,train_kl,test_recon,test_joint_cm,sampling_probability,learning_rate,"
      "seconds\n";
  for (int e = 1; e <= 100; ++e) {
    const double p = e <= 30 ? 0 : e >= 60 ? 1 : (e - 30) / 30.0;
    text += absl::StrFormat("%d,%.6g,%.6g,%.6g,%.4f,%.4f,%.6g,800\n", e, 60 * std::exp(-0.05 * e),
                            2 + 0.01 * e, 50 * std::exp(-0.03 * e), 9 - 0.05 * e, p,
                            5e-5 * (1 - 0.0098 * (e - 1)));
  }
  const std::string csv = WriteFile("motion_run.csv", text);
  const std::string png = TempPath("motion_run.png");
  const LossPlotOptions options = MotionNetLossPlot();
  const absl::Status status = WriteLossPlot(csv, png, options);
  ASSERT_TRUE(status.ok()) << status;
  Image image;
  image.surface = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(image.surface), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(image.height(), options.Height());
  const int h = options.panel_height;
  for (int panel = 0; panel < 3; ++panel) {
    EXPECT_GT(image.CountColor(LossPlotColor(0), 44 + panel * h, 44 + (panel + 1) * h), 50)
        << "panel " << panel;
  }
}

TEST(LossPlotTest, DrawsOneEpochAndTheMotionNetColumns) {
  const std::string csv = WriteFile(
      "motion.csv",
      "epoch,train_recon,train_kl,test_recon,test_joint_cm,sampling_probability,learning_rate,"
      "seconds\n1,40.5,0,38.1,7.25,0,5e-05,812\n");
  const std::string png = TempPath("motion.png");
  const absl::Status status = WriteLossPlot(csv, png, MotionNetLossPlot());
  ASSERT_TRUE(status.ok()) << status;
  Image image;
  image.surface = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(image.surface), CAIRO_STATUS_SUCCESS);
  // One epoch still shows its markers; train_kl's 0 is left off the log axis
  // (only its legend swatch, at the plot's right, has colour 2).
  EXPECT_GT(image.CountColor(LossPlotColor(0), 44, 344), 10);
}

LossPlotOptions OnePanel(const std::string& column) {
  LossPlotOptions options;
  options.title = "t";
  options.panels = {{"p", {column}, "y", false}};
  return options;
}

TEST(LossPlotTest, ErrorsNameTheFileTheLineAndTheColumn) {
  const std::string png = TempPath("error.png");
  const absl::Status missing = WriteLossPlot(TempPath("absent.csv"), png, GoalNetLossPlot());
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.message()), HasSubstr("absent.csv"));

  // A MotionNet CSV lacks GoalNet's test_position_cm.
  const std::string motion = WriteFile(
      "motion_only.csv",
      "epoch,train_recon,train_kl,test_recon,test_joint_cm,sampling_probability,learning_rate,"
      "seconds\n1,1,1,1,1,0,1,1\n");
  const absl::Status column = WriteLossPlot(motion, png, GoalNetLossPlot());
  EXPECT_EQ(column.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(column.message()), HasSubstr("no column \"test_position_cm\""));
  EXPECT_THAT(std::string(column.message()), HasSubstr("motion_only.csv"));

  const std::string bad_number =
      WriteFile("bad_number.csv", "epoch,train_recon\n1,0.5\n2,zero\n3,0.2\n");
  const absl::Status number = WriteLossPlot(bad_number, png, OnePanel("train_recon"));
  EXPECT_EQ(number.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(number.message()),
              HasSubstr("bad_number.csv:3: column \"train_recon\": \"zero\" is not a number"));

  const std::string short_row = WriteFile("short_row.csv", "epoch,a,b\n1,2,3\n2,3\n");
  const absl::Status fields = WriteLossPlot(short_row, png, OnePanel("a"));
  EXPECT_THAT(std::string(fields.message()), HasSubstr("short_row.csv:3: 2 fields"));

  const absl::Status empty = WriteLossPlot(WriteFile("empty.csv", ""), png, GoalNetLossPlot());
  EXPECT_THAT(std::string(empty.message()), HasSubstr("no header line"));

  const absl::Status duplicate =
      WriteLossPlot(WriteFile("duplicate.csv", "epoch,a,a\n"), png, OnePanel("a"));
  EXPECT_THAT(std::string(duplicate.message()), HasSubstr("duplicate.csv:1"));
  EXPECT_FALSE(std::filesystem::exists(png));
}

TEST(LossPlotTest, OptionsAreValidated) {
  const std::string csv = WriteFile("valid.csv", GoalCsv(3));
  LossPlotOptions options = GoalNetLossPlot();
  options.width = 100;
  EXPECT_THAT(std::string(WriteLossPlot(csv, TempPath("o.png"), options).message()),
              HasSubstr("LossPlotOptions.width"));
  options = GoalNetLossPlot();
  options.panels.clear();
  EXPECT_THAT(std::string(WriteLossPlot(csv, TempPath("o.png"), options).message()),
              HasSubstr("LossPlotOptions.panels"));
  options = GoalNetLossPlot();
  options.panels[1].columns.clear();
  EXPECT_THAT(std::string(WriteLossPlot(csv, TempPath("o.png"), options).message()),
              HasSubstr("LossPlotOptions.panels[1].columns"));
}

TEST(LossPlotTest, NonFiniteAndNonPositiveValuesAreLeftOut) {
  // A diverged epoch (nan) and a zero on the log axis break the line but do
  // not fail the plot.
  const std::string csv = WriteFile("gaps.csv", "epoch,loss\n1,0.5\n2,nan\n3,0\n4,0.1\n");
  LossPlotOptions options;
  options.title = "gaps";
  options.panels = {{"Loss", {"loss"}, "loss", true}};
  const std::string png = TempPath("gaps.png");
  ASSERT_TRUE(WriteLossPlot(csv, png, options).ok());
  Image image;
  image.surface = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(image.surface), CAIRO_STATUS_SUCCESS);
  EXPECT_GT(image.CountColor(LossPlotColor(0), 0, image.height()), 10);
}

}  // namespace
}  // namespace samp::training
