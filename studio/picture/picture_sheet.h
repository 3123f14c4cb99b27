// Picture sheets: a grid of cells, each a 3D view of furniture meshes,
// goal markers and stick figures, written as one PNG, so that a person can
// look at what the studio makes (the parametric furniture gallery, the
// dataset's contact sheet; docs/furniture.md, docs/datasets.md).
//
// Each cell looks at a box of the world from a camera orbiting +Y: `yaw`
// turns it from looking at the front (+Z toward the viewer) to the right,
// `pitch` raises it. Triangles are flat-shaded by a fixed light; all the
// cell's primitives are sorted far to near and painted in that order (a
// painter's algorithm: right for separate pieces and limbs, approximate
// where long triangles interleave).
//
// Thread safety: one sheet per thread.
#ifndef SAMP_STUDIO_PICTURE_PICTURE_SHEET_H_
#define SAMP_STUDIO_PICTURE_PICTURE_SHEET_H_

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"
#include "core/scene/mesh.h"

namespace samp::studio::picture {

struct Rgb {
  double r = 0, g = 0, b = 0;  // [Limit: 0 .. 1]
};

class PictureSheet {
 public:
  // A white sheet of columns x rows cells, cell_px square, with a title
  // line above them. Errors: InvalidArgument for a size outside 1 .. 64
  // cells a side or 32 .. 1024 px a cell; cairo's errors.
  static absl::StatusOr<PictureSheet> Create(int columns, int rows, int cell_px,
                                             std::string_view title);
  PictureSheet(PictureSheet&&) noexcept;
  PictureSheet& operator=(PictureSheet&&) noexcept;
  ~PictureSheet();

  // Starts cell `index` (row-major; the previous cell is painted first),
  // fitting `bounds` (world) seen from yaw/pitch, with a caption under it.
  // An index outside the grid or empty bounds make the cell's drawing go
  // nowhere (checked by the caller's loop, not an error).
  void BeginCell(int index, const geometry::Aabb& bounds, double yaw_deg, double pitch_deg,
                 std::string_view caption);
  // Adds to the current cell: a mesh's triangles, shaded from `colour`;
  // segments (bones) `width_px` wide; dots `radius_px` wide.
  void AddMesh(const scene::TriangleMesh& mesh, const Rgb& colour);
  void AddSegment(const geometry::Vec3& a, const geometry::Vec3& b, const Rgb& colour,
                  double width_px);
  void AddDot(const geometry::Vec3& p, const Rgb& colour, double radius_px);
  // An arrow on the floor-parallel plane through `p` along `direction`.
  void AddArrow(const geometry::Vec3& p, const geometry::Vec3& direction, double length,
                const Rgb& colour);

  // Paints the open cell and writes the PNG (whole or not at all, as
  // png::PngCanvas does).
  absl::Status WritePng(const std::string& path);

 private:
  struct State;
  explicit PictureSheet(std::unique_ptr<State> state);
  void PaintCell();
  std::unique_ptr<State> state_;
};

}  // namespace samp::studio::picture

#endif  // SAMP_STUDIO_PICTURE_PICTURE_SHEET_H_
