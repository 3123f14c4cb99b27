#include "core/motion/character.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/model/feature_layout.h"
#include "core/model/latent.h"
#include "core/model/motion_state.h"
#include "core/motion/foot_contact.h"
#include "core/nn/layers.h"

namespace samp::motion {
namespace {

using clip::Action;
using model::FeatureLayout;
using model::TrajectorySample;
using skeleton::Joint;

constexpr int kA = static_cast<int>(Action::kIdle);
constexpr int kW = static_cast<int>(Action::kWalk);
constexpr int kS = static_cast<int>(Action::kSit);
constexpr int kL = static_cast<int>(Action::kLieDown);
constexpr float kPi = 3.14159265f;

// The window at frame resolution: 61 sub-samples from -1 s to +1 s, the
// current frame at 30; window key k is sub-sample 5 k.
constexpr int kDense = 2 * FeatureLayout::kFrameRate + 1;
constexpr int kNow = FeatureLayout::kFrameRate;
constexpr int kStep = FeatureLayout::kFramesPerSample;

// Controller constants. method.md gives the blend weights; the stand-in's
// speeds and turning rates are the studio's (studio/root_motion.cc); the
// rest were tuned with samp-motion-eval on the demo room, and where a value
// departs from method.md, docs/quality.md ("The motion controller on the
// demo room") says what the method's value did with the shipped model.
struct Control {
  // Network goal corrections kept per frame (method.md run-time step 5:
  // 0.1 idle, 0.25 walking, 0 sitting). Walking at 0.25 the network's own
  // goal drags the goal along its drift and it circles its target, so 0.
  float net_goal_idle = 0.1f;
  float net_goal_walk = 0.0f;
  // The stand-in's goal path blended into the goal series per frame
  // (method.md's user-control weight).
  float user_goal = 0.25f;
  // The stand-in's facing blended into the future trajectory's directions,
  // scaled by how far ahead the sub-sample lies (0 now, 1 at +1 s). Its
  // positions are not blended: that made the network veer.
  float user_direction = 1.0f;
  // Holding still (idle, standing up) the stand-in's positions are blended
  // into the future trajectory too: the network left alone slides sideways
  // at about 3 cm/s while standing and rarely gets up from lying.
  float idle_hold = 0.25f;
  // The static goal's per-frame weight at sub-sample i: ((i+1)/61)^2 x this.
  float static_goal = 0.25f;
  // The stand-in's actions blended into the future trajectory's labels
  // (ramped like the directions), and standing up from a seat or a bed.
  float user_actions = 0.5f;
  float stand_up_actions = 0.5f;
  float sit_up_weight = 0.5f;  // lie weight above which getting up sits up first
  float sit_up_actions = 0.25f;
  // Once seated on the bed's edge (pelvis contact above seated_contact),
  // lying: the labels ahead are drawn to lying at this weight (ramped,
  // clamped to 1).
  float lie_push = 2.0f;
  // Lying: the approach facing kept in the future directions while the
  // sit + lie weight is below turn_on_below (see FinishFrame).
  float approach_turn = 1.0f;
  float turn_on_below = 0.5f;
  float turn_on_above = 0.45f;  // [Units: rad] facing error
  // A lie that stalls (lying, the pelvis no nearer the goal by
  // stall_progress for stall_seconds while further than the tolerance) is
  // given up: the body gets up to the stand point and approaches again,
  // at most max_retries times. Left lying there it creeps toward the goal
  // over many seconds, most of them with an arm or the torso in the
  // mattress.
  float stall_lie_weight = 0.9f;
  float stall_progress = 0.03f;  // [Units: m]
  double stall_seconds = 1.0;    // [Units: s]
  int max_retries = 1;
  float seated_contact = 0.8f;
  float moving_speed = 0.3f;  // [Units: m/s] the stand-in above: walking labels
  // The stand-in (studio/root_motion.cc: cruise 0.9 .. 1.6 m/s, about
  // 1.3 m/s^2, 2.5 rad/s moving and 1.6 rad/s on the spot).
  float navigation_speed = 1.2f;  // [Units: m/s]
  float acceleration = 1.3f;      // [Units: m/s^2]
  float deceleration = 1.5f;      // [Units: m/s^2]
  float yaw_rate_moving = 2.5f;   // [Units: rad/s]
  float yaw_rate_on_spot = 1.6f;  // [Units: rad/s]
  // The authors' demo: forward while within 45 degrees, turning beyond 10.
  float turn_above = 0.7854f;       // [Units: rad]
  float walk_within = 0.1745f;      // [Units: rad]
  float lookahead = 0.5f;           // [Units: m] pursuit point along the path
  float end_radius = 0.08f;         // [Units: m] at the path's end
  float settle_radius = 0.3f;       // [Units: m] turn to the final facing within
  float shuffle_rate = 1.5f;        // [Units: 1/s] settling: share of the rest per second
  float hold_radius = 0.3f;         // [Units: m] idle: walk back beyond this
  float locomote_reach = 20.0f;     // [Units: m] a locomote command's line
  float locomote_lookahead = 2.5f;  // [Units: m] how far ahead it is checked for obstacles
  // Path following (method.md: 0.3-0.5 m).
  float waypoint_radius = 0.4f;
  // The sit/lie goal and the object's grid come on at the stand point:
  // within arrive_radius of it, or settled within settle_radius for
  // settle_timeout, facing out of the seat within arrive_facing. (Switched
  // on at the last corner, as method.md has it, the network walks straight
  // at the seat, through its arm.)
  float arrive_radius = 0.1f;      // [Units: m] sitting
  float arrive_radius_lie = 0.3f;  // [Units: m]
  float arrive_facing = 1.0f;      // [Units: rad]
  double settle_timeout = 1.5;     // [Units: s]
  // How far in front of a sit goal the character walks to (the studio's
  // StandDistance: about a thigh, at least the seat's depth ahead of the
  // pelvis plus 0.15 m).
  float stand_distance = 0.5f;
  float max_exit_distance = 2.0f;  // [Units: m] standing up: farther, not the seat left
  // Lying: the edge seat lies edge_inset inside the bed's edge beside the
  // goal, the stand point lie_stand_distance out from it (studio/rooms.h).
  float edge_inset = 0.2f;
  float lie_stand_distance = 0.45f;
  // A partial path ending further than this from its target fails the task.
  float partial_tolerance = 0.5f;
  // The interaction grid glides onto (and off) the object at this factor.
  float grid_filter = 0.9f;
  // Standing up: the object stays sensed until sit + lie weight falls below.
  float release_weight = 0.25f;

  // MoveRoot: the root stays on the navigable floor (within nav_slack of
  // the mesh, which keeps the agent radius from obstacles); a root found
  // off it (rising from a seat) is brought back at nav_recover_speed. While
  // the body is on or at its object the root may also stand in the
  // object's engaged region (world.h's InEngagedRegion).
  float nav_slack = 0.03f;         // [Units: m]
  float nav_recover_speed = 1.0f;  // [Units: m/s]
  float squeeze_speed = 0.3f;      // [Units: m/s] a blocked walk toward its path's line
  float max_wall_push = 0.3f;      // [Units: m] per frame, out of walls
  // SettleOnGoal: once the sit/lie weight passes settle_weight with the
  // pelvis on the seat (its contact above settle_contact) within
  // settle_reach of the goal, the body is warped toward the goal's pelvis
  // and facing at most settle_speed and settle_turn (the network lands
  // within 10-20 cm of the goal and stops correcting). Warping earlier, while
  // the body still lowers, drags the thighs through the seat's front (7 %
  // of the demo sofa's frames penetrating against 0.6 %); pressing the
  // pelvis down onto the seat did the same (15 %).
  float settle_weight = 0.9f;
  float settle_contact = 0.5f;      // and the pelvis on the seat
  float settle_reach = 0.35f;       // [Units: m]
  float settle_speed = 0.15f;       // [Units: m/s]
  float settle_turn = 0.52f;        // [Units: rad/s] 30 deg/s
  float settle_max_facing = 0.79f;  // [Units: rad] 45 deg
  float settle_clearance = 0.02f;   // [Units: m] how deep the torso may rest in a backrest
  // The progress watchdog: the task's remaining-work measure must fall by
  // progress_step within kNoProgressSeconds (m of path or distance; facing
  // error counts facing_metres per radian, a sit/lie weight short of its
  // end weight_metres per unit).
  float progress_step = 0.05f;  // [Units: m]
  float facing_metres = 0.3f;   // [Units: m/rad]
  float weight_metres = 0.5f;   // [Units: m]
  // Reading the body: upright while the torso (pelvis to neck) stays within
  // upright_angle of vertical.
  float upright_angle = 0.785f;  // [Units: rad] 45 deg
  // Standing up counts as done with the ankles within feet_on_floor of
  // their flat-foot height and no joint deeper than body_clear in furniture.
  float feet_on_floor = 0.03f;  // [Units: m]
  float body_clear = 0.03f;     // [Units: m]
  // PlantFeet: a foot joint inside furniture is lifted out by stepping up
  // to at most surface_search metres, or moved out through its side as far.
  float surface_search = 0.4f;  // [Units: m]
  float surface_step = 0.02f;   // [Units: m]
};
constexpr Control kControl;
// A point this close to the navmesh is on it (Detour's float rounding).
constexpr float kOnMesh = 1e-3f;  // [Units: m]

float Clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }

Vec3 Horizontal(const Vec3& v) { return Vec3(v.x(), 0.0f, v.z()); }

using geometry::HorizontalDistance;

Vec3 ForwardOf(const Rigid& frame) { return frame.linear() * Vec3::UnitZ(); }

Vec3 UnitHorizontal(const Vec3& v, const Vec3& fallback) {
  const Vec3 h = Horizontal(v);
  const float n = h.norm();
  return n > 1e-6f ? Vec3(h / n) : fallback;
}

// The angle between two directions' horizontal parts, radians in [0, pi].
float HorizontalAngle(const Vec3& a, const Vec3& b) {
  const Vec3 ha = UnitHorizontal(a, Vec3::UnitZ());
  const Vec3 hb = UnitHorizontal(b, Vec3::UnitZ());
  return std::acos(std::clamp(ha.dot(hb), -1.0f, 1.0f));
}

// Signed yaw from `from` to `to` (radians, positive turns +Z toward +X).
float SignedYaw(const Vec3& from, const Vec3& to) {
  return std::remainder(std::atan2(to.x(), to.z()) - std::atan2(from.x(), from.z()), 2.0f * kPi);
}

clip::ActionWeights OneHot(int action) {
  clip::ActionWeights w = {0, 0, 0, 0, 0};
  w[static_cast<size_t>(action)] = 1.0f;
  return w;
}

template <typename T>
T Lerp(const T& a, const T& b, float t) {
  return a + t * (b - a);
}

clip::ActionWeights LerpActions(const clip::ActionWeights& a, const clip::ActionWeights& b,
                                float t) {
  clip::ActionWeights out;
  for (int k = 0; k < clip::kActionCount; ++k) out[k] = a[k] + t * (b[k] - a[k]);
  return out;
}

bool FiniteVec(const Vec3& v) { return v.allFinite(); }

// The standing start (see Character::Create): the rest pose with the arms
// lowered from the T-pose to hang beside the body, at `position` facing
// `heading`.
skeleton::GlobalPose StandingPose(const skeleton::Skeleton& sk, const Vec3& position,
                                  float heading) {
  skeleton::Pose pose = skeleton::Pose::Rest(sk);
  // Rest arms point along +-X; 80 degrees about +-Z brings them down to a
  // relaxed hang a little away from the thighs.
  constexpr float kArmDown = 80.0f * 3.14159265f / 180.0f;
  pose.local_rotations[skeleton::Index(Joint::kLeftShoulder)] =
      Quat(Eigen::AngleAxisf(-kArmDown, Vec3::UnitZ()));
  pose.local_rotations[skeleton::Index(Joint::kRightShoulder)] =
      Quat(Eigen::AngleAxisf(kArmDown, Vec3::UnitZ()));
  // A slight bend at the elbows, as people stand.
  pose.local_rotations[skeleton::Index(Joint::kLeftElbow)] =
      Quat(Eigen::AngleAxisf(-0.15f, Vec3::UnitY()));
  pose.local_rotations[skeleton::Index(Joint::kRightElbow)] =
      Quat(Eigen::AngleAxisf(0.15f, Vec3::UnitY()));
  const Quat yaw(Eigen::AngleAxisf(heading, Vec3::UnitY()));
  pose.local_rotations[0] = yaw * pose.local_rotations[0];
  const Vec3 rest_pelvis = sk.RestPosition(Joint::kPelvis);
  pose.root_position = position + yaw * Vec3(0.0f, rest_pelvis.y(), 0.0f);
  return skeleton::ForwardKinematics(sk, pose);
}

// ---------------------------------------------------------------------------
// Tasks: what each command keeps while it runs (one alternative per command,
// so that a new command has one obvious place).

// A planned path being walked: its waypoints and the next one to reach.
struct Route {
  std::vector<Vec3> waypoints;
  size_t next = 1;
  bool fails_at_end = false;  // a partial path: the task fails at its end
  float shortfall = 0.0f;     // [Units: m] its end's distance from the target

  bool OnLastLeg() const { return next + 1 >= waypoints.size(); }
  // Passes waypoints within the radius (method.md: 0.3-0.5 m).
  void Advance(const Vec3& here) {
    while (next + 1 < waypoints.size() &&
           HorizontalDistance(here, waypoints[next]) < kControl.waypoint_radius) {
      ++next;
    }
  }
  // Horizontal metres left along the path from `here`.
  float Remaining(const Vec3& here) const {
    float remaining = 0.0f;
    for (size_t w = next; w < waypoints.size(); ++w) {
      remaining += HorizontalDistance(w == next ? here : waypoints[w - 1], waypoints[w]);
    }
    return remaining;
  }
};

struct IdleTask {};
struct LocomoteTask {
  Vec3 direction = Vec3::UnitZ();  // horizontal unit
};
struct GoToTask {
  Route route;
};
struct InteractTask {
  enum class Stage {
    kWalking,      // along the route to the stand point, turning there
    kApproaching,  // the sit/lie goal and the object's grid are on
    kRetrying,     // a stalled lie given up: getting up to the stand point
  };
  Stage stage = Stage::kWalking;
  Route route;
  const scene::SceneObject* object = nullptr;
  clip::Goal goal;  // the static goal: pelvis, forward, one-hot action
  bool lie = false;
  ReachTolerances tolerances;
  Vec3 approach_point = Vec3::Zero();    // where the walk ends
  Vec3 approach_facing = Vec3::UnitZ();  // and the way the body turns there
  double settled_seconds = 0.0;          // near the approach point, facing out
  // A lie that stalls (kControl.stall_*) is retried at most max_retries.
  int retries = 0;
  float stall_best = geometry::kInfinity;  // [Units: m] nearest pelvis-goal distance since
  double stall_since = 0.0;                // [Units: s] it last improved
};
struct StandUpTask {};
using Task = std::variant<IdleTask, LocomoteTask, GoToTask, InteractTask, StandUpTask>;

// What the reach rule (ReachTolerances) finds at a frame.
struct ReachCheck {
  float distance = 0.0f;  // [Units: m] pelvis to goal, horizontal
  float height = 0.0f;    // [Units: m] pelvis above the surface under it, less kPelvisAboveSeat
  float facing = 0.0f;    // [Units: degrees]
  float weight = 0.0f;    // the action's weight
  bool resting = false;   // pelvis contact on and |height| within kRestingHeight
  float depth = 0.0f;     // [Units: m] the deepest joint inside furniture
  Joint deepest = Joint::kPelvis;
};

std::string JointText(Joint joint) { return std::string(skeleton::JointName(joint)); }

}  // namespace

struct Character::State {
  explicit State(skeleton::Skeleton body) : skeleton(std::move(body)) {}

  std::shared_ptr<const World> world;
  CharacterOptions options;
  skeleton::Skeleton skeleton;
  base::SeededRandom latent_random{0};
  base::SeededRandom goal_random{0};
  int latent_size = 0;

  // The character's state: MotionState's keys are refreshed from the
  // frame-resolution window after every frame.
  model::MotionState state;
  Rigid root = Rigid::Identity();
  std::array<TrajectorySample, kDense> trajectory;
  std::array<clip::Goal, kDense> goals;
  bool root_on_floor = true;  // within kControl.nav_slack of the navmesh last frame

  // The sensed object and how far its grid has glided in (0 .. 1).
  const scene::SceneObject* grid_object = nullptr;
  float grid_alpha = 0.0f;
  // An object left behind by a command change, sensed until the sit/lie
  // weight falls below kControl.release_weight.
  const scene::SceneObject* lingering_object = nullptr;

  // The running command.
  Task task;
  TaskStatus status;
  double time_budget = kDefaultTaskBudgetSeconds;
  float speed = kWalkSpeed;
  clip::Action gait = Action::kWalk;
  // Where holding still (idle, standing up, a retry) stands and faces.
  Vec3 hold_spot = Vec3::Zero();
  Vec3 hold_forward = Vec3::UnitZ();
  // Where the last sitting down or lying down began: standing up returns there.
  bool has_exit = false;
  Vec3 exit_point = Vec3::Zero();
  Vec3 exit_facing = Vec3::UnitZ();
  // The progress watchdog: the least remaining work seen and since when.
  float progress_best = geometry::kInfinity;
  double progress_since = 0.0;
  Phase phase = Phase::kIdle;

  double time = 0.0;
  CharacterFrame current;
  bool prepared = false;
  FootContact feet;

  // Step()'s batch of one.
  nn::Matrix x, i, z, y;

  float ActionWeight(int a) const { return trajectory[kNow].actions[static_cast<size_t>(a)]; }
  float SeatedWeight() const { return ActionWeight(kS) + ActionWeight(kL); }
  float PelvisContact() const {
    return state.contacts[static_cast<int>(clip::ContactPoint::kPelvis)];
  }
  InteractTask* interact() { return std::get_if<InteractTask>(&task); }
  const InteractTask* interact() const { return std::get_if<InteractTask>(&task); }
  float StandingHeight() const { return 0.85f * skeleton.RestPosition(Joint::kPelvis).y(); }
  float FloorAt(const Vec3& p) const { return world->floor->HeightAt(p.x(), p.z()); }

  void RefreshKeys() {
    for (int k = 0; k < FeatureLayout::kWindowSamples; ++k) {
      state.trajectory[k] = trajectory[kStep * k];
      state.goals[k] = goals[kStep * k];
    }
  }

  // ---- Reading the body (the streamed pose).

  // The torso's angle from vertical, radians.
  float TorsoTilt() const { return TorsoTiltOf(current.global_positions); }
  bool Upright() const { return TorsoTilt() < kControl.upright_angle; }
  bool PelvisUp() const {
    const Vec3& pelvis = current.global_positions[0];
    return pelvis.y() - FloorAt(pelvis) > StandingHeight();
  }
  // Which way the body at `positions` faces for a goal: seated, the root's
  // forward; lying, along the body from the pelvis to the neck (the lie
  // goal's forward).
  Vec3 FacingOf(const skeleton::JointPositions& positions, bool lie) const {
    if (!lie) return ForwardOf(root);
    return UnitHorizontal(positions[skeleton::Index(Joint::kNeck)] - positions[0], ForwardOf(root));
  }
  Vec3 BodyFacing(bool lie) const { return FacingOf(current.global_positions, lie); }
  // The deepest joint inside furniture.
  std::pair<float, Joint> DeepestJoint() const {
    float depth = 0.0f;
    Joint deepest = Joint::kPelvis;
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      const float d = world->scene->PenetrationDepth(current.global_positions[j]);
      if (d > depth) {
        depth = d;
        deepest = skeleton::JointAt(j);
      }
    }
    return {depth, deepest};
  }
  // The higher ankle's height above its flat-foot height on the floor.
  float FeetAboveFloor() const {
    float worst = 0.0f;
    for (Joint ankle : {Joint::kLeftAnkle, Joint::kRightAnkle}) {
      const Vec3& a = current.global_positions[skeleton::Index(ankle)];
      worst = std::max(worst, a.y() - FloorAt(a) - skeleton.ankle_height());
    }
    return worst;
  }
  // How far the root is off the navigable floor (0 on it).
  float RootOffFloor() const {
    const Vec3 here = root.translation();
    absl::StatusOr<Vec3> near = world->navmesh->NearestNavigable(here);
    return near.ok() ? HorizontalDistance(*near, here) : geometry::kInfinity;
  }

  // The seat under the pelvis: the highest point of the object's own mesh
  // below it (NaN off the object).
  static float SeatUnder(const scene::SceneObject& object, const Vec3& pelvis) {
    return scene::HighestSurfaceBelow(object.world_mesh, object.world_bounds, pelvis.x(),
                                      pelvis.z(), pelvis.y());
  }

  // The reach rule's measures; the costly ones (the seat under the pelvis,
  // every joint's depth) only when `full` or the cheap ones pass.
  ReachCheck CheckReach(const InteractTask& t, bool full = false) const {
    ReachCheck c;
    const Vec3& pelvis = current.global_positions[0];
    c.distance = HorizontalDistance(pelvis, t.goal.position);
    c.facing = HorizontalAngle(BodyFacing(t.lie), t.goal.forward) * 180.0f / kPi;
    c.weight = ActionWeight(t.lie ? kL : kS);
    if (!full && (c.distance > t.tolerances.position || c.facing > t.tolerances.facing_degrees ||
                  c.weight <= options.reached_action_weight || PelvisContact() <= 0.5f)) {
      return c;  // not reached whatever the rest: height, resting and depth unmeasured
    }
    c.height = pelvis.y() - kPelvisAboveSeat - SeatUnder(*t.object, pelvis);  // NaN: none
    c.resting = PelvisContact() > 0.5f && std::fabs(c.height) <= kRestingHeight;
    std::tie(c.depth, c.deepest) = DeepestJoint();
    return c;
  }
  bool Reached(const InteractTask& t, const ReachCheck& c) const {
    return c.distance <= t.tolerances.position && c.resting &&
           c.facing <= t.tolerances.facing_degrees && c.weight > options.reached_action_weight &&
           c.depth <= t.tolerances.penetration;
  }
  // What keeps a sit or lie from counting as reached, for people.
  std::string ReachShortfall(const InteractTask& t, const ReachCheck& c) const {
    std::string out = absl::StrFormat("%.2f m from the goal", c.distance);
    if (c.facing > t.tolerances.facing_degrees)
      absl::StrAppendFormat(&out, ", facing %.0f deg off", c.facing);
    if (c.weight <= options.reached_action_weight) {
      absl::StrAppendFormat(&out, ", %s weight %.2f", t.lie ? "lie" : "sit", c.weight);
    }
    if (!c.resting) {
      if (!std::isfinite(c.height)) {
        out += ", no seat under the pelvis";
      } else {
        absl::StrAppendFormat(&out, ", pelvis %.2f m %s its resting height%s", std::fabs(c.height),
                              c.height > 0 ? "above" : "below",
                              PelvisContact() > 0.5f ? "" : " without seat contact");
      }
    }
    if (c.depth > t.tolerances.penetration) {
      absl::StrAppendFormat(&out, ", the %s %.1f cm inside furniture", JointText(c.deepest),
                            100.0f * c.depth);
    }
    return out;
  }

  // ---- Frames.

  void FillFrame(const skeleton::Pose& local, const skeleton::GlobalPose& global) {
    current.time = time;
    current.root = root;
    current.local_rotations = local.local_rotations;
    current.global_positions = global.positions;
    current.contacts = state.contacts;
    current.actions = trajectory[kNow].actions;
    current.phase = phase;
  }

  // Why a task ran out of time, for people: how far from what it was
  // heading for, and where it got stuck. A distance that is not finite
  // (a body that diverged) is said so rather than printed as "inf".
  std::string BudgetFailure() const {
    const Vec3 here = root.translation();
    const Vec3& pelvis = current.global_positions[0];
    std::string where;
    float distance = 0.0f;
    if (const InteractTask* t = interact()) {
      distance = (pelvis - t->goal.position).norm();
      where = absl::StrCat(" from the goal (", PhaseName(phase));
      if (t->stage == InteractTask::Stage::kWalking) {
        absl::StrAppend(&where, absl::StrFormat(", %.2f m from the stand point",
                                                HorizontalDistance(here, t->approach_point)));
      }
      if (t->retries > 0) absl::StrAppend(&where, ", after ", t->retries, " retried approach");
      where += ")";
    } else if (const GoToTask* g = std::get_if<GoToTask>(&task)) {
      distance =
          g->route.waypoints.empty() ? 0.0f : HorizontalDistance(here, g->route.waypoints.back());
      where = " from the goal";
    } else if (std::holds_alternative<StandUpTask>(task)) {
      return absl::StrFormat("time budget of %g s exhausted standing up: %s", time_budget,
                             StandUpShortfall());
    }
    if (!std::isfinite(distance)) {
      return absl::StrCat("time budget of ", absl::StrFormat("%g", time_budget),
                          " s exhausted; the body's position is not finite");
    }
    return absl::StrFormat("time budget of %g s exhausted %.2f m%s", time_budget, distance, where);
  }

  // What keeps standing up from counting as done (StandUpCommand).
  std::string StandUpShortfall() const {
    std::vector<std::string> missing;
    const float seated = SeatedWeight();
    if (seated >= kControl.release_weight) {
      missing.push_back(absl::StrFormat("still %s (sit + lie weight %.2f)",
                                        Upright() ? "seated" : "lying", seated));
    }
    if (!PelvisUp()) missing.push_back("the pelvis below standing height");
    const float feet = FeetAboveFloor();
    if (feet > kControl.feet_on_floor) {
      missing.push_back(absl::StrFormat("a foot %.2f m above the floor", feet));
    }
    const float off = RootOffFloor();
    if (off > kControl.nav_slack) {
      missing.push_back(std::isfinite(off)
                            ? absl::StrFormat("the root %.2f m off the navigable floor", off)
                            : std::string("the root far off the navigable floor"));
    }
    const auto [depth, joint] = DeepestJoint();
    if (depth > kControl.body_clear) {
      missing.push_back(
          absl::StrFormat("the %s %.1f cm inside furniture", JointText(joint), 100.0f * depth));
    }
    return missing.empty() ? std::string("standing") : absl::StrJoin(missing, ", ");
  }

  bool StoodUp() const {
    return SeatedWeight() < kControl.release_weight && PelvisUp() &&
           FeetAboveFloor() <= kControl.feet_on_floor && RootOffFloor() <= kControl.nav_slack &&
           DeepestJoint().first <= kControl.body_clear;
  }

  const scene::SceneObject* DesiredGridObject() const {
    const InteractTask* t = interact();
    if (t != nullptr && t->stage == InteractTask::Stage::kApproaching) return t->object;
    return lingering_object;
  }

  // The object the body is on or at, over whose footprint the root may
  // stand (MoveRoot): the interaction's once it walks its last leg, else
  // one being left.
  const scene::SceneObject* EngagedObject() const {
    const InteractTask* t = interact();
    if (t != nullptr && status.state != TaskState::kFailed &&
        (t->stage != InteractTask::Stage::kWalking || t->route.OnLastLeg())) {
      return t->object;
    }
    if (lingering_object != nullptr) return lingering_object;
    if (grid_object != nullptr && SeatedWeight() >= kControl.release_weight) return grid_object;
    return nullptr;
  }

  bool InEngagedRegion(const scene::SceneObject& object, const Vec3& p) const {
    return motion::InEngagedRegion(*world->scene, *world->floor, world->navmesh->agent().radius,
                                   object, p);
  }

  // ---- Stages of FinishFrame (in order).

  // Step 3: the predicted positions averaged with the old ones moved by the
  // predicted velocities, rotations from the predicted axes, the skeleton's
  // bone lengths re-imposed.
  void ApplyPose(const model::MotionState& next) {
    constexpr float kDt = static_cast<float>(kFrameSeconds);
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      state.pose.positions[j] = 0.5f * (state.pose.positions[j] + next.velocities[j] * kDt) +
                                0.5f * next.pose.positions[j];
      state.pose.rotations[j] = next.pose.rotations[j];
    }
    skeleton::ImposeBoneLengths(skeleton, &state.pose.positions);
    state.velocities = next.velocities;
    state.future_positions = next.future_positions;
    for (int c = 0; c < clip::kContactCount; ++c) state.contacts[c] = Clamp01(next.contacts[c]);
  }

  // Where the root may go from `from` toward `want` (horizontal; y unused):
  // on the navigable floor it goes; off it, a root that was on the floor
  // slides along the mesh's edge (Detour's moveAlongSurface), one that was
  // not is brought back toward the floor at nav_recover_speed. While the
  // body is at its object the object's padded footprint is allowed too,
  // and a move out of it onto other off-mesh floor is refused.
  Vec3 KeepOnFloor(const Vec3& from, const Vec3& want) {
    const nav::NavMesh& nav = *world->navmesh;
    const scene::SceneObject* engaged = EngagedObject();
    if (engaged != nullptr && InEngagedRegion(*engaged, want)) {
      root_on_floor = false;
      return want;
    }
    // On the mesh (to Detour's rounding) the move stands; anything further
    // out is slid back, so that a walk pressing into an obstacle never
    // settles in the slack band, where the squeeze below would not act.
    const absl::StatusOr<Vec3> near = nav.NearestNavigable(want);
    if (near.ok() && HorizontalDistance(*near, want) <= kOnMesh) {
      root_on_floor = true;
      return want;
    }
    if (engaged != nullptr && InEngagedRegion(*engaged, from)) {
      root_on_floor = false;
      return from;
    }
    if (root_on_floor) {
      absl::StatusOr<Vec3> slid = nav.MoveAlongSurface(from, want);
      const Vec3 wanted = Horizontal(want - from);
      if (slid.ok() && Horizontal(*slid - from).dot(wanted) < 0.5f * wanted.squaredNorm()) {
        // Blocked (walking into the inside of a corner the path hugs): the
        // walk squeezes toward the path's line, where the corridor is.
        const Vec3 pull = PathPull(from);
        if (pull.squaredNorm() > 0.0f) {
          absl::StatusOr<Vec3> squeezed = nav.MoveAlongSurface(from, want + pull);
          if (squeezed.ok()) slid = squeezed;
        }
      }
      if (slid.ok()) {
        root_on_floor = true;
        return *slid;
      }
    }
    root_on_floor = false;
    if (!near.ok()) return want;
    const Vec3 back = Horizontal(*near - want);
    const float gap = back.norm();
    const float step =
        std::min(gap, kControl.nav_recover_speed * static_cast<float>(kFrameSeconds));
    if (gap - step <= kControl.nav_slack) root_on_floor = true;
    return want + (step / gap) * back;
  }

  // Toward the line of the route's current leg, or along it when on it
  // (zero where there is no route); at most kControl.squeeze_speed for one
  // frame.
  Vec3 PathPull(const Vec3& here) const {
    const GoToTask* g = std::get_if<GoToTask>(&task);
    const InteractTask* t = interact();
    const Route* route = g != nullptr                                                  ? &g->route
                         : (t != nullptr && t->stage == InteractTask::Stage::kWalking) ? &t->route
                                                                                       : nullptr;
    if (route == nullptr || route->next == 0 || route->next >= route->waypoints.size()) {
      return Vec3::Zero();
    }
    const Vec3 a = Horizontal(route->waypoints[route->next - 1]);
    const Vec3 b = Horizontal(route->waypoints[route->next]);
    const Vec3 p = Horizontal(here);
    const Vec3 ab = b - a;
    const float l2 = ab.squaredNorm();
    const float u = l2 > 1e-8f ? std::clamp((p - a).dot(ab) / l2, 0.0f, 1.0f) : 0.0f;
    // Off the line: toward it. On it (at a corner the walk cannot turn):
    // along it, toward the leg's end, which is where the corridor goes.
    const float step = kControl.squeeze_speed * static_cast<float>(kFrameSeconds);
    Vec3 off = Vec3(a + u * ab) - p;
    if (off.norm() < 0.5f * step) off = b - p;
    const float n = off.norm();
    return n > step ? Vec3(off * (step / n)) : off;
  }

  // Step 4: the predicted sample 6 is the new root, on the floor under it
  // and kept on the navigable floor (KeepOnFloor); the body moves with it.
  // Returns the predicted future keys (on the floor).
  model::Trajectory MoveRoot(const model::MotionState& next) {
    const Rigid old_root = root;
    Rigid moved = model::TrajectoryFrame(next.trajectory[FeatureLayout::kCurrentSample]);
    const Vec3 want = moved.translation();
    const Vec3 kept = KeepOnFloor(old_root.translation(), want);
    const Vec3 shift(kept.x() - want.x(), 0.0f, kept.z() - want.z());
    moved.translation().x() = kept.x();
    moved.translation().z() = kept.z();
    const float floor = FloorAt(moved.translation());
    moved.translation().y() = floor;
    const Vec3 delta = shift + Vec3(0.0f, floor - old_root.translation().y(), 0.0f);
    if (delta.squaredNorm() > 0.0f) {
      for (Vec3& p : state.pose.positions) p += delta;
      for (Vec3& p : state.future_positions) p += delta;
    }
    root = moved;
    model::Trajectory keys = next.trajectory;
    for (auto& key : keys) {
      for (float& a : key.actions) a = Clamp01(a);
      key.position += shift;
      key.position.y() = floor;
    }
    return keys;
  }

  // Step 6: the past shifts by one frame, the present is the new root, the
  // future is re-interpolated between the predicted keys.
  void ShiftWindow(const model::Trajectory& keys) {
    for (int i = 0; i < kDense - 1; ++i) {
      if (i < kNow) trajectory[i] = trajectory[i + 1];
      goals[i] = goals[i + 1];
    }
    trajectory[kNow].position = root.translation();
    trajectory[kNow].direction = ForwardOf(root);
    trajectory[kNow].actions = keys[FeatureLayout::kCurrentSample].actions;
    for (int i = kNow + 1; i < kDense; ++i) {
      const int k0 = i / kStep;
      const float t = static_cast<float>(i - k0 * kStep) / kStep;
      const TrajectorySample& a = k0 == FeatureLayout::kCurrentSample ? trajectory[kNow] : keys[k0];
      const TrajectorySample& b = keys[std::min(k0 + 1, FeatureLayout::kWindowSamples - 1)];
      TrajectorySample& out = trajectory[i];
      out.position = Lerp(a.position, b.position, t);
      out.direction = UnitHorizontal(Lerp(a.direction, b.direction, t), a.direction);
      out.actions = LerpActions(a.actions, b.actions, t);
    }
  }

  void Steer(const model::MotionState& next);

  // Sitting or lying, the body is warped the last centimetres and degrees
  // onto the goal (kControl.settle_*): rotated about the pelvis and moved,
  // its present and future with it, so the network sees where it is.
  void SettleOnGoal() {
    const InteractTask* t = interact();
    if (t == nullptr || t->stage != InteractTask::Stage::kApproaching ||
        status.state != TaskState::kRunning) {
      return;
    }
    if (ActionWeight(t->lie ? kL : kS) < kControl.settle_weight ||
        PelvisContact() < kControl.settle_contact)
      return;
    const Vec3 pelvis = state.pose.positions[0];
    const Vec3 error = Horizontal(t->goal.position - pelvis);
    const float distance = error.norm();
    if (distance > kControl.settle_reach) return;
    // A lying body's facing means something once it is down.
    const float yaw_error =
        t->lie && TorsoTiltOf(state.pose.positions) < kControl.upright_angle
            ? 0.0f
            : SignedYaw(FacingOf(state.pose.positions, t->lie), t->goal.forward);
    // A body facing far from the goal stays as it is: spinning it round on
    // the seat would be no sitting anyone does.
    if (std::fabs(yaw_error) > kControl.settle_max_facing) return;
    constexpr float kDt = static_cast<float>(kFrameSeconds);
    const float turn =
        std::clamp(yaw_error, -kControl.settle_turn * kDt, kControl.settle_turn * kDt);
    Vec3 move = distance > 1e-6f
                    ? Vec3(error * (std::min(distance, kControl.settle_speed * kDt) / distance))
                    : Vec3::Zero();
    // Never into the furniture: a move that brings the torso or head deeper
    // than kControl.settle_clearance into a backrest or armrest (their flesh
    // radii as the penetration measure has them) is not taken.
    if (move.squaredNorm() > 0.0f && TorsoIntrudes(move)) move = Vec3::Zero();
    const Quat spin(Eigen::AngleAxisf(turn, Vec3::UnitY()));
    const Vec3 pivot(pelvis.x(), 0.0f, pelvis.z());
    auto place = [&](const Vec3& p) { return Vec3(pivot + spin * (p - pivot) + move); };
    for (Vec3& p : state.pose.positions) p = place(p);
    for (Quat& q : state.pose.rotations) q = (spin * q).normalized();
    for (Vec3& v : state.velocities) v = spin * v;
    for (Vec3& p : state.future_positions) p = place(p);
    root.translation() = place(root.translation());
    root.linear() = spin.toRotationMatrix() * root.linear();
    for (int i = kNow; i < kDense; ++i) {
      trajectory[i].position = place(trajectory[i].position);
      trajectory[i].direction = spin * trajectory[i].direction;
    }
    RefreshKeys();
  }

  // No joint inside a wall: a body that reaches into one (a head lying
  // against it, a back leaning into it) is moved out, horizontally, by the
  // deepest joint's way out of each wall it is in, its present and future
  // with it (the network sees where it is). Walls are WALL objects, boxes
  // in their own frames. Run on the network's pose, and again on the
  // streamed one after PlantFeet (KeepFrameOutOfWalls), whose IK can move a
  // foot the last centimetre into a wall the body stands against.
  void KeepOutOfWalls() { MoveBody(WallPush(state.pose.positions)); }

  void KeepFrameOutOfWalls() {
    const Vec3 push = WallPush(current.global_positions);
    if (push.squaredNorm() <= 0.0f) return;
    MoveBody(push);
    for (Vec3& p : current.global_positions) p += push;
    current.root = root;
    feet.Shift(push);
  }

  // The horizontal move (at most kControl.max_wall_push) that takes every
  // one of `joints` out of every wall, on the root's side.
  Vec3 WallPush(const skeleton::JointPositions& joints) const {
    Vec3 push = Vec3::Zero();
    for (const scene::SceneObject& wall : world->scene->objects()) {
      if (wall.category != scene::ObjectCategory::kWall) continue;
      const Rigid to_local = wall.pose.inverse();
      const geometry::Aabb& b = wall.local_bounds;
      // Out on the root's side (the room's): a joint that went more than
      // half through a thin wall must not be pushed on through it. Along an
      // axis where the root lies within the wall's extent that face is no
      // way out; a root inside the wall takes the nearer face.
      const Vec3 r = to_local * root.translation();
      Vec3 out = Vec3::Zero();  // the largest way out over the joints, wall-local
      for (const Vec3& p : joints) {
        const Vec3 q = to_local * (p + push);
        if (!b.Contains(q)) continue;
        auto way_out = [&](float v, float lo, float hi, float side) {
          if (side < lo) return lo - v - 0.01f;
          if (side > hi) return hi - v + 0.01f;
          return geometry::kInfinity;
        };
        float dx = way_out(q.x(), b.min.x(), b.max.x(), r.x());
        float dz = way_out(q.z(), b.min.z(), b.max.z(), r.z());
        if (!std::isfinite(dx) && !std::isfinite(dz)) {
          dx = q.x() - b.min.x() < b.max.x() - q.x() ? b.min.x() - q.x() - 0.01f
                                                     : b.max.x() - q.x() + 0.01f;
          dz = q.z() - b.min.z() < b.max.z() - q.z() ? b.min.z() - q.z() - 0.01f
                                                     : b.max.z() - q.z() + 0.01f;
        }
        const Vec3 step = std::fabs(dx) < std::fabs(dz) ? Vec3(dx, 0, 0) : Vec3(0, 0, dz);
        if (step.squaredNorm() > out.squaredNorm()) out = step;
      }
      push += Horizontal(wall.pose.linear() * out);
    }
    const float n = push.norm();
    if (n > kControl.max_wall_push) push *= kControl.max_wall_push / n;
    return push;
  }

  // Moves the body's present and future (pose, root, trajectory) by `push`.
  void MoveBody(const Vec3& push) {
    if (push.squaredNorm() <= 0.0f) return;
    for (Vec3& p : state.pose.positions) p += push;
    for (Vec3& p : state.future_positions) p += push;
    root.translation() += push;
    for (int i = kNow; i < kDense; ++i) trajectory[i].position += push;
    RefreshKeys();
  }

  // Whether moving the body by `move` takes a torso or head joint deeper
  // into geometry than it is now, past kControl.settle_clearance (signed
  // distance less the joint's flesh radius).
  bool TorsoIntrudes(const Vec3& move) const {
    struct Part {
      Joint joint;
      float radius;  // [Units: m] studio/penetration.h's capsule radii
    };
    static constexpr std::array<Part, 5> kParts = {{{Joint::kSpine1, 0.12f},
                                                    {Joint::kSpine2, 0.12f},
                                                    {Joint::kSpine3, 0.12f},
                                                    {Joint::kNeck, 0.08f},
                                                    {Joint::kHead, 0.10f}}};
    const scene::Scene& scene = *world->scene;
    auto clearance = [&](const Vec3& p, float radius) {
      const float inside = scene.PenetrationDepth(p);
      return (inside > 0.0f ? -inside : scene.SurfaceDistance(p)) - radius;
    };
    for (const Part& part : kParts) {
      const Vec3& p = state.pose.positions[skeleton::Index(part.joint)];
      const float after = clearance(p + move, part.radius);
      if (after < -kControl.settle_clearance && after < clearance(p, part.radius)) return true;
    }
    return false;
  }

  // The surface a foot joint at `p` must stay above: the floor, or the top
  // of furniture it is sunk into by at most kControl.surface_search.
  float SurfaceUnder(const Vec3& p) const {
    const float floor = FloorAt(p);
    const scene::Scene& scene = *world->scene;
    if (p.y() <= floor || scene.PenetrationDepth(p) <= 0.01f) return floor;
    for (float up = kControl.surface_step; up <= kControl.surface_search;
         up += kControl.surface_step) {
      const Vec3 q(p.x(), p.y() + up, p.z());
      if (scene.PenetrationDepth(q) <= 0.0f) return q.y();
    }
    return floor;  // deep inside: not a surface the foot stands on
  }

  // The way out of a solid's side for a foot joint at `p` (foot_contact.h's
  // SurfaceExit): deeper than 1 cm in furniture, it goes horizontally
  // toward the nearest navigable floor (where the free floor beside the
  // furniture is) until it is out, kControl.surface_step at a time for at
  // most kControl.surface_search, when that is shorter than the way up to
  // the top (SurfaceUnder): a toe in a sofa's front comes forward rather
  // than up onto the seat. Elsewhere, or with no way out that near, zero.
  // (The depth's own slope is no guide: furniture modelled as separate
  // parts has hollows whose nearest way out leads under a seat.)
  Vec3 WayOutOfSide(const Vec3& p) const {
    const scene::Scene& scene = *world->scene;
    if (scene.PenetrationDepth(p) <= 0.01f) return Vec3::Zero();
    const float top = SurfaceUnder(p);
    const float up = top > FloorAt(p) ? top - p.y() : geometry::kInfinity;
    const absl::StatusOr<Vec3> free = world->navmesh->NearestNavigable(p);
    if (!free.ok()) return Vec3::Zero();
    const Vec3 way = Horizontal(*free - p);
    const float n = way.norm();
    if (n < 1e-4f) return Vec3::Zero();
    const Vec3 unit = way / n;
    for (float moved = kControl.surface_step; moved <= kControl.surface_search && moved < up;
         moved += kControl.surface_step) {
      const Vec3 q = p + moved * unit;
      if (scene.PenetrationDepth(q) <= 0.0f) return q - p;
    }
    return Vec3::Zero();
  }

  // The contact stage (foot_contact.h) on the rotations fitted to the
  // positions: the streamed pose, and the state when fed back.
  void PlantFeet() {
    const skeleton::JointRotations fitted =
        skeleton::FitRotationsToPositions(skeleton, state.pose.positions, state.pose.rotations);
    skeleton::Pose local = skeleton::ToLocal(fitted, state.pose.positions[0]);
    const bool grounded = SeatedWeight() < 0.5f && PelvisContact() < 0.5f &&
                          TorsoTiltOf(state.pose.positions) < kControl.upright_angle;
    feet.Apply(
        skeleton, state.contacts, grounded, static_cast<float>(kFrameSeconds),
        [this](const Vec3& p) { return SurfaceUnder(p); },
        [this](const Vec3& p) { return WayOutOfSide(p); }, &local);
    const skeleton::GlobalPose global = skeleton::ForwardKinematics(skeleton, local);
    if (options.feed_back_contacts) {
      state.pose.positions = global.positions;
      state.pose.rotations = global.rotations;
    }
    FillFrame(local, global);
  }

  static float TorsoTiltOf(const skeleton::JointPositions& p) {
    const Vec3 up = p[skeleton::Index(Joint::kNeck)] - p[skeleton::Index(Joint::kPelvis)];
    const float n = up.norm();
    return n > 1e-6f ? std::acos(std::clamp(up.y() / n, -1.0f, 1.0f)) : 0.0f;
  }

  void AdvanceTask();
  // Each stage of a task is a new piece of work for the watchdog (its
  // measure jumps between stages).
  void RestartWatchdog() {
    progress_best = geometry::kInfinity;
    progress_since = time;
  }
  float RemainingWork() const;
  std::string NoProgressFailure() const;

  // ---- The desired motion: a kinematic stand-in for the person the data
  // recorded (studio/root_motion.cc's rules), simulated over the next 2 s
  // along a polyline so that the trajectory and goal series the network is
  // shown look like the data's: walk forward when the way ahead is within
  // kControl.turn_above of the heading, else stop and turn on the spot
  // until within kControl.walk_within; ease into and out of the cruise
  // speed; stop at the polyline's end and turn to `final_facing` there.
  void BuildPolyline(const Vec3& here, const Route& route) {
    polyline_count = 0;
    polyline[polyline_count++] = Horizontal(here);
    float length = 0.0f;
    for (size_t w = route.next; w < route.waypoints.size() && polyline_count < kMaxPolyline; ++w) {
      const Vec3 p = Horizontal(route.waypoints[w]);
      length += (p - polyline[polyline_count - 1]).norm();
      polyline[polyline_count++] = p;
      if (length > kPolylineReach) break;
    }
  }

  void Simulate(const Vec3& here, const Vec3& heading, float cruise, const Vec3* final_facing) {
    constexpr float kDtSim = static_cast<float>(kFrameSeconds);
    std::array<float, kMaxPolyline> arc;
    arc[0] = 0.0f;
    for (int k = 1; k < polyline_count; ++k) {
      arc[k] = arc[k - 1] + (polyline[k] - polyline[k - 1]).norm();
    }
    const float total = arc[polyline_count - 1];
    auto point_at = [&](float s) {
      if (polyline_count == 1 || s >= total) return polyline[polyline_count - 1];
      int k = 1;
      while (k < polyline_count - 1 && arc[k] < s) ++k;
      const float l = arc[k] - arc[k - 1];
      const float t = l > 1e-6f ? (s - arc[k - 1]) / l : 1.0f;
      return Vec3(polyline[k - 1] + t * (polyline[k] - polyline[k - 1]));
    };
    Vec3 p = Horizontal(here);
    float yaw = std::atan2(heading.x(), heading.z());
    // The speed now, from the last sixth of a second of the trajectory.
    float speed = std::min(cruise * 1.2f, HorizontalDistance(trajectory[kNow].position,
                                                             trajectory[kNow - kStep].position) *
                                              (1.0f / FeatureLayout::kSampleSeconds));
    float progress = 0.0f;
    bool turning = false;
    for (int m = 0; m < kDense; ++m) {
      desired_position[m] = Vec3(p.x(), here.y(), p.z());
      desired_direction[m] = Vec3(std::sin(yaw), 0.0f, std::cos(yaw));
      desired_speed[m] = speed;
      desired_turning[m] = turning;
      // Progress: the nearest point of the polyline ahead of the last one.
      if (polyline_count > 1) {
        float best = progress;
        float best_d = (point_at(progress) - p).squaredNorm();
        for (float s = progress; s <= std::min(total, progress + 0.2f); s += 0.02f) {
          const float d = (point_at(s) - p).squaredNorm();
          if (d < best_d) {
            best_d = d;
            best = s;
          }
        }
        progress = best;
      }
      const float remaining = polyline_count > 1 ? total - progress : (polyline[0] - p).norm();
      const Vec3 target = point_at(progress + kControl.lookahead);
      const Vec3 to_target = target - p;
      float target_yaw = yaw;
      const Vec3 to_end_point = polyline[polyline_count - 1] - p;
      const bool at_end = to_end_point.norm() < kControl.end_radius;
      // Within settle_radius of the end the stand-in no longer walks there
      // (turning toward a point just behind would spin it round): it turns
      // to the final facing and shuffles the rest of the way.
      const bool settling =
          final_facing != nullptr && polyline_count > 1 && remaining < kControl.settle_radius;
      if (settling) {
        target_yaw = std::atan2(final_facing->x(), final_facing->z());
      } else if (!at_end && to_target.norm() > 1e-3f) {
        target_yaw = std::atan2(to_target.x(), to_target.z());
      } else if (final_facing != nullptr) {
        target_yaw = std::atan2(final_facing->x(), final_facing->z());
      }
      float error = std::remainder(target_yaw - yaw, 2.0f * 3.14159265f);
      // The authors' demo: forward while within 45 degrees, turning beyond 10.
      if (std::fabs(error) > kControl.turn_above) turning = true;
      if (std::fabs(error) < kControl.walk_within) turning = false;
      float v_target = (turning || at_end || settling) ? 0.0f : cruise;
      const float to_end = std::max(0.0f, remaining - 0.5f * kControl.end_radius);
      v_target = std::min(v_target, std::sqrt(2.0f * kControl.deceleration * to_end));
      const float dv = v_target - speed;
      speed += std::clamp(dv, -kControl.deceleration * kDtSim, kControl.acceleration * kDtSim);
      const float rate = speed > 0.3f ? kControl.yaw_rate_moving : kControl.yaw_rate_on_spot;
      yaw += std::clamp(error, -rate * kDtSim, rate * kDtSim);
      p += speed * kDtSim * Vec3(std::sin(yaw), 0.0f, std::cos(yaw));
      if (settling) p += std::min(1.0f, kControl.shuffle_rate * kDtSim) * to_end_point;
    }
  }

  static constexpr int kMaxPolyline = 16;
  static constexpr float kPolylineReach = 6.0f;  // m: beyond 2 s of walking
  std::array<Vec3, kMaxPolyline> polyline;
  int polyline_count = 0;
  // desired_*[m]: the stand-in m frames from now (m = 0 .. 60).
  std::array<Vec3, kDense> desired_position;
  std::array<Vec3, kDense> desired_direction;
  std::array<float, kDense> desired_speed;
  // Turning on the spot: the studio's people step round, labelled walking.
  std::array<bool, kDense> desired_turning;
};

const char* PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kIdle:
      return "idle";
    case Phase::kLocomoting:
      return "locomoting";
    case Phase::kNavigating:
      return "navigating";
    case Phase::kApproaching:
      return "approaching";
    case Phase::kSittingDown:
      return "sitting_down";
    case Phase::kSeated:
      return "seated";
    case Phase::kLyingDown:
      return "lying_down";
    case Phase::kLying:
      return "lying";
    case Phase::kStandingUp:
      return "standing_up";
  }
  return "";
}

// Step 5: the running task's control of the goal series and the future
// trajectory, through the kinematic stand-in.
void Character::State::Steer(const model::MotionState& next) {
  const Vec3 here = root.translation();
  const Vec3 facing = ForwardOf(root);
  InteractTask* it = interact();
  GoToTask* go = std::get_if<GoToTask>(&task);
  Route* route = go != nullptr ? &go->route : (it != nullptr ? &it->route : nullptr);
  if (route != nullptr) route->Advance(here);
  const float remaining = route != nullptr ? route->Remaining(here) : 0.0f;

  if (it != nullptr && it->stage == InteractTask::Stage::kWalking &&
      status.state == TaskState::kRunning) {
    const bool last_leg = it->route.OnLastLeg();
    // At the stand point facing out of the seat (kControl.arrive_*).
    const float arrive_radius = it->lie ? kControl.arrive_radius_lie : kControl.arrive_radius;
    const bool facing_out = facing.dot(it->approach_facing) > std::cos(kControl.arrive_facing);
    // Settled close by but short of the point (the network shuffles the
    // last few centimetres very slowly): after settle_timeout, close enough.
    if (last_leg && remaining < kControl.settle_radius && facing_out) {
      it->settled_seconds += kFrameSeconds;
    } else {
      it->settled_seconds = 0.0;
    }
    if (last_leg && facing_out &&
        (remaining < arrive_radius || it->settled_seconds > kControl.settle_timeout)) {
      if (!it->route.fails_at_end) {
        it->stage = InteractTask::Stage::kApproaching;
        RestartWatchdog();
        has_exit = true;
        exit_point = it->approach_point;
        exit_facing = it->approach_facing;
        if (lingering_object == it->object) lingering_object = nullptr;
      } else if (remaining < kControl.waypoint_radius) {
        status.state = TaskState::kFailed;
        status.detail = absl::StrFormat(
            "no path: the goal's floor is not reachable from here (the path ends %.2f m from "
            "where the approach begins)",
            it->route.shortfall);
      }
    }
  }

  enum class Drive { kHold, kLocomote, kPath, kApproach };
  Drive drive = Drive::kHold;
  bool hold_walks = false;  // holding still walks to the hold spot and turns there
  float net_goal = kControl.net_goal_idle;
  float actions_weight = kControl.user_actions;
  clip::ActionWeights moving_action = OneHot(static_cast<int>(gait));
  const float getting_up_actions = ActionWeight(kL) > kControl.sit_up_weight
                                       ? kControl.sit_up_actions
                                       : kControl.stand_up_actions;
  if (std::holds_alternative<StandUpTask>(task)) {
    actions_weight = getting_up_actions;
    hold_walks = true;
  } else if (std::holds_alternative<LocomoteTask>(task)) {
    drive = Drive::kLocomote;
    net_goal = kControl.net_goal_walk;
  } else if (go != nullptr) {
    if (status.state == TaskState::kRunning) {
      drive = Drive::kPath;
      net_goal = kControl.net_goal_walk;
    }
  } else if (it != nullptr && status.state != TaskState::kFailed) {
    if (it->stage == InteractTask::Stage::kRetrying) {
      // Getting up as StandUp does (held on the stand point, through sitting).
      actions_weight = getting_up_actions;
      hold_walks = true;
    } else {
      const bool approaching = it->stage == InteractTask::Stage::kApproaching;
      drive = approaching ? Drive::kApproach : Drive::kPath;
      net_goal = approaching ? 0.0f : kControl.net_goal_walk;
      moving_action = OneHot(kW);
    }
  }
  switch (drive) {
    case Drive::kHold:
      if (hold_walks) {
        polyline_count = 2;
        polyline[0] = Horizontal(here);
        polyline[1] = Horizontal(hold_spot);
        Simulate(here, facing, speed, &hold_forward);
        break;
      }
      polyline_count = 1;
      polyline[0] = HorizontalDistance(here, hold_spot) > kControl.hold_radius
                        ? Horizontal(hold_spot)
                        : Horizontal(here);
      Simulate(here, facing, speed, nullptr);
      break;
    case Drive::kLocomote: {
      // The line ahead as far as the floor goes: slid along what is in the
      // way (a walk into a wall stops at it, one at an angle follows it).
      const Vec3& direction = std::get<LocomoteTask>(task).direction;
      Vec3 end = here + kControl.locomote_reach * direction;
      if (absl::StatusOr<Vec3> slid = world->navmesh->MoveAlongSurface(
              here, here + kControl.locomote_lookahead * direction);
          slid.ok() && HorizontalDistance(*slid, here) < kControl.locomote_lookahead - 0.05f) {
        end = *slid;
      }
      polyline_count = 2;
      polyline[0] = Horizontal(here);
      polyline[1] = Horizontal(end);
      Simulate(here, facing, speed, nullptr);
      break;
    }
    case Drive::kPath:
      BuildPolyline(here, *route);
      Simulate(here, facing, speed, it != nullptr ? &it->approach_facing : nullptr);
      break;
    case Drive::kApproach:
      BuildPolyline(here, *route);
      Simulate(here, facing, speed, &it->approach_facing);
      break;
  }

  // Network goal corrections (future sub-samples, interpolated keys).
  if (net_goal > 0.0f) {
    for (int i = kNow; i < kDense; ++i) {
      const int k0 = i / kStep;
      const float t = static_cast<float>(i - k0 * kStep) / kStep;
      const clip::Goal& a = next.goals[k0];
      const clip::Goal& b = next.goals[std::min(k0 + 1, FeatureLayout::kWindowSamples - 1)];
      clip::Goal& g = goals[i];
      g.position = Lerp(g.position, Lerp(a.position, b.position, t), net_goal);
      g.forward =
          UnitHorizontal(Lerp(g.forward, Lerp(a.forward, b.forward, t), net_goal), g.forward);
      for (int k = 0; k < clip::kActionCount; ++k) {
        const float predicted = Clamp01(a.action[k] + t * (b.action[k] - a.action[k]));
        g.action[k] = Lerp(g.action[k], predicted, net_goal);
      }
    }
  }
  // Getting up from lying goes through sitting (the studio's people sit up
  // on the edge, then stand): while the lie weight is high the labels ahead
  // are drawn toward sitting rather than straight to standing.
  const clip::ActionWeights resting =
      ActionWeight(kL) > kControl.sit_up_weight ? OneHot(kS) : OneHot(kA);
  auto action_at = [&](int m) {
    return desired_speed[m] > kControl.moving_speed || desired_turning[m] ? moving_action : resting;
  };
  if (drive == Drive::kApproach) {
    // The static goal, blended over the whole window with ((i+1)/61)^2 x 0.25.
    for (int i = 0; i < kDense; ++i) {
      const float r = static_cast<float>(i + 1) / kDense;
      const float w = r * r * kControl.static_goal;
      clip::Goal& g = goals[i];
      g.position = Lerp(g.position, it->goal.position, w);
      g.forward = UnitHorizontal(Lerp(g.forward, it->goal.forward, w), g.forward);
      g.action = LerpActions(g.action, it->goal.action, w);
    }
  } else {
    // The data's walking goal is the root 1 s ahead: sub-sample i wants the
    // stand-in at (i - 30) / 30 + 1 s, which is desired index i.
    for (int i = kNow; i < kDense; ++i) {
      clip::Goal& g = goals[i];
      const float w = kControl.user_goal;
      g.position = Lerp(g.position, desired_position[i], w);
      g.forward = UnitHorizontal(Lerp(g.forward, desired_direction[i], w), g.forward);
      g.action = LerpActions(g.action, action_at(i), w);
    }
  }
  // The future trajectory's directions and labels are pulled toward the
  // stand-in's, the more the further ahead; during the approach the network
  // is left alone to sit or lie, but for the push toward lying.
  // Once on the seat, the labels ahead are drawn toward the goal's action:
  // the studio's lying begins seated on the bed's edge, and the network
  // left alone lingers there (its own labels change too slowly).
  float push = 0.0f;
  if (drive == Drive::kApproach && it->lie && PelvisContact() > kControl.seated_contact &&
      SeatedWeight() > 0.5f) {
    push = kControl.lie_push;
  }
  // Lying, the turn out of the bed is carried on while the body is still
  // standing: left alone once the goal comes on, the network sits down
  // however far it has turned, and an edge seat taken turned toward the
  // bed's foot lies down skewed, short of the goal with the torso in the
  // mattress.
  float turn_on = 0.0f;
  if (drive == Drive::kApproach && it->lie && SeatedWeight() < kControl.turn_on_below &&
      facing.dot(it->approach_facing) < std::cos(kControl.turn_on_above)) {
    turn_on = kControl.approach_turn;
  }
  for (int i = kNow + 1; i < kDense; ++i) {
    const int m = i - kNow;
    const float ramp = static_cast<float>(m) / kNow;
    TrajectorySample& t = trajectory[i];
    if (drive == Drive::kHold && kControl.idle_hold > 0.0f) {
      t.position = Lerp(t.position, desired_position[m], kControl.idle_hold * ramp);
    }
    if (drive != Drive::kApproach) {
      const float wd = kControl.user_direction * ramp;
      t.direction = UnitHorizontal(Lerp(t.direction, desired_direction[m], wd), t.direction);
      t.actions = LerpActions(t.actions, action_at(m), actions_weight * ramp);
    } else if (push > 0.0f) {
      t.actions = LerpActions(t.actions, it->goal.action, std::min(1.0f, push * ramp));
    } else if (turn_on > 0.0f) {
      t.direction =
          UnitHorizontal(Lerp(t.direction, it->approach_facing, turn_on * ramp), t.direction);
    }
  }
  RefreshKeys();
}

// What is left of the running task, in metres (kControl.progress_step).
float Character::State::RemainingWork() const {
  const Vec3 here = root.translation();
  const Vec3& pelvis = current.global_positions[0];
  const float getting_up = kControl.weight_metres * SeatedWeight() +
                           std::max(0.0f, StandingHeight() - (pelvis.y() - FloorAt(pelvis))) +
                           HorizontalDistance(here, hold_spot);
  if (const GoToTask* g = std::get_if<GoToTask>(&task)) return g->route.Remaining(here);
  if (std::holds_alternative<StandUpTask>(task)) return getting_up;
  if (const InteractTask* t = interact()) {
    switch (t->stage) {
      case InteractTask::Stage::kWalking: {
        // Turning toward what comes next counts as progress too: the next
        // waypoint, or near the end the way into the seat (turning round at
        // the stand point, or after overshooting it).
        const float left = t->route.Remaining(here);
        const Vec3 next =
            t->route.waypoints[std::min(t->route.next, t->route.waypoints.size() - 1)];
        const Vec3 toward = left < kControl.settle_radius
                                ? t->approach_facing
                                : UnitHorizontal(next - here, t->approach_facing);
        return left + kControl.facing_metres * HorizontalAngle(ForwardOf(root), toward);
      }
      case InteractTask::Stage::kApproaching:
        return (pelvis - t->goal.position).norm() +
               (t->lie && Upright() ? 0.0f
                                    : kControl.facing_metres *
                                          HorizontalAngle(BodyFacing(t->lie), t->goal.forward)) +
               kControl.weight_metres * (1.0f - ActionWeight(t->lie ? kL : kS));
      case InteractTask::Stage::kRetrying:
        return getting_up;
    }
  }
  return 0.0f;
}

std::string Character::State::NoProgressFailure() const {
  const std::string head = absl::StrFormat("no progress for %g s", kNoProgressSeconds);
  const Vec3 here = root.translation();
  if (const GoToTask* g = std::get_if<GoToTask>(&task)) {
    return absl::StrFormat(
        "%s navigating: %.2f m of the path left, the root %.2f m off the "
        "navigable floor",
        head, g->route.Remaining(here), std::min(RootOffFloor(), 99.0f));
  }
  if (std::holds_alternative<StandUpTask>(task)) {
    return absl::StrCat(head, " standing up: ", StandUpShortfall());
  }
  if (const InteractTask* t = interact()) {
    switch (t->stage) {
      case InteractTask::Stage::kWalking:
        return absl::StrFormat(
            "%s navigating to the stand point of '%s': %.2f m of the path left, the root %.2f m "
            "off the navigable floor, facing %.0f deg off the way to %s",
            head, t->object->id, t->route.Remaining(here), std::min(RootOffFloor(), 99.0f),
            HorizontalAngle(ForwardOf(root), t->approach_facing) * 180.0f / kPi,
            t->lie ? "lie down" : "sit down");
      case InteractTask::Stage::kApproaching:
        return absl::StrCat(head, " ", PhaseName(phase), " on '", t->object->id,
                            "': ", ReachShortfall(*t, CheckReach(*t, /*full=*/true)));
      case InteractTask::Stage::kRetrying:
        return absl::StrCat(head, " getting up to retry the lie: ", StandUpShortfall());
    }
  }
  return head;
}

void Character::State::AdvanceTask() {
  const float seated = SeatedWeight();
  if (lingering_object != nullptr && seated < kControl.release_weight) {
    lingering_object = nullptr;
  }
  const bool upright = Upright();
  // What a body that is not doing the task's own thing is doing: lying,
  // rising from a seat, or `standing`.
  auto body = [&](Phase standing) {
    if (!upright) return Phase::kLying;
    if (seated >= kControl.release_weight) return Phase::kStandingUp;
    return standing;
  };
  const Vec3 here = root.translation();
  const Vec3 facing = ForwardOf(root);
  if (std::holds_alternative<IdleTask>(task)) {
    phase = body(Phase::kIdle);
  } else if (std::holds_alternative<LocomoteTask>(task)) {
    phase = body(Phase::kLocomoting);
  } else if (GoToTask* g = std::get_if<GoToTask>(&task)) {
    if (status.state == TaskState::kRunning) {
      const Vec3& end = g->route.waypoints.back();
      if (g->route.OnLastLeg() && HorizontalDistance(here, end) < options.arrive_tolerance_m) {
        if (g->route.fails_at_end) {
          status.state = TaskState::kFailed;
          status.detail = absl::StrFormat(
              "no path: the target is not reachable from here (the nearest reachable floor "
              "is %.2f m from it)",
              g->route.shortfall);
        } else {
          status.state = TaskState::kReached;
        }
        hold_spot = here;
        hold_forward = facing;
      }
    }
    phase = body(status.state == TaskState::kRunning ? Phase::kNavigating : Phase::kIdle);
  } else if (InteractTask* t = interact()) {
    const Vec3& pelvis = current.global_positions[0];
    if (status.state == TaskState::kFailed) {
      phase = body(Phase::kIdle);
      if (phase == Phase::kStandingUp && PelvisContact() > 0.5f) phase = Phase::kSeated;
    } else if (t->stage == InteractTask::Stage::kRetrying) {
      phase = upright ? Phase::kStandingUp : Phase::kLying;
      if (seated < kControl.release_weight && PelvisUp()) {
        // Up: walk the last of the way to the stand point and approach
        // again from there.
        t->stage = InteractTask::Stage::kWalking;
        RestartWatchdog();
        t->settled_seconds = 0.0;
        t->route.next = std::max<size_t>(1, t->route.waypoints.size() - 1);
        phase = Phase::kNavigating;
      }
    } else if (t->stage == InteractTask::Stage::kWalking) {
      phase = body(Phase::kNavigating);
    } else if (status.state == TaskState::kReached) {
      phase = t->lie ? Phase::kLying : Phase::kSeated;
    } else {
      if (t->lie && (ActionWeight(kL) > 0.25f || !upright)) {
        phase = Phase::kLyingDown;
      } else if (seated > 0.25f || !upright) {
        phase = t->lie ? Phase::kLyingDown : Phase::kSittingDown;
      } else {
        phase = Phase::kApproaching;
      }
      if (ActionWeight(t->lie ? kL : kS) > options.reached_action_weight &&
          Reached(*t, CheckReach(*t))) {
        status.state = TaskState::kReached;
        phase = t->lie ? Phase::kLying : Phase::kSeated;
      }
    }
    if (status.state == TaskState::kRunning && t->stage == InteractTask::Stage::kApproaching &&
        t->lie) {
      const float d = (pelvis - t->goal.position).norm();
      if (ActionWeight(kL) < kControl.stall_lie_weight ||
          d < t->stall_best - kControl.stall_progress) {
        t->stall_best = d;
        t->stall_since = time;
      } else if (time - t->stall_since > kControl.stall_seconds &&
                 t->retries < kControl.max_retries && has_exit) {
        ++t->retries;
        t->stage = InteractTask::Stage::kRetrying;
        lingering_object = t->object;
        hold_spot = exit_point;
        hold_forward = exit_facing;
        t->stall_best = geometry::kInfinity;
        t->stall_since = time;
        RestartWatchdog();
        phase = upright ? Phase::kStandingUp : Phase::kLying;
      }
    }
  } else if (std::holds_alternative<StandUpTask>(task)) {
    if (status.state == TaskState::kRunning && StoodUp()) status.state = TaskState::kReached;
    phase = status.state == TaskState::kReached ? Phase::kIdle
                                                : (upright ? Phase::kStandingUp : Phase::kLying);
  }

  if (status.state == TaskState::kRunning) {
    const float work = RemainingWork();
    if (!(work >= progress_best - kControl.progress_step)) {  // NaN counts as progress once
      progress_best = std::isfinite(work) ? work : progress_best;
      progress_since = time;
    } else if (time - progress_since > kNoProgressSeconds) {
      status.state = TaskState::kFailed;
      status.detail = NoProgressFailure();
      hold_spot = here;
      hold_forward = facing;
    }
  }
  if (status.state == TaskState::kRunning && time - status.started_at > time_budget) {
    status.state = TaskState::kFailed;
    status.detail = BudgetFailure();
    hold_spot = here;
    hold_forward = facing;
  }
  current.phase = phase;
}

Character::Character(std::unique_ptr<State> state) : state_(std::move(state)) {}
Character::~Character() = default;

absl::Status ValidateReachTolerances(const ReachTolerances& t, std::string_view prefix) {
  auto check = [&](const char* field, float value, float lo, float hi, const char* unit) {
    if (std::isfinite(value) && value >= lo && value <= hi) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrFormat("%s.%s: must be in [%g, %g] %s, got %g",
                                                      prefix, field, lo, hi, unit, value));
  };
  if (absl::Status s = check("position", t.position, 0.01f, 1.0f, "m"); !s.ok()) return s;
  if (absl::Status s = check("facing_degrees", t.facing_degrees, 1.0f, 180.0f, "degrees");
      !s.ok()) {
    return s;
  }
  return check("penetration", t.penetration, 0.005f, 0.5f, "m");
}

absl::StatusOr<std::unique_ptr<Character>> Character::Create(std::shared_ptr<const World> world,
                                                             const CharacterOptions& options) {
  if (world == nullptr || world->scene == nullptr || world->navmesh == nullptr ||
      world->floor == nullptr || world->motion_net == nullptr || world->goal_net == nullptr) {
    return absl::FailedPreconditionError("world: every member must be set");
  }
  const model::MotionNetArchitecture& arch = world->motion_net->architecture();
  if (arch.state_size != FeatureLayout::kMotionSize ||
      arch.interaction_size != FeatureLayout::kInteractionSize) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "world.motion_net: state and interaction sizes %d, %d are not the feature layout's %d, %d",
        arch.state_size, arch.interaction_size, FeatureLayout::kMotionSize,
        FeatureLayout::kInteractionSize));
  }
  if (!FiniteVec(options.start_position)) {
    return absl::InvalidArgumentError("start_position: must be finite");
  }
  const geometry::Aabb bounds = world->scene->bounds();
  if (!bounds.Empty() &&
      (options.start_position.x() < bounds.min.x() || options.start_position.x() > bounds.max.x() ||
       options.start_position.z() < bounds.min.z() ||
       options.start_position.z() > bounds.max.z())) {
    return absl::InvalidArgumentError(
        absl::StrFormat("start_position: (%g, %g) lies outside the scene's horizontal bounds",
                        options.start_position.x(), options.start_position.z()));
  }
  if (!std::isfinite(options.start_heading)) {
    return absl::InvalidArgumentError("start_heading: must be finite");
  }
  if (absl::Status s = model::ValidateLatentSigma(options.latent_sigma, "latent_sigma"); !s.ok()) {
    return s;
  }
  if (!std::isfinite(options.arrive_tolerance_m) || options.arrive_tolerance_m <= 0.0f ||
      options.arrive_tolerance_m > 5.0f) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "arrive_tolerance_m: must be in (0, 5] m, got %g", options.arrive_tolerance_m));
  }
  if (!std::isfinite(options.reached_action_weight) || options.reached_action_weight < 0.0f ||
      options.reached_action_weight > 1.0f) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "reached_action_weight: must be in [0, 1], got %g", options.reached_action_weight));
  }
  // A start inside furniture or against a wall stands on the nearest
  // navigable floor instead (the body would otherwise begin inside it).
  Vec3 start = options.start_position;
  start.y() = world->floor->HeightAt(start.x(), start.z());
  absl::StatusOr<Vec3> navigable = world->navmesh->NearestNavigable(start, kMaxStartSnap);
  if (!navigable.ok()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "start_position: (%g, %g) has no navigable floor within %g m (inside furniture, a wall "
        "or outside the rooms)",
        options.start_position.x(), options.start_position.z(), kMaxStartSnap));
  }
  if (HorizontalDistance(*navigable, start) > kControl.nav_slack) {
    start.x() = navigable->x();
    start.z() = navigable->z();
    start.y() = world->floor->HeightAt(start.x(), start.z());
  }
  absl::StatusOr<skeleton::Skeleton> sk = skeleton::Skeleton::Create();
  if (!sk.ok()) return sk.status();

  auto s = std::make_unique<State>(*std::move(sk));
  s->world = std::move(world);
  s->options = options;
  // Two streams from one seed: goals sampled for a command never shift the
  // latent codes of the frames that follow.
  s->latent_random = base::SeededRandom(options.seed);
  s->goal_random = base::SeededRandom(options.seed ^ 0x5bd1e9955bd1e995ull);
  s->latent_size = arch.latent_size;

  // The start: the rest pose with lowered arms standing still. The studio's
  // idle clips begin from a standing pose with the arms down, all
  // velocities zero, the trajectory and the goal at the root (an idle goal
  // is the root 1 s ahead, which is the root itself), and labels idle: a
  // frame of that distribution, so the network starts in known territory
  // rather than from the T-pose, which no clip contains.
  const skeleton::GlobalPose pose = StandingPose(s->skeleton, start, options.start_heading);
  s->state.pose = pose;
  s->state.velocities.fill(Vec3::Zero());
  s->state.future_positions = pose.positions;
  s->state.contacts = {0, 0, 0, 1, 1};
  s->root = skeleton::RootFrame(pose, start.y());
  TrajectorySample sample;
  sample.position = s->root.translation();
  sample.direction = ForwardOf(s->root);
  sample.actions = OneHot(kA);
  s->trajectory.fill(sample);
  clip::Goal goal;
  goal.position = sample.position;
  goal.forward = sample.direction;
  goal.action = OneHot(kA);
  s->goals.fill(goal);
  s->hold_spot = sample.position;
  s->hold_forward = sample.direction;
  s->RefreshKeys();
  s->FillFrame(skeleton::ToLocal(pose), pose);

  s->x.resize(FeatureLayout::kMotionSize, 1);
  s->i.resize(FeatureLayout::kInteractionSize, 1);
  s->z.resize(arch.latent_size, 1);
  return std::unique_ptr<Character>(new Character(std::move(s)));
}

absl::StatusOr<TaskPlan> Character::SetCommand(const Command& command) {
  State& s = *state_;
  if (s.prepared) {
    std::fprintf(stderr, "Character::SetCommand between PrepareFrame and FinishFrame\n");
    std::abort();
  }
  if (!std::isfinite(command.time_budget_s) || command.time_budget_s <= 0.0 ||
      command.time_budget_s > kMaxTaskBudgetSeconds) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "time_budget: must be in (0, %g] s, got %g", kMaxTaskBudgetSeconds, command.time_budget_s));
  }
  const scene::Scene& scene = *s.world->scene;
  const nav::NavMesh& navmesh = *s.world->navmesh;
  const Vec3 here = s.root.translation();

  // Everything is validated and planned into these before the state changes.
  Task task;
  TaskPlan plan;
  float speed = kWalkSpeed;
  Action gait = Action::kWalk;
  TaskStatus status;
  status.started_at = s.time;
  status.state = TaskState::kRunning;

  auto plan_path = [&](const Vec3& target, float tolerance, Route* route) {
    absl::StatusOr<nav::Path> path = navmesh.FindPath(here, target);
    if (!path.ok()) {
      status.state = TaskState::kFailed;
      status.detail = absl::StrCat("no path: ", path.status().message());
      plan.waypoints = {here};
      plan.partial = true;
      route->waypoints = plan.waypoints;
      return;
    }
    plan.waypoints = path->waypoints;
    plan.partial = path->partial && path->goal_distance > tolerance;
    route->waypoints = plan.waypoints;
    route->fails_at_end = plan.partial;
    route->shortfall = path->goal_distance;
  };

  if (std::holds_alternative<IdleCommand>(command.kind)) {
    task = IdleTask{};
    status.state = TaskState::kNone;
    plan.action = Action::kIdle;
  } else if (const auto* c = std::get_if<LocomoteCommand>(&command.kind)) {
    if (!FiniteVec(c->direction) || Horizontal(c->direction).norm() < 1e-6f) {
      return absl::InvalidArgumentError(
          "locomote.direction: must be finite with a horizontal component");
    }
    if (!std::isfinite(c->speed) || c->speed < 0.0f || c->speed > 5.0f) {
      return absl::InvalidArgumentError(
          absl::StrFormat("locomote.speed: must be in [0, 5] m/s, got %g", c->speed));
    }
    task = LocomoteTask{Horizontal(c->direction).normalized()};
    gait = c->run ? Action::kRun : Action::kWalk;
    speed = c->speed > 0.0f ? c->speed : (c->run ? kRunSpeed : kWalkSpeed);
    if (c->speed > 0.0f && !c->run && c->speed > 2.0f) gait = Action::kRun;
    status.state = TaskState::kNone;
    plan.action = gait;
  } else if (const auto* c = std::get_if<GoToCommand>(&command.kind)) {
    const geometry::Aabb& b = scene.bounds();
    if (!FiniteVec(c->target) ||
        (!b.Empty() && (c->target.x() < b.min.x() - 0.5f || c->target.x() > b.max.x() + 0.5f ||
                        c->target.z() < b.min.z() - 0.5f || c->target.z() > b.max.z() + 0.5f))) {
      return absl::InvalidArgumentError(
          "go_to.target: must be finite and inside the scene's horizontal bounds");
    }
    gait = c->run ? Action::kRun : Action::kWalk;
    speed = c->run ? kRunSpeed : kControl.navigation_speed;
    Vec3 target = c->target;
    target.y() = s.world->floor->HeightAt(target.x(), target.z());
    GoToTask go;
    plan_path(target, s.options.arrive_tolerance_m, &go.route);
    task = std::move(go);
    plan.action = gait;
  } else if (const auto* c = std::get_if<InteractCommand>(&command.kind)) {
    const scene::SceneObject* object = scene.FindObject(c->object_id);
    if (object == nullptr) {
      return absl::NotFoundError(
          absl::StrCat("interact.object_id: no object '", c->object_id, "' in the scene"));
    }
    if ((c->action != Action::kSit && c->action != Action::kLieDown) ||
        !Affords(object->category, c->action) || !object->grid.has_value()) {
      return absl::InvalidArgumentError(
          absl::StrCat("interact.action: object '", c->object_id, "' (",
                       std::string(scene::CategoryName(object->category)), ") cannot be ",
                       c->action == Action::kLieDown ? "lain on" : "sat on with this action"));
    }
    if (absl::Status st = ValidateReachTolerances(c->tolerances, "interact.tolerances"); !st.ok()) {
      return st;
    }
    InteractionGoal goal;
    if (c->goal.has_value()) {
      const geometry::Aabb reach = object->world_bounds.Padded(0.5f);
      if (!FiniteVec(c->goal->position) || !reach.Contains(c->goal->position)) {
        return absl::InvalidArgumentError(
            absl::StrCat("interact.goal.position: must be finite and within 0.5 m of object '",
                         c->object_id, "'"));
      }
      if (!FiniteVec(c->goal->forward) || Horizontal(c->goal->forward).norm() < 1e-6f) {
        return absl::InvalidArgumentError(
            "interact.goal.forward: must be finite with a horizontal component");
      }
      goal.position = c->goal->position;
      goal.forward = Horizontal(c->goal->forward).normalized();
    } else {
      absl::StatusOr<std::vector<InteractionGoal>> sampled =
          SampleInteractionGoals(scene, *object, c->action, 1, *s.world->goal_net, &s.goal_random);
      if (!sampled.ok()) {
        return absl::Status(sampled.status().code(),
                            absl::StrCat("interact.", sampled.status().message()));
      }
      goal = sampled->front();
    }
    InteractTask it;
    it.object = object;
    it.lie = c->action == Action::kLieDown;
    it.tolerances = c->tolerances;
    it.goal.position = goal.position;
    it.goal.forward = goal.forward;
    it.goal.action = OneHot(it.lie ? kL : kS);
    // Sitting, walk to the front of the seat; lying, to the navigable floor
    // nearest the goal (beside the bed), where the data's edge seats are.
    Vec3 approach = goal.position;
    if (!it.lie) approach += kControl.stand_distance * goal.forward;
    approach.y() = s.world->floor->HeightAt(approach.x(), approach.z());
    plan_path(approach, kControl.partial_tolerance, &it.route);
    if (status.state != TaskState::kFailed && plan.partial && !it.lie) {
      // In front of the seat is blocked (a chair pushed under a table): the
      // nearest navigable floor beside it instead.
      Vec3 beside = goal.position;
      beside.y() = approach.y();
      plan_path(beside, kControl.partial_tolerance + 0.6f, &it.route);
    }
    if (status.state != TaskState::kFailed && !plan.partial && !it.lie &&
        HorizontalDistance(plan.waypoints.back(), approach) > 0.02f &&
        HorizontalDistance(plan.waypoints.back(), approach) < kControl.partial_tolerance) {
      // The navmesh keeps the agent's radius from the seat, but the studio's
      // people stand closer, with their calves near the seat's front: the
      // last step is taken off the mesh.
      plan.waypoints.push_back(approach);
      it.route.waypoints = plan.waypoints;
    }
    it.approach_point = plan.waypoints.back();
    it.approach_facing = ForwardOf(s.root);
    if (!it.lie) {
      it.approach_facing = goal.forward;
    } else {
      // Lying starts seated on the bed's edge facing out of it (the studio's
      // edge seats): out along the object's axis nearest the way from the
      // goal to where the walk ends.
      const Vec3 out = Horizontal(it.approach_point - goal.position);
      const Eigen::Matrix3f axes = object->grid->box_to_world().linear();
      float best = -2.0f;
      it.approach_facing = UnitHorizontal(out, goal.forward);
      for (int axis : {0, 2}) {
        for (float sign : {-1.0f, 1.0f}) {
          const Vec3 a = UnitHorizontal(sign * axes.col(axis), Vec3::UnitZ());
          const float cosine = a.dot(UnitHorizontal(out, a));
          if (cosine > best) {
            best = cosine;
            it.approach_facing = a;
          }
        }
      }
      // The studio's edge seat: beside the goal, edge_inset inside the
      // bed's edge on that side; its stand point a short stand distance
      // out (studio/rooms.cc). The navmesh keeps the agent radius from the
      // bed, so the last step is taken off the mesh as for sitting.
      const geometry::Aabb& b = object->world_bounds;
      float exit = geometry::kInfinity;
      for (int axis : {0, 2}) {
        const float d = it.approach_facing[axis];
        if (std::fabs(d) < 1e-6f) continue;
        exit = std::min(exit, ((d > 0 ? b.max[axis] : b.min[axis]) - goal.position[axis]) / d);
      }
      if (status.state != TaskState::kFailed && std::isfinite(exit) && exit > kControl.edge_inset) {
        Vec3 stand = goal.position + (exit - kControl.edge_inset + kControl.lie_stand_distance) *
                                         it.approach_facing;
        stand.y() = s.world->floor->HeightAt(stand.x(), stand.z());
        const TaskPlan first_plan = plan;
        const TaskStatus first_status = status;
        const Route first_route = it.route;
        plan_path(stand, kControl.partial_tolerance, &it.route);
        if (status.state == TaskState::kFailed || plan.partial) {
          // The edge seat's stand point is not reachable: keep the walk to
          // the navigable floor nearest the goal.
          status = first_status;
          plan = first_plan;
          it.route = first_route;
        } else if (HorizontalDistance(plan.waypoints.back(), stand) > 0.02f) {
          plan.waypoints.push_back(stand);
          it.route.waypoints = plan.waypoints;
        }
        it.approach_point = plan.waypoints.back();
      }
    }
    plan.goal = goal;
    plan.action = c->action;
    gait = Action::kWalk;
    speed = kControl.navigation_speed;
    task = std::move(it);
  } else {
    task = StandUpTask{};
    plan.action = Action::kIdle;
  }

  // Commit. The sensed object lingers while the body is still on it
  // (method.md: standing up keeps sensing it until the sit/lie weight falls
  // below 0.25).
  const InteractTask* next_interact = std::get_if<InteractTask>(&task);
  if (s.grid_object != nullptr && s.SeatedWeight() >= kControl.release_weight &&
      !(next_interact != nullptr && next_interact->object == s.grid_object)) {
    s.lingering_object = s.grid_object;
  }
  const bool standing_up = std::holds_alternative<StandUpTask>(task);
  const bool holding = standing_up || std::holds_alternative<IdleTask>(task);
  s.task = std::move(task);
  s.status = status;
  s.time_budget = command.time_budget_s;
  s.speed = speed;
  s.gait = gait;
  s.RestartWatchdog();
  if (holding) {
    s.hold_spot = here;
    s.hold_forward = ForwardOf(s.root);
    if (standing_up && s.SeatedWeight() >= kControl.release_weight) {
      // Stand where the sitting down began (the studio's people rise to
      // their stand point, facing out of the seat or bed), on the navigable
      // floor nearest it; without one, in front of the seated root.
      Vec3 spot = s.has_exit && HorizontalDistance(here, s.exit_point) < kControl.max_exit_distance
                      ? s.exit_point
                      : Vec3(here + kControl.stand_distance * s.hold_forward);
      if (s.has_exit && spot == s.exit_point) s.hold_forward = s.exit_facing;
      if (absl::StatusOr<Vec3> floor = navmesh.NearestNavigable(spot); floor.ok()) spot = *floor;
      s.hold_spot = spot;
    }
  }
  return plan;
}

void Character::PrepareFrame(absl::Span<float> x, absl::Span<float> i, absl::Span<float> z) {
  State& s = *state_;
  if (s.prepared || x.size() != static_cast<size_t>(FeatureLayout::kMotionSize) ||
      i.size() != static_cast<size_t>(FeatureLayout::kInteractionSize) ||
      z.size() != static_cast<size_t>(s.latent_size)) {
    std::fprintf(stderr, "Character::PrepareFrame: called twice or with wrong sizes\n");
    std::abort();
  }
  s.prepared = true;
  model::EncodeState(s.state, s.root, x);

  // The grid glides onto its object (and off it) by the low-pass filter of
  // method.md. An empty grid is all cells at the root with occupancy 0, so
  // gliding from it is scaling the root-relative grid from 0 to 1.
  const scene::SceneObject* want = s.DesiredGridObject();
  if (want == s.grid_object) {
    s.grid_alpha = want == nullptr
                       ? 0.0f
                       : kControl.grid_filter * s.grid_alpha + (1.0f - kControl.grid_filter);
  } else {
    s.grid_alpha *= kControl.grid_filter;
    if (s.grid_object == nullptr || s.grid_alpha < 0.01f) {
      s.grid_object = want;
      s.grid_alpha = want == nullptr ? 0.0f : 1.0f - kControl.grid_filter;
    }
  }
  if (s.grid_object == nullptr || !s.grid_object->grid.has_value() || s.grid_alpha <= 0.0f) {
    model::FillEmptyInteraction(i);
  } else {
    s.grid_object->grid->Query(s.root, i);
    if (s.grid_alpha < 0.999f) {
      for (float& v : i) v *= s.grid_alpha;
    }
  }
  Eigen::Map<nn::Vector> codes(z.data(), static_cast<Eigen::Index>(z.size()));
  model::DrawLatent(s.options.latent_sigma, &s.latent_random, codes);
}

CharacterFrame Character::FinishFrame(absl::Span<const float> y) {
  State& s = *state_;
  if (!s.prepared || y.size() != static_cast<size_t>(FeatureLayout::kMotionSize)) {
    std::fprintf(stderr, "Character::FinishFrame without PrepareFrame or with a wrong size\n");
    std::abort();
  }
  s.prepared = false;
  s.time += kFrameSeconds;
  const model::MotionState next = model::DecodeState(y, s.root);
  s.ApplyPose(next);
  const model::Trajectory keys = s.MoveRoot(next);
  s.ShiftWindow(keys);
  s.Steer(next);
  s.SettleOnGoal();
  s.KeepOutOfWalls();
  s.PlantFeet();
  s.KeepFrameOutOfWalls();
  s.AdvanceTask();
  return s.current;
}

absl::StatusOr<CharacterFrame> Character::Step(model::MotionNetScratch* scratch,
                                               model::TaskRunner* runner) {
  State& s = *state_;
  PrepareFrame(absl::MakeSpan(s.x.data(), static_cast<size_t>(s.x.size())),
               absl::MakeSpan(s.i.data(), static_cast<size_t>(s.i.size())),
               absl::MakeSpan(s.z.data(), static_cast<size_t>(s.z.size())));
  if (absl::Status st = s.world->motion_net->Evaluate(s.x, s.i, s.z, scratch, &s.y, runner);
      !st.ok()) {
    AbandonFrame();
    return st;
  }
  return FinishFrame(absl::MakeConstSpan(s.y.data(), static_cast<size_t>(s.y.size())));
}

void Character::AbandonFrame() { state_->prepared = false; }

const World& Character::world() const { return *state_->world; }
const TaskStatus& Character::task() const { return state_->status; }
Phase Character::phase() const { return state_->phase; }
double Character::time() const { return state_->time; }
const skeleton::Skeleton& Character::skeleton() const { return state_->skeleton; }
const CharacterFrame& Character::current() const { return state_->current; }

}  // namespace samp::motion
