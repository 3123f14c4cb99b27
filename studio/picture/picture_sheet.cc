#include "studio/picture/picture_sheet.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/png/png_canvas.h"

namespace samp::studio::picture {
namespace {

using geometry::Vec3;

constexpr double kTitleHeight = 30;
constexpr double kCaptionHeight = 18;
constexpr double kMargin = 8;
constexpr char kFont[] = "DejaVu Sans";
constexpr double kPi = 3.14159265358979;

// One thing to paint, at its depth (larger is farther).
struct Primitive {
  enum class Kind { kTriangle, kSegment, kDot } kind = Kind::kTriangle;
  double depth = 0;
  double x[3] = {}, y[3] = {};
  Rgb colour;
  double size = 1;  // segment width, dot radius
};

}  // namespace

struct PictureSheet::State {
  explicit State(png::PngCanvas c) : canvas(std::move(c)) {}
  png::PngCanvas canvas;
  int columns = 1, rows = 1, cell_px = 256;
  // The open cell: its origin on the sheet, the camera and the scale.
  bool open = false;
  double left = 0, top = 0, scale = 1, centre_x = 0, centre_y = 0;
  Eigen::Matrix3d camera = Eigen::Matrix3d::Identity();  // world -> (right, up, toward viewer)
  Vec3 focus = Vec3::Zero();
  std::vector<Primitive> primitives;
  std::vector<Primitive> overlay;  // painted after the sorted primitives
  // Triangles longer than this are split before sorting, so that a large
  // face does not paint over what stands on it. [Units: m]
  float max_edge = 0.1f;

  // Sheet x, y and depth of a world point.
  Eigen::Vector3d Project(const Vec3& p) const {
    const Eigen::Vector3d v = camera * (p - focus).cast<double>();
    return {left + centre_x + scale * v.x(), top + centre_y - scale * v.y(), -v.z()};
  }
};

PictureSheet::PictureSheet(std::unique_ptr<State> state) : state_(std::move(state)) {}
PictureSheet::PictureSheet(PictureSheet&&) noexcept = default;
PictureSheet& PictureSheet::operator=(PictureSheet&&) noexcept = default;
PictureSheet::~PictureSheet() = default;

absl::StatusOr<PictureSheet> PictureSheet::Create(int columns, int rows, int cell_px,
                                                  std::string_view title) {
  if (columns < 1 || columns > 64 || rows < 1 || rows > 64) {
    return absl::InvalidArgumentError(absl::StrCat(
        "picture sheet: columns and rows must be in [1, 64], got ", columns, " x ", rows));
  }
  if (cell_px < 32 || cell_px > 1024) {
    return absl::InvalidArgumentError(
        absl::StrCat("picture sheet: cell_px must be in [32, 1024], got ", cell_px));
  }
  absl::StatusOr<png::PngCanvas> canvas = png::PngCanvas::Create(
      columns * cell_px, static_cast<int>(kTitleHeight) + rows * cell_px, /*with_alpha=*/false);
  if (!canvas.ok()) return canvas.status();
  auto state = std::make_unique<State>(std::move(*canvas));
  state->columns = columns;
  state->rows = rows;
  state->cell_px = cell_px;
  cairo_t* cr = state->canvas.cr();
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 15);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, kMargin, kTitleHeight - 9);
  cairo_show_text(cr, std::string(title).c_str());
  return PictureSheet(std::move(state));
}

void PictureSheet::BeginCell(int index, const geometry::Aabb& bounds, double yaw_deg,
                             double pitch_deg, std::string_view caption) {
  PaintCell();
  State& s = *state_;
  if (index < 0 || index >= s.columns * s.rows || bounds.Empty()) return;
  s.open = true;
  s.left = (index % s.columns) * s.cell_px;
  s.top = kTitleHeight + (index / s.columns) * s.cell_px;
  const double yaw = yaw_deg * kPi / 180, pitch = pitch_deg * kPi / 180;
  // Turn the world by -yaw about +Y, then tilt it toward the viewer.
  s.camera = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
             Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.focus = (bounds.min + bounds.max) / 2;
  s.max_edge = std::max(0.02f, (bounds.max - bounds.min).norm() / 30);
  // Fit the box's eight corners into the cell above the caption.
  double lo_x = 1e30, hi_x = -1e30, lo_y = 1e30, hi_y = -1e30;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? bounds.max.x() : bounds.min.x(),
                      (c & 2) ? bounds.max.y() : bounds.min.y(),
                      (c & 4) ? bounds.max.z() : bounds.min.z());
    const Eigen::Vector3d v = s.camera * (corner - s.focus).cast<double>();
    lo_x = std::min(lo_x, v.x());
    hi_x = std::max(hi_x, v.x());
    lo_y = std::min(lo_y, v.y());
    hi_y = std::max(hi_y, v.y());
  }
  const double room = s.cell_px - 2 * kMargin;
  const double height = room - kCaptionHeight;
  s.scale = std::min(room / std::max(hi_x - lo_x, 1e-6), height / std::max(hi_y - lo_y, 1e-6));
  s.centre_x = kMargin + room / 2 - s.scale * (lo_x + hi_x) / 2;
  s.centre_y = kMargin + height / 2 + s.scale * (lo_y + hi_y) / 2;
  cairo_t* cr = s.canvas.cr();
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, s.left + 0.5, s.top + 0.5, s.cell_px - 1, s.cell_px - 1);
  cairo_stroke(cr);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, s.left + kMargin, s.top + s.cell_px - kMargin);
  cairo_show_text(cr, std::string(caption).c_str());
}

void PictureSheet::AddMesh(const scene::TriangleMesh& mesh, const Rgb& colour) {
  State& s = *state_;
  if (!s.open) return;
  // A light from above, the front left and the viewer's side.
  const Eigen::Vector3d light = Eigen::Vector3d(-0.35, 0.85, 0.4).normalized();
  struct Piece {
    Vec3 a, b, c;
  };
  std::vector<Piece> pending;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a).cast<double>();
    if (n.norm() < 1e-12) continue;
    const double lit = 0.45 + 0.55 * std::abs(n.normalized().dot(light));
    const Rgb shade = {colour.r * lit, colour.g * lit, colour.b * lit};
    // Halve the longest edge until every piece is short (the stack stays
    // under 4096 pieces).
    pending.assign(1, {a, b, c});
    while (!pending.empty()) {
      const Piece q = pending.back();
      pending.pop_back();
      const float ab = (q.b - q.a).norm(), bc = (q.c - q.b).norm(), ca = (q.a - q.c).norm();
      const float longest = std::max({ab, bc, ca});
      if (longest > s.max_edge && pending.size() < 4096) {
        if (longest == ab) {
          const Vec3 m = (q.a + q.b) / 2;
          pending.push_back({q.a, m, q.c});
          pending.push_back({m, q.b, q.c});
        } else if (longest == bc) {
          const Vec3 m = (q.b + q.c) / 2;
          pending.push_back({q.a, q.b, m});
          pending.push_back({q.a, m, q.c});
        } else {
          const Vec3 m = (q.c + q.a) / 2;
          pending.push_back({q.a, q.b, m});
          pending.push_back({m, q.b, q.c});
        }
        continue;
      }
      Primitive p;
      p.kind = Primitive::Kind::kTriangle;
      const Vec3* corners[3] = {&q.a, &q.b, &q.c};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d projected = s.Project(*corners[k]);
        p.x[k] = projected.x();
        p.y[k] = projected.y();
        p.depth += projected.z() / 3;
      }
      p.colour = shade;
      s.primitives.push_back(p);
    }
  }
}

void PictureSheet::AddSegment(const Vec3& a, const Vec3& b, const Rgb& colour, double width_px) {
  State& s = *state_;
  if (!s.open) return;
  Primitive p;
  p.kind = Primitive::Kind::kSegment;
  const Eigen::Vector3d qa = s.Project(a), qb = s.Project(b);
  p.x[0] = qa.x();
  p.y[0] = qa.y();
  p.x[1] = qb.x();
  p.y[1] = qb.y();
  // A bone is painted as if a little nearer than its middle, so that it
  // shows over the surface it rests on.
  p.depth = (qa.z() + qb.z()) / 2 - 0.02;
  p.colour = colour;
  p.size = width_px;
  s.primitives.push_back(p);
}

void PictureSheet::AddDot(const Vec3& at, const Rgb& colour, double radius_px) {
  State& s = *state_;
  if (!s.open) return;
  Primitive p;
  p.kind = Primitive::Kind::kDot;
  const Eigen::Vector3d q = s.Project(at);
  p.x[0] = q.x();
  p.y[0] = q.y();
  p.depth = q.z() - 0.05;
  p.colour = colour;
  p.size = radius_px;
  s.primitives.push_back(p);
}

void PictureSheet::AddArrow(const Vec3& at, const Vec3& direction, double length,
                            const Rgb& colour) {
  State& s = *state_;
  if (!s.open) return;
  const Vec3 d = direction.normalized() * static_cast<float>(length);
  const Vec3 side = Vec3(-d.z(), 0.0f, d.x()) * 0.3f;
  const Vec3 tip = at + d;
  // Arrows are marks, not things: painted over everything.
  const size_t before = s.primitives.size();
  AddSegment(at, tip, colour, 2.5);
  AddSegment(tip, tip - 0.35f * d + side, colour, 2.5);
  AddSegment(tip, tip - 0.35f * d - side, colour, 2.5);
  AddDot(at, colour, 3.5);
  s.overlay.insert(s.overlay.end(), s.primitives.begin() + static_cast<std::ptrdiff_t>(before),
                   s.primitives.end());
  s.primitives.resize(before);
}

void PictureSheet::PaintCell() {
  State& s = *state_;
  if (!s.open) return;
  cairo_t* cr = s.canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, s.left + 1, s.top + 1, s.cell_px - 2, s.cell_px - 2);
  cairo_clip(cr);
  std::stable_sort(s.primitives.begin(), s.primitives.end(),
                   [](const Primitive& a, const Primitive& b) { return a.depth > b.depth; });
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  s.primitives.insert(s.primitives.end(), s.overlay.begin(), s.overlay.end());
  for (const Primitive& p : s.primitives) {
    cairo_set_source_rgb(cr, p.colour.r, p.colour.g, p.colour.b);
    switch (p.kind) {
      case Primitive::Kind::kTriangle:
        cairo_move_to(cr, p.x[0], p.y[0]);
        cairo_line_to(cr, p.x[1], p.y[1]);
        cairo_line_to(cr, p.x[2], p.y[2]);
        cairo_close_path(cr);
        // A hairline of the same colour closes the seams between triangles.
        cairo_set_line_width(cr, 0.6);
        cairo_fill_preserve(cr);
        cairo_stroke(cr);
        break;
      case Primitive::Kind::kSegment:
        cairo_set_line_width(cr, p.size);
        cairo_move_to(cr, p.x[0], p.y[0]);
        cairo_line_to(cr, p.x[1], p.y[1]);
        cairo_stroke(cr);
        break;
      case Primitive::Kind::kDot:
        cairo_arc(cr, p.x[0], p.y[0], p.size, 0, 2 * kPi);
        cairo_fill(cr);
        break;
    }
  }
  cairo_restore(cr);
  s.primitives.clear();
  s.overlay.clear();
  s.open = false;
}

absl::Status PictureSheet::WritePng(const std::string& path) {
  PaintCell();
  return state_->canvas.WritePng(path);
}

}  // namespace samp::studio::picture
