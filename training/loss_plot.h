// The trainers' loss curves as a PNG (docs/training.md, "losses.png"),
// drawn with cairo from the losses.csv they write after every epoch.
//
//   ReadLossTable(csv)  ->  LossTable  ->  WriteLossPlot(table, png, options)
//
// The CSV: a header line of column names, then one row of numbers per epoch;
// the first column is the x axis (the epoch). The image: a title, then one
// panel per LossPlotPanel, stacked, each with its columns as lines with
// markers, x and y axes with ticks and numbers, a legend and the y axis's
// label; a log y axis is labelled "(log)" and leaves out values <= 0 (a
// line breaks there). Text uses "DejaVu Sans" (Debian fonts-dejavu-core);
// without a usable font the lines and axes are still drawn.
//
// Errors: NotFound for a missing CSV; InvalidArgument naming the file (and
// the line) for a malformed CSV, naming the column for a column the CSV
// lacks and naming the field for bad options; Internal for cairo or for
// writing the PNG (written as "<png>.partial", then renamed). Thread
// safety: reentrant.
#ifndef SAMP_TRAINING_LOSS_PLOT_H_
#define SAMP_TRAINING_LOSS_PLOT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace samp::training {

struct LossTable {
  std::vector<std::string> columns;       // the header's names, in order
  std::vector<std::vector<double>> rows;  // columns.size() values each
};

// Limits that bound a wrong file, not a real run (100000 epochs at most).
struct LossTableLimits {
  static constexpr int64_t kMaxBytes = 64 << 20;
  static constexpr int kMaxColumns = 64;
};

absl::StatusOr<LossTable> ParseLossTable(const std::string& text, const std::string& what);
absl::StatusOr<LossTable> ReadLossTable(const std::string& csv_path);

struct LossPlotPanel {
  std::string title;                 // above the panel
  std::vector<std::string> columns;  // CSV columns drawn in it [Limit: 1..8]
  std::string y_label;               // beside the y axis
  bool log_y = false;
  // A linear axis spans at least [y_min, y_max] (e.g. a probability's [0, 1]).
  bool fixed_range = false;
  double y_min = 0, y_max = 1;
};

struct LossPlotOptions {
  std::string title;                  // above all panels
  std::vector<LossPlotPanel> panels;  // top to bottom [Limit: 1..8]
  int width = 960;                    // pixels [Limit: 320..4096]
  int panel_height = 300;             // pixels [Limit: 160..2048]

  // Errors: InvalidArgument naming the field, e.g. "LossPlotOptions.width".
  absl::Status Validate() const;
  // title + panels * panel_height, plus a margin.
  int Height() const;
};

// What the trainers draw: losses (train_recon, test_recon, train_kl) on a
// log axis, then the held-out errors.
LossPlotOptions GoalNetLossPlot();    // + test_position_cm, + test_angle_deg
LossPlotOptions MotionNetLossPlot();  // + test_joint_cm, + sampling_probability

// A line's colour: the n-th column of a panel gets LossPlotColor(n)
// (n modulo the palette's size), at full opacity in the markers' centres.
struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};
Rgb LossPlotColor(int n);

// Draws `table`'s panels (the first column on x) into `png_path`.
absl::Status WriteLossPlot(const LossTable& table, const std::string& png_path,
                           const LossPlotOptions& options);
// ReadLossTable, then the above; errors are prefixed with the CSV's path.
absl::Status WriteLossPlot(const std::string& csv_path, const std::string& png_path,
                           const LossPlotOptions& options);

}  // namespace samp::training

#endif  // SAMP_TRAINING_LOSS_PLOT_H_
