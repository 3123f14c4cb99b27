// A white image for cairo to draw on, written out as a PNG file that a
// reader never sees half-written. Shared by the pictures the tools write
// (the CLI's top view, the training loss curves, the realism plot).
//
// Thread safety: one canvas per thread; distinct canvases are independent.
#ifndef SAMP_CORE_PNG_PNG_CANVAS_H_
#define SAMP_CORE_PNG_PNG_CANVAS_H_

#include <cairo.h>

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace samp::png {

class PngCanvas {
 public:
  // A white width x height image, with an alpha channel (ARGB32) or
  // without (RGB24). Errors: InternalError with cairo's reason (a size
  // cairo cannot allocate, say).
  static absl::StatusOr<PngCanvas> Create(int width, int height, bool with_alpha);

  PngCanvas(PngCanvas&& other) noexcept;
  PngCanvas& operator=(PngCanvas&& other) noexcept;
  PngCanvas(const PngCanvas&) = delete;
  PngCanvas& operator=(const PngCanvas&) = delete;
  ~PngCanvas();

  // The drawing context; valid while the canvas lives.
  cairo_t* cr() const { return cr_; }

  // Writes the image to `path` + ".partial", then renames that onto
  // `path`, so `path` is either the old file or the whole new one. Errors:
  // InternalError naming the file and cairo's or the file system's reason.
  absl::Status WritePng(const std::string& path) const;

 private:
  PngCanvas(cairo_surface_t* surface, cairo_t* cr) : surface_(surface), cr_(cr) {}
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace samp::png

#endif  // SAMP_CORE_PNG_PNG_CANVAS_H_
