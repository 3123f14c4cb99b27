#include "client/cli/top_view.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "absl/strings/str_cat.h"
#include "core/geometry/geometry.h"
#include "core/png/png_canvas.h"

namespace samp::cli {
namespace {

constexpr int kMinSize = 64;
constexpr int kMaxSize = 8192;
constexpr double kMarginPx = 24;
constexpr double kLegendPx = 56;      // band at the top: title and legend
constexpr double kGoalArrowM = 0.35;  // [Units: m] facing arrow length

struct Rgb {
  double r, g, b;
};

Rgb PhaseColour(client::Phase phase) {
  switch (phase) {
    case client::Phase::kIdle:
      return {0.45, 0.45, 0.45};
    case client::Phase::kLocomoting:
      return {0.0, 0.6, 0.6};
    case client::Phase::kNavigating:
      return {0.1, 0.35, 0.9};
    case client::Phase::kApproaching:
      return {0.0, 0.75, 0.95};
    case client::Phase::kSittingDown:
      return {0.95, 0.55, 0.0};
    case client::Phase::kSeated:
      return {0.85, 0.1, 0.1};
    case client::Phase::kLyingDown:
      return {0.6, 0.2, 0.8};
    case client::Phase::kLying:
      return {0.9, 0.1, 0.7};
    case client::Phase::kStandingUp:
      return {0.1, 0.7, 0.2};
    case client::Phase::kUnspecified:
      break;
  }
  return {0.0, 0.0, 0.0};
}

Rgb CategoryFill(client::ObjectCategory category) {
  switch (category) {
    case client::ObjectCategory::kFloor:
      return {0.96, 0.95, 0.92};
    case client::ObjectCategory::kWall:
      return {0.3, 0.3, 0.3};
    case client::ObjectCategory::kChair:
    case client::ObjectCategory::kArmchair:
    case client::ObjectCategory::kStool:
    case client::ObjectCategory::kBench:
    case client::ObjectCategory::kSofa:
    case client::ObjectCategory::kLShapedSofa:
      return {0.86, 0.74, 0.56};
    case client::ObjectCategory::kBed:
      return {0.68, 0.8, 0.92};
    case client::ObjectCategory::kTable:
      return {0.72, 0.6, 0.5};
    case client::ObjectCategory::kObstacle:
      break;
  }
  return {0.7, 0.7, 0.7};
}

void SetColour(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

// The outline of points on the floor: their convex hull in (x, z).
std::vector<client::Vec3> FloorHull(const std::vector<client::Vec3>& points) {
  std::vector<Eigen::Vector2d> flat;
  flat.reserve(points.size());
  for (const client::Vec3& p : points) flat.emplace_back(p.x, p.z);
  std::vector<client::Vec3> hull;
  for (const Eigen::Vector2d& p : geometry::ConvexHull(std::move(flat))) {
    hull.push_back({static_cast<float>(p.x()), 0.0f, static_cast<float>(p.y())});
  }
  return hull;
}

client::Vec3 Rotate(const client::Quaternion& q_in, const client::Vec3& v) {
  const double n = std::sqrt(q_in.x * q_in.x + q_in.y * q_in.y + q_in.z * q_in.z + q_in.w * q_in.w);
  const double qx = n > 0 ? q_in.x / n : 0, qy = n > 0 ? q_in.y / n : 0,
               qz = n > 0 ? q_in.z / n : 0, qw = n > 0 ? q_in.w / n : 1;
  // v + 2w (q x v) + 2 q x (q x v)
  const double tx = 2 * (qy * v.z - qz * v.y);
  const double ty = 2 * (qz * v.x - qx * v.z);
  const double tz = 2 * (qx * v.y - qy * v.x);
  return {static_cast<float>(v.x + qw * tx + (qy * tz - qz * ty)),
          static_cast<float>(v.y + qw * ty + (qz * tx - qx * tz)),
          static_cast<float>(v.z + qw * tz + (qx * ty - qy * tx))};
}

// World <-> image mapping, fitted to a box of the x-z plane.
class Mapping {
 public:
  Mapping(double min_x, double min_z, double max_x, double max_z, int width, int height) {
    const double w = std::max(max_x - min_x, 1e-3);
    const double d = std::max(max_z - min_z, 1e-3);
    const double avail_w = width - 2 * kMarginPx;
    const double avail_h = height - 2 * kMarginPx - kLegendPx;
    scale_ = std::max(1e-6, std::min(avail_w / w, avail_h / d));
    x0_ = kMarginPx + 0.5 * (avail_w - scale_ * w) - scale_ * min_x;
    y0_ = kMarginPx + kLegendPx + 0.5 * (avail_h - scale_ * d) - scale_ * min_z;
  }
  double X(double x) const { return x0_ + scale_ * x; }
  double Y(double z) const { return y0_ + scale_ * z; }
  double Scale() const { return scale_; }

 private:
  double scale_ = 1, x0_ = 0, y0_ = 0;
};

void DrawArrow(cairo_t* cr, double x0, double y0, double x1, double y1, double head) {
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
  const double angle = std::atan2(y1 - y0, x1 - x0);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - head * std::cos(angle - 0.45), y1 - head * std::sin(angle - 0.45));
  cairo_line_to(cr, x1 - head * std::cos(angle + 0.45), y1 - head * std::sin(angle + 0.45));
  cairo_close_path(cr);
  cairo_fill(cr);
}

void DrawLegend(cairo_t* cr, const std::string& title, int width) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 15);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, kMarginPx, kMarginPx + 4);
  cairo_show_text(cr, title.c_str());
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  constexpr client::Phase kPhases[] = {
      client::Phase::kIdle,        client::Phase::kLocomoting,  client::Phase::kNavigating,
      client::Phase::kApproaching, client::Phase::kSittingDown, client::Phase::kSeated,
      client::Phase::kLyingDown,   client::Phase::kLying,       client::Phase::kStandingUp};
  double x = kMarginPx;
  double y = kMarginPx + 26;
  for (client::Phase phase : kPhases) {
    const char* name = client::PhaseName(phase);
    cairo_text_extents_t extents;
    cairo_text_extents(cr, name, &extents);
    if (x > kMarginPx && x + 16 + extents.x_advance > width - kMarginPx) {
      x = kMarginPx;
      y += 16;
    }
    SetColour(cr, PhaseColour(phase));
    cairo_rectangle(cr, x, y - 9, 12, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x + 16, y);
    cairo_show_text(cr, name);
    x += 16 + extents.x_advance + 14;
  }
  cairo_move_to(cr, kMarginPx, y + 16);
  cairo_show_text(cr,
                  "dashed: planned paths; dots: a phase begins; circle/arrow: goal and facing "
                  "(bold: used); disc: start, square: end; +x right, +z down");
}

}  // namespace

std::vector<Footprint> FootprintsOf(const client::SceneSpec& scene) {
  std::vector<Footprint> footprints;
  for (const client::ObjectSpec& object : scene.objects) {
    const auto* triangles = std::get_if<client::TriangleArrays>(&object.mesh);
    if (triangles == nullptr) continue;
    std::vector<client::Vec3> points;
    points.reserve(triangles->positions.size() / 3);
    for (size_t i = 0; i + 2 < triangles->positions.size(); i += 3) {
      client::Vec3 v{triangles->positions[i] * object.unit_scale,
                     triangles->positions[i + 1] * object.unit_scale,
                     triangles->positions[i + 2] * object.unit_scale};
      if (object.up_axis == client::UpAxis::kZ) v = {v.x, v.z, -v.y};
      v = {v.x * object.scale.x, v.y * object.scale.y, v.z * object.scale.z};
      v = Rotate(object.rotation, v);
      points.push_back(
          {v.x + object.translation.x, v.y + object.translation.y, v.z + object.translation.z});
    }
    Footprint& footprint = footprints.emplace_back();
    footprint.id = object.id;
    footprint.category = object.category;
    footprint.outline = FloorHull(points);
  }
  // Floors underneath everything else.
  std::stable_partition(footprints.begin(), footprints.end(), [](const Footprint& f) {
    return f.category == client::ObjectCategory::kFloor;
  });
  return footprints;
}

void AddRecording(const Recording& recording, TopView* view) {
  for (const client::Frame& frame : recording.frames) {
    view->trajectory.push_back({frame.root_translation.x, frame.root_translation.z, frame.phase});
  }
  for (const CommandRun& run : recording.runs) {
    if (!run.plan) continue;
    if (!run.plan->waypoints.empty()) view->paths.push_back(run.plan->waypoints);
    if (run.plan->goal) view->goals.push_back({*run.plan->goal, true});
  }
}

absl::Status WriteTopViewPng(const TopView& view, const TopViewOptions& options,
                             const std::string& path) {
  for (auto [name, value] : {std::pair{"width", options.width}, {"height", options.height}}) {
    if (value < kMinSize || value > kMaxSize) {
      return absl::InvalidArgumentError(absl::StrCat("options.", name, ": must be in [", kMinSize,
                                                     ", ", kMaxSize, "], got ", value));
    }
  }
  double min_x = std::numeric_limits<double>::infinity(), min_z = min_x;
  double max_x = -min_x, max_z = -min_x;
  const auto extend = [&](double x, double z) {
    if (!std::isfinite(x) || !std::isfinite(z)) return;
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_z = std::min(min_z, z);
    max_z = std::max(max_z, z);
  };
  for (const Footprint& f : view.objects) {
    for (const client::Vec3& p : f.outline) extend(p.x, p.z);
  }
  for (const auto& p : view.paths) {
    for (const client::Vec3& w : p) extend(w.x, w.z);
  }
  for (const TopViewGoal& g : view.goals) extend(g.goal.position.x, g.goal.position.z);
  for (const TrajectoryPoint& t : view.trajectory) extend(t.x, t.z);
  if (!(min_x <= max_x)) min_x = min_z = -1, max_x = max_z = 1;
  const Mapping map(min_x, min_z, max_x, max_z, options.width, options.height);

  absl::StatusOr<png::PngCanvas> canvas =
      png::PngCanvas::Create(options.width, options.height, /*with_alpha=*/true);
  if (!canvas.ok()) return canvas.status();
  cairo_t* cr = canvas->cr();

  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const Footprint& f : view.objects) {
    if (f.outline.size() < 3) continue;
    cairo_move_to(cr, map.X(f.outline[0].x), map.Y(f.outline[0].z));
    for (size_t i = 1; i < f.outline.size(); ++i) {
      cairo_line_to(cr, map.X(f.outline[i].x), map.Y(f.outline[i].z));
    }
    cairo_close_path(cr);
    SetColour(cr, CategoryFill(f.category));
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  for (const Footprint& f : view.objects) {
    if (f.outline.size() < 3 || f.category == client::ObjectCategory::kFloor ||
        f.category == client::ObjectCategory::kWall) {
      continue;
    }
    double cx = 0, cz = 0;
    for (const client::Vec3& p : f.outline) cx += p.x, cz += p.z;
    cx /= f.outline.size();
    cz /= f.outline.size();
    cairo_text_extents_t extents;
    cairo_text_extents(cr, f.id.c_str(), &extents);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_move_to(cr, map.X(cx) - 0.5 * extents.width, map.Y(cz) + 0.5 * extents.height);
    cairo_show_text(cr, f.id.c_str());
  }

  const double dashes[] = {6.0, 4.0};
  cairo_set_dash(cr, dashes, 2, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.8);
  for (const auto& p : view.paths) {
    if (p.size() < 2) continue;
    cairo_move_to(cr, map.X(p[0].x), map.Y(p[0].z));
    for (size_t i = 1; i < p.size(); ++i) cairo_line_to(cr, map.X(p[i].x), map.Y(p[i].z));
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  cairo_set_line_width(cr, 3.0);
  for (size_t i = 1; i < view.trajectory.size(); ++i) {
    const TrajectoryPoint& a = view.trajectory[i - 1];
    const TrajectoryPoint& b = view.trajectory[i];
    SetColour(cr, PhaseColour(b.phase));
    cairo_move_to(cr, map.X(a.x), map.Y(a.z));
    cairo_line_to(cr, map.X(b.x), map.Y(b.z));
    cairo_stroke(cr);
  }
  // A phase can last a frame or two (seated is reached, then the next
  // command starts): a dot where each phase begins keeps it visible.
  for (size_t i = 1; i < view.trajectory.size(); ++i) {
    const TrajectoryPoint& p = view.trajectory[i];
    if (p.phase == view.trajectory[i - 1].phase) continue;
    cairo_arc(cr, map.X(p.x), map.Y(p.z), 4, 0, 2 * M_PI);
    SetColour(cr, PhaseColour(p.phase));
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  if (!view.trajectory.empty()) {
    const TrajectoryPoint& start = view.trajectory.front();
    const TrajectoryPoint& end = view.trajectory.back();
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_arc(cr, map.X(start.x), map.Y(start.z), 5, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_rectangle(cr, map.X(end.x) - 5, map.Y(end.z) - 5, 10, 10);
    cairo_fill(cr);
  }

  const double arrow_px = kGoalArrowM * map.Scale();
  for (const TopViewGoal& g : view.goals) {
    const double x = map.X(g.goal.position.x), y = map.Y(g.goal.position.z);
    const double fx = g.goal.forward.x, fz = g.goal.forward.z;
    const double n = std::hypot(fx, fz);
    cairo_set_line_width(cr, g.chosen ? 2.5 : 1.2);
    if (g.chosen) {
      cairo_set_source_rgb(cr, 0.8, 0.0, 0.0);
    } else {
      cairo_set_source_rgba(cr, 0.2, 0.2, 0.6, 0.85);
    }
    cairo_arc(cr, x, y, g.chosen ? 5 : 3.5, 0, 2 * M_PI);
    cairo_stroke(cr);
    if (n > 1e-6) {
      DrawArrow(cr, x, y, x + arrow_px * fx / n, y + arrow_px * fz / n, g.chosen ? 9 : 6);
    }
  }

  DrawLegend(cr, view.title, options.width);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    return absl::InternalError(
        absl::StrCat("drawing the top view: ", cairo_status_to_string(cairo_status(cr))));
  }
  return canvas->WritePng(path);
}

}  // namespace samp::cli
