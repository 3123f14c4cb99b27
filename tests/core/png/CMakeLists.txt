# Tests for core/png.
samp_add_test(png_canvas_test
  SOURCES png_canvas_test.cc
  LIBS samp::png_canvas)
