// The dataset's contact sheet (issue 18): one frame of a sample of the
// generated clips, the body on the furniture it sits or lies on, drawn
// on a picture sheet (studio/picture) so that a person can look at what
// the networks will learn (docs/datasets.md, "The data report").
//
// Thread safety: pure functions.
#ifndef SAMP_STUDIO_CONTACT_SHEET_H_
#define SAMP_STUDIO_CONTACT_SHEET_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/clip/clip.h"
#include "core/scene/mesh.h"
#include "core/scene/scene.h"
#include "core/skeleton/skeleton.h"

namespace samp::studio {

// One cell: a pose and the furniture around it, in world coordinates.
struct SheetFrame {
  std::string caption;
  // The camera: this far round from the body's front toward its right,
  // and this far above the horizon.
  double yaw_from_front_deg = 40.0;
  double pitch_deg = 25.0;
  skeleton::GlobalPose pose;
  std::vector<scene::TriangleMesh> furniture;  // world
};

// The frame of `clip` to show: the middle of its longest run of frames
// whose sit or lie weight is at least 0.9; the middle frame when none is.
// Precondition: the clip has frames.
size_t InteractionFrame(const clip::Clip& clip);

// Frame `t` of `clip` with the pieces of `inputs` (a room's scene inputs;
// floor and walls left out) whose bounds come within 1.5 m of the pelvis.
// Precondition: t < clip.frames.size().
SheetFrame MakeSheetFrame(const clip::Clip& clip, size_t t,
                          absl::Span<const scene::ObjectInput> inputs, std::string caption);

// Draws the frames, 6 to a row (at most 64 rows), each seen from its
// camera, the furniture in wood colour, the body's
// bones dark blue with the left side lighter, on a floor patch. Errors:
// InvalidArgument for no frames or more than 384; those of writing.
absl::Status WriteContactSheet(absl::Span<const SheetFrame> frames, const std::string& title,
                               const std::string& path);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_CONTACT_SHEET_H_
