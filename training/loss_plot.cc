#include "training/loss_plot.h"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "core/png/png_canvas.h"

namespace samp::training {
namespace {

constexpr int kMaxPanels = 8;
constexpr int kMaxColumnsPerPanel = 8;

// Layout in pixels. The legend sits right of the plot area rather than on
// it, so that it never hides a curve.
constexpr double kTitleHeight = 44;
constexpr double kBottomMargin = 8;
constexpr double kPanelTitleHeight = 30;
constexpr double kLeftMargin = 86;
constexpr double kLegendWidth = 196;
constexpr double kXAxisHeight = 50;
constexpr double kLegendEntryHeight = 36;
constexpr double kFontSize = 13;
constexpr double kTitleFontSize = 18;
constexpr double kLineWidth = 2.5;  // wide enough that some pixels are fully the curve's colour
constexpr double kMarkerRadius = 3.5;
constexpr size_t kMaxMarkedPoints = 60;  // beyond, markers would merge into a thick line
constexpr char kFont[] = "DejaVu Sans";

constexpr std::array<Rgb, 8> kPalette = {{{31, 119, 180},
                                          {255, 127, 14},
                                          {44, 160, 44},
                                          {214, 39, 40},
                                          {148, 103, 189},
                                          {140, 86, 75},
                                          {227, 119, 194},
                                          {127, 127, 127}}};

void SetColor(cairo_t* cr, Rgb c) {
  cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

// An axis maps data values to pixels; a log axis works in log10 of them.
struct Axis {
  double lo = 0, hi = 1;  // in axis units (log10 for a log axis)
  bool log = false;
  std::vector<double> ticks;  // data values
  double tick_step = 0;       // between linear ticks (a log axis may have them); 0: decades
  bool Usable(double v) const { return std::isfinite(v) && (!log || v > 0); }
  double Unit(double v) const { return log ? std::log10(v) : v; }
};

// 1, 2 or 5 times a power of ten, near `raw`.
double NiceStep(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / power;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * power;
}

void LinearTicks(Axis* axis, double lo, double hi, double min_step) {
  axis->tick_step = std::max(NiceStep((hi - lo) / 6), min_step);
  axis->ticks.clear();
  for (double t = std::ceil(lo / axis->tick_step - 1e-9) * axis->tick_step;
       t <= hi + 1e-9 * axis->tick_step; t += axis->tick_step) {
    axis->ticks.push_back(std::abs(t) < 1e-12 * axis->tick_step ? 0 : t);
  }
}

Axis MakeLinearAxis(double lo, double hi, double min_step, double pad_share) {
  Axis axis;
  if (!(hi > lo)) {
    const double spread = std::abs(lo) > 0 ? 0.1 * std::abs(lo) : 1;
    lo -= spread;
    hi += spread;
  }
  const double pad = pad_share * (hi - lo);
  axis.lo = lo - pad;
  axis.hi = hi + pad;
  LinearTicks(&axis, axis.lo, axis.hi, min_step);
  return axis;
}

Axis MakeLogAxis(double lo, double hi) {
  Axis axis;
  axis.log = true;
  double a = std::log10(lo), b = std::log10(hi);
  if (!(b - a > 1e-9)) {
    a -= 0.5;
    b += 0.5;
  }
  const double pad = 0.05 * (b - a);
  axis.lo = a - pad;
  axis.hi = b + pad;
  const double span = axis.hi - axis.lo;
  // Decades only over a wide range (every other one beyond 8), 1-3 or 1-2-5
  // over a few (1-2-5 over four decades crowds a panel); under one decade
  // such ticks are too few, and linear ones in value space read better.
  std::vector<double> multipliers = {1};
  if (span <= 2) {
    multipliers = {1, 2, 5};
  } else if (span <= 5) {
    multipliers = {1, 3};
  }
  const int decade_step = span > 8 ? 2 : 1;
  for (int k = static_cast<int>(std::floor(axis.lo)); k <= static_cast<int>(std::ceil(axis.hi));
       ++k) {
    if (k % decade_step != 0) continue;
    for (double m : multipliers) {
      const double v = m * std::pow(10.0, k);
      const double u = std::log10(v);
      if (u >= axis.lo - 1e-9 && u <= axis.hi + 1e-9) axis.ticks.push_back(v);
    }
  }
  if (axis.ticks.size() < 3) {
    Axis linear;
    LinearTicks(&linear, std::pow(10.0, axis.lo), std::pow(10.0, axis.hi), 0);
    axis.tick_step = linear.tick_step;
    axis.ticks.clear();
    for (double t : linear.ticks) {
      if (t > 0) axis.ticks.push_back(t);
    }
  }
  return axis;
}

std::string TickLabel(const Axis& axis, double v) {
  if (axis.tick_step == 0) return absl::StrFormat("%.3g", v);
  const double magnitude = std::max(std::abs(v), axis.tick_step);
  if (magnitude >= 1e5 || axis.tick_step < 1e-3) return absl::StrFormat("%.3g", v);
  const int decimals =
      std::max(0, static_cast<int>(-std::floor(std::log10(axis.tick_step) + 1e-9)));
  return absl::StrFormat("%.*f", decimals, v);
}

std::string ValueLabel(double v) {
  if (!std::isfinite(v)) return absl::StrCat(v);
  return absl::StrFormat("%.4g", v);
}

struct Box {
  double left, top, right, bottom;
};

double ToPixelX(const Axis& axis, const Box& box, double v) {
  return box.left + (axis.Unit(v) - axis.lo) / (axis.hi - axis.lo) * (box.right - box.left);
}
double ToPixelY(const Axis& axis, const Box& box, double v) {
  return box.bottom - (axis.Unit(v) - axis.lo) / (axis.hi - axis.lo) * (box.bottom - box.top);
}

enum class Align { kLeft, kCenter, kRight };

// Text at (x, y): y is the vertical centre of the text.
void DrawText(cairo_t* cr, const std::string& text, double x, double y, Align align, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  double left = x - extents.x_bearing;
  if (align == Align::kCenter) left = x - extents.width / 2 - extents.x_bearing;
  if (align == Align::kRight) left = x - extents.width - extents.x_bearing;
  cairo_move_to(cr, left, y - extents.height / 2 - extents.y_bearing);
  cairo_show_text(cr, text.c_str());
}

// The widest font size up to `size` at which `text` fits `width` pixels.
double FittingSize(cairo_t* cr, const std::string& text, double width, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  if (extents.x_advance <= width || extents.x_advance <= 0) return size;
  return std::max(7.0, size * width / extents.x_advance);
}

struct PanelData {
  const LossPlotPanel* panel;
  std::vector<int> columns;  // indices into the table
  Box box;
  Axis x, y;
};

// Lines, markers, axes and grid: everything but text, so that a font
// failure (which puts cairo into an error state) cannot cost the curves.
void DrawGraphics(cairo_t* cr, const LossTable& table, const PanelData& p) {
  const Box& b = p.box;
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
  for (double t : p.y.ticks) {
    const double y = std::round(ToPixelY(p.y, b, t)) + 0.5;
    cairo_move_to(cr, b.left, y);
    cairo_line_to(cr, b.right, y);
  }
  for (double t : p.x.ticks) {
    const double x = std::round(ToPixelX(p.x, b, t)) + 0.5;
    cairo_move_to(cr, x, b.top);
    cairo_line_to(cr, x, b.bottom);
  }
  cairo_stroke(cr);

  cairo_save(cr);
  cairo_rectangle(cr, b.left, b.top, b.right - b.left, b.bottom - b.top);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (size_t n = 0; n < p.columns.size(); ++n) {
    const int c = p.columns[n];
    SetColor(cr, LossPlotColor(static_cast<int>(n)));
    cairo_set_line_width(cr, kLineWidth);
    bool drawing = false;
    for (const std::vector<double>& row : table.rows) {
      if (!p.y.Usable(row[c])) {
        drawing = false;
        continue;
      }
      const double x = ToPixelX(p.x, b, row[0]), y = ToPixelY(p.y, b, row[c]);
      drawing ? cairo_line_to(cr, x, y) : cairo_move_to(cr, x, y);
      drawing = true;
    }
    cairo_stroke(cr);
    if (table.rows.size() <= kMaxMarkedPoints) {
      for (const std::vector<double>& row : table.rows) {
        if (!p.y.Usable(row[c])) continue;
        cairo_new_sub_path(cr);
        cairo_arc(cr, ToPixelX(p.x, b, row[0]), ToPixelY(p.y, b, row[c]), kMarkerRadius, 0,
                  2 * M_PI);
      }
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);

  // Frame and tick marks.
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, std::round(b.left) + 0.5, std::round(b.top) + 0.5,
                  std::round(b.right - b.left) - 1, std::round(b.bottom - b.top) - 1);
  for (double t : p.y.ticks) {
    const double y = std::round(ToPixelY(p.y, b, t)) + 0.5;
    cairo_move_to(cr, b.left - 5, y);
    cairo_line_to(cr, b.left, y);
  }
  for (double t : p.x.ticks) {
    const double x = std::round(ToPixelX(p.x, b, t)) + 0.5;
    cairo_move_to(cr, x, b.bottom);
    cairo_line_to(cr, x, b.bottom + 5);
  }
  cairo_stroke(cr);

  // Legend swatches.
  for (size_t n = 0; n < p.columns.size(); ++n) {
    const double y = b.top + 12 + n * kLegendEntryHeight;
    const double x = b.right + 16;
    SetColor(cr, LossPlotColor(static_cast<int>(n)));
    cairo_set_line_width(cr, kLineWidth);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + 24, y);
    cairo_stroke(cr);
    cairo_arc(cr, x + 12, y, kMarkerRadius, 0, 2 * M_PI);
    cairo_fill(cr);
  }
}

void DrawPanelText(cairo_t* cr, const LossTable& table, const PanelData& p) {
  const Box& b = p.box;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  DrawText(cr, p.panel->title, b.left, b.top - kPanelTitleHeight / 2, Align::kLeft, kFontSize + 1);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (double t : p.y.ticks) {
    DrawText(cr, TickLabel(p.y, t), b.left - 9, ToPixelY(p.y, b, t), Align::kRight, kFontSize - 1);
  }
  for (double t : p.x.ticks) {
    DrawText(cr, TickLabel(p.x, t), ToPixelX(p.x, b, t), b.bottom + 16, Align::kCenter,
             kFontSize - 1);
  }
  DrawText(cr, table.columns[0], (b.left + b.right) / 2, b.bottom + 36, Align::kCenter, kFontSize);
  const std::string y_label = p.panel->y_label + (p.y.log ? " (log)" : "");
  cairo_save(cr);
  cairo_translate(cr, 16, (b.top + b.bottom) / 2);
  cairo_rotate(cr, -M_PI / 2);
  DrawText(cr, y_label, 0, 0, Align::kCenter,
           FittingSize(cr, y_label, b.bottom - b.top, kFontSize));
  cairo_restore(cr);

  const double text_x = b.right + 48;
  const double text_width = kLegendWidth - 52;
  for (size_t n = 0; n < p.columns.size(); ++n) {
    const int c = p.columns[n];
    const double y = b.top + 12 + n * kLegendEntryHeight;
    const std::string& name = table.columns[c];
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    DrawText(cr, name, text_x, y, Align::kLeft, FittingSize(cr, name, text_width, kFontSize));
    if (!table.rows.empty()) {
      cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
      DrawText(cr, "last " + ValueLabel(table.rows.back()[c]), text_x, y + 15, Align::kLeft,
               kFontSize - 2);
    }
  }
}

int ColumnIndex(const LossTable& table, const std::string& name) {
  for (size_t i = 0; i < table.columns.size(); ++i) {
    if (table.columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

absl::StatusOr<LossTable> ParseLossTable(const std::string& text, const std::string& what) {
  if (static_cast<int64_t>(text.size()) > LossTableLimits::kMaxBytes) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: %d bytes, more than the limit of %d", what, text.size(), LossTableLimits::kMaxBytes));
  }
  LossTable table;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    absl::ConsumeSuffix(&line, "\r");
    if (absl::StripAsciiWhitespace(line).empty()) continue;
    std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
    for (absl::string_view& field : fields) field = absl::StripAsciiWhitespace(field);
    if (table.columns.empty()) {
      if (fields.size() < 2 || static_cast<int>(fields.size()) > LossTableLimits::kMaxColumns) {
        return absl::InvalidArgumentError(
            absl::StrFormat("%s:%d: the header has %d columns, must have 2..%d", what, line_number,
                            fields.size(), LossTableLimits::kMaxColumns));
      }
      std::set<absl::string_view> seen;
      for (absl::string_view field : fields) {
        if (field.empty() || !seen.insert(field).second) {
          return absl::InvalidArgumentError(absl::StrFormat(
              "%s:%d: the header's column names must be distinct and not empty, got \"%s\"", what,
              line_number, line));
        }
        table.columns.emplace_back(field);
      }
      continue;
    }
    if (fields.size() != table.columns.size()) {
      return absl::InvalidArgumentError(absl::StrFormat("%s:%d: %d fields, the header has %d", what,
                                                        line_number, fields.size(),
                                                        table.columns.size()));
    }
    std::vector<double> row(fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      if (!absl::SimpleAtod(fields[i], &row[i])) {
        return absl::InvalidArgumentError(
            absl::StrFormat("%s:%d: column \"%s\": \"%s\" is not a number", what, line_number,
                            table.columns[i], fields[i]));
      }
    }
    if (!std::isfinite(row[0])) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s:%d: column \"%s\" (the x axis) must be finite", what, line_number, table.columns[0]));
    }
    table.rows.push_back(std::move(row));
  }
  if (table.columns.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": no header line"));
  }
  return table;
}

absl::StatusOr<LossTable> ReadLossTable(const std::string& csv_path) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(csv_path, error);
  if (error) {
    if (error == std::errc::no_such_file_or_directory) {
      return absl::NotFoundError(absl::StrCat(csv_path, ": no such file"));
    }
    return absl::InvalidArgumentError(absl::StrCat(csv_path, ": ", error.message()));
  }
  if (size > static_cast<uintmax_t>(LossTableLimits::kMaxBytes)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d bytes, more than the limit of %d",
                                                      csv_path, size, LossTableLimits::kMaxBytes));
  }
  std::ifstream in(csv_path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(csv_path, ": cannot open for reading"));
  std::ostringstream text;
  text << in.rdbuf();
  return ParseLossTable(text.str(), csv_path);
}

absl::Status LossPlotOptions::Validate() const {
  if (width < 320 || width > 4096) {
    return absl::InvalidArgumentError(
        absl::StrFormat("LossPlotOptions.width: must be in [320, 4096], got %d", width));
  }
  if (panel_height < 160 || panel_height > 2048) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "LossPlotOptions.panel_height: must be in [160, 2048], got %d", panel_height));
  }
  if (panels.empty() || static_cast<int>(panels.size()) > kMaxPanels) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "LossPlotOptions.panels: must have 1..%d panels, got %d", kMaxPanels, panels.size()));
  }
  for (size_t i = 0; i < panels.size(); ++i) {
    const size_t n = panels[i].columns.size();
    if (n == 0 || static_cast<int>(n) > kMaxColumnsPerPanel) {
      return absl::InvalidArgumentError(
          absl::StrFormat("LossPlotOptions.panels[%d].columns: must have 1..%d columns, got %d", i,
                          kMaxColumnsPerPanel, n));
    }
  }
  return absl::OkStatus();
}

int LossPlotOptions::Height() const {
  return static_cast<int>(kTitleHeight + kBottomMargin) +
         static_cast<int>(panels.size()) * panel_height;
}

LossPlotOptions GoalNetLossPlot() {
  LossPlotOptions options;
  options.title = "GoalNet training";
  options.panels = {
      {"Losses", {"train_recon", "test_recon", "train_kl"}, "normalised", true},
      {"Test split: goal position error (z = mu)", {"test_position_cm"}, "cm", false},
      {"Test split: goal forward angle error (z = mu)", {"test_angle_deg"}, "degrees", false},
  };
  return options;
}

LossPlotOptions MotionNetLossPlot() {
  LossPlotOptions options;
  options.title = "MotionNet training";
  options.panels = {
      {"Losses", {"train_recon", "test_recon", "train_kl"}, "per frame", true},
      {"Test split: joint position error (teacher-forced)", {"test_joint_cm"}, "cm", false},
      {"Scheduled sampling", {"sampling_probability"}, "probability", false, true, 0, 1},
  };
  return options;
}

Rgb LossPlotColor(int n) {
  const int size = static_cast<int>(kPalette.size());
  return kPalette[((n % size) + size) % size];
}

absl::Status WriteLossPlot(const LossTable& table, const std::string& png_path,
                           const LossPlotOptions& options) {
  if (absl::Status status = options.Validate(); !status.ok()) return status;
  if (table.columns.empty()) return absl::InvalidArgumentError("the table has no columns");
  for (const std::vector<double>& row : table.rows) {
    if (row.size() != table.columns.size()) {
      return absl::InvalidArgumentError(absl::StrFormat("a row has %d values, the table %d columns",
                                                        row.size(), table.columns.size()));
    }
  }
  // The x axis: the epochs, integer ticks.
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (const std::vector<double>& row : table.rows) {
    x_lo = std::min(x_lo, row[0]);
    x_hi = std::max(x_hi, row[0]);
  }
  if (table.rows.empty()) x_lo = x_hi = 1;
  const Axis x_axis = MakeLinearAxis(x_lo, x_hi, 1, 0.02);

  std::vector<PanelData> panels;
  for (size_t i = 0; i < options.panels.size(); ++i) {
    PanelData p;
    p.panel = &options.panels[i];
    for (const std::string& name : p.panel->columns) {
      const int c = ColumnIndex(table, name);
      if (c < 0) {
        return absl::InvalidArgumentError(
            absl::StrFormat("LossPlotOptions.panels[%d]: no column \"%s\" in the CSV (it has %s)",
                            i, name, absl::StrJoin(table.columns, ", ")));
      }
      p.columns.push_back(c);
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const int c : p.columns) {
      for (const std::vector<double>& row : table.rows) {
        if (!std::isfinite(row[c]) || (p.panel->log_y && row[c] <= 0)) continue;
        lo = std::min(lo, row[c]);
        hi = std::max(hi, row[c]);
      }
    }
    if (!(lo <= hi)) lo = hi = 1;  // nothing to draw: an axis around 1
    if (!p.panel->log_y && p.panel->fixed_range) {
      lo = std::min(lo, p.panel->y_min);
      hi = std::max(hi, p.panel->y_max);
    }
    p.y = p.panel->log_y ? MakeLogAxis(lo, hi) : MakeLinearAxis(lo, hi, 0, 0.06);
    p.x = x_axis;
    const double top = kTitleHeight + i * options.panel_height;
    p.box = {kLeftMargin, top + kPanelTitleHeight, options.width - kLegendWidth,
             top + options.panel_height - kXAxisHeight};
    panels.push_back(std::move(p));
  }

  absl::StatusOr<png::PngCanvas> canvas =
      png::PngCanvas::Create(options.width, options.Height(), /*with_alpha=*/true);
  if (!canvas.ok()) return canvas.status();
  cairo_t* const cr = canvas->cr();
  for (const PanelData& p : panels) DrawGraphics(cr, table, p);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    return absl::InternalError(
        absl::StrCat("cairo drawing: ", cairo_status_to_string(cairo_status(cr))));
  }
  // A text failure leaves the graphics on the surface; the plot is written
  // without (the rest of) its text.
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  DrawText(cr, options.title, options.width / 2.0, kTitleHeight / 2 + 2, Align::kCenter,
           FittingSize(cr, options.title, options.width - 20, kTitleFontSize));
  for (const PanelData& p : panels) DrawPanelText(cr, table, p);
  return canvas->WritePng(png_path);
}

absl::Status WriteLossPlot(const std::string& csv_path, const std::string& png_path,
                           const LossPlotOptions& options) {
  absl::StatusOr<LossTable> table = ReadLossTable(csv_path);
  if (!table.ok()) return table.status();
  if (absl::Status status = WriteLossPlot(*table, png_path, options); !status.ok()) {
    return absl::Status(status.code(), absl::StrCat(csv_path, ": ", status.message()));
  }
  return absl::OkStatus();
}

}  // namespace samp::training
