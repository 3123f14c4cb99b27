// The contact stage after MotionNet (docs/method.md, "The contact stage"):
// leg IK on each frame's pose so that a foot labelled in contact stays where
// it landed and no foot joint goes under the surface below it. MotionNet
// predicts positions relative to the root and drifts: left alone its feet
// slide through the stance and sink into the floor as the pelvis sinks.
//
// Per frame, on the pose in joint space (skeleton::Pose):
//   1. Body height: while the body stands on its feet, the pelvis is raised
//      (or lowered, a little) so that the feet in contact stand at their
//      flat-foot height on the surface, smoothed over a few frames.
//   2. Locks: a foot whose ankle contact label rises above lock_on while it
//      moves slower than max_lock_speed is locked where it is; the lock is
//      let go when the label falls below lock_off, and dragged along to
//      stay within max_drift of the network's ankle (a network gliding the
//      body with its feet in contact glides the shown feet as smoothly,
//      never faster than its own). The IK target blends into a lock
//      over blend_in_frames and out of it over blend_out_frames, so no lock
//      pops the foot by more than the motion itself moves it.
//   3. Surface: the ankle is kept at least min_ankle_share of its flat-foot
//      height above the surface under it, the ball (foot joint) half its own
//      (pitching the ankle, and lifting it where pitching cannot); a foot
//      deep inside furniture's side is first moved out through it.
//   4. Two-bone IK (skeleton::SolveTwoBoneIk) moves each ankle to its target
//      with the knee in the plane it already bends in; a locked foot's ankle
//      then turns so that the ball points where it was at the lock (the
//      whole foot stays put, not only the ankle), and the ankle pitches so
//      that the ball clears the surface.
//
// Thread safety: one FootContact belongs to one character (one thread at a
// time). No allocation.
#ifndef SAMP_CORE_MOTION_FOOT_CONTACT_H_
#define SAMP_CORE_MOTION_FOOT_CONTACT_H_

#include <array>

#include "absl/functional/function_ref.h"
#include "core/clip/clip.h"
#include "core/geometry/geometry.h"
#include "core/skeleton/skeleton.h"

namespace samp::motion {

using geometry::Vec3;

struct FootContactOptions {
  float lock_on = 0.6f;           // contact label that locks a foot [Limit: 0 .. 1]
  float lock_off = 0.4f;          // and that lets it go (< lock_on)
  float max_lock_speed = 1.0f;    // [Units: m/s] a faster foot is swinging, not landing
  float max_drift = 0.2f;         // [Units: m] the farthest a lock trails the network's ankle
  int blend_in_frames = 3;        // [Limit: >= 1]
  int blend_out_frames = 6;       // [Limit: >= 1]
  float min_ankle_share = 0.85f;  // of the flat-foot ankle height, above the surface
  float min_ball_share = 0.5f;    // of the flat-foot ball height
  // The most the ankle's pitch may raise the ball above the ankle, as a
  // share of the ankle-ball bone (sin 45 deg); a ball needing more lifts
  // the ankle too.
  float max_ball_rise = 0.7f;
  float max_lift = 0.2f;    // [Units: m] body height correction, up
  float max_lower = 0.05f;  // [Units: m] and down
  float lift_rate = 0.35f;  // share of the remaining correction per frame
};

// The height of the surface a foot joint at `p` must stay above (world y,
// metres): the floor, or the top of furniture the joint is inside.
using SurfaceHeight = absl::FunctionRef<float(const Vec3& p)>;
// The horizontal move that takes a foot joint at `p` out of furniture it
// is inside with no top near above it (a toe in a sofa's base, whose way
// out is its side); zero where there is none.
using SurfaceExit = absl::FunctionRef<Vec3(const Vec3& p)>;

class FootContact {
 public:
  explicit FootContact(const FootContactOptions& options = {}) : options_(options) {}

  // Corrects `pose` (in/out) as described at the top of this file.
  // `contacts` are the frame's labels (clip::ContactPoint order);
  // `grounded` is whether the body stands on its feet (false seated or
  // lying: the pelvis is then left where it is and the height correction
  // relaxes to 0); `dt` the frame time in seconds.
  void Apply(const skeleton::Skeleton& skeleton, const clip::ContactLabels& contacts, bool grounded,
             float dt, SurfaceHeight surface, SurfaceExit exit, skeleton::Pose* pose);

  // Forgets locks and the height correction (a teleport, a new start).
  void Reset();
  // Moves the locks by `offset` (the whole body was moved, e.g. out of a
  // wall), so that a locked foot moves with it.
  void Shift(const Vec3& offset);

  // For tests and measurements: whether the left (0) or right (1) foot is
  // locked, and the current body height correction in metres.
  bool locked(int side) const { return feet_[static_cast<size_t>(side)].locked; }
  float lift() const { return lift_; }

 private:
  struct Foot {
    bool locked = false;
    Vec3 lock = Vec3::Zero();       // the ankle's locked horizontal place (y unused)
    Vec3 lock_ball = Vec3::Zero();  // the ball's, at the same moment
    float weight = 0.0f;            // how far the target has blended into the lock
    Vec3 last_ankle = Vec3::Zero();
    bool has_last = false;
  };
  FootContactOptions options_;
  std::array<Foot, 2> feet_;
  float lift_ = 0.0f;
};

}  // namespace samp::motion

#endif  // SAMP_CORE_MOTION_FOOT_CONTACT_H_
