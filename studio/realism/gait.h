// Gait events, strides and the per-stride statistics of issue 17, measured
// the same way on real capture, studio clips and the service's output.
//
// Definitions (docs/quality.md, "Realism"; they follow the real figures'
// own): L is the leg length (hip centre to knee to ankle). The forward
// direction at frame t is the pelvis's horizontal travel over a centred
// window of +-0.5 s (about one stride, so that sway cancels); "lateral" is
// horizontal and perpendicular to it. Gait events by the coordinate method:
// a heel strike is a frame where the ankle is farthest in front of the
// pelvis, a toe off where the ball (the ankle where a layout has no ball) is
// farthest behind it: the largest (smallest) forward offset within +-0.25 s,
// on a frame where the pelvis travels. A stride runs from a heel strike to
// the same foot's next, with exactly one toe off of that foot between.
//
// Thread safety: pure functions over const inputs.
#ifndef SAMP_STUDIO_REALISM_GAIT_H_
#define SAMP_STUDIO_REALISM_GAIT_H_

#include <array>
#include <vector>

#include "studio/realism/keypoints.h"

namespace samp::studio::realism {

inline constexpr double kGravity = 9.81;  // [Units: m/s^2]

struct GaitOptions {
  double heading_window_s = 0.5;    // [Units: s] half-width of the travel window
  double extremum_window_s = 0.25;  // [Units: s] half-width of an event's neighbourhood
  double min_froude = 0.15;         // slower strides are not gait (speed / sqrt(g L))
  double max_turn_deg = 30;         // [Units: deg] heading change over a usable stride
  double max_speed_change = 0.25;   // relative; first half vs second half of a stride
  double min_stride_s = 0.35;       // [Units: s]
  double max_stride_s = 2.5;        // [Units: s]
  // Contact (for the flight share): a foot is on the floor while its ankle
  // or ball is within contact_height of the floor there (the lowest that
  // keypoint of either foot comes within +-1 s) and moves slower than
  // contact_speed horizontally.
  double contact_height = 0.05;  // [Units: m]
  double contact_speed = 1.0;    // [Units: m/s]
  // A stride is running when its flight share reaches this, or when its
  // stance (heel strike to toe off) is under half of it.
  double min_run_flight = 0.1;
};

struct Stride {
  Side side = Side::kLeft;
  int heel_strike = 0;       // frame
  int toe_off = 0;           // frame, heel_strike < toe_off < next_heel_strike
  int next_heel_strike = 0;  // frame
  // Running (GaitOptions::min_run_flight): a walker always has a foot down,
  // and both for a while.
  bool running = false;
};

struct GaitEvents {
  std::vector<Vec3d> forward;                    // per frame, unit horizontal (zero where still)
  std::vector<double> speed;                     // per frame, pelvis speed over the window, m/s
  std::array<std::vector<int>, 2> heel_strikes;  // per side, ascending frames
  std::array<std::vector<int>, 2> toe_offs;
  std::array<std::vector<bool>, 2> contact;  // per side, per frame
  std::vector<Stride> strides;               // usable strides, both sides, by heel strike
};

GaitEvents FindGait(const KeypointTrack& track, const GaitOptions& options = {});

// Angles of one frame, degrees.
// Knee flexion: 180 minus the hip-knee-ankle angle.
double KneeFlexion(const KeypointFrame& f, Side side);
// Thigh (hip to knee) against the vertical in the sagittal plane of
// `forward`: positive with the knee ahead (hip flexion), negative behind
// (extension).
double ThighAngle(const KeypointFrame& f, Side side, const Vec3d& forward);
// Ankle-to-ball direction against the horizontal in the sagittal plane,
// positive with the ball above the ankle; unreferenced (see FootReference).
double FootAngle(const KeypointFrame& f, Side side, const Vec3d& forward);

// What a foot looks like flat on the floor: its angle (FootAngle) and ball
// height in mid-stance (the middle fifth of each stance: both heel and ball
// are down there), medians over the side's strides. Foot pitch is FootAngle
// minus `angle`, toe clearance the ball's height minus `ball_height`, so
// neither depends on where a skeleton puts its ankle or floor.
struct FootReference {
  double angle = 0;
  double ball_height = 0;
};
std::array<FootReference, 2> FootReferences(const KeypointTrack& track, const GaitEvents& events);

// The statistics of one stride. Lengths in metres unless "/ L"; NaN where a
// layout lacks the keypoint (no ball: pitch and clearance).
struct StrideStats {
  double froude = 0;       // mean pelvis speed over the stride / sqrt(g L)
  double speed = 0;        // m/s
  double cadence = 0;      // steps/min: 120 / stride time
  double step_length = 0;  // / L: half the pelvis travel over the stride
  double knee_heel_strike = 0;
  double knee_loading = 0;       // largest flexion in the first half of stance
  double knee_mid_stance = 0;    // smallest flexion from the loading peak to toe off
  double knee_swing = 0;         // largest flexion from toe off to the next heel strike
  double hip_extension = 0;      // largest thigh angle behind the vertical
  double hip_flexion = 0;        // largest ahead
  double pitch_heel_strike = 0;  // foot pitch, toe up +
  double pitch_toe_off = 0;
  double toe_clearance = 0;  // m: lowest ball height in mid-swing (its middle half)
  double bob = 0;            // / L: pelvis height range about the line between the ends
  double sway = 0;           // m: pelvis lateral range about the stride's chord
  double head_lateral = 0;   // m: the same of the head
  double wrist_swing = 0;    // / L: fore-aft range of wrist minus pelvis, mean of both
  double ball_speed = 0;     // m/s: stance ball, horizontal, middle fifth of stance
  double stance_share = 0;   // (toe off - heel strike) / stride
  double flight_share = 0;   // share of the stride's frames with neither foot in contact
};

StrideStats MeasureStride(const KeypointTrack& track, const GaitEvents& events,
                          const Stride& stride, const std::array<FootReference, 2>& feet,
                          double leg_length);

// Knee flexion, thigh angle and foot pitch over one stride, resampled at
// 0, 1, ..., 100 % of it (linear interpolation between frames).
inline constexpr int kCycleSamples = 101;
struct CycleCurves {
  std::array<double, kCycleSamples> knee{};
  std::array<double, kCycleSamples> hip{};
  std::array<double, kCycleSamples> pitch{};  // NaN without a ball
  double toe_off_percent = 0;
};
CycleCurves StrideCurves(const KeypointTrack& track, const GaitEvents& events, const Stride& stride,
                         const std::array<FootReference, 2>& feet);

}  // namespace samp::studio::realism

#endif  // SAMP_STUDIO_REALISM_GAIT_H_
