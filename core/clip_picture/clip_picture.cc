#include "core/clip_picture/clip_picture.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace samp::clip_picture {
namespace {

using geometry::Vec3;
using skeleton::Index;
using skeleton::Joint;

constexpr int kMargin = 20;
constexpr int kTitleHeight = 30;

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

const char* SideColour(Joint j) {
  switch (skeleton::SideOf(j)) {
    case skeleton::Side::kLeft:
      return "#d04040";
    case skeleton::Side::kRight:
      return "#3060d0";
    case skeleton::Side::kCentre:
      break;
  }
  return "#303030";
}

absl::Status Validate(const std::vector<skeleton::GlobalPose>& frames, double frame_rate,
                      const PictureOptions& o) {
  if (frames.empty()) return absl::InvalidArgumentError("frames: the clip has no frames");
  if (!(frame_rate > 0.0 && frame_rate <= 1000.0)) {
    return absl::InvalidArgumentError("frame_rate: must be in (0, 1000]");
  }
  if (o.figure_count < 1 || o.figure_count > 200) {
    return absl::InvalidArgumentError("options.figure_count: must be in [1, 200]");
  }
  if (o.width_px < 200 || o.width_px > 10000) {
    return absl::InvalidArgumentError("options.width_px: must be in [200, 10000]");
  }
  if (o.path_height_px < 100 || o.path_height_px > 10000) {
    return absl::InvalidArgumentError("options.path_height_px: must be in [100, 10000]");
  }
  if (o.figure_height_px < 100 || o.figure_height_px > 2000) {
    return absl::InvalidArgumentError("options.figure_height_px: must be in [100, 2000]");
  }
  for (size_t f = 0; f < frames.size(); ++f) {
    for (const Vec3& p : frames[f].positions) {
      if (!p.allFinite()) {
        return absl::InvalidArgumentError(absl::StrCat("frames[", f, "]: non-finite position"));
      }
    }
  }
  return absl::OkStatus();
}

// Maps world (x, z) to the top panel: seen from above with +Z up the page,
// which puts +X (the character's left when facing +Z) on the left.
struct TopView {
  float scale;   // px per metre
  float cx, cz;  // world centre
  float px, py;  // panel centre
  float X(const Vec3& p) const { return px - scale * (p.x() - cx); }
  float Y(const Vec3& p) const { return py - scale * (p.z() - cz); }
};

}  // namespace

absl::StatusOr<std::string> ClipPictureSvg(const std::vector<skeleton::GlobalPose>& frames,
                                           double frame_rate, const PictureOptions& options) {
  if (absl::Status s = Validate(frames, frame_rate, options); !s.ok()) return s;
  const int n = static_cast<int>(frames.size());
  const int count = std::min(options.figure_count, n);
  const int width = options.width_px;
  const int top = kTitleHeight;
  const int strip_top = top + options.path_height_px + kMargin;
  const int height = strip_top + options.figure_height_px + kMargin;

  std::vector<geometry::Rigid> roots(n);
  for (int f = 0; f < n; ++f) roots[f] = skeleton::RootFrame(frames[f], 0.0f);

  std::string svg = absl::StrFormat(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
      "viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"white\"/>\n",
      width, height, width, height, width, height);
  absl::StrAppendFormat(&svg, "<text x=\"%d\" y=\"20\" font-size=\"16\">%s</text>\n", kMargin,
                        Escape(absl::StrFormat("%s%s%d frames, %.2f s at %g fps", options.title,
                                               options.title.empty() ? "" : " - ", n,
                                               (n - 1) / frame_rate, frame_rate)));

  // Top-down path of the pelvis on the floor.
  geometry::Aabb box;
  for (int f = 0; f < n; ++f) box.Extend(roots[f].translation());
  const float panel_w = width - 2.0f * kMargin;
  const float panel_h = options.path_height_px - 2.0f * kMargin;
  const float extent_x = std::max(box.Size().x(), 1.0f) + 1.0f;  // 0.5 m either side
  const float extent_z = std::max(box.Size().z(), 1.0f) + 1.0f;
  const TopView view{std::min(panel_w / extent_x, panel_h / extent_z), box.Centre().x(),
                     box.Centre().z(), width / 2.0f, top + options.path_height_px / 2.0f};
  svg += "<g class=\"path-panel\">\n";
  absl::StrAppendFormat(&svg,
                        "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"#f8f8f8\" "
                        "stroke=\"#c0c0c0\"/>\n",
                        kMargin, top, width - 2 * kMargin, options.path_height_px);
  // 1 m grid over the visible area (bounded: the extent is clamped by the
  // panel size in pixels, at most a few hundred lines even for long clips).
  const float half_w = panel_w / 2 / view.scale, half_h = panel_h / 2 / view.scale;
  const int grid_lines = static_cast<int>(2 * (half_w + half_h)) + 4;
  if (grid_lines < 2000) {
    for (float x = std::ceil(view.cx - half_w); x <= view.cx + half_w; x += 1.0f) {
      const float sx = view.X(Vec3(x, 0, 0));
      absl::StrAppendFormat(&svg,
                            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                            "stroke=\"#e0e0e0\"/>\n",
                            sx, view.py - panel_h / 2, sx, view.py + panel_h / 2);
    }
    for (float z = std::ceil(view.cz - half_h); z <= view.cz + half_h; z += 1.0f) {
      const float sy = view.Y(Vec3(0, 0, z));
      absl::StrAppendFormat(&svg,
                            "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                            "stroke=\"#e0e0e0\"/>\n",
                            view.px - panel_w / 2, sy, view.px + panel_w / 2, sy);
    }
  }
  svg +=
      "<polyline class=\"root-path\" fill=\"none\" stroke=\"#202020\" stroke-width=\"2\" points=\"";
  for (int f = 0; f < n; ++f) {
    const Vec3 p = roots[f].translation();
    absl::StrAppendFormat(&svg, "%s%.1f,%.1f", f ? " " : "", view.X(p), view.Y(p));
  }
  svg += "\"/>\n";
  // Facing ticks, one per second.
  const int step = std::max(1, static_cast<int>(std::lround(frame_rate)));
  for (int f = 0; f < n; f += step) {
    const Vec3 p = roots[f].translation();
    const Vec3 q = p + 0.3f * (roots[f].linear() * Vec3::UnitZ());
    absl::StrAppendFormat(&svg,
                          "<line class=\"facing\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                          "stroke=\"#e08000\" stroke-width=\"2\"/>\n",
                          view.X(p), view.Y(p), view.X(q), view.Y(q));
  }
  const Vec3 start = roots.front().translation(), end = roots.back().translation();
  absl::StrAppendFormat(&svg,
                        "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#20a020\"/>\n"
                        "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#c02020\"/>\n",
                        view.X(start), view.Y(start), view.X(end), view.Y(end));
  absl::StrAppendFormat(&svg,
                        "<text x=\"%d\" y=\"%d\">top view, grid 1 m, +Z up the page; green start, "
                        "red end, orange ticks: facing each second</text>\n",
                        kMargin + 6, top + options.path_height_px - 6);
  svg += "</g>\n";

  // Side-view figures, each in its own root frame: x = forward, y = up.
  const float cell = static_cast<float>(width - 2 * kMargin) / count;
  const float figure_scale = (options.figure_height_px - 30) / 2.1f;  // 2.1 m tall cell
  const float floor_y = strip_top + options.figure_height_px - 20.0f;
  absl::StrAppendFormat(&svg,
                        "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#a0a0a0\"/>\n",
                        kMargin, floor_y, width - kMargin, floor_y);
  for (int i = 0; i < count; ++i) {
    const int f = count == 1 ? 0 : static_cast<int>(std::lround(double(i) * (n - 1) / (count - 1)));
    const geometry::Rigid to_root = roots[f].inverse();
    const float cx = kMargin + cell * (i + 0.5f);
    const float s = std::min(figure_scale, cell / 1.2f);  // keep reaching arms inside the cell
    auto sx = [&](const Vec3& p) { return cx + s * (to_root * p).z(); };
    auto sy = [&](const Vec3& p) { return floor_y - s * (to_root * p).y(); };
    absl::StrAppendFormat(&svg, "<g class=\"figure\" data-frame=\"%d\">\n", f);
    // Far side (left, the character faces right so its left is away from us)
    // first, so the near side is drawn on top.
    for (skeleton::Side side :
         {skeleton::Side::kLeft, skeleton::Side::kCentre, skeleton::Side::kRight}) {
      for (Joint j : skeleton::AllJoints()) {
        const int p = skeleton::Parent(j);
        if (p < 0 || skeleton::SideOf(j) != side) continue;
        const Vec3& a = frames[f].positions[p];
        const Vec3& b = frames[f].positions[Index(j)];
        absl::StrAppendFormat(&svg,
                              "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                              "stroke=\"%s\" stroke-width=\"2.5\" stroke-linecap=\"round\"/>\n",
                              sx(a), sy(a), sx(b), sy(b), SideColour(j));
      }
    }
    const Vec3& head = frames[f].positions[Index(Joint::kHead)];
    absl::StrAppendFormat(&svg,
                          "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"none\" "
                          "stroke=\"#303030\" stroke-width=\"2\"/>\n",
                          sx(head), sy(head), 0.09f * s);
    absl::StrAppendFormat(&svg,
                          "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.2f s</text>\n", cx,
                          floor_y + 15, f / frame_rate);
    svg += "</g>\n";
  }
  absl::StrAppendFormat(&svg,
                        "<text x=\"%d\" y=\"%d\">side views in each frame's root (facing right); "
                        "red left, blue right</text>\n",
                        kMargin + 6, strip_top + 14);
  svg += "</svg>\n";
  return svg;
}

}  // namespace samp::clip_picture
