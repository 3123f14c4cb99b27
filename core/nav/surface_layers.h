// How deep a scene's surfaces are stacked over the floor, from its triangles
// alone, before Recast rasterises any (nav::NavBuildOptions::max_layer_work).
//
// Rasterising inserts each span into its column's sorted list, and the span
// filters walk the neighbouring columns' lists: surfaces stacked above one
// another cost the square of their count per column. Forty floor slabs over
// a 100 m square (480 triangles) took 148 s and 1.8 GiB. This estimate lets
// such a scene be refused in milliseconds; the exact count after
// rasterising (and the bounds on spans and time) catches what it misses.
#ifndef SAMP_CORE_NAV_SURFACE_LAYERS_H_
#define SAMP_CORE_NAV_SURFACE_LAYERS_H_

#include "core/nav/navmesh.h"

namespace samp::nav {

struct SurfaceLayers {
  // The sum over the columns of the square of the surfaces above them,
  // each column taken as the mean of its bin of kLayerBinCells^2 columns
  // (a floor slab, top and bottom: 4 a column; ten stacked: 400).
  double layer_work = 0;
  // The most surfaces above the columns of one bin, on the bin's mean.
  double max_layers = 0;
};

inline constexpr int kLayerBinCells = 32;

// From the triangles' areas projected onto the floor, spread over the bins
// they cover, for columns of `cell_size` metres (> 0) over input.bounds.
// Exact for large flat surfaces; it does not count surfaces smaller than a
// column (their spans may merge or not), so it never refuses a fine mesh
// for its fineness. One step per triangle and row of bins it crosses.
SurfaceLayers EstimateSurfaceLayers(const NavInput& input, float cell_size);

}  // namespace samp::nav

#endif  // SAMP_CORE_NAV_SURFACE_LAYERS_H_
