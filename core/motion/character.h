// One virtual human: its state, the command it carries out, and the
// per-frame controller of method.md ("Run-time loop", "Path planning and the
// task") around MotionNet.
//
// A frame is split in two so that a scheduler can evaluate many characters as
// one batch (core/motion/batch.h):
//   PrepareFrame: build X and I from the state (shared feature layout,
//     core/model/motion_state.h) and draw z from the character's own source;
//   (the caller evaluates MotionNet on the column)
//   FinishFrame:  apply Y in named stages (method.md's run-time loop;
//     character.cc has one function per stage):
//       ApplyPose     pose blend and bone lengths (step 3);
//       MoveRoot      the predicted root on the floor, kept on the navigable
//                     floor (slid along obstacles as Detour's
//                     moveAlongSurface) or, from the last steps to its
//                     object until it has left it, in the object's engaged
//                     region (world.h) (step 4);
//       ShiftWindow   the past shifts, the future is re-interpolated (6);
//       Steer         the running task's control of the goal series and the
//                     future trajectory (a simulated walker along the path;
//                     lying keeps turning the body out of the bed while it
//                     stands) (step 5);
//       SettleOnGoal  seated or lying on the object, the last centimetres
//                     and degrees to the goal are warped in (at most
//                     0.15 m/s, 30 deg/s);
//       KeepOutOfWalls a body reaching into a WALL object is moved out;
//       PlantFeet     the contact stage (foot_contact.h): leg IK keeps a
//                     foot labelled in contact where it landed and no foot
//                     joint under the surface below it nor inside
//                     furniture's side; the corrected pose is streamed, the
//                     network's own fed back
//                     (CharacterOptions::feed_back_contacts; docs/quality.md
//                     measures both choices);
//       KeepFrameOutOfWalls the streamed pose, whose feet PlantFeet moved,
//                     out of walls as KeepOutOfWalls (the body with it);
//       AdvanceTask   reached / failed (the strict reach rule, a
//                     no-progress watchdog, the time budget) and the phase,
//                     read from the body as well as the command.
//     method.md's goal-relative takeover is off: with the shipped model it
//     slid the seated body into the backrest (docs/quality.md lists every
//     departure and its measurement).
// Step() does both around a batch of one. A character's frames depend only on
// its start, its seed and its commands (with the frame at which each was
// given), never on the batch it was evaluated in.
//
// Frames: world, right-handed, +Y up, metres, characters face +Z
// (method.md); time in seconds since Create, one frame = 1/30 s.
//
// How the commands steer (method.md, measured with samp-motion-eval; see
// docs/quality.md, "The motion controller on the demo room"): a kinematic
// stand-in walker with the studio's speeds and turning rates follows the
// planned path (or the locomote direction) and gives the goal series (the
// data's walking goal: the root 1 s ahead) and the future trajectory's
// directions; everything else of the trajectory is the network's. An
// interaction walks to a stand point (sitting: 0.5 m in front of the goal;
// lying: the studio's edge seat beside the goal), turns to face out of the
// seat, and only then switches the sit/lie goal and the object's grid on.
// Per frame, no heap allocation.
//
// Thread safety: a Character is used by one thread at a time; different
// characters may run concurrently (the World is shared and immutable).
#ifndef SAMP_CORE_MOTION_CHARACTER_H_
#define SAMP_CORE_MOTION_CHARACTER_H_

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/base/seeded_random.h"
#include "core/clip/clip.h"
#include "core/geometry/geometry.h"
#include "core/model/motion_net.h"
#include "core/model/task_runner.h"
#include "core/motion/goals.h"
#include "core/motion/world.h"
#include "core/skeleton/skeleton.h"

namespace samp::motion {

using geometry::Quat;
using geometry::Rigid;
using geometry::Vec3;

inline constexpr double kFrameSeconds = 1.0 / 30.0;
inline constexpr float kWalkSpeed = 1.0f;  // [Units: m/s] method.md
inline constexpr float kRunSpeed = 3.0f;   // [Units: m/s]
inline constexpr double kDefaultTaskBudgetSeconds = 60.0;
inline constexpr double kMaxTaskBudgetSeconds = 3600.0;
// A task whose body makes no progress toward its end (path left, distance
// and facing to the goal, getting up) for this long fails with the reason.
inline constexpr double kNoProgressSeconds = 5.0;  // [Units: s] of motion time

// ---------------------------------------------------------------------------
// Commands. Field names in errors are given relative to the command, e.g.
// "interact.object_id"; callers prefix their own path ("command.").
// ---------------------------------------------------------------------------

struct IdleCommand {};
// Walk or run in a world direction (horizontal; normalised here).
struct LocomoteCommand {
  Vec3 direction = Vec3::UnitZ();
  float speed = 0.0f;  // [Units: m/s] [Limit: 0 .. 5] 0 = kWalkSpeed, or kRunSpeed when run
  bool run = false;
};
// Walk (or run) along a planned path to a point on the floor; reached when
// the root is within CharacterOptions::arrive_tolerance_m of the path's end
// (a target on furniture is reached next to it). A path that ends short of
// the target (nav::Path::partial) is walked to its end and then fails.
struct GoToCommand {
  Vec3 target = Vec3::Zero();
  bool run = false;
};
// When a sit or lie counts as reached (docs/sessions.md, "Reached"): the
// pelvis within `position` of the goal horizontally and resting on the
// surface (pelvis contact on, the pelvis kPelvisAboveSeat above the surface
// under it within kRestingHeight, as the training data's goals have it),
// the body facing within `facing_degrees` of the goal's forward (lying:
// along the body, pelvis to neck), the action's weight above
// CharacterOptions::reached_action_weight, and no joint deeper than
// `penetration` inside any furniture (scene::Scene::PenetrationDepth).
// Clients may loosen them.
struct ReachTolerances {
  float position = 0.08f;        // [Units: m] [Limit: 0.01 .. 1]
  float facing_degrees = 15.0f;  // [Units: degrees] [Limit: 1 .. 180]
  float penetration = 0.03f;     // [Units: m] [Limit: 0.005 .. 0.5]
};
inline constexpr float kPelvisAboveSeat = 0.10f;  // [Units: m]
// Cushions give: the meshes are their uncompressed tops, and the shipped
// network rests the pelvis 0.14-0.15 m above a soft sofa's (samp-motion-eval).
inline constexpr float kRestingHeight = 0.07f;  // [Units: m]
// Errors: InvalidArgument naming "<prefix>.position" etc.
absl::Status ValidateReachTolerances(const ReachTolerances& tolerances, std::string_view prefix);

// Walk to an object along a planned path and sit or lie on it.
struct InteractCommand {
  std::string object_id;
  clip::Action action = clip::Action::kSit;  // kSit or kLieDown
  std::optional<InteractionGoal> goal;       // unset: sampled by GoalNet
  ReachTolerances tolerances;
};
// Leave the seat or bed, then stand idle where the sitting down began.
// Reached when standing beside the object: sit/lie weight below 0.25, the
// pelvis above 85 % of its rest height, both feet on the floor (ankles
// within 3 cm of their flat-foot height), the root on the navigable floor
// and no joint deeper than 3 cm in any furniture; the body steps away to
// the stand point first where it must. On the next frame when already
// standing there.
struct StandUpCommand {};

struct Command {
  std::variant<IdleCommand, LocomoteCommand, GoToCommand, InteractCommand, StandUpCommand> kind;
  // Motion time after which a task (go to, interact, stand up) fails.
  double time_budget_s = kDefaultTaskBudgetSeconds;  // [Units: s] [Limit: > 0 .. kMax...]
};

// ---------------------------------------------------------------------------
// Phases, tasks, frames
// ---------------------------------------------------------------------------

// What the body is doing, read from the pose as well as the command: a
// phase never says standing or walking while the torso is horizontal, nor
// standing up while the body lies (tests/core/motion checks the pose
// against the phase). Upright: the torso (pelvis to neck) within 45 degrees
// of vertical; lying: beyond it.
enum class Phase {
  kIdle,         // upright, standing
  kLocomoting,   // upright, a locomote command
  kNavigating,   // upright, following the path's waypoints (to the stand point, turning there)
  kApproaching,  // upright at the stand point: the sit/lie goal and the grid are on
  kSittingDown,  // upright, lowering onto the seat (sit weight above 0.25)
  kSeated,       // a sit reached
  kLyingDown,    // lowering or lying on the way to the lie goal
  kLying,        // a lie reached, or a lying body on its way up (a retry, stand up)
  kStandingUp,   // upright or sitting up, rising from a seat or bed
};
const char* PhaseName(Phase phase);  // "idle", "navigating", ...

enum class TaskState {
  kNone,  // idle or locomote: no end condition
  kRunning,
  kReached,  // stays reached until the next command
  kFailed,   // stays failed until the next command
};

struct TaskStatus {
  TaskState state = TaskState::kNone;
  // kFailed: why, for people ("no progress for 5 s seated 0.12 m from the
  // goal, facing 20 deg off", "no path: the goal's floor is not reachable
  // from here", "time budget of 30 s exhausted 0.84 m from the goal", ...).
  std::string detail;
  double started_at = 0.0;  // [Units: s] character time of the command
};

// What SetCommand decided: the route and, for an interaction, the goal.
struct TaskPlan {
  std::vector<Vec3> waypoints;  // empty for idle, locomote, stand up
  bool partial = false;         // the path ends short of the goal
  std::optional<InteractionGoal> goal;
  clip::Action action = clip::Action::kIdle;
};

// One output frame.
struct CharacterFrame {
  double time = 0.0;  // [Units: s] since Create; the first frame is 1/30
  Rigid root;         // on the floor, +Z its forward (skeleton::RootFrame)
  // Per joint, relative to its parent's: the network's rotations fitted to
  // its positions (skeleton::FitRotationsToPositions), so that engines
  // playing rotations see the positions' contacts.
  skeleton::JointRotations local_rotations;
  // World; forward kinematics of local_rotations from the rest offsets (the
  // two agree to float rounding).
  skeleton::JointPositions global_positions;
  clip::ContactLabels contacts;  // pelvis, right_wrist, left_wrist, right_ankle, left_ankle
  clip::ActionWeights actions;   // idle, walk, run, sit, lie_down
  Phase phase = Phase::kIdle;
};

// ---------------------------------------------------------------------------
// The character
// ---------------------------------------------------------------------------

struct CharacterOptions {
  // World; y is replaced by the floor height. Off the navigable floor (in
  // furniture, against a wall) it is moved to the nearest navigable point
  // within kMaxStartSnap; current().root says where the character stands.
  Vec3 start_position = Vec3::Zero();
  float start_heading = 0.0f;  // [Units: rad] about +Y; 0 faces +Z
  uint64_t seed = 0;
  // MotionNet's latent code z ~ N(0, sigma^2) every frame (latent.h).
  float latent_sigma = model::kMotionNetLatentSigma;  // [Limit: 0 .. kMaxLatentSigma]
  float arrive_tolerance_m = 0.3f;                    // [Units: m] go-to target, horizontal
  // An interaction is reached (with its ReachTolerances) once the action's
  // weight exceeds this.
  float reached_action_weight = 0.75f;  // [Limit: 0 .. 1]
  // The contact stage's corrected pose is only what is streamed (false: the
  // network's own pose is fed back), or also what the next frame's input
  // sees (true). Fed back, the planted feet hold the network's walk back and
  // it stalls short of its stand points (docs/quality.md measures both).
  bool feed_back_contacts = false;
};
inline constexpr float kMaxStartSnap = 1.0f;  // [Units: m]

class Character {
 public:
  // A character standing idle at the start. Errors: InvalidArgument naming
  // "start_position" (not finite, outside the scene bounds, or no navigable
  // floor within kMaxStartSnap), "start_heading", "latent_sigma" and the
  // tolerances; FailedPrecondition
  // when the world lacks a member or its MotionNet's state and interaction
  // sizes are not the feature layout's.
  static absl::StatusOr<std::unique_ptr<Character>> Create(std::shared_ptr<const World> world,
                                                           const CharacterOptions& options);
  ~Character();
  Character(const Character&) = delete;
  Character& operator=(const Character&) = delete;

  // Replaces the running command from the next frame on; the motion stays
  // continuous (the state is kept, only the control changes). Plans the
  // route (core/nav) and, for an interaction without a goal, samples one
  // with SampleInteractionGoals from the character's random source.
  // Errors (the running command is then unchanged): InvalidArgument naming
  // the field ("locomote.direction" not finite or without horizontal extent,
  // "locomote.speed", "go_to.target", "interact.action" for an action the
  // object does not afford, "interact.goal.position",
  // "interact.tolerances.*", "time_budget");
  // NotFound naming "interact.object_id" for an unknown object. An
  // unreachable target is not an error: the task runs and fails with a
  // reason (a partial path is followed to its end first).
  absl::StatusOr<TaskPlan> SetCommand(const Command& command);

  // The two halves of a frame (see the top of this file). `x` is 647 floats,
  // `i` 2048, `z` the MotionNet's latent size; `y` 647. Every PrepareFrame
  // must be followed by exactly one FinishFrame before the next
  // PrepareFrame or SetCommand (a programming error otherwise: aborts).
  void PrepareFrame(absl::Span<float> x, absl::Span<float> i, absl::Span<float> z);
  CharacterFrame FinishFrame(absl::Span<const float> y);
  // Ends a PrepareFrame whose network evaluation failed, without a frame:
  // the state is as before PrepareFrame except that the latent code was
  // drawn and the interaction grid's filter advanced one step. No-op when
  // no frame is prepared.
  void AbandonFrame();

  // One frame on its own (a batch of one).
  absl::StatusOr<CharacterFrame> Step(model::MotionNetScratch* scratch,
                                      model::TaskRunner* runner = nullptr);

  const TaskStatus& task() const;
  Phase phase() const;
  double time() const;  // [Units: s] of the last finished frame
  const skeleton::Skeleton& skeleton() const;
  const World& world() const;
  // The frame the character is in now (before any step: its start).
  const CharacterFrame& current() const;

 private:
  struct State;
  explicit Character(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace samp::motion

#endif  // SAMP_CORE_MOTION_CHARACTER_H_
