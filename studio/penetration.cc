#include "studio/penetration.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "core/base/status_macros.h"

namespace samp::studio {
namespace {

using geometry::Aabb;
using geometry::Vec3;
using skeleton::Joint;

constexpr float kReferenceHeight = 1.75f;  // the table's body [Units: m]
// An ankle this far above the floor stands on something (its rest height
// is 0.07 m). [Units: m]
constexpr float kRaisedFoot = 0.15f;

// Which capsules rest on the furniture in a frame, from its labels.
struct Resting {
  bool seated = false;
  bool lying = false;
  bool left_wrist = false, right_wrist = false;
  bool left_ankle = false, right_ankle = false;
};

Resting RestingOf(const clip::Frame& frame) {
  auto on = [&](clip::ContactPoint point) {
    return frame.contacts[static_cast<int>(point)] > 0.5f;
  };
  Resting r;
  r.seated = on(clip::ContactPoint::kPelvis);
  r.lying = r.seated && frame.actions[static_cast<int>(clip::Action::kLieDown)] > 0.5f;
  r.left_wrist = on(clip::ContactPoint::kLeftWrist);
  r.right_wrist = on(clip::ContactPoint::kRightWrist);
  // Ankle contacts are mostly the floor; only a foot resting well above it
  // (on a rung, a footrest) touches furniture.
  const float floor = frame.root.translation().y();
  auto raised = [&](Joint ankle) {
    return frame.joints.positions[skeleton::Index(ankle)].y() - floor > kRaisedFoot;
  };
  r.left_ankle = on(clip::ContactPoint::kLeftAnkle) && raised(Joint::kLeftAnkle);
  r.right_ankle = on(clip::ContactPoint::kRightAnkle) && raised(Joint::kRightAnkle);
  return r;
}

bool IsContact(const BodyCapsule& c, const Resting& r) {
  if (r.lying) return true;
  const skeleton::Side side = skeleton::SideOf(c.to);
  const bool left = side == skeleton::Side::kLeft;
  switch (c.part) {
    case BodyPart::kGirdle:
    case BodyPart::kThigh:
    case BodyPart::kTorso:
      return r.seated;
    case BodyPart::kForearm:
      return left ? r.left_wrist : r.right_wrist;
    case BodyPart::kFoot:
    case BodyPart::kShin:
      return left ? r.left_ankle : r.right_ankle;
    default:
      return false;
  }
}

float Distance(const Aabb& box, const Vec3& p) {
  const Vec3 d = (box.min - p).cwiseMax(p - box.max).cwiseMax(Vec3::Zero());
  return d.norm();
}

}  // namespace

const std::array<BodyCapsule, kBodyCapsuleCount>& BodyCapsules() {
  static const std::array<BodyCapsule, kBodyCapsuleCount> kCapsules = {{
      {Joint::kPelvis, Joint::kLeftHip, BodyPart::kGirdle, 0.07f},
      {Joint::kLeftHip, Joint::kLeftKnee, BodyPart::kThigh, 0.075f, 0.05f},
      {Joint::kLeftKnee, Joint::kLeftAnkle, BodyPart::kShin, 0.05f, 0.035f},
      {Joint::kLeftAnkle, Joint::kLeftFoot, BodyPart::kFoot, 0.04f},
      {Joint::kPelvis, Joint::kRightHip, BodyPart::kGirdle, 0.07f},
      {Joint::kRightHip, Joint::kRightKnee, BodyPart::kThigh, 0.075f, 0.05f},
      {Joint::kRightKnee, Joint::kRightAnkle, BodyPart::kShin, 0.05f, 0.035f},
      {Joint::kRightAnkle, Joint::kRightFoot, BodyPart::kFoot, 0.04f},
      {Joint::kPelvis, Joint::kSpine1, BodyPart::kTorso, 0.12f},
      {Joint::kSpine1, Joint::kSpine2, BodyPart::kTorso, 0.12f},
      {Joint::kSpine2, Joint::kSpine3, BodyPart::kTorso, 0.12f},
      {Joint::kSpine3, Joint::kNeck, BodyPart::kChest, 0.08f},
      {Joint::kSpine3, Joint::kLeftCollar, BodyPart::kCollar, 0.06f},
      {Joint::kLeftCollar, Joint::kLeftShoulder, BodyPart::kShoulder, 0.05f},
      {Joint::kLeftShoulder, Joint::kLeftElbow, BodyPart::kUpperArm, 0.045f},
      {Joint::kLeftElbow, Joint::kLeftWrist, BodyPart::kForearm, 0.04f, 0.03f},
      {Joint::kSpine3, Joint::kRightCollar, BodyPart::kCollar, 0.06f},
      {Joint::kRightCollar, Joint::kRightShoulder, BodyPart::kShoulder, 0.05f},
      {Joint::kRightShoulder, Joint::kRightElbow, BodyPart::kUpperArm, 0.045f},
      {Joint::kRightElbow, Joint::kRightWrist, BodyPart::kForearm, 0.04f, 0.03f},
      {Joint::kNeck, Joint::kHead, BodyPart::kNeck, 0.05f},
      {Joint::kHead, Joint::kHead, BodyPart::kHead, 0.10f},
  }};
  return kCapsules;
}

std::string CapsuleName(int capsule) {
  if (capsule < 0 || capsule >= kBodyCapsuleCount) return absl::StrCat("capsule ", capsule);
  const BodyCapsule& c = BodyCapsules()[capsule];
  absl::string_view part;
  switch (c.part) {
    case BodyPart::kGirdle:
      part = "girdle";
      break;
    case BodyPart::kThigh:
      part = "thigh";
      break;
    case BodyPart::kShin:
      part = "shin";
      break;
    case BodyPart::kFoot:
      part = "foot";
      break;
    case BodyPart::kTorso:
      part = "torso";
      break;
    case BodyPart::kChest:
      part = "chest";
      break;
    case BodyPart::kCollar:
      part = "collar";
      break;
    case BodyPart::kShoulder:
      part = "shoulder";
      break;
    case BodyPart::kUpperArm:
      part = "upper_arm";
      break;
    case BodyPart::kForearm:
      part = "forearm";
      break;
    case BodyPart::kNeck:
      part = "neck";
      break;
    case BodyPart::kHead:
      part = "head";
      break;
  }
  switch (skeleton::SideOf(c.to)) {
    case skeleton::Side::kLeft:
      return absl::StrCat("left_", part);
    case skeleton::Side::kRight:
      return absl::StrCat("right_", part);
    case skeleton::Side::kCentre:
      break;
  }
  // The three torso capsules are named by the joint they end at.
  if (c.part == BodyPart::kTorso)
    return absl::StrCat("torso_", std::string(skeleton::JointName(c.to)));
  return std::string(part);
}

float ClipPenetration::PenetratingShare() const {
  return frames == 0 ? 0.0f : static_cast<float>(penetrating_frames) / static_cast<float>(frames);
}

absl::Status ValidatePenetrationOptions(const PenetrationOptions& o) {
  auto check = [](absl::string_view field, float value, float lo, float hi) -> absl::Status {
    if (value >= lo && value <= hi) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrCat("penetration_options.", field, ": must be in [",
                                                   lo, ", ", hi, "], got ", value));
  };
  SAMP_RETURN_IF_ERROR(check("tolerance", o.tolerance, 0.0f, 0.2f));
  SAMP_RETURN_IF_ERROR(check("contact_tolerance", o.contact_tolerance, 0.0f, 0.2f));
  SAMP_RETURN_IF_ERROR(check("sample_spacing", o.sample_spacing, 0.005f, 0.5f));
  return absl::OkStatus();
}

absl::StatusOr<ClipPenetration> MeasurePenetration(const clip::Clip& clip,
                                                   const scene::Scene& scene,
                                                   const PenetrationOptions& options) {
  SAMP_RETURN_IF_ERROR(ValidatePenetrationOptions(options));
  SAMP_RETURN_IF_ERROR(skeleton::ValidateProportions(clip.proportions));
  const float scale = clip.proportions.height / kReferenceHeight;
  // Boxes of the geometry the distance queries see: a sample farther than
  // its radius from all of them cannot touch anything, so most samples of
  // a character walking in the open cost no query.
  std::vector<Aabb> boxes;
  for (const scene::SceneObject& object : scene.objects()) {
    if (object.category != scene::ObjectCategory::kFloor) boxes.push_back(object.world_bounds);
  }
  const auto& capsules = BodyCapsules();

  ClipPenetration result;
  result.frames = clip.frames.size();
  for (size_t f = 0; f < clip.frames.size(); ++f) {
    const clip::Frame& frame = clip.frames[f];
    const Resting resting = RestingOf(frame);
    bool penetrating = false, contact = false;
    for (int c = 0; c < kBodyCapsuleCount; ++c) {
      const BodyCapsule& capsule = capsules[c];
      // The largest radius bounds the early-outs; each sample uses its own.
      const float radius = std::max(capsule.radius, capsule.EndRadius()) * scale;
      const bool rests = options.allow_contacts && IsContact(capsule, resting);
      const float tolerance = rests ? options.contact_tolerance : options.tolerance;
      contact = contact || rests;
      const Vec3& a = frame.joints.positions[skeleton::Index(capsule.from)];
      const Vec3& b = frame.joints.positions[skeleton::Index(capsule.to)];
      const float length = (b - a).norm();
      const int segments =
          std::max(1, static_cast<int>(std::ceil(length / options.sample_spacing)));
      const float step = length / segments;
      float depth = -geometry::kInfinity;
      // Distances are 1-Lipschitz: a sample at distance d > radius outside
      // all geometry proves the axis clear (and outside, as no surface is
      // crossed) for the next d - radius metres.
      float clear_until = -1.0f;
      for (int s = 0; s <= segments; ++s) {
        const float t = step * s;
        if (t < clear_until) continue;
        const float along = static_cast<float>(s) / segments;
        const Vec3 p = a + (b - a) * along;
        const float here =
            (capsule.radius + (capsule.EndRadius() - capsule.radius) * along) * scale;
        float box_distance = geometry::kInfinity;
        for (const Aabb& box : boxes) box_distance = std::min(box_distance, Distance(box, p));
        if (box_distance >= radius) {
          clear_until = t + box_distance - radius;
          continue;
        }
        // The same test as Scene::PenetrationDepth, with one distance query.
        const bool inside = scene.occupancy().Inside(p);
        const float d = scene.SurfaceDistance(p);
        depth = std::max(depth, inside ? here + d : here - d);
        if (!inside && d > radius) clear_until = t + d - radius;
      }
      if (!(depth > 0.0f)) continue;
      if (result.worst.capsule < 0 ||
          depth - tolerance > result.worst.depth - result.worst.tolerance) {
        result.worst = {depth, tolerance, c, f, 0};
      }
      if (depth > tolerance) {
        penetrating = true;
        ++result.frames_per_capsule[c];
      }
    }
    result.penetrating_frames += penetrating;
    result.contact_frames += contact;
    result.penetrating_contact_frames += penetrating && contact;
  }
  return result;
}

ClipPenetration PoolPenetration(absl::Span<const ClipPenetration> clips) {
  ClipPenetration pooled;
  for (size_t i = 0; i < clips.size(); ++i) {
    const ClipPenetration& c = clips[i];
    pooled.frames += c.frames;
    pooled.penetrating_frames += c.penetrating_frames;
    pooled.contact_frames += c.contact_frames;
    pooled.penetrating_contact_frames += c.penetrating_contact_frames;
    for (int k = 0; k < kBodyCapsuleCount; ++k)
      pooled.frames_per_capsule[k] += c.frames_per_capsule[k];
    if (c.worst.capsule >= 0 &&
        (pooled.worst.capsule < 0 ||
         c.worst.depth - c.worst.tolerance > pooled.worst.depth - pooled.worst.tolerance)) {
      pooled.worst = c.worst;
      pooled.worst.clip = i;
    }
  }
  return pooled;
}

namespace {

// Whether contact label `point` of `f` has its body point on geometry
// (the rule of MeasureContactConsistency).
bool ContactSupported(const scene::Scene& scene, const clip::Frame& f, clip::ContactPoint point,
                      float scale, float floor_height) {
  const auto& p = f.joints.positions;
  switch (point) {
    case clip::ContactPoint::kPelvis:
      return scene.SurfaceDistance(p[skeleton::Index(Joint::kPelvis)]) <= 0.25f * scale;
    case clip::ContactPoint::kLeftWrist:
    case clip::ContactPoint::kRightWrist:
      return scene.SurfaceDistance(p[skeleton::Index(clip::JointOf(point))]) <= 0.1f;
    case clip::ContactPoint::kLeftAnkle:
    case clip::ContactPoint::kRightAnkle: {
      // A foot touches where its ankle or its ball does (the heel lifts).
      const bool left = point == clip::ContactPoint::kLeftAnkle;
      const Vec3& a = p[skeleton::Index(left ? Joint::kLeftAnkle : Joint::kRightAnkle)];
      const Vec3& b = p[skeleton::Index(left ? Joint::kLeftFoot : Joint::kRightFoot)];
      return std::min(a.y(), b.y()) - floor_height <= 0.05f + 0.1f * scale ||
             std::min(scene.SurfaceDistance(a), scene.SurfaceDistance(b)) <= 0.1f;
    }
  }
  return false;
}

constexpr clip::ContactPoint kContactPoints[] = {
    clip::ContactPoint::kPelvis, clip::ContactPoint::kRightWrist, clip::ContactPoint::kLeftWrist,
    clip::ContactPoint::kRightAnkle, clip::ContactPoint::kLeftAnkle};

}  // namespace

ContactConsistency MeasureContactConsistency(const clip::Clip& clip, const scene::Scene& scene,
                                             float floor_height) {
  ContactConsistency result;
  const float scale = clip.proportions.height / kReferenceHeight;
  for (const clip::Frame& f : clip.frames) {
    bool frame_ok = true;
    for (clip::ContactPoint point : kContactPoints) {
      if (f.contacts[static_cast<int>(point)] != 1.0f) continue;
      ++result.labels;
      if (ContactSupported(scene, f, point, scale, floor_height)) {
        ++result.consistent;
      } else {
        frame_ok = false;
      }
    }
    if (!frame_ok) ++result.frames;
  }
  return result;
}

size_t ConfirmContacts(const scene::Scene& scene, clip::Clip* clip, float floor_height) {
  size_t dropped = 0;
  const float scale = clip->proportions.height / kReferenceHeight;
  for (clip::Frame& f : clip->frames) {
    for (clip::ContactPoint point : kContactPoints) {
      float& label = f.contacts[static_cast<int>(point)];
      if (label == 1.0f && !ContactSupported(scene, f, point, scale, floor_height)) {
        label = 0.0f;
        ++dropped;
      }
    }
  }
  return dropped;
}

ContactConsistency PoolContacts(absl::Span<const ContactConsistency> clips) {
  ContactConsistency pooled;
  for (const ContactConsistency& c : clips) {
    pooled.labels += c.labels;
    pooled.consistent += c.consistent;
    pooled.frames += c.frames;
  }
  return pooled;
}

}  // namespace samp::studio
