// A picture of a clip as SVG, so a person can see motion without a 3D viewer:
// on top the root's path seen from above (1 m grid, facing ticks every
// second, start and end marked), below a strip of side-view stick figures
// sampled evenly over the clip, each drawn in its own root frame (facing
// right, the floor at y = 0) so that turns do not hide a figure.
#ifndef SAMP_CORE_CLIP_PICTURE_CLIP_PICTURE_H_
#define SAMP_CORE_CLIP_PICTURE_CLIP_PICTURE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/skeleton/skeleton.h"

namespace samp::clip_picture {

struct PictureOptions {
  int figure_count = 12;       // [Limit: 1 .. 200] at most one per frame
  int width_px = 1200;         // [Units: px] [Limit: 200 .. 10000]
  int path_height_px = 420;    // [Units: px] [Limit: 100 .. 10000]
  int figure_height_px = 240;  // [Units: px] [Limit: 100 .. 2000]
  std::string title;           // shown at the top; XML-escaped
};

// The SVG document (UTF-8 text). `frames` are global poses (world, metres)
// at `frame_rate` Hz. Figures are `<g class="figure">` elements, one per
// sampled frame (min(figure_count, frames.size()) of them), at frames
// round(i * (n - 1) / (count - 1)). Errors: InvalidArgument for no frames,
// a bad frame rate or option (naming the field), or a non-finite position
// (naming the frame). Thread-safe (pure).
absl::StatusOr<std::string> ClipPictureSvg(const std::vector<skeleton::GlobalPose>& frames,
                                           double frame_rate, const PictureOptions& options = {});

}  // namespace samp::clip_picture

#endif  // SAMP_CORE_CLIP_PICTURE_CLIP_PICTURE_H_
