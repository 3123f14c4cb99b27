#include "studio/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "studio/picture/picture_sheet.h"

namespace samp::studio {
namespace {

using geometry::Vec3;

constexpr int kColumns = 6;
constexpr int kCellPx = 300;
constexpr float kNearby = 1.5f;  // [Units: m] pieces this close to the pelvis are drawn
constexpr float kInteracting = 0.9f;

const picture::Rgb kWood = {0.78, 0.66, 0.5};
const picture::Rgb kFloor = {0.86, 0.86, 0.84};
const picture::Rgb kRightBones = {0.05, 0.15, 0.45};
const picture::Rgb kLeftBones = {0.25, 0.5, 0.9};

}  // namespace

size_t InteractionFrame(const clip::Clip& clip) {
  size_t best_start = 0, best_length = 0, start = 0;
  for (size_t t = 0; t <= clip.frames.size(); ++t) {
    const bool interacting =
        t < clip.frames.size() &&
        std::max(clip.frames[t].actions[static_cast<int>(clip::Action::kSit)],
                 clip.frames[t].actions[static_cast<int>(clip::Action::kLieDown)]) >= kInteracting;
    if (interacting) continue;
    if (t - start > best_length) {
      best_length = t - start;
      best_start = start;
    }
    start = t + 1;
  }
  if (best_length == 0) return clip.frames.size() / 2;
  return best_start + best_length / 2;
}

SheetFrame MakeSheetFrame(const clip::Clip& clip, size_t t,
                          absl::Span<const scene::ObjectInput> inputs, std::string caption) {
  SheetFrame frame;
  frame.caption = std::move(caption);
  frame.pose = clip.frames[t].joints;
  const Vec3 pelvis = frame.pose.positions[skeleton::Index(skeleton::Joint::kPelvis)];
  for (const scene::ObjectInput& input : inputs) {
    if (input.category == scene::ObjectCategory::kFloor ||
        input.category == scene::ObjectCategory::kWall) {
      continue;
    }
    scene::TriangleMesh mesh =
        scene::Transformed(input.local_mesh, Eigen::Affine3f(input.pose.matrix()));
    const geometry::Aabb bounds = mesh.Bounds();
    const Vec3 nearest = pelvis.cwiseMax(bounds.min).cwiseMin(bounds.max);
    if ((nearest - pelvis).norm() <= kNearby) frame.furniture.push_back(std::move(mesh));
  }
  return frame;
}

absl::Status WriteContactSheet(absl::Span<const SheetFrame> frames, const std::string& title,
                               const std::string& path) {
  if (frames.empty() || frames.size() > 64 * kColumns) {
    return absl::InvalidArgumentError(absl::StrCat("contact sheet: frames must number 1 .. ",
                                                   64 * kColumns, ", got ", frames.size()));
  }
  const int rows = static_cast<int>((frames.size() + kColumns - 1) / kColumns);
  absl::StatusOr<picture::PictureSheet> sheet =
      picture::PictureSheet::Create(kColumns, rows, kCellPx, title);
  if (!sheet.ok()) return sheet.status();
  for (size_t k = 0; k < frames.size(); ++k) {
    const SheetFrame& frame = frames[k];
    // The view: the body and 0.6 m around it, the furniture's height.
    geometry::Aabb body;
    for (const Vec3& p : frame.pose.positions) body.Extend(p);
    geometry::Aabb view = body;
    view.Extend(body.min - Vec3(0.6f, 0.0f, 0.6f));
    view.Extend(body.max + Vec3(0.6f, 0.0f, 0.6f));
    view.min.y() = 0.0f;
    // Seen from the body's front right: its facing from the hips' line.
    const Vec3 hips = frame.pose.positions[skeleton::Index(skeleton::Joint::kLeftHip)] -
                      frame.pose.positions[skeleton::Index(skeleton::Joint::kRightHip)];
    // forward = left x up, with left along the hips.
    const float facing = std::atan2(-hips.z(), hips.x());
    const double yaw = 180.0 / M_PI * facing + frame.yaw_from_front_deg;
    sheet->BeginCell(static_cast<int>(k), view, yaw, frame.pitch_deg, frame.caption);
    sheet->AddMesh(scene::BoxMesh(Vec3(view.min.x(), -0.02f, view.min.z()),
                                  Vec3(view.max.x(), 0.0f, view.max.z())),
                   kFloor);
    for (const scene::TriangleMesh& mesh : frame.furniture) sheet->AddMesh(mesh, kWood);
    for (const skeleton::Joint joint : skeleton::AllJoints()) {
      const int parent = skeleton::Parent(joint);
      if (parent < 0) continue;
      const bool left = skeleton::SideOf(joint) == skeleton::Side::kLeft;
      sheet->AddSegment(frame.pose.positions[parent], frame.pose.positions[skeleton::Index(joint)],
                        left ? kLeftBones : kRightBones, 4.0);
    }
    sheet->AddDot(frame.pose.positions[skeleton::Index(skeleton::Joint::kHead)], kRightBones, 6.0);
  }
  return sheet->WritePng(path);
}

}  // namespace samp::studio
