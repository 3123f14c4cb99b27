#include "core/png/png_canvas.h"

#include <filesystem>
#include <system_error>
#include <utility>

#include "absl/strings/str_cat.h"

namespace samp::png {

absl::StatusOr<PngCanvas> PngCanvas::Create(int width, int height, bool with_alpha) {
  cairo_surface_t* surface = cairo_image_surface_create(
      with_alpha ? CAIRO_FORMAT_ARGB32 : CAIRO_FORMAT_RGB24, width, height);
  if (const cairo_status_t status = cairo_surface_status(surface); status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    return absl::InternalError(
        absl::StrCat("cairo image surface: ", cairo_status_to_string(status)));
  }
  PngCanvas canvas(surface, cairo_create(surface));
  cairo_set_source_rgb(canvas.cr_, 1, 1, 1);
  cairo_paint(canvas.cr_);
  return canvas;
}

PngCanvas::PngCanvas(PngCanvas&& other) noexcept
    : surface_(std::exchange(other.surface_, nullptr)), cr_(std::exchange(other.cr_, nullptr)) {}

PngCanvas& PngCanvas::operator=(PngCanvas&& other) noexcept {
  std::swap(surface_, other.surface_);
  std::swap(cr_, other.cr_);
  return *this;
}

PngCanvas::~PngCanvas() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (surface_ != nullptr) cairo_surface_destroy(surface_);
}

absl::Status PngCanvas::WritePng(const std::string& path) const {
  cairo_surface_flush(surface_);
  const std::string partial = path + ".partial";
  if (const cairo_status_t written = cairo_surface_write_to_png(surface_, partial.c_str());
      written != CAIRO_STATUS_SUCCESS) {
    return absl::InternalError(absl::StrCat(partial, ": ", cairo_status_to_string(written)));
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) return absl::InternalError(absl::StrCat(path, ": rename: ", error.message()));
  return absl::OkStatus();
}

}  // namespace samp::png
