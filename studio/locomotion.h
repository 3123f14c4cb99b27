// The studio's procedural locomotion (issue 3): a character that idles,
// walks, runs, starts, stops, turns on the spot and follows a 2D route, with
// the gait built as real gait is (docs/studio.md), recorded as a labelled clip.
//
// The pipeline is three named stages, each testable alone:
//
//   LocomotionScript --PlanRootMotion--> RootMotion (per-frame root path,
//   heading and speed: what the character's body does as a whole)
//   --PlanFootsteps--> Footsteps (gait phase, which foot is planted where)
//   --SynthesizeLocomotion--> clip::Clip (poses by IK, labelled).
//
// Locomote() runs all three. Everything is deterministic: the same script,
// style and options give bit-identical clips.
//
// Frames: the recording's world frame (right-handed, +Y up, metres, see
// core/geometry). A 2D point (x, z) lies on the floor plane y =
// floor_height. Yaw is radians about +Y, 0 = facing +Z, positive turns
// toward +X (skeleton::RootYaw). Thread safety: pure functions over const
// inputs.
#ifndef SAMP_STUDIO_LOCOMOTION_H_
#define SAMP_STUDIO_LOCOMOTION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/clip/clip.h"
#include "core/geometry/geometry.h"
#include "core/skeleton/skeleton.h"
#include "studio/style.h"

namespace samp::studio {

using geometry::Vec2;  // (x, z) on the floor

// ---------------------------------------------------------------------------
// The script: what the character is asked to do, in order.

enum class Gait { kWalk, kRun };

// How far above the mattress a lying body's head rest may rise. [Units: m]
inline constexpr float kMaxHeadRestRise = 0.3f;

// The object a kSit / kLie move uses, in world coordinates.
struct InteractionTarget {
  std::string object_id;  // [Limit: 1 .. 256 bytes] copied into the clip's target
  geometry::Rigid object_transform = geometry::Rigid::Identity();  // object -> world
  // The pelvis joint when seated or lying (furniture::InteractionGoal in
  // world coordinates) and, sitting, the direction faced; lying, the
  // direction from the pelvis toward the head. Horizontal.
  geometry::Vec3 goal_position = geometry::Vec3::Zero();  // [Units: m]
  geometry::Vec3 goal_forward = geometry::Vec3::UnitZ();
  float surface_height = 0.0f;  // [Units: m] world y of the seat or mattress top
  // Lying only: the bed's edge the character sits on first, as the seated
  // pelvis there, facing out of the bed.
  geometry::Vec3 edge_position = geometry::Vec3::Zero();
  geometry::Vec3 edge_forward = geometry::Vec3::UnitZ();
  // Optional seat features (0 = none): armrest tops beside the goal, and a
  // footrest rung of a high stool. [Units: m, world heights; half_width
  // from the goal to each armrest's middle]
  float armrest_height = 0.0f;
  float armrest_half_width = 0.0f;
  float rung_height = 0.0f;
  // With a rung: how far ahead of the goal, along goal_forward, the rung's
  // front is (the ball of the foot rests behind it). [Units: m]
  float rung_distance = 0.0f;
  // Optional seat geometry (0 = unknown), horizontal distances from the
  // seated pelvis (for kLie, the edge seat's): to the seat's front edge
  // along the facing direction (the feet stand beyond it) and to the
  // backrest behind it (the back rests against it; sitting only).
  float seat_front = 0.0f;     // [Units: m]
  float back_distance = 0.0f;  // [Units: m]
  // Optional (0 = unknown): how far ahead of the seated pelvis, along the
  // facing, the furniture reaches at shin height (front legs, a rung, a
  // sloped or footed front); the feet stand beyond it. [Units: m]
  float base_front = 0.0f;
  // Lying only (0 = the mattress, surface_height): world y of the highest
  // top under the shoulders and head, such as pillows. The lying trunk is
  // propped up onto it. [Units: m] [Limit: 0, or surface_height ..
  // surface_height + kMaxHeadRestRise]
  float head_rest_height = 0.0f;
};

// How a character sits: posture, then where the hands rest, then the legs.
enum class SitPosture { kUpright, kLeanBack, kLeanForward };
// kArmrests falls back to kSeat on a target without armrests.
enum class SitHands { kLap, kKnees, kSeat, kArmrests, kCrossed };
// Once seated the feet may move: stretched forward, apart, or the right leg
// crossed over the left. On a seat too high for the floor the feet hang, or
// rest on the target's rung when it has one.
enum class SitLegs { kTucked, kForward, kWide, kCrossed };
enum class LieSide { kBack, kLeft, kRight };

struct SitStyle {
  SitPosture posture = SitPosture::kUpright;
  SitHands hands = SitHands::kLap;
  SitLegs legs = SitLegs::kTucked;
  // Sitting down: the hands reach for the seat beside the hips first.
  bool hands_support = false;
};

struct Move {
  enum class Kind {
    kIdle,    // stand for `duration_s`
    kTurn,    // turn on the spot to face `yaw`
    kFollow,  // follow `route` (after the current position) with `gait`
    // Walk `route` (ending in front of the seat; empty: straight there),
    // turn to face away from it, sit down, stay seated `duration_s`, stand
    // up. The character ends standing in front of the seat.
    kSit,
    // As kSit on the target's edge, then lie down along the bed, stay
    // `duration_s`, sit up and stand up.
    kLie,
  };
  Kind kind = Kind::kIdle;
  float duration_s = 1.0f;  // kIdle [Units: s] [Limit: 0 .. 600]
  float yaw = 0.0f;         // kTurn [Units: rad] absolute, any finite value
  // kFollow: waypoints (x, z) to pass through, in order, starting from where
  // the previous move ended. [Limit: 1 .. kMaxRoutePoints]
  std::vector<Vec2> route;
  Gait gait = Gait::kWalk;
  // kFollow: cruising speed; 0 = the style's walk_speed or run_speed.
  // [Units: m/s] [Limit: 0, or 0.5 .. 1.8 walking, 2 .. 4 running]
  float speed = 0.0f;
  // kSit / kLie.
  InteractionTarget target;
  SitStyle sit_style;
  LieSide lie_side = LieSide::kBack;
};

// How far in front of the seated pelvis (along the facing) the root stands
// before sitting down: about a thigh (`thigh`, metres) so the knees fold to
// about a right angle, further for low seats (the seated shin stays near
// vertical) and less for high ones (`seat_height` above the floor), and
// never with the calves inside a deep seat: at least `seat_front` (the
// target's, 0 = unknown) plus 0.15 m x `body_scale` (height / 1.75), and
// with the shins clear of the furniture's base: at least `base_front` (the
// target's, 0 = unknown) plus 0.1 m x `body_scale`.
// PlanRootMotion's rule; rooms (studio/rooms.h) check their stand points
// with it before any body or seat geometry is known (seat_front, base_front
// and body_scale 0).
float StandDistance(float thigh, float seat_height, float seat_front = 0.0f,
                    float body_scale = 1.0f, float base_front = 0.0f);

// Shorthands for the plain moves of a script.
Move IdleMove(float seconds);
Move TurnMove(float yaw);
// `speed` 0: the style's cruising speed for `gait`.
Move FollowMove(std::vector<Vec2> route, Gait gait = Gait::kWalk, float speed = 0.0f);

inline constexpr size_t kMaxMoves = 256;
inline constexpr size_t kMaxRoutePoints = 1024;
inline constexpr float kMaxScriptSeconds = 1200.0f;  // the clip's length limit

struct LocomotionScript {
  Vec2 start = Vec2::Zero();  // (x, z) of the root at frame 0
  float start_yaw = 0.0f;     // [Units: rad]
  float floor_height = 0.0f;  // [Units: m] world y of the floor
  // Consecutive kFollow moves are one continuous route: the character
  // changes gait or speed at the joint without stopping. It comes to a stop
  // at the end of the last of them, or before a kIdle / kTurn. A kFollow
  // whose first leg points more than 60 degrees away from the character's
  // heading, while it stands, is preceded by a turn on the spot; at a route
  // corner sharper than 110 degrees the character stops and turns there.
  std::vector<Move> moves;  // [Limit: 1 .. kMaxMoves]
  std::string sequence_id;  // [Limit: 0 .. 256 bytes] copied into the clip
};

// Errors: InvalidArgument naming the field, e.g.
// "script.moves[2].speed: must be 0 or in [2, 4] for running, got 5".
absl::Status ValidateScript(const LocomotionScript& script);

// ---------------------------------------------------------------------------
// Stage 1: root motion.

struct RootSample {
  Vec2 position = Vec2::Zero();  // (x, z) on the floor
  float yaw = 0.0f;              // [Units: rad] unwrapped (continuous over frames)
  float speed = 0.0f;            // [Units: m/s] along the route, >= 0
  float acceleration = 0.0f;     // [Units: m/s^2] d speed / dt
  float yaw_rate = 0.0f;         // [Units: rad/s]
  // 0 walking, 1 running; ramps with speed when the gait is kRun so that a
  // start from standing walks its first steps.
  float run_weight = 0.0f;
  // The interaction this frame belongs to (an index into
  // RootMotion::interactions), -1 for plain locomotion.
  int interaction = -1;
};

// The frames of one kSit / kLie move, half-open ranges in frame indices:
// approach [approach_begin, sit_begin): walking to the seat and turning;
// sitting down [sit_begin, seated_begin); seated [seated_begin, rise_begin),
// which for kLie holds lying down [lie_begin, lying_begin), lying
// [lying_begin, getup_begin) and sitting up [getup_begin, getup_end);
// standing up [rise_begin, end).
struct InteractionSpan {
  Move::Kind kind = Move::Kind::kSit;
  InteractionTarget target;
  SitStyle sit_style;
  LieSide lie_side = LieSide::kBack;
  Vec2 stand_point = Vec2::Zero();  // where the root stands before sitting
  size_t approach_begin = 0, sit_begin = 0, seated_begin = 0;
  size_t lie_begin = 0, lying_begin = 0, getup_begin = 0, getup_end = 0;
  size_t rise_begin = 0, end = 0;
};

struct RootMotion {
  float frame_rate = clip::kDefaultFrameRate;
  std::vector<RootSample> samples;  // one per frame
  std::vector<InteractionSpan> interactions;
};

// Turns the script into per-frame root samples: routes are rounded at their
// corners (a corner is cut by at most 0.25 m, so clearance from obstacles
// shrinks by at most that much), speeds follow an acceleration-limited
// profile that slows for curves and stops at the end, and the heading turns
// toward the direction of travel at a bounded rate. Errors: those of
// ValidateScript, and InvalidArgument "script: longer than 1200 s" when the
// planned motion exceeds kMaxScriptSeconds.
absl::StatusOr<RootMotion> PlanRootMotion(const LocomotionScript& script,
                                          const LocomotionStyle& style);

// ---------------------------------------------------------------------------
// Stage 2: footsteps.

// Per frame, the gait phase and each foot's state. A gait cycle is two
// steps; phase in [0, 1) runs per cycle. The left foot is planted for local
// phase u in [0, duty) and swings for u in [duty, 1), with u = phase for the
// left foot and phase + 0.5 (mod 1) for the right. While the character
// stands still the phase pauses with both feet planted.
struct FootState {
  bool planted = true;
  // Planted: where. Swinging: the plant it left and the one it will land on.
  Vec2 plant = Vec2::Zero();       // (x, z) of the ankle's ground point
  float plant_yaw = 0.0f;          // [Units: rad] the foot's heading
  Vec2 next_plant = Vec2::Zero();  // swinging only
  float next_plant_yaw = 0.0f;     // swinging only
  float swing_progress = 0.0f;     // swinging only, [0, 1)
  float stance_progress = 0.0f;    // planted only, [0, 1]; 0 while paused
};

struct GaitFrame {
  float phase = 0.0f;      // [0, 1)
  float duty = 0.6f;       // stance share of the cycle, (0, 1)
  float frequency = 0.0f;  // [Units: cycles/s] 0 while paused
  bool stepping = false;   // false while paused (idle)
  FootState left;
  FootState right;
};

struct Footsteps {
  std::vector<GaitFrame> frames;  // one per root sample
};

// Plans the steps: step frequency and stance share from speed and gait,
// each foot landing where the root will be 35 % into its stance (offset
// sideways by the style's step width and turned out by its toe-out),
// steps on the spot while turning, and a closing step that brings the feet
// side by side when the character stops.
Footsteps PlanFootsteps(const RootMotion& root, const LocomotionStyle& style,
                        const skeleton::Skeleton& skeleton);

// ---------------------------------------------------------------------------
// Stage 3: poses and labels.

// Poses every frame (the pelvis carried by the stance legs at real gait's
// knee flexion, with sway and lean; feet that land on the heel, roll flat
// and push off from the ball; swing trajectories; two-bone IK; a
// counter-rotating trunk, counter-phase arm swing, a stabilised head, idle
// breathing and weight shifts) and labels it (studio/labels.h). The clip's proportions are the
// style's; its frame rate is root.frame_rate.
clip::Clip SynthesizeLocomotion(const RootMotion& root, const Footsteps& steps,
                                const LocomotionStyle& style, const skeleton::Skeleton& skeleton,
                                const LocomotionScript& script);

// All three stages. Errors: those of PlanRootMotion, and of
// skeleton::Skeleton::Create for the style's proportions.
absl::StatusOr<clip::Clip> Locomote(const LocomotionScript& script, const LocomotionStyle& style);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_LOCOMOTION_H_
