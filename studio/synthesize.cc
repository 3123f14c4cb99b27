// Stage 3 of the locomotion pipeline: poses by IK, and the labels
// (studio/locomotion.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "studio/labels.h"
#include "studio/locomotion.h"
#include "studio/locomotion_internal.h"

namespace samp::studio {
namespace {

using internal::Clamp01;
using internal::Forward;
using internal::kDeg;
using internal::kGravity;
using internal::kPi;
using internal::Left;
using internal::Lerp;
using internal::SmoothStep;
using skeleton::Joint;
using skeleton::Limb;
using skeleton::Pose;
using skeleton::Quat;
using skeleton::Vec3;

constexpr float kTwoPi = 2.0f * kPi;

Quat AxisAngle(float radians, const Vec3& axis) { return Quat(Eigen::AngleAxisf(radians, axis)); }
Quat Yaw(float radians) { return AxisAngle(radians, Vec3::UnitY()); }
// Rotations about the character's own axes (x = left, z = forward):
// positive pitch leans forward, positive roll lifts the left side.
Quat Pitch(float radians) { return AxisAngle(radians, Vec3::UnitX()); }
Quat Roll(float radians) { return AxisAngle(radians, Vec3::UnitZ()); }

// Slow, smooth noise in about [-1, 1]: three sines of random frequency and
// phase, for the idle wander of head and arms.
class Wander {
 public:
  Wander() = default;
  explicit Wander(SeededRandom* random) {
    for (Wave& w : waves_) {
      w.frequency = random->Uniform(0.07f, 0.35f);
      w.phase = random->Uniform(0.0f, kTwoPi);
      w.amplitude = random->Uniform(0.2f, 0.5f);
    }
  }
  float At(float t) const {
    float sum = 0.0f;
    for (const Wave& w : waves_) sum += w.amplitude * std::sin(kTwoPi * w.frequency * t + w.phase);
    return sum;
  }

 private:
  struct Wave {
    float frequency = 0.0f, phase = 0.0f, amplitude = 0.0f;
  };
  std::array<Wave, 3> waves_ = {};
};

// How far the pelvis stands below its rest height: knees a little
// unlocked, about kStandingKneeDeg. [Units: m, deg]
constexpr float kStandingDrop = 0.006f;
constexpr float kStandingKneeDeg = 12.0f;
// The straightest a stance leg gets: no pelvis is higher than its planted
// legs reach with this knee. [Units: deg]
constexpr float kStraightKneeDeg = 3.0f;
// The most a runner's stance knee bends as the leg takes the weight (real
// runners: about 40-45). [Units: deg]
constexpr float kRunDeepestKneeDeg = 40.0f;
// How far the heel is behind the ankle, as a share of the ankle-to-ball
// distance.
constexpr float kHeelBack = 0.35f;
// A planted heel may rise from this share of the stance on, at most
// kMaxHeelPitch. [Units: rad]
constexpr float kHeelOff = 0.55f;
constexpr float kMaxHeelPitch = 75.0f * kDeg;
// The least height of a swinging ball above the floor while it travels:
// lower and moving, it would read as a foot skimming the floor. [Units: m]
constexpr float kSwingClearance = 0.052f;
// A foot slower than this over the floor is not skimming it. [Units: m/s]
constexpr float kCrawlSpeed = 0.45f;
// The shortest a landed foot takes to roll flat about its heel. [Units: s]
constexpr float kMinRollSeconds = 0.13f;
// The fastest a swinging foot travels over the ground, walking and
// running (real walkers' feet reach about 4-5.5 m/s, runners' about 8).
// [Units: m/s]
constexpr float kMaxWalkSwingSpeed = 6.6f;
constexpr float kMaxRunSwingSpeed = 7.6f;
// The share of the forward lean of sitting down and rising that the pelvis
// takes (tilting at the hips) while it is up; the spine bends the rest.
constexpr float kPelvisLeanShare = 0.5f;

// A key of a smooth curve through (x, y) points: `Keyed` eases between
// neighbouring keys (flat at each key), holding the end values outside.
struct Key {
  float x, y;
};
template <size_t N>
float Keyed(const std::array<Key, N>& keys, float x) {
  if (x <= keys[0].x) return keys[0].y;
  for (size_t k = 1; k < N; ++k) {
    if (x <= keys[k].x) {
      return Lerp(keys[k - 1].y, keys[k].y,
                  SmoothStep((x - keys[k - 1].x) / (keys[k].x - keys[k - 1].x)));
    }
  }
  return keys[N - 1].y;
}

// Where a foot is and how it is turned, for the leg IK.
struct FootTarget {
  Vec3 ankle;
  Quat foot;  // the ankle joint's world rotation
  Quat toes;  // the foot (ball) joint's world rotation
};

class Synthesizer {
 public:
  Synthesizer(const RootMotion& root, const Footsteps& steps, const LocomotionStyle& style,
              const skeleton::Skeleton& sk, const LocomotionScript& script)
      : root_(root), steps_(steps), style_(style), sk_(sk), floor_(script.floor_height) {
    SeededRandom random(style.wander_seed);
    for (Wander& w : wander_) w = Wander(&random);
    shift_phase_ = random.Uniform(0.0f, kTwoPi);
    breath_phase_ = random.Uniform(0.0f, kTwoPi);
    const float dt = 1.0f / root.frame_rate;
    std::vector<float> stepping(root.samples.size());
    for (size_t i = 0; i < stepping.size(); ++i) stepping[i] = steps.frames[i].stepping ? 1 : 0;
    activity_ = internal::Blur(stepping, 0.25f / dt);
    const Vec3 ball = sk.RestOffset(Joint::kLeftFoot);
    ball_offset_ = Vec3(0.0f, ball.y(), ball.z());
    // How long each swing really lasts and how far the foot really goes
    // (the plan changes as the gait speeds up or slows down during it).
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const size_t n = root.samples.size();
      swing_seconds_[side].assign(n, 1.0f);
      swing_distance_[side].assign(n, 0.0f);
      for (size_t a = 0; a < n;) {
        if (FootOf(a, left).planted) {
          ++a;
          continue;
        }
        size_t b = a;
        while (b < n && !FootOf(b, left).planted) ++b;
        const Vec2 from = FootOf(a, left).plant;
        const Vec2 to = b < n ? FootOf(b, left).plant : FootOf(n - 1, left).next_plant;
        // The swing's progress may run faster in some frames than others (the
        // gait speeding up or slowing down): its duration at the fastest rate.
        float fastest = 1.0f / static_cast<float>(b - a + 1);
        for (size_t k = a; k < b; ++k) {
          const float previous = k == a ? 0.0f : FootOf(k - 1, left).swing_progress;
          fastest = std::max(fastest, FootOf(k, left).swing_progress - previous);
        }
        for (size_t k = a; k < b; ++k) {
          swing_seconds_[side][k] = std::min(static_cast<float>(b - a) * dt, dt / fastest);
          swing_distance_[side][k] = (to - from).norm();
        }
        a = b;
      }
    }
    // The heel: on the floor below the ankle, a little behind it.
    heel_offset_ = Vec3(0.0f, -sk.ankle_height(), -kHeelBack * ball.z());
  }

  clip::Clip Run(const LocomotionScript& script) {
    const size_t n = root_.samples.size();
    height_ = CarriedHeights();

    clip::Clip clip;
    clip.proportions = sk_.proportions();
    clip.frame_rate = root_.frame_rate;
    clip.sequence_id = script.sequence_id;
    clip.frames.resize(n);
    std::vector<clip::Action> hard(n);
    std::vector<LabelHints> hints(n);
    for (size_t i = 0; i < n; ++i) {
      const Pose pose = PoseAt(i);
      clip::Frame& f = clip.frames[i];
      f.joints = skeleton::ForwardKinematics(sk_, pose);
      f.root = skeleton::RootFrame(f.joints, floor_);
      hard[i] = HardAction(i);
      hints[i] = Hints(i, f.joints);
    }
    LabelOptions labels;
    labels.floor_height = floor_;
    LabelClip(hard, hints, sk_, labels, &clip);
    return clip;
  }

 private:
  float Time(size_t i) const { return static_cast<float>(i) / root_.frame_rate; }
  const FootState& FootOf(size_t i, bool left) const {
    return left ? steps_.frames[i].left : steps_.frames[i].right;
  }

  clip::Action HardAction(size_t i) const {
    const int index = root_.samples[i].interaction;
    if (index >= 0) {
      const InteractionSpan& span = root_.interactions[static_cast<size_t>(index)];
      if (i >= span.lie_begin && i < span.getup_end) return clip::Action::kLieDown;
      if (i >= span.sit_begin) return clip::Action::kSit;
    }
    if (!steps_.frames[i].stepping) return clip::Action::kIdle;
    return root_.samples[i].run_weight >= 0.5f ? clip::Action::kRun : clip::Action::kWalk;
  }

  // Contacts with the furniture, and the interaction goal and target, from
  // the span a frame belongs to: the goal is the seated (or lying) pelvis
  // from the approach until halfway up again, the object stays targeted
  // until the character is nearly upright.
  LabelHints Hints(size_t i, const skeleton::GlobalPose& joints) const {
    LabelHints h;
    const SitBlend sit = BlendAt(i);
    if (sit.span == nullptr) return h;
    const InteractionSpan& span = *sit.span;
    const bool lie = span.kind == Move::Kind::kLie;
    const float surface = span.target.surface_height;
    h.pelvis_contact = sit.down >= 0.97f;
    // A hand rests where PlaceHands put it on a surface: the seat (as the
    // style or as support once the pelvis is over the seat), an armrest, or
    // the mattress lying; and its wrist is at that surface's height.
    const bool on_armrests =
        span.sit_style.hands == SitHands::kArmrests && span.target.armrest_height > 0.0f;
    const float rest_height = on_armrests && sit.settle > 0.95f && sit.support <= 0.8f
                                  ? span.target.armrest_height
                                  : surface;
    auto on_surface = [&](Joint wrist) {
      return std::fabs(joints.positions[skeleton::Index(wrist)].y() - rest_height) < 0.09f &&
             ((sit.support > 0.8f && sit.back > 0.9f) ||
              (sit.settle > 0.95f && (span.sit_style.hands == SitHands::kSeat || on_armrests)) ||
              sit.lie > 0.95f);
    };
    h.left_wrist_contact = on_surface(Joint::kLeftWrist);
    h.right_wrist_contact = on_surface(Joint::kRightWrist);
    const size_t goal_end = span.rise_begin + (span.end - span.rise_begin) / 2;
    if (i < goal_end) {
      clip::Goal goal;
      goal.position = span.target.goal_position;
      goal.forward = span.target.goal_forward;
      goal.action = {0, 0, 0, 0, 0};
      goal.action[static_cast<int>(lie ? clip::Action::kLieDown : clip::Action::kSit)] = 1.0f;
      h.goal = goal;
    }
    if (i < span.rise_begin + 3 * (span.end - span.rise_begin) / 4) {
      h.target = clip::TargetObject{span.target.object_id, span.target.object_transform};
    }
    return h;
  }

  // How much a moving gait shows (bob, sway, hip rotation): 0 standing.
  float Gait(size_t i) const { return activity_[i] * SmoothStep(root_.samples[i].speed / 0.8f); }

  // ---- pelvis ----

  struct Pelvis {
    Vec3 position;
    Quat rotation;
    float twist;  // yaw relative to the heading (hip rotation)
    float list;   // roll of the gait (the swing side drops)
  };

  // The pelvis before the legs carry it: placed over the route (sway,
  // idle weight shift, lean into turns) and turned (hip rotation, list),
  // at its standing height, the knees a little unlocked.
  Pelvis StandingPelvis(size_t i) const {
    const RootSample& r = root_.samples[i];
    const GaitFrame& g = steps_.frames[i];
    const float t = Time(i);
    const float v = r.speed;
    const float w = r.run_weight;
    const float gait = Gait(i);
    const float idle = 1.0f - activity_[i];
    const double phase = g.phase;

    // Sway toward the stance foot (the left is planted around phase 0.3),
    // a few centimetres each way walking (more when slow), little running.
    const float sway_factor = Lerp(0.8f, 1.3f, Clamp01((style_.sway - 0.6f) / 0.8f));
    const float gait_sway = gait * sway_factor *
                            Lerp(0.044f - 0.008f * std::min(v, 1.8f), 0.008f, w) *
                            std::sin(kTwoPi * static_cast<float>(phase - 0.05));
    // Idle: a slow weight shift from foot to foot.
    const float shift = idle * style_.idle_shift * 0.03f *
                        std::sin(kTwoPi * t / style_.idle_shift_period_s + shift_phase_);
    // Lean into turns: the body tilts toward the centre of the curve.
    const float turn_lean = 0.6f * std::atan(v * r.yaw_rate / kGravity);
    const float hip_height = sk_.RestPosition(Joint::kPelvis).y();
    const float lateral = gait_sway + shift + hip_height * std::tan(turn_lean) * 0.5f;

    Pelvis p;
    const Vec2 ground = r.position + lateral * Left(r.yaw);
    p.position = Vec3(ground.x(), floor_ + hip_height - kStandingDrop, ground.y());
    // Hip rotation: the left hip is forward at left heel strike (phase 0).
    p.twist = -gait * style_.hip_rotation * Lerp(5.0f, 7.0f, w) * kDeg *
              std::cos(kTwoPi * static_cast<float>(phase));
    p.list = gait * style_.hip_rotation * Lerp(3.0f, 2.0f, w) * kDeg *
                 std::sin(kTwoPi * static_cast<float>(phase - 0.05)) -
             idle * shift * 1.2f;  // the unloaded side drops while idling
    // The pelvis itself tilts little (its tilt eats into hip extension);
    // the trunk's lean is the spine's.
    const float pitch = 1.0f * kDeg + 0.5f * std::atan(r.acceleration / kGravity);
    p.rotation = Yaw(r.yaw + p.twist) * Pitch(pitch) * Roll(p.list - turn_lean);
    return p;
  }

  // The pelvis as the stance legs carry it (pass 1's height).
  Pelvis PelvisAt(size_t i) const {
    Pelvis p = StandingPelvis(i);
    p.position.y() = height_[i];
    return p;
  }

  // ---- the stance legs carry the pelvis ----

  // The knee flexion a planted leg has at `stance` (its stance progress,
  // 0 at heel strike, 1 at toe-off), as real gait has it: walking, a
  // little bent at heel strike, more as it takes the weight, nearly
  // straight from mid-stance until the heel rises, then bending for
  // push-off; running, most bent at mid-stance. Standing: unlocked.
  // [Units: rad]
  float StanceKnee(size_t i, float stance) const {
    const RootSample& r = root_.samples[i];
    // The style's bob deepens the loading dip.
    const float loading = Lerp(32.0f, 42.0f, Clamp01((style_.bob - 0.7f) / 0.6f));
    const std::array<Key, 6> walk = {
        Key{0.0f, 22.0f}, Key{0.18f, loading}, Key{0.45f, style_.stance_knee_deg},
        Key{0.75f, 5.0f}, Key{0.88f, 6.0f},    Key{1.0f, 42.0f}};
    const float run_loading = Lerp(32.0f, 42.0f, Clamp01((style_.bob - 0.7f) / 0.6f));
    const std::array<Key, 3> run = {Key{0.0f, 24.0f}, Key{0.4f, run_loading}, Key{1.0f, 6.0f}};
    const float moving = Lerp(Keyed(walk, stance), Keyed(run, stance), r.run_weight);
    return Lerp(kStandingKneeDeg, moving, Gait(i)) * kDeg;
  }

  // Hip to ankle with the knee bent `knee` (radians).
  float LegSpan(float knee) const {
    const float a = sk_.BoneLength(Joint::kLeftKnee);
    const float b = sk_.BoneLength(Joint::kLeftAnkle);
    return std::sqrt(a * a + b * b + 2.0f * a * b * std::cos(knee));
  }

  // Pass 1: the pelvis height per frame. A planted leg before heel-off
  // carries it: the pelvis is as high as that leg reaches its foot with the
  // knee StanceKnee gives it, so it vaults over a nearly straight leg. Past
  // heel-off (walking or running) the heel rises as the leg needs
  // (HeelPitchForKnee), so such a leg only bounds the height by its reach
  // with the heel fully up; while no leg carries it (terminal stance into
  // the next heel strike) the pelvis eases from the height before to the
  // height after. Smoothed so that it stays at or below what each frame
  // allows (a min filter, then a narrower blur). Running, it bounces
  // instead (Bounce), between the knee at its deepest
  // (kRunDeepestKneeDeg) and the stance legs straight.
  std::vector<float> CarriedHeights() const {
    const size_t n = root_.samples.size();
    std::vector<float> upper(n, 0.0f), carried(n, 0.0f), reach(n, 0.0f), deepest(n, 0.0f);
    std::vector<bool> is_carried(n, false);
    const float straight_leg = LegSpan(kStraightKneeDeg * kDeg);
    const float deep_leg = LegSpan(kRunDeepestKneeDeg * kDeg);
    for (size_t i = 0; i < n; ++i) {
      const Pelvis p = StandingPelvis(i);
      // Standing, the knees stay unlocked; moving, they may straighten.
      upper[i] = p.position.y() + Gait(i) * kStandingDrop;
      carried[i] = upper[i];
      // In flight nothing holds the pelvis down (Bounce throws it).
      reach[i] = std::numeric_limits<float>::infinity();
      deepest[i] = -reach[i];
      for (int side = 0; side < 2; ++side) {
        const bool left = side == 0;
        const FootState& s = FootOf(i, left);
        if (!s.planted) continue;
        const bool heel_free = s.stance_progress > kHeelOff && Gait(i) >= 0.5f;
        const Joint hip_joint = left ? Joint::kLeftHip : Joint::kRightHip;
        const Vec3 hip_offset = p.rotation * sk_.RestOffset(hip_joint);
        // The hip's horizontal distance to a foot, and the pelvis's height
        // when a leg `leg` long reaches that foot from there.
        const auto across = [&](const Vec3& foot) {
          return std::hypot(p.position.x() + hip_offset.x() - foot.x(),
                            p.position.z() + hip_offset.z() - foot.z());
        };
        const auto height_over = [&](const Vec3& foot, float distance, float leg) {
          return foot.y() - hip_offset.y() +
                 std::sqrt(std::max(0.0f, leg * leg - distance * distance));
        };
        const Vec3 ankle =
            FootTargetAt(i, left, heel_free ? kMaxHeelPitch : StancePitch(i, left)).ankle;
        const float horizontal = across(ankle);
        reach[i] = std::min({reach[i], upper[i], height_over(ankle, horizontal, straight_leg)});
        // Measured with the heel down: a low pelvis lowers a rising heel
        // before it bends the knee further.
        const Vec3 heel_down =
            heel_free ? FootTargetAt(i, left, StancePitch(i, left)).ankle : ankle;
        const float under = heel_free ? across(heel_down) : horizontal;
        if (under < deep_leg) {
          deepest[i] = std::max(deepest[i], height_over(heel_down, under, deep_leg));
        }
        const float span = LegSpan(StanceKnee(i, s.stance_progress));
        // Out of reach at that knee: the heel rise must do it.
        if (horizontal >= 0.99f * span) continue;
        const float height =
            ankle.y() + std::sqrt(span * span - horizontal * horizontal) - hip_offset.y();
        if (heel_free) {
          upper[i] = std::min(upper[i], height);
        } else {
          carried[i] = std::min(carried[i], height);
          is_carried[i] = true;
        }
      }
    }
    std::vector<float> allowed(n, 0.0f);
    for (size_t i = 0; i < n; ++i) allowed[i] = std::min(upper[i], carried[i]);
    for (size_t i = 0; i < n;) {
      if (is_carried[i]) {
        ++i;
        continue;
      }
      size_t end = i;
      while (end < n && !is_carried[end]) ++end;
      if (i > 0 && end < n) {
        const float before = allowed[i - 1], after = allowed[end];
        const float frames = static_cast<float>(end - i + 1);
        for (size_t k = i; k < end; ++k) {
          const float u = static_cast<float>(k - i + 1);
          const float w = root_.samples[k].run_weight;
          allowed[k] =
              std::min(upper[k], Lerp(before, after, Lerp(SmoothStep(u / frames), u / frames, w)));
        }
      }
      i = end;
    }
    std::vector<float> lowest(n, 0.0f);
    constexpr int kRadius = 2;
    for (size_t i = 0; i < n; ++i) {
      lowest[i] = allowed[i];
      for (int k = -kRadius; k <= kRadius; ++k) {
        const int j = std::clamp(static_cast<int>(i) + k, 0, static_cast<int>(n) - 1);
        lowest[i] = std::min(lowest[i], allowed[static_cast<size_t>(j)]);
      }
    }
    std::vector<float> height = internal::Blur(lowest, 1.2f);
    for (size_t i = 0; i < n; ++i) height[i] = std::min(height[i], allowed[i]);
    // Running: the pelvis bounces about the line through the heights the
    // stance legs give it at each touchdown and toe-off (a min filter
    // would flatten a runner's short stance to its lowest point).
    RunningBounce run = Bounce(allowed);
    for (size_t i = 0; i < n; ++i) run.height[i] = std::max(run.height[i], deepest[i]);
    run.height = internal::Blur(run.height, 1.0f);
    for (size_t i = 0; i < n; ++i) {
      height[i] = std::min(Lerp(height[i], run.height[i], run.weight[i]), reach[i]);
    }
    return height;
  }

  // A runner's body moves as a mass on a spring: in flight it falls freely;
  // in stance the leg pushes with a force that rises and falls as a half
  // sine, whose impulse carries the body's weight over the whole step
  // (stance and flight). Integrated over the run, this is the pelvis's
  // vertical oscillation: lowest at mid-stance, highest in mid-flight
  // (runners 3-15 cm, 5-10 running efficiently), about the line through
  // the heights `allowed` (CarriedHeights) gives at each touchdown and
  // toe-off, scaled by the style's bob. `weight` says how far each frame
  // is a run.
  struct RunningBounce {
    std::vector<float> height;  // [Units: m] the pelvis's
    std::vector<float> weight;  // 0 walking .. 1 running
  };
  RunningBounce Bounce(const std::vector<float>& allowed) const {
    const size_t n = root_.samples.size();
    const float dt = 1.0f / root_.frame_rate;
    std::vector<bool> contact(n);
    for (size_t i = 0; i < n; ++i) {
      contact[i] = steps_.frames[i].left.planted || steps_.frames[i].right.planted;
    }
    // Frames [begin, end) of each run of equal `contact`.
    std::vector<std::pair<size_t, size_t>> spans;
    for (size_t i = 0; i < n;) {
      size_t end = i;
      while (end < n && contact[end] == contact[i]) ++end;
      spans.emplace_back(i, end);
      i = end;
    }
    std::vector<float> acceleration(n, 0.0f);
    for (size_t s = 0; s < spans.size(); ++s) {
      const auto [begin, end] = spans[s];
      if (!contact[begin]) {
        for (size_t k = begin; k < end; ++k) acceleration[k] = -kGravity;
        continue;
      }
      // The stance's share of the flights on either side of it.
      const auto flight = [&](size_t t) {
        return t < spans.size() ? static_cast<float>(spans[t].second - spans[t].first) * dt : 0.0f;
      };
      const float stance = static_cast<float>(end - begin) * dt;
      const float flights = 0.5f * (flight(s + 1) + (s > 0 ? flight(s - 1) : 0.0f));
      const float peak = kGravity * (stance + flights) * kPi / (2.0f * stance);
      for (size_t k = begin; k < end; ++k) {
        const float tau = (static_cast<float>(k - begin) + 0.5f) * dt;
        acceleration[k] = peak * std::sin(kPi * tau / stance) - kGravity;
      }
    }
    // Integrate twice, taking out the drift an uneven step leaves (about
    // a stride wide) after each integration.
    constexpr float kDriftSeconds = 0.4f;
    std::vector<float> velocity(n, 0.0f), offset(n, 0.0f);
    for (size_t i = 1; i < n; ++i) velocity[i] = velocity[i - 1] + acceleration[i - 1] * dt;
    std::vector<float> drift = internal::Blur(velocity, kDriftSeconds / dt);
    for (size_t i = 0; i < n; ++i) velocity[i] -= drift[i];
    for (size_t i = 1; i < n; ++i) offset[i] = offset[i - 1] + velocity[i - 1] * dt;
    drift = internal::Blur(offset, kDriftSeconds / dt);
    for (size_t i = 0; i < n; ++i) offset[i] -= drift[i];
    // The spring gives the body back at toe-off the height it took it at
    // touchdown: the leg extends (the heel rising as it must) to push off.
    std::vector<float> edge_height = allowed;
    for (const auto& [begin, end] : spans) {
      if (contact[begin]) edge_height[end - 1] = std::max(allowed[end - 1], allowed[begin]);
    }
    RunningBounce run;
    run.height.assign(n, 0.0f);
    for (size_t s = 0; s < spans.size(); ++s) {
      const auto [begin, end] = spans[s];
      // A stance spans its own first and last frames; a flight, the last
      // of the stance before and the first of the one after.
      const size_t first = contact[begin] || begin == 0 ? begin : begin - 1;
      const size_t last = contact[begin] || end == n ? end - 1 : end;
      for (size_t k = begin; k < end; ++k) {
        const float u =
            last > first ? static_cast<float>(k - first) / static_cast<float>(last - first) : 0.0f;
        run.height[k] = Lerp(edge_height[first], edge_height[last], u) +
                        style_.bob * (offset[k] - Lerp(offset[first], offset[last], u));
      }
    }
    // The bounce comes in as the run takes over (walking, both feet share
    // the load and `offset` means nothing).
    run.weight.assign(n, 0.0f);
    for (size_t i = 0; i < n; ++i) {
      const float w = root_.samples[i].run_weight;
      run.weight[i] = w * w * Gait(i);
    }
    run.weight = internal::Blur(run.weight, 0.1f / dt);
    return run;
  }

  // ---- feet ----

  // The foot's pitch on a planted foot (positive: heel up, about the ball;
  // negative: toes up, about the heel): walking, it lands on the heel toes
  // up and rolls flat over the first fifth of the stance (a runner lands
  // on the midfoot, a little heel up), stays flat until mid-stance, then
  // the heel rises ever faster toward toe-off.
  float StancePitch(size_t i, bool left) const {
    const FootState& s = FootOf(i, left);
    if (!s.planted) return 0.0f;
    const RootSample& r = root_.samples[i];
    const float w = r.run_weight;
    const float moving = Gait(i);
    // Flat by a fifth of the stance, and no sooner than kMinRollSeconds:
    // a quicker slap would sweep the ball forward over the floor.
    const GaitFrame& g = steps_.frames[i];
    const float stance_seconds = g.frequency > 0.0f ? g.duty / g.frequency : 1.0f;
    const float roll_share = std::max(0.2f, kMinRollSeconds / stance_seconds);
    const float roll = Lerp(1.0f - SmoothStep(s.stance_progress / roll_share), 1.0f, w);
    const float rise = std::max(0.0f, (s.stance_progress - 0.8f) / 0.2f);
    return moving * (StrikePitch(w) * roll +
                     style_.push_off * Lerp(70.0f, 40.0f, w) * kDeg * std::pow(rise, 1.5f));
  }

  // Past heel-off, while walking or running, a planted heel rises as far
  // as it takes for the knee to keep StanceKnee's flexion, so that the
  // trailing leg of double support pushes off instead of buckling: the
  // pitch (at least `pitch`, at most kMaxHeelPitch) at which the ankle is
  // that far from `hip`, by bisection (the ankle nears the hip as the heel
  // rises).
  float HeelPitchForKnee(size_t i, bool left, const Vec3& hip, float pitch) const {
    const FootState& s = FootOf(i, left);
    if (!s.planted || s.stance_progress <= kHeelOff || Gait(i) < 0.5f) return pitch;
    const float span = LegSpan(StanceKnee(i, s.stance_progress));
    auto distance = [&](float p) {
      return (FootPose(s.plant, s.plant_yaw, p, 0.0f).ankle - hip).norm();
    };
    if (distance(pitch) <= span) return pitch;
    if (distance(kMaxHeelPitch) >= span) return kMaxHeelPitch;
    float low = pitch, high = kMaxHeelPitch;
    for (int k = 0; k < 14; ++k) {
      const float middle = 0.5f * (low + high);
      (distance(middle) > span ? low : high) = middle;
    }
    return high;
  }

  // The pitch a foot lands with (see StancePitch).
  float StrikePitch(float run_weight) const {
    // Runners land anywhere from the heel (toes up) to the forefoot (heel
    // up); the style's heel strike walking says which.
    const float style = Clamp01((style_.heel_strike_deg - 25.0f) / 11.0f);
    return Lerp(-style_.heel_strike_deg - 4.0f, Lerp(16.0f, -12.0f, style), run_weight) * kDeg;
  }

  // A foot whose flat position has its ankle over `ankle_ground`, turned
  // `yaw`, raised `lift` and pitched `pitch`: positive raises the heel
  // about the ball, negative the toes about the heel, so that a planted
  // foot rolls without its contact sliding. The toes stay flat while the
  // heel is up (on the floor, bent at the ball) and turn with the foot
  // when the toes are up.
  FootTarget FootPose(const Vec2& ankle_ground, float yaw, float pitch, float lift) const {
    FootTarget t;
    t.foot = Yaw(yaw) * Pitch(pitch);
    t.toes = pitch >= 0.0f ? Yaw(yaw) : t.foot;
    const Vec3& pivot_offset = pitch >= 0.0f ? ball_offset_ : heel_offset_;
    const Vec3 flat_ankle(ankle_ground.x(), floor_ + sk_.ankle_height() + lift, ankle_ground.y());
    const Vec3 pivot = flat_ankle + Yaw(yaw) * pivot_offset;
    t.ankle = pivot - t.foot * pivot_offset;
    return t;
  }

  // The foot's pitch before limits: StancePitch while planted; in the
  // swing the lift-off pitch held a moment, relaxing to flat by mid-swing,
  // then turning to the strike pitch for landing.
  float BasePitch(size_t i, bool left) const {
    const FootState& s = FootOf(i, left);
    if (s.planted) return StancePitch(i, left);
    const float u = s.swing_progress;
    const float w = root_.samples[i].run_weight;
    const float strike = Gait(i) * StrikePitch(w);
    // The foot goes on rolling over the toes as it leaves the floor.
    const float liftoff = liftoff_pitch_[left ? 0 : 1];
    const float toe_off =
        std::max(liftoff, Gait(i) * style_.push_off * Lerp(64.0f, 40.0f, w) * kDeg);
    return Lerp(liftoff, toe_off, SmoothStep(u / 0.12f)) *
               (1.0f - SmoothStep((u - 0.12f) / 0.43f)) +
           strike * SmoothStep((u - 0.55f) / 0.4f);
  }

  FootTarget FootTargetAt(size_t i, bool left, float pitch) const {
    const FootState& s = FootOf(i, left);
    if (s.planted) return FootPose(s.plant, s.plant_yaw, pitch, 0.0f);
    const RootSample& r = root_.samples[i];
    const int side = left ? 0 : 1;
    const float u = s.swing_progress;
    const float w = r.run_weight;
    // The foot rises first and sets down last, travelling in between, so
    // it never moves fast near the floor. Walking, it clears the floor by
    // a few centimetres through the swing; a runner's foot kicks up
    // behind the body first and comes through later (the thigh stays
    // below level).
    // The foot travels over the middle of the swing (a walker's once it
    // has risen, a runner's in the middle 60 %), or over more of it where
    // that would be faster than the gait's kMax*SwingSpeed (a long stride
    // in a short swing); the travel's peak speed is 1.5 times its mean.
    const float base_start = Lerp(0.14f, 0.2f, w), base_window = Lerp(0.76f, 0.6f, w);
    const float distance = std::max(swing_distance_[side][i], (s.next_plant - s.plant).norm());
    const float fastest = Lerp(kMaxWalkSwingSpeed, kMaxRunSwingSpeed, w);
    const float window =
        std::clamp(1.5f * distance / (fastest * swing_seconds_[side][i]), base_window, 0.94f);
    const float start = Lerp(base_start, 0.03f, (window - base_window) / (0.94f - base_window));
    const float travel = SmoothStep((u - start) / window);
    const float yaw = Lerp(
        s.plant_yaw, s.plant_yaw + internal::WrapAngle(s.next_plant_yaw - s.plant_yaw), travel);
    const Vec2 ground = s.plant + travel * (s.next_plant - s.plant);
    // Walking, the foot comes down early onto its raised toes (BasePitch);
    // stepping on the spot, with the foot flat, it stays up longer.
    const float gait = Gait(i);
    const float walk_peak = Lerp(0.08f, 0.058f, gait) + 0.02f * (style_.swing_lift - 1.0f);
    const float walk_lift = walk_peak * SmoothStep(u / 0.16f) *
                            (1.0f - SmoothStep((u - Lerp(0.75f, 0.62f, gait)) / 0.25f));
    const float kick = Lerp(0.7f, 1.5f, Clamp01((style_.swing_lift - 0.85f) / 0.35f));
    // How early the heel kicks up: from the swing knee fold.
    const float kick_timing = Clamp01((style_.swing_knee - 0.8f) / 0.4f);
    // A runner's heel kicks up behind at once and comes through high; it
    // rises at most as fast as a straight ramp over the first 15 % of the
    // swing (a long kick in a short swing would otherwise jump).
    const float kick_peak = kick * (0.12f + 0.03f * r.speed);
    const float run_lift =
        kick_peak *
        std::min(
            u / 0.15f,
            std::pow(std::max(0.0f, std::sin(kPi * std::pow(u, Lerp(0.55f, 0.85f, kick_timing)))),
                     0.4f));
    FootTarget target = FootPose(ground, yaw, pitch, Lerp(walk_lift, run_lift, w));
    // Until the foot is within a few centimetres of where it lands, and
    // while it still moves more than a crawl from frame to frame, its ball
    // stays clear of the floor whatever pitch the ankle allows (a quick
    // step never skims it).
    const float span = (s.next_plant - s.plant).norm();
    const float remaining = (1.0f - travel) * span;
    const FootState& before = FootOf(i > 0 ? i - 1 : i, left);
    const float travel_before =
        before.planted ? 0.0f : SmoothStep((before.swing_progress - start) / window);
    const float moved = std::fabs(travel - travel_before) * span;
    const float crawl = kCrawlSpeed / root_.frame_rate;
    const float clear =
        kSwingClearance * std::max(SmoothStep(remaining / 0.06f), SmoothStep(moved / crawl));
    const float ball_sole =
        (target.ankle + target.foot * ball_offset_).y() - floor_ - sk_.foot_height();
    if (ball_sole < clear) target.ankle.y() += clear - ball_sole;
    return target;
  }

  // ---- the pose ----

  Pose PoseAt(size_t i) {
    const RootSample& r = root_.samples[i];
    const float t = Time(i);
    const float w = r.run_weight;
    const float idle = 1.0f - activity_[i];
    Pose pose = Pose::Rest(sk_);
    const SitBlend sit = BlendAt(i);
    Pelvis pelvis = PelvisAt(i);
    if (sit.span != nullptr) SeatPelvis(sit, &pelvis);
    pose.root_position = pelvis.position;
    auto& q = pose.local_rotations;
    q[skeleton::Index(Joint::kPelvis)] = pelvis.rotation;

    // Trunk: posture lean (the pelvis already tilts 1 degree), the chest
    // turning against the hips with the arms, the list undone so the
    // shoulders stay level, and breathing.
    const float breath = std::sin(kTwoPi * t / style_.breath_period_s + breath_phase_);
    const float spine_pitch = (style_.trunk_lean_deg - 1.0f + w * 6.0f) * kDeg + sit.lean -
                              PelvisLean(sit) + sit.settle * SeatedLean(sit);
    const float spine_yaw = -1.6f * pelvis.twist;
    // The trunk leans a little over the stance foot as the pelvis sways.
    const float stance_lean =
        Gait(i) * (1.0f - w) * 2.0f * kDeg * std::sin(kTwoPi * (steps_.frames[i].phase - 0.05f));
    const float spine_roll = -pelvis.list - stance_lean;
    constexpr std::array<float, 3> kShare = {0.4f, 0.35f, 0.25f};
    constexpr std::array<Joint, 3> kSpine = {Joint::kSpine1, Joint::kSpine2, Joint::kSpine3};
    for (int k = 0; k < 3; ++k) {
      const float breathing = (k == 0 ? -0.4f : 0.6f) * kDeg * breath;
      q[skeleton::Index(kSpine[k])] = Yaw(kShare[k] * spine_yaw) *
                                      Pitch(kShare[k] * spine_pitch + breathing) *
                                      Roll(kShare[k] * spine_roll);
    }

    // Feet and legs.
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      SolveLeg(i, left, sit, &pose);
    }

    // Arms swing against the legs: the left arm goes back as the left foot
    // goes forward, by how far that foot is ahead of the pelvis.
    const skeleton::GlobalPose g = skeleton::ForwardKinematics(sk_, pose);
    const Vec2 forward = Forward(r.yaw);
    auto ahead = [&](Joint ankle) {
      const Vec3 d = g.positions[skeleton::Index(ankle)] - pelvis.position;
      return Vec2(d.x(), d.z()).dot(forward);
    };
    const float per_metre = Lerp(45.0f, 70.0f, w) * style_.arm_swing * kDeg;
    const float carry = w * 12.0f * kDeg;  // runners hold the arms forward
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const float sign = left ? 1.0f : -1.0f;
      const float swing = -per_metre * ahead(left ? Joint::kLeftAnkle : Joint::kRightAnkle) +
                          carry + idle * 3.0f * kDeg * wander_[left ? 2 : 3].At(t);
      // Lower the arm from the T-pose to the side (about +Z for the left,
      // -Z for the right), then swing it about the body's left axis.
      const float lower = (90.0f - style_.arm_abduction_deg - 2.0f * w) * kDeg;
      q[skeleton::Index(left ? Joint::kLeftShoulder : Joint::kRightShoulder)] =
          Pitch(-swing) * Roll(-sign * lower);
      const float elbow = Lerp(style_.elbow_walk_deg, style_.elbow_run_deg, w) * kDeg +
                          0.3f * std::max(0.0f, swing) +
                          idle * 4.0f * kDeg * wander_[left ? 4 : 5].At(t);
      // The elbow hinge folds the forearm forward: about -y on the left.
      q[skeleton::Index(left ? Joint::kLeftElbow : Joint::kRightElbow)] =
          AxisAngle(elbow, Vec3(0.0f, -sign, 0.0f));
      q[skeleton::Index(left ? Joint::kLeftCollar : Joint::kRightCollar)] =
          Roll(-sign * (1.5f * kDeg * breath - 2.0f * kDeg));
      q[skeleton::Index(left ? Joint::kLeftWrist : Joint::kRightWrist)] =
          AxisAngle(-sign * 8.0f * kDeg, Vec3::UnitZ());
    }

    if (sit.span != nullptr) PlaceHands(sit, g, &pose);

    // A stabilised head: it faces the heading (a little into the turn,
    // wandering while idle) whatever the trunk does.
    const Quat chest =
        skeleton::ForwardKinematics(sk_, pose).rotations[skeleton::Index(Joint::kSpine3)];
    const float look_yaw = r.yaw + std::clamp(0.25f * r.yaw_rate, -0.35f, 0.35f) +
                           (0.04f + 0.12f * idle) * wander_[0].At(t);
    const float look_pitch =
        style_.head_pitch_deg * kDeg + (0.02f + 0.05f * idle) * wander_[1].At(t) + 0.3f * sit.lean;
    const Quat relative = chest.conjugate() * Yaw(look_yaw) * Pitch(look_pitch);
    const Quat neck = Quat::Identity().slerp(0.5f, relative);
    q[skeleton::Index(Joint::kNeck)] = neck;
    q[skeleton::Index(Joint::kHead)] = neck.conjugate() * relative;

    // Joints without contacts stay inside their limits; the legs were
    // solved within theirs.
    for (Joint j :
         {Joint::kSpine1, Joint::kSpine2, Joint::kSpine3, Joint::kNeck, Joint::kHead,
          Joint::kLeftCollar, Joint::kLeftShoulder, Joint::kLeftElbow, Joint::kLeftWrist,
          Joint::kRightCollar, Joint::kRightShoulder, Joint::kRightElbow, Joint::kRightWrist}) {
      q[skeleton::Index(j)] = skeleton::ClampToLimits(j, q[skeleton::Index(j)]);
    }
    if (sit.lie > 0.0f) {
      BlendToLying(sit, &pose);
      // Blending two poses inside the limits can pass outside them (a
      // swing and a twist at once); off the floor every joint may be held.
      for (Joint j : skeleton::AllJoints()) {
        if (j != Joint::kPelvis)
          q[skeleton::Index(j)] = skeleton::ClampToLimits(j, q[skeleton::Index(j)]);
      }
      FoldLegAboveFloor(/*left=*/true, &pose);
      FoldLegAboveFloor(/*left=*/false, &pose);
    }
    return pose;
  }

  // ---- sitting and lying ----

  // Where frame i is in its interaction, as blend weights.
  struct SitBlend {
    const InteractionSpan* span = nullptr;
    float back = 0.0f;     // horizontal progress of the pelvis to the seat
    float down = 0.0f;     // vertical progress
    float lean = 0.0f;     // extra forward lean of the trunk [rad]
    float settle = 0.0f;   // seated posture and hands
    float support = 0.0f;  // hands on the seat while sitting down or rising
    float lie = 0.0f;      // 0 seated on the edge .. 1 lying
    float legs = 0.0f;     // 0 feet where they stood .. 1 seated leg style
  };

  SitBlend BlendAt(size_t i) const {
    SitBlend b;
    const int index = root_.samples[i].interaction;
    if (index < 0) return b;
    const InteractionSpan& span = root_.interactions[static_cast<size_t>(index)];
    b.span = &span;
    auto progress = [i](size_t begin, size_t end) {
      return end > begin ? Clamp01((static_cast<float>(i) - static_cast<float>(begin)) /
                                   static_cast<float>(end - begin))
                         : 1.0f;
    };
    const float lean_peak = 34.0f * kDeg;
    const bool support = span.sit_style.hands_support || span.sit_style.hands == SitHands::kSeat;
    if (i < span.sit_begin) return b;
    if (i < span.seated_begin) {
      // Sitting down: the hips go back first, the trunk leans forward to
      // keep the weight over the feet, then the pelvis lowers onto the seat
      // and the trunk straightens.
      const float u = progress(span.sit_begin, span.seated_begin);
      b.back = SmoothStep(u / 0.8f);
      b.down = SmoothStep((u - 0.1f) / 0.85f);
      b.lean = lean_peak * std::sin(kPi * std::min(1.0f, 1.1f * u));
      b.settle = SmoothStep((u - 0.6f) / 0.4f);
      b.support = support ? std::sin(kPi * u) : 0.0f;
    } else if (i < span.rise_begin) {
      b.back = b.down = b.settle = 1.0f;
      // The feet move to the seated style after settling and come back
      // before rising (0.7 s each way, less on short sits).
      const float fps = root_.frame_rate;
      const float in = (static_cast<float>(i) - static_cast<float>(span.seated_begin)) / fps;
      const float out = (static_cast<float>(span.rise_begin) - static_cast<float>(i)) / fps;
      if (span.kind == Move::Kind::kSit) {
        b.legs = SmoothStep((in - 0.2f) / 0.7f) * SmoothStep((out - 0.1f) / 0.7f);
      }
      if (span.kind == Move::Kind::kLie) {
        if (i < span.lying_begin) {
          b.lie = SmoothStep(progress(span.lie_begin, span.lying_begin));
        } else if (i < span.getup_begin) {
          b.lie = 1.0f;
        } else {
          b.lie = 1.0f - SmoothStep(progress(span.getup_begin, span.getup_end));
        }
      }
    } else {
      // Standing up: lean forward over the feet first, then rise.
      const float u = progress(span.rise_begin, span.end);
      b.back = 1.0f - SmoothStep((u - 0.25f) / 0.75f);
      b.down = 1.0f - SmoothStep((u - 0.2f) / 0.8f);
      b.lean = lean_peak * 1.05f * std::sin(kPi * std::min(1.0f, 1.2f * u));
      b.settle = 1.0f - SmoothStep(u / 0.3f);
      b.support = support ? std::sin(kPi * std::min(1.0f, 1.5f * u)) : 0.0f;
    }
    return b;
  }

  // The part of the forward lean of sitting down or rising that the pelvis
  // takes, tilting at the hips: kPelvisLeanShare of it while the pelvis is
  // up, none once it is down on the seat, where the folded hips have no
  // flexion to spare. [Units: rad]
  static float PelvisLean(const SitBlend& sit) {
    return kPelvisLeanShare * (1.0f - sit.down) * sit.lean;
  }

  // The seated pelvis of a span: on the seat (or the bed's edge), facing
  // away from it, tilted back as people sit.
  Pelvis SeatedPelvis(const InteractionSpan& span) const {
    const bool lie = span.kind == Move::Kind::kLie;
    const Vec3& seat = lie ? span.target.edge_position : span.target.goal_position;
    const Vec3& facing = lie ? span.target.edge_forward : span.target.goal_forward;
    Pelvis p;
    p.position = seat;
    float tilt = 12.0f;
    if (span.sit_style.posture == SitPosture::kLeanBack) tilt = 20.0f;
    if (span.sit_style.posture == SitPosture::kLeanForward) tilt = 4.0f;
    p.rotation = Yaw(internal::YawOf(Vec2(facing.x(), facing.z()))) * Pitch(-tilt * kDeg);
    p.twist = p.list = 0.0f;
    return p;
  }

  // The trunk's lean on the seat relative to the locomotion posture: upright
  // undoes the pelvis tilt, leaning back rests on the backrest.
  float SeatedLean(const SitBlend& sit) const {
    if (sit.span == nullptr) return 0.0f;
    switch (sit.span->sit_style.posture) {
      case SitPosture::kUpright:
        return 10.0f * kDeg;
      case SitPosture::kLeanBack:
        return 4.0f * kDeg;
      case SitPosture::kLeanForward:
        return 18.0f * kDeg;
    }
    return 0.0f;
  }

  void SeatPelvis(const SitBlend& sit, Pelvis* pelvis) const {
    const Pelvis seated = SeatedPelvis(*sit.span);
    pelvis->position.x() = Lerp(pelvis->position.x(), seated.position.x(), sit.back);
    pelvis->position.z() = Lerp(pelvis->position.z(), seated.position.z(), sit.back);
    pelvis->position.y() = Lerp(pelvis->position.y(), seated.position.y(), sit.down);
    // The pelvis leans forward with the trunk while the body folds at the
    // hips (sitting down, rising), so the lean comes from the hips.
    pelvis->rotation = pelvis->rotation.slerp(sit.down, seated.rotation) * Pitch(PelvisLean(sit));
    pelvis->twist *= 1.0f - sit.down;
    pelvis->list *= 1.0f - sit.down;
  }

  // Hands: on the lap, the knees or the seat beside the hips once seated,
  // and on the seat while sitting down or rising if the style supports,
  // blended from where the arms' swing put them. `g` is the pose before
  // the arms were posed (its hips, knees and trunk are used).
  void PlaceHands(const SitBlend& sit, const skeleton::GlobalPose& g, Pose* pose) const {
    const SitStyle& style = sit.span->sit_style;
    const float rest = sit.settle;
    const Quat pelvis_rotation = pose->local_rotations[skeleton::Index(Joint::kPelvis)];
    const Vec3 up = Vec3::UnitY();
    const skeleton::GlobalPose arms = skeleton::ForwardKinematics(sk_, *pose);
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const float sign = left ? 1.0f : -1.0f;
      const Joint hip = left ? Joint::kLeftHip : Joint::kRightHip;
      const Joint knee = left ? Joint::kLeftKnee : Joint::kRightKnee;
      const Joint wrist = left ? Joint::kLeftWrist : Joint::kRightWrist;
      const Vec3 hip_p = g.positions[skeleton::Index(hip)];
      const Vec3 knee_p = g.positions[skeleton::Index(knee)];
      const Vec3 lateral = pelvis_rotation * Vec3(sign, 0.0f, 0.0f);
      // Beside the thigh, well inside a chair's seat.
      const Vec3 seat_spot = hip_p + 0.1f * lateral + 0.06f * (pelvis_rotation * Vec3::UnitZ());
      // The wrist rests a hand's thickness above the seat, the forearm clear.
      const Vec3 on_seat(seat_spot.x(), sit.span->target.surface_height + 0.06f, seat_spot.z());
      Vec3 seated_target;
      switch (style.hands) {
        case SitHands::kLap:
          seated_target = hip_p + 0.55f * (knee_p - hip_p) + 0.07f * up - 0.05f * lateral;
          break;
        case SitHands::kKnees:
          seated_target = knee_p + 0.06f * up - 0.02f * lateral;
          break;
        case SitHands::kSeat:
          seated_target = on_seat;
          break;
        case SitHands::kArmrests: {
          const InteractionTarget& t = sit.span->target;
          if (t.armrest_height > 0.0f) {
            const Vec3 rest = t.goal_position + t.armrest_half_width * lateral +
                              0.12f * (pelvis_rotation * Vec3::UnitZ());
            seated_target = Vec3(rest.x(), t.armrest_height + 0.03f, rest.z());
          } else {
            seated_target = on_seat;
          }
          break;
        }
        case SitHands::kCrossed: {
          // Forearms folded across the belly: each wrist in front of the
          // other side's hip.
          const Vec3 belly = g.positions[skeleton::Index(Joint::kSpine1)] +
                             0.2f * (pelvis_rotation * Vec3::UnitZ()) + 0.05f * up;
          seated_target = belly - 0.1f * lateral + (left ? 0.02f : -0.02f) * up;
          break;
        }
      }
      // Where the swinging arm has put the wrist: `g` was taken before the
      // arms were posed, and blending from its (T-pose) wrist made both
      // arms jump about 0.6 m in the frame a sit began or a rise ended.
      const Vec3 current = arms.positions[skeleton::Index(wrist)];
      Vec3 target = current + rest * (seated_target - current);
      target += sit.support * (on_seat - target);
      if (rest <= 0.0f && sit.support <= 0.0f) continue;
      // Elbows point back and out.
      const Vec3 pole = pelvis_rotation * Vec3(0.6f * sign, -0.3f, -1.0f);
      skeleton::SolveTwoBoneIk(sk_, left ? Limb::kLeftArm : Limb::kRightArm, target, pole, pose);
    }
  }

  // The lying pose of a span: along the bed from the pelvis toward the
  // head, on the back or a side, legs nearly straight (curled on a side).
  Pose LyingPose(const InteractionSpan& span) const {
    Pose p = Pose::Rest(sk_);
    const Vec3 toward_head =
        Vec3(span.target.goal_forward.x(), 0.0f, span.target.goal_forward.z()).normalized();
    const Vec3 up = Vec3::UnitY();
    Vec3 body_front = up;  // where the chest faces
    float hip_flex = 10.0f, knee_flex = 12.0f, lift = 0.0f;
    if (span.lie_side != LieSide::kBack) {
      // On the left side the left of the body is down: its front is
      // (body left) x (body up) = (-up or +up) x toward_head.
      const Vec3 body_left = span.lie_side == LieSide::kLeft ? Vec3(-up) : up;
      body_front = body_left.cross(toward_head);
      hip_flex = 45.0f;
      knee_flex = 60.0f;
      lift = 0.0f;  // the goal is the pelvis, whichever side it lies on
    }
    p.root_position = span.target.goal_position + Vec3(0.0f, lift, 0.0f);
    auto& q = p.local_rotations;
    q[skeleton::Index(Joint::kPelvis)] = skeleton::RotationFromAxes(body_front, toward_head);
    for (Joint hip : {Joint::kLeftHip, Joint::kRightHip}) {
      q[skeleton::Index(hip)] = Pitch(-hip_flex * kDeg);
    }
    for (Joint knee : {Joint::kLeftKnee, Joint::kRightKnee}) {
      q[skeleton::Index(knee)] = Pitch(knee_flex * kDeg);
    }
    for (Joint ankle : {Joint::kLeftAnkle, Joint::kRightAnkle}) {
      q[skeleton::Index(ankle)] = Pitch(20.0f * kDeg);  // relaxed feet point away
    }
    q[skeleton::Index(Joint::kNeck)] = Pitch(12.0f * kDeg);  // on a pillow
    // Propped on pillows: the trunk bends up at spine1 so the shoulders,
    // about 0.3 m up the spine, rise onto the head rest (toward the body's
    // front lying on the back, sideways lying on a side), and the neck
    // gives back part of it so the face does not point at the knees.
    const float rise =
        span.target.head_rest_height > 0.0f
            ? std::clamp(span.target.head_rest_height - span.target.surface_height, 0.0f, 0.3f)
            : 0.0f;
    if (rise > 0.0f) {
      const float shoulder_run = sk_.RestOffset(Joint::kSpine2).norm() +
                                 sk_.RestOffset(Joint::kSpine3).norm() +
                                 sk_.RestOffset(Joint::kLeftCollar).norm();
      const float prop = std::asin(std::min(0.8f, rise / shoulder_run));
      Quat& spine = q[skeleton::Index(Joint::kSpine1)];
      if (span.lie_side == LieSide::kBack) {
        spine = Pitch(prop);
        q[skeleton::Index(Joint::kNeck)] = Pitch(std::max(0.0f, 12.0f * kDeg - 0.5f * prop));
      } else {
        // Lying on the left side, up is the body's right (-X): Roll(+) bends
        // the spine toward it.
        spine = Roll(span.lie_side == LieSide::kLeft ? prop : -prop);
      }
    }
    for (int side = 0; side < 2; ++side) {
      const float sign = side == 0 ? 1.0f : -1.0f;
      const bool curled = span.lie_side != LieSide::kBack;
      // On a side, the arm underneath reaches forward in front of the chest
      // (never under the body) and the upper one rests along the flank.
      const bool underneath = (span.lie_side == LieSide::kLeft && side == 0) ||
                              (span.lie_side == LieSide::kRight && side == 1);
      const float forward_swing = underneath ? 85.0f : (curled ? 20.0f : 0.0f);
      q[skeleton::Index(side == 0 ? Joint::kLeftShoulder : Joint::kRightShoulder)] =
          Pitch(-forward_swing * kDeg) * Roll(-sign * 75.0f * kDeg);
      q[skeleton::Index(side == 0 ? Joint::kLeftElbow : Joint::kRightElbow)] =
          AxisAngle((underneath ? 70.0f
                     : curled   ? 30.0f
                                : 15.0f) *
                        kDeg,
                    Vec3(0.0f, -sign, 0.0f));
    }
    for (Joint j : skeleton::AllJoints()) {
      if (j != Joint::kPelvis) {
        q[skeleton::Index(j)] = skeleton::ClampToLimits(j, q[skeleton::Index(j)]);
      }
    }
    return p;
  }

  // From seated on the edge to lying, in three overlapping stages: the
  // legs fold up off the floor (the feet rise almost straight up), the
  // trunk reclines and turns along the bed while the pelvis slides onto it,
  // then the legs stretch out. Getting up runs the same path backwards.
  void BlendToLying(const SitBlend& sit, Pose* pose) const {
    const Pose lying = LyingPose(*sit.span);
    const float fold = SmoothStep(sit.lie / 0.3f);
    const float trunk = SmoothStep((sit.lie - 0.2f) / 0.6f);
    const float stretch = SmoothStep((sit.lie - 0.7f) / 0.3f);
    pose->root_position += trunk * (lying.root_position - pose->root_position);
    for (Joint j : skeleton::AllJoints()) {
      Quat& q = pose->local_rotations[skeleton::Index(j)];
      const Quat& target = lying.local_rotations[skeleton::Index(j)];
      const bool hip = j == Joint::kLeftHip || j == Joint::kRightHip;
      const bool knee = j == Joint::kLeftKnee || j == Joint::kRightKnee;
      const bool foot = j == Joint::kLeftAnkle || j == Joint::kRightAnkle ||
                        j == Joint::kLeftFoot || j == Joint::kRightFoot;
      if (hip || knee) {
        const Quat folded = hip ? Pitch(-100.0f * kDeg) : Pitch(110.0f * kDeg);
        q = q.slerp(fold, folded).slerp(stretch, target);
      } else if (foot) {
        q = q.slerp(fold, target);
      } else {
        q = q.slerp(trunk, target);
      }
    }
  }

  // A leg off the floor whose sole still goes below it (on a low bed or
  // sofa the folded legs turn with the reclining trunk; on a low stool the
  // hip's limits may hold a moving foot down) folds further at the hip,
  // in the pelvis's frame, 6 degrees at a time up to 60, until the sole
  // clears the floor, as a person lifts the foot; then, at the hip's
  // limit, the knee bends 8 degrees at a time, up to 80.
  void FoldLegAboveFloor(bool left, Pose* pose) const {
    const Joint hip = left ? Joint::kLeftHip : Joint::kRightHip;
    const Joint ankle = left ? Joint::kLeftAnkle : Joint::kRightAnkle;
    const Joint toes = left ? Joint::kLeftFoot : Joint::kRightFoot;
    const Joint knee = left ? Joint::kLeftKnee : Joint::kRightKnee;
    auto below = [&] {
      const skeleton::GlobalPose g = skeleton::ForwardKinematics(sk_, *pose);
      return DepthBelowFloor(g.positions[skeleton::Index(ankle)],
                             g.positions[skeleton::Index(toes)]) > 0.003f;
    };
    Quat& q = pose->local_rotations[skeleton::Index(hip)];
    for (int step = 0; step < 10 && below(); ++step) {
      q = skeleton::ClampToLimits(hip, Pitch(-6.0f * kDeg) * q);
    }
    // A hip at its limit: the knee bends the shin back up instead.
    Quat& k = pose->local_rotations[skeleton::Index(knee)];
    for (int step = 0; step < 10 && below(); ++step) {
      k = skeleton::ClampToLimits(knee, k * Pitch(8.0f * kDeg));
    }
  }

  // Places one foot: two-bone IK to the ankle, then the ankle and toes
  // turned as the foot target says. A planted foot whose ankle would bend
  // past its limit raises its heel (pivoting about the planted ball)
  // instead of sliding.
  void SolveLeg(size_t i, bool left, const SitBlend& sit, Pose* pose) {
    const int side = left ? 0 : 1;
    const FootState& s = FootOf(i, left);
    const Limb limb = left ? Limb::kLeftLeg : Limb::kRightLeg;
    const Joint knee = left ? Joint::kLeftKnee : Joint::kRightKnee;
    const Joint ankle = left ? Joint::kLeftAnkle : Joint::kRightAnkle;
    const Joint toes = left ? Joint::kLeftFoot : Joint::kRightFoot;
    const Vec3 pole = Vec3(std::sin(FootYaw(s)), 0.0f, std::cos(FootYaw(s)));
    const Joint hip_joint = left ? Joint::kLeftHip : Joint::kRightHip;
    const Vec3 hip = pose->root_position + pose->local_rotations[skeleton::Index(Joint::kPelvis)] *
                                               sk_.RestOffset(hip_joint);
    // A swinging leg stays bent, straightening toward heel strike.
    const float fold = 0.93f - 0.09f * style_.swing_knee;
    const std::array<Key, 5> kComfortable = {Key{0.0f, 0.93f}, Key{0.25f, fold}, Key{0.55f, 0.93f},
                                             Key{0.85f, 0.985f}, Key{1.0f, 0.99f}};
    const float comfortable =
        Keyed(kComfortable, s.swing_progress) * (sk_.BoneLength(knee) + sk_.BoneLength(ankle));
    // The leg solved for a foot pitch, and how far its ankle is then past
    // its limit (degrees).
    auto solve = [&](float pitch, Pose* out, float* reachable_pitch = nullptr) {
      FootTarget target = FootTargetAt(i, left, pitch);
      if (!s.planted) {
        // A swinging leg stays bent: a target out of comfortable reach is
        // raised until it is in reach (so the foot only clears more and
        // never slides near the floor), or, too far for that, pulled
        // toward the hip.
        const Vec3 to_ankle = target.ankle - hip;
        const float distance = to_ankle.norm();
        const float horizontal = std::hypot(to_ankle.x(), to_ankle.z());
        if (distance > comfortable && horizontal < comfortable) {
          target.ankle.y() =
              hip.y() - std::sqrt(comfortable * comfortable - horizontal * horizontal);
        } else if (distance > comfortable) {
          target.ankle = hip + to_ankle * (comfortable / distance);
        }
      }
      *out = *pose;
      skeleton::SolveTwoBoneIk(sk_, limb, target.ankle, pole, out);
      const skeleton::GlobalPose g = skeleton::ForwardKinematics(sk_, *out);
      const Quat knee_world = g.rotations[skeleton::Index(knee)];
      Quat& ankle_local = out->local_rotations[skeleton::Index(ankle)];
      ankle_local = knee_world.conjugate() * target.foot;
      float over = skeleton::LimitViolation(ankle, ankle_local);
      ankle_local = skeleton::ClampToLimits(ankle, ankle_local);
      if (reachable_pitch != nullptr) {
        const Vec3 toes_dir = knee_world * ankle_local * Vec3::UnitZ();
        *reachable_pitch = std::atan2(-toes_dir.y(), std::hypot(toes_dir.x(), toes_dir.z()));
      }
      out->local_rotations[skeleton::Index(toes)] =
          skeleton::ClampToLimits(toes, (knee_world * ankle_local).conjugate() * target.toes);
      // A planted foot far behind (slowing from a run) would stretch the
      // hip past its limit: that too raises the heel, which bends the knee
      // and brings the thigh forward.
      if (s.planted) {
        over = std::max(over, skeleton::LimitViolation(
                                  hip_joint, out->local_rotations[skeleton::Index(hip_joint)]));
      }
      return over;
    };
    // A planted ankle past its limit raises the heel about the planted ball
    // instead, so the ball never slides to fit the leg. A swinging foot
    // takes the nearest pitch its ankle allows, still about the ball, so
    // the ball keeps the clearance of its swing path.
    // Tucked feet stay planted where they stood (the planted solve below);
    // the other styles, and seats above reach, move them.
    if (sit.span != nullptr && i >= sit.span->sit_begin &&
        ((sit.legs > 0.0f && sit.span->sit_style.legs != SitLegs::kTucked) ||
         SeatAboveReach(*sit.span))) {
      SeatedLeg(i, left, sit, pose);
      return;
    }
    float pitch = HeelPitchForKnee(i, left, hip, BasePitch(i, left));
    Pose best;
    float reachable = pitch;
    float over = solve(pitch, &best, &reachable);
    for (int attempt = 0; !s.planted && attempt < 4 && over > 0.2f; ++attempt) {
      pitch = reachable;
      over = solve(pitch, &best, &reachable);
    }
    for (int attempt = 0; s.planted && attempt < 8 && over > 0.2f; ++attempt) {
      Pose up;
      const float next = pitch + (0.7f * over + 0.5f) * kDeg;
      const float over_up = solve(next, &up);
      if (over_up >= over) break;
      pitch = next;
      best = up;
      over = over_up;
    }
    // A swinging leg may carry a target the hip cannot turn to (a heel
    // kicked far behind while turning); the hip stops at its limit and the
    // foot, in the air, follows. A planted leg whose hip the heel rise could
    // not bring inside (a stop with the feet turned) stops there too: the
    // foot shifts by a few millimetres rather than the hip overturning.
    Quat& hip_local = best.local_rotations[skeleton::Index(hip_joint)];
    if (!s.planted || skeleton::LimitViolation(hip_joint, hip_local) > 0.3f) {
      hip_local = skeleton::ClampToLimits(hip_joint, hip_local);
    }
    // A limit that turned the foot (or the clamped hip) may have brought it
    // into the floor: lift the ankle by the depth and solve again (the
    // limit may turn the lifted foot a little differently, so a few times).
    for (int attempt = 0; attempt < 3; ++attempt) {
      const skeleton::GlobalPose g = skeleton::ForwardKinematics(sk_, best);
      const float depth =
          DepthBelowFloor(g.positions[skeleton::Index(ankle)], g.positions[skeleton::Index(toes)]);
      if (depth <= 0.003f) break;
      const Vec3 lifted = g.positions[skeleton::Index(ankle)] + Vec3(0.0f, depth, 0.0f);
      skeleton::SolveTwoBoneIk(sk_, limb, lifted, pole, &best);
      Quat& ankle_local = best.local_rotations[skeleton::Index(ankle)];
      ankle_local = skeleton::ClampToLimits(ankle, ankle_local);
    }
    *pose = best;
    if (s.planted) liftoff_pitch_[side] = pitch;
  }

  // A seat the standing feet cannot reach from once seated (bar stools):
  // the hip would be more than 0.95 of the leg above the floor.
  bool SeatAboveReach(const InteractionSpan& span) const {
    const float leg = sk_.BoneLength(Joint::kLeftKnee) + sk_.BoneLength(Joint::kLeftAnkle);
    const float hip = span.target.goal_position.y() + sk_.RestOffset(Joint::kLeftHip).y();
    return hip - floor_ - sk_.ankle_height() > 0.95f * leg;
  }

  // The ankle of a seated leg in its style: the planted spot (kTucked),
  // stretched forward, apart, or crossed over the other knee; on a seat
  // above reach the feet hang below the knees or rest on the rung. Moving
  // there the foot lifts off the floor first, so it never drags.
  void SeatedLeg(size_t i, bool left, const SitBlend& sit, Pose* pose) const {
    const InteractionSpan& span = *sit.span;
    const FootState& s = FootOf(i, left);
    const Limb limb = left ? Limb::kLeftLeg : Limb::kRightLeg;
    const Joint knee = left ? Joint::kLeftKnee : Joint::kRightKnee;
    const Joint ankle = left ? Joint::kLeftAnkle : Joint::kRightAnkle;
    const Joint toes = left ? Joint::kLeftFoot : Joint::kRightFoot;
    const float sign = left ? 1.0f : -1.0f;
    const Pelvis seated = SeatedPelvis(span);
    const float seat_yaw =
        internal::YawOf(Vec2(span.target.goal_forward.x(), span.target.goal_forward.z()));
    const Vec3 forward(std::sin(seat_yaw), 0.0f, std::cos(seat_yaw));
    const Vec3 lateral(std::cos(seat_yaw), 0.0f, -std::sin(seat_yaw));  // the body's left
    const float leg = sk_.BoneLength(Joint::kLeftKnee) + sk_.BoneLength(Joint::kLeftAnkle);
    const Vec3 planted = FootPose(s.plant, s.plant_yaw, 0.0f, 0.0f).ankle;
    const float ground = floor_ + sk_.ankle_height();
    Vec3 styled = planted;
    const Vec3 base(seated.position.x(), ground, seated.position.z());
    switch (span.sit_style.legs) {
      case SitLegs::kTucked:
        break;
      case SitLegs::kForward:
        styled = base + 0.8f * leg * forward + sign * 0.1f * lateral;
        break;
      case SitLegs::kWide:
        styled = base + 0.45f * leg * forward + sign * 0.3f * lateral;
        break;
      case SitLegs::kCrossed:
        if (!left) {
          // The right ankle rests beside the left shin, below the knee.
          const Vec3 left_knee = seated.position +
                                 0.5f * sk_.BoneLength(Joint::kLeftKnee) * forward +
                                 sk_.RestOffset(Joint::kLeftHip).x() * lateral;
          styled = left_knee + 0.35f * sk_.BoneLength(Joint::kLeftAnkle) * forward +
                   0.05f * lateral + Vec3(0.0f, -0.05f, 0.0f);
        }
        break;
    }
    if (SeatAboveReach(span)) {
      const Vec3 knee_p = seated.position + sk_.RestOffset(Joint::kLeftHip).y() * Vec3::UnitY() +
                          sign * sk_.RestOffset(Joint::kLeftHip).x() * lateral +
                          0.95f * sk_.BoneLength(Joint::kLeftKnee) * forward;
      const float hang = span.target.rung_height > 0.0f
                             ? span.target.rung_height + sk_.ankle_height()
                             : knee_p.y() - 0.95f * sk_.BoneLength(Joint::kLeftAnkle);
      styled = Vec3(knee_p.x(), std::max(hang, ground), knee_p.z()) - 0.05f * forward;
      if (span.target.rung_height > 0.0f && span.target.rung_distance > 0.0f) {
        // The ball of the foot on the bar, the ankle a foot's length behind
        // it, but no further back than the shin reaches from the knee.
        const float shin = sk_.BoneLength(Joint::kLeftAnkle);
        const float drop = knee_p.y() - styled.y();
        const float reach_back = std::sqrt(std::max(0.0f, shin * shin - drop * drop));
        const float knee_along = (knee_p - seated.position).dot(forward);
        const float ankle_along =
            std::max(span.target.rung_distance - 0.03f - 0.9f * sk_.BoneLength(Joint::kLeftFoot),
                     knee_along - 0.95f * reach_back);
        Vec3 on_rung = styled + (ankle_along - (styled - seated.position).dot(forward)) * forward;
        // A rung the shin cannot reach with the thigh level on the seat
        // would pull the thigh down through the seat's edge: the feet
        // hang instead.
        if ((on_rung - knee_p).norm() <= 0.97f * shin)
          styled = on_rung;
        else
          styled = Vec3(knee_p.x(), knee_p.y() - 0.95f * shin, knee_p.z()) - 0.05f * forward;
      }
    }
    // Standing up and sitting down the feet are on their planted spots;
    // on a high seat they leave them as the pelvis settles.
    const float weight = SeatAboveReach(span) ? std::max(sit.legs, sit.down) : sit.legs;
    Vec3 target = planted + weight * (styled - planted);
    // (sin(pi * 1) is a hair below 0 in floats: never the root of that.)
    target.y() += 0.1f * std::sqrt(std::max(0.0f, std::sin(kPi * weight))) *
                  std::min(1.5f, (styled - planted).norm() / 0.3f);
    const Vec3 pole = forward + 0.5f * Vec3::UnitY();
    // The leg is off the floor or barely loaded: it stays within its limits
    // (a crossed leg lands where its hip allows), and if the limits bring
    // the foot down into the floor the target rises by the depth.
    const Pose before = *pose;
    const Quat flat = Yaw(s.plant_yaw);
    for (int attempt = 0; attempt < 4; ++attempt) {
      *pose = before;
      skeleton::SolveTwoBoneIk(sk_, limb, target, pole, pose);
      for (Joint j : {left ? Joint::kLeftHip : Joint::kRightHip, knee}) {
        Quat& q = pose->local_rotations[skeleton::Index(j)];
        q = skeleton::ClampToLimits(j, q);
      }
      // The foot keeps its heading, flat where the ankle allows.
      const skeleton::GlobalPose placed = skeleton::ForwardKinematics(sk_, *pose);
      const Quat knee_world = placed.rotations[skeleton::Index(knee)];
      Quat& ankle_local = pose->local_rotations[skeleton::Index(ankle)];
      ankle_local = skeleton::ClampToLimits(ankle, knee_world.conjugate() * flat);
      const Quat ankle_world = knee_world * ankle_local;
      pose->local_rotations[skeleton::Index(toes)] =
          skeleton::ClampToLimits(toes, ankle_world.conjugate() * flat);
      const Vec3 ankle_p = placed.positions[skeleton::Index(ankle)];
      const Vec3 ball_p = ankle_p + ankle_world * sk_.RestOffset(toes);
      const float depth = DepthBelowFloor(ankle_p, ball_p);
      if (depth <= 0.003f) break;
      target.y() += depth + 0.005f;
    }
    // Where the limits still hold the foot in the floor (a leg moving
    // apart on a low stool), the hip folds it out.
    FoldLegAboveFloor(left, pose);
  }

  // How far the lower of a foot's sole points (ankle and ball, each less
  // its rest height) lies below the floor; negative when above.
  float DepthBelowFloor(const Vec3& ankle, const Vec3& ball) const {
    return floor_ - std::min(ankle.y() - sk_.ankle_height(), ball.y() - sk_.foot_height());
  }

  static float FootYaw(const FootState& s) {
    if (s.planted) return s.plant_yaw;
    return Lerp(s.plant_yaw, s.plant_yaw + internal::WrapAngle(s.next_plant_yaw - s.plant_yaw),
                s.swing_progress);
  }

  const RootMotion& root_;
  const Footsteps& steps_;
  const LocomotionStyle& style_;
  const skeleton::Skeleton& sk_;
  const float floor_;
  // Head yaw, head pitch, left and right arm, left and right elbow.
  std::array<Wander, 6> wander_;
  float shift_phase_ = 0.0f;
  float breath_phase_ = 0.0f;
  std::vector<float> activity_;
  std::vector<float> height_;  // the pelvis joint's world y, pass 1
  // Left, right: per frame, the whole swing's duration (1 while planted)
  // and distance. [Units: s, m]
  std::array<std::vector<float>, 2> swing_seconds_, swing_distance_;
  Vec3 ball_offset_;  // ankle to ball of the foot, in the foot's frame
  Vec3 heel_offset_;  // ankle to heel, in the foot's frame
  std::array<float, 2> liftoff_pitch_ = {0.0f, 0.0f};
};

}  // namespace

clip::Clip SynthesizeLocomotion(const RootMotion& root, const Footsteps& steps,
                                const LocomotionStyle& style, const skeleton::Skeleton& skeleton,
                                const LocomotionScript& script) {
  Synthesizer synthesizer(root, steps, style, skeleton, script);
  return synthesizer.Run(script);
}

absl::StatusOr<clip::Clip> Locomote(const LocomotionScript& script, const LocomotionStyle& style) {
  absl::StatusOr<skeleton::Skeleton> sk = skeleton::Skeleton::Create(style.proportions);
  if (!sk.ok()) return sk.status();
  absl::StatusOr<RootMotion> root = PlanRootMotion(script, style);
  if (!root.ok()) return root.status();
  const Footsteps steps = PlanFootsteps(*root, style, *sk);
  return SynthesizeLocomotion(*root, steps, style, *sk, script);
}

}  // namespace samp::studio
