# samp::png_canvas: a white cairo image written out as a PNG file whole.
# cairo is public: the canvas hands out its drawing context.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(samp_png_canvas png_canvas.cc)
add_library(samp::png_canvas ALIAS samp_png_canvas)
target_link_libraries(samp_png_canvas
  PUBLIC samp::base PkgConfig::CAIRO absl::status absl::statusor
  PRIVATE absl::strings)
