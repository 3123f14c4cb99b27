#include "studio/realism/plot.h"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/png/png_canvas.h"

namespace samp::studio::realism {
namespace {

constexpr int kWidth = 1500;
constexpr int kHeight = 560;
constexpr double kTitleHeight = 40;
constexpr double kLegendHeight = 34;
constexpr double kPanelGap = 24;
constexpr double kLeftAxis = 56;
constexpr double kBottomAxis = 48;
constexpr double kPanelTitle = 28;
constexpr double kFontSize = 13;
constexpr char kFont[] = "DejaVu Sans";

struct Rgb {
  double r, g, b;
};
// The first group (the real reference when given) is black, the others take
// colours that stay apart from it and from each other.
constexpr std::array<Rgb, 4> kColours = {
    {{0.1, 0.1, 0.1}, {0.85, 0.2, 0.1}, {0.1, 0.4, 0.85}, {0.1, 0.6, 0.2}}};

enum class Curve { kKnee, kHip, kPitch };
const std::array<double, kCycleSamples>& Of(const CycleCurves& c, Curve curve) {
  return curve == Curve::kKnee ? c.knee : curve == Curve::kHip ? c.hip : c.pitch;
}

void Text(cairo_t* cr, const std::string& text, double x, double y, double align, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - align * e.width - e.x_bearing, y - e.height / 2 - e.y_bearing);
  cairo_show_text(cr, text.c_str());
}

double NiceStep(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / power;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * power;
}

struct GroupCurves {
  std::vector<CycleCurves> files;  // per-file means
  CycleCurves mean;
  bool running = false;
};

GroupCurves Collect(const PlotGroup& group, bool running) {
  GroupCurves g;
  g.running = running;
  for (const FileMeasure& f : group.files) {
    CycleCurves c;
    if (MeanCurve(running ? f.run_cycles : f.walk_cycles, &c)) g.files.push_back(c);
  }
  MeanCurve(g.files, &g.mean);
  return g;
}

void Line(cairo_t* cr, const std::array<double, kCycleSamples>& y, double x0, double x1, double y0,
          double y1, double lo, double hi) {
  bool drawing = false;
  for (int i = 0; i < kCycleSamples; ++i) {
    if (!std::isfinite(y[i])) {
      drawing = false;
      continue;
    }
    const double px = x0 + (x1 - x0) * i / (kCycleSamples - 1.0);
    const double py = y1 - (y[i] - lo) / (hi - lo) * (y1 - y0);
    if (drawing) {
      cairo_line_to(cr, px, py);
    } else {
      cairo_move_to(cr, px, py);
      drawing = true;
    }
  }
  cairo_stroke(cr);
}

void Panel(cairo_t* cr, const std::vector<GroupCurves>& groups, Curve curve,
           const std::string& title, double left, double top, double right, double bottom) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const GroupCurves& g : groups) {
    for (const CycleCurves& c : g.files) {
      for (double v : Of(c, curve)) {
        if (std::isfinite(v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, title, (left + right) / 2, top + kPanelTitle / 2, 0.5, 15);
  const double x0 = left + kLeftAxis, x1 = right, y0 = top + kPanelTitle, y1 = bottom - kBottomAxis;
  if (!std::isfinite(lo)) {
    Text(cr, "no data (no ball-of-foot joint)", (x0 + x1) / 2, (y0 + y1) / 2, 0.5, kFontSize);
    return;
  }
  const double step = NiceStep(std::max(1.0, hi - lo) / 6);
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  if (hi <= lo) hi = lo + step;
  // Grid, ticks and the zero line.
  cairo_set_line_width(cr, 1);
  for (double v = lo; v <= hi + 1e-9; v += step) {
    const double py = y1 - (v - lo) / (hi - lo) * (y1 - y0);
    cairo_set_source_rgb(cr, std::abs(v) < 1e-9 ? 0.55 : 0.88, std::abs(v) < 1e-9 ? 0.55 : 0.88,
                         std::abs(v) < 1e-9 ? 0.55 : 0.88);
    cairo_move_to(cr, x0, py);
    cairo_line_to(cr, x1, py);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, absl::StrFormat("%g", v), x0 - 6, py, 1.0, kFontSize);
  }
  for (int p = 0; p <= 100; p += 20) {
    const double px = x0 + (x1 - x0) * p / 100.0;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, px, y0);
    cairo_line_to(cr, px, y1);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, absl::StrCat(p), px, y1 + 12, 0.5, kFontSize);
  }
  Text(cr, "% of the gait cycle (0: heel strike)", (x0 + x1) / 2, y1 + 32, 0.5, kFontSize);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
  cairo_stroke(cr);
  // Curves: each file thin and translucent, the group's mean thick, its toe
  // off dashed.
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const Rgb c = kColours[gi % kColours.size()];
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.3);
    cairo_set_line_width(cr, 1.2);
    for (const CycleCurves& f : groups[gi].files) Line(cr, Of(f, curve), x0, x1, y0, y1, lo, hi);
  }
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    if (groups[gi].files.empty()) continue;
    const Rgb c = kColours[gi % kColours.size()];
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, 3.5);
    Line(cr, Of(groups[gi].mean, curve), x0, x1, y0, y1, lo, hi);
    const double px = x0 + (x1 - x0) * groups[gi].mean.toe_off_percent / 100.0;
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, px, y0);
    cairo_line_to(cr, px, y1);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

}  // namespace

bool MeanCurve(const std::vector<CycleCurves>& cycles, CycleCurves* mean) {
  if (cycles.empty()) return false;
  CycleCurves m;
  const double n = static_cast<double>(cycles.size());
  for (int i = 0; i < kCycleSamples; ++i) {
    double k = 0, h = 0, p = 0;
    for (const CycleCurves& c : cycles) {
      k += c.knee[i];
      h += c.hip[i];
      p += c.pitch[i];  // NaN without a ball: stays NaN
    }
    m.knee[i] = k / n;
    m.hip[i] = h / n;
    m.pitch[i] = p / n;
  }
  double to = 0;
  for (const CycleCurves& c : cycles) to += c.toe_off_percent;
  m.toe_off_percent = to / n;
  *mean = m;
  return true;
}

absl::Status WriteGaitPlot(const std::vector<PlotGroup>& groups, const std::string& png_path) {
  size_t walk = 0, run = 0;
  if (!groups.empty()) {
    for (const FileMeasure& f : groups.back().files) {
      walk += f.walk_cycles.size();
      run += f.run_cycles.size();
    }
  }
  const bool running = run > walk;
  std::vector<GroupCurves> curves;
  bool any = false;
  for (const PlotGroup& g : groups) {
    curves.push_back(Collect(g, running));
    any = any || !curves.back().files.empty();
  }
  if (!any) return absl::InvalidArgumentError("no file has a stride to draw");
  absl::StatusOr<png::PngCanvas> canvas =
      png::PngCanvas::Create(kWidth, kHeight, /*with_alpha=*/false);
  if (!canvas.ok()) return canvas.status();
  cairo_t* cr = canvas->cr();
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr,
       "Gait over the normalised cycle: thick = mean of the group, thin = each file, dashed = toe "
       "off",
       kWidth / 2.0, kTitleHeight / 2 + 4, 0.5, 18);
  // Legend.
  double x = 30;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const Rgb c = kColours[gi % kColours.size()];
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, 3.5);
    const double y = kTitleHeight + kLegendHeight / 2;
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + 36, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    const std::string label =
        absl::StrCat(groups[gi].name, ": ", curves[gi].files.size(),
                     curves[gi].files.size() == 1 ? " file" : " files",
                     curves[gi].running ? " (running strides)" : " (walking strides)");
    cairo_set_font_size(cr, 14);
    cairo_text_extents_t e;
    cairo_text_extents(cr, label.c_str(), &e);
    Text(cr, label, x + 44, y, 0, 14);
    x += 44 + e.x_advance + 40;
  }
  const double top = kTitleHeight + kLegendHeight;
  const double panel_width = (kWidth - 36 - 2 * kPanelGap) / 3;  // room for the last "100"
  const struct {
    Curve curve;
    const char* title;
  } panels[] = {{Curve::kKnee, "knee flexion (deg)"},
                {Curve::kHip, "thigh from vertical (deg, + ahead = hip flexion)"},
                {Curve::kPitch, "foot pitch (deg, + toe up; 0 = flat, mid-stance)"}};
  for (int p = 0; p < 3; ++p) {
    const double left = 10 + p * (panel_width + kPanelGap);
    Panel(cr, curves, panels[p].curve, panels[p].title, left, top, left + panel_width, kHeight - 8);
  }
  return canvas->WritePng(png_path);
}

}  // namespace samp::studio::realism
