#include "core/motion/foot_contact.h"

#include <algorithm>
#include <cmath>

namespace samp::motion {
namespace {

using skeleton::Joint;
using skeleton::Limb;

struct Leg {
  Limb limb;
  Joint hip, knee, ankle, ball;
  clip::ContactPoint contact;
};
// Side 0 is the left leg, 1 the right (FootContact::locked).
constexpr std::array<Leg, 2> kLegs = {{
    {Limb::kLeftLeg, Joint::kLeftHip, Joint::kLeftKnee, Joint::kLeftAnkle, Joint::kLeftFoot,
     clip::ContactPoint::kLeftAnkle},
    {Limb::kRightLeg, Joint::kRightHip, Joint::kRightKnee, Joint::kRightAnkle, Joint::kRightFoot,
     clip::ContactPoint::kRightAnkle},
}};

int I(Joint joint) { return skeleton::Index(joint); }

using geometry::HorizontalDistance;

// The direction the knee bends toward: its offset from the hip-ankle line,
// so that IK keeps the bend plane the network chose. A straight leg falls
// back to the body's forward (knees bend forward).
Vec3 KneePole(const skeleton::GlobalPose& g, const Leg& leg) {
  const Vec3 hip = g.positions[I(leg.hip)];
  const Vec3 knee = g.positions[I(leg.knee)];
  const Vec3 ankle = g.positions[I(leg.ankle)];
  const Vec3 axis = ankle - hip;
  const float n2 = axis.squaredNorm();
  Vec3 off = knee - hip;
  if (n2 > 1e-8f) off -= (off.dot(axis) / n2) * axis;
  if (off.norm() > 1e-3f) return off.normalized();
  return g.rotations[I(Joint::kPelvis)] * Vec3::UnitZ();
}

// The lowest height at or above `p.y()` that is `clearance` above the
// surface under it. Raising a joint out of one solid can put it into
// another above (a bed's frame under its mattress), so the surface is
// asked again at each new height, a few times.
float ClearedHeight(SurfaceHeight surface, Vec3 p, float clearance) {
  constexpr int kMaxRaises = 4;
  for (int i = 0; i < kMaxRaises; ++i) {
    const float want = surface(p) + clearance;
    if (p.y() >= want) break;
    p.y() = want;
  }
  return p.y();
}

}  // namespace

void FootContact::Reset() {
  feet_ = {};
  lift_ = 0.0f;
}

void FootContact::Shift(const Vec3& offset) {
  for (Foot& foot : feet_) {
    foot.lock += offset;
    foot.lock_ball += offset;
    foot.last_ankle += offset;
  }
}

void FootContact::Apply(const skeleton::Skeleton& sk, const clip::ContactLabels& contacts,
                        bool grounded, float dt, SurfaceHeight surface, SurfaceExit exit,
                        skeleton::Pose* pose) {
  const float ankle_height = sk.ankle_height();
  const float ball_height = sk.foot_height();
  skeleton::GlobalPose g = skeleton::ForwardKinematics(sk, *pose);

  // 1. Body height from the feet in contact.
  float want = 0.0f;
  bool any = false;
  if (grounded) {
    for (const Leg& leg : kLegs) {
      if (contacts[static_cast<size_t>(leg.contact)] < options_.lock_on) continue;
      const Vec3& ankle = g.positions[I(leg.ankle)];
      const float deficit = surface(ankle) + ankle_height - ankle.y();
      want = any ? std::max(want, deficit) : deficit;
      any = true;
    }
    // In flight (running) no foot says where the ground is: keep the
    // correction rather than drop the body.
    want = any ? std::clamp(want, -options_.max_lower, options_.max_lift) : lift_;
  }
  lift_ += options_.lift_rate * (want - lift_);
  if (std::fabs(lift_) > 1e-5f) {
    pose->root_position.y() += lift_;
    skeleton::ForwardKinematics(sk, *pose, &g);
  }

  // 2-4. Locks, the surface, IK.
  for (size_t side = 0; side < kLegs.size(); ++side) {
    const Leg& leg = kLegs[side];
    Foot& foot = feet_[side];
    const Vec3 ankle = g.positions[I(leg.ankle)];
    const Vec3 ball = g.positions[I(leg.ball)];
    const float label = contacts[static_cast<size_t>(leg.contact)];
    const float speed =
        foot.has_last && dt > 0.0f ? HorizontalDistance(ankle, foot.last_ankle) / dt : 0.0f;
    foot.last_ankle = ankle;
    foot.has_last = true;
    if (!foot.locked && label > options_.lock_on && speed < options_.max_lock_speed) {
      foot.locked = true;
      // A foot still blending out of its last lock lands where it is shown.
      foot.lock = foot.weight > 0.0f ? Vec3(ankle + foot.weight * (foot.lock - ankle)) : ankle;
      foot.lock_ball =
          foot.weight > 0.0f ? Vec3(ball + foot.weight * (foot.lock_ball - ball)) : ball;
    } else if (foot.locked && label < options_.lock_off) {
      foot.locked = false;
    } else if (foot.locked) {
      // The network slides the whole body (a shuffle it labels as
      // contact): the lock is dragged along to max_drift behind its ankle,
      // so the shown foot glides as the network's does. Letting go here
      // and locking again the next frame stepped the foot by a sixth of
      // the drift every other frame.
      const float drift = HorizontalDistance(ankle, foot.lock);
      if (drift > options_.max_drift) {
        const float pull = 1.0f - options_.max_drift / drift;
        const Vec3 move(pull * (ankle.x() - foot.lock.x()), 0.0f,
                        pull * (ankle.z() - foot.lock.z()));
        foot.lock += move;
        foot.lock_ball += move;
      }
    }
    const float step = foot.locked ? 1.0f / static_cast<float>(options_.blend_in_frames)
                                   : -1.0f / static_cast<float>(options_.blend_out_frames);
    foot.weight = std::clamp(foot.weight + step, 0.0f, 1.0f);

    Vec3 target = ankle;
    if (foot.weight > 0.0f) {
      target.x() += foot.weight * (foot.lock.x() - ankle.x());
      target.z() += foot.weight * (foot.lock.z() - ankle.z());
    }
    // Out of a solid's side: by the ankle's own way out, then the ball's.
    target += exit(target);
    target += exit(ball + (target - ankle));
    // A ball that pitching the ankle cannot lift clear (toes in a sofa's
    // armrest) lifts the ankle with it, then the ankle clears its own.
    const Vec3 ball_at = ball + (target - ankle);
    const float ball_clear = ClearedHeight(surface, ball_at, options_.min_ball_share * ball_height);
    const float pitch_reach = options_.max_ball_rise * (ball - ankle).norm();
    target.y() = std::max(target.y(), ball_clear - pitch_reach);
    target.y() = ClearedHeight(surface, target, options_.min_ankle_share * ankle_height);
    if ((target - ankle).squaredNorm() > 1e-8f) {
      skeleton::SolveTwoBoneIk(sk, leg.limb, target, KneePole(g, leg), pose);
      skeleton::ForwardKinematics(sk, *pose, &g);
    }

    // A locked foot keeps its heading: the ankle turns about the vertical
    // so that the ball's horizontal direction is the lock's (blended).
    if (foot.weight > 0.0f) {
      const Vec3 a = g.positions[I(leg.ankle)];
      const Vec3 now(g.positions[I(leg.ball)].x() - a.x(), 0.0f,
                     g.positions[I(leg.ball)].z() - a.z());
      const Vec3 locked(foot.lock_ball.x() - foot.lock.x(), 0.0f,
                        foot.lock_ball.z() - foot.lock.z());
      if (now.norm() > 1e-3f && locked.norm() > 1e-3f) {
        const float yaw = std::atan2(now.cross(locked).y(), now.dot(locked));
        const geometry::Quat turn(Eigen::AngleAxisf(foot.weight * yaw, Vec3::UnitY()));
        const geometry::Quat global = (turn * g.rotations[I(leg.ankle)]).normalized();
        pose->local_rotations[I(leg.ankle)] =
            (g.rotations[I(leg.knee)].conjugate() * global).normalized();
        skeleton::ForwardKinematics(sk, *pose, &g);
      }
    }

    // The ball clears the surface: pitch the ankle about the axis that
    // lifts the ankle-to-ball bone, keeping its horizontal heading.
    const Vec3 a = g.positions[I(leg.ankle)];
    const Vec3 b = g.positions[I(leg.ball)];
    const float floor_b = ClearedHeight(surface, b, options_.min_ball_share * ball_height);
    if (b.y() < floor_b) {
      const Vec3 bone = b - a;
      const float length = bone.norm();
      const float dy = floor_b - a.y();
      const Vec3 flat(bone.x(), 0.0f, bone.z());
      if (length > 1e-4f && std::fabs(dy) < length && flat.norm() > 1e-4f) {
        const Vec3 raised =
            flat.normalized() * std::sqrt(length * length - dy * dy) + Vec3(0.0f, dy, 0.0f);
        const geometry::Quat swing = geometry::Quat::FromTwoVectors(bone, raised);
        const geometry::Quat global = (swing * g.rotations[I(leg.ankle)]).normalized();
        const geometry::Quat& parent = g.rotations[I(leg.knee)];
        pose->local_rotations[I(leg.ankle)] = (parent.conjugate() * global).normalized();
        skeleton::ForwardKinematics(sk, *pose, &g);
      }
    }

    // A ball that the turns above left inside a solid's side takes the foot
    // out with it (IK keeps the ankle's rotation, so the foot moves whole).
    const Vec3 ball_out = exit(g.positions[I(leg.ball)]);
    if (ball_out.squaredNorm() > 0.0f) {
      skeleton::SolveTwoBoneIk(sk, leg.limb, g.positions[I(leg.ankle)] + ball_out, KneePole(g, leg),
                               pose);
      skeleton::ForwardKinematics(sk, *pose, &g);
    }
  }
}

}  // namespace samp::motion
