#include "core/motion/character.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/model/feature_layout.h"
#include "core/model/latent.h"
#include "core/model/motion_state.h"
#include "core/nn/layers.h"

namespace samp::motion {
namespace {

using clip::Action;
using model::FeatureLayout;
using model::TrajectorySample;
using skeleton::Joint;

constexpr int kA = static_cast<int>(Action::kIdle);
constexpr int kW = static_cast<int>(Action::kWalk);
constexpr int kR = static_cast<int>(Action::kRun);
constexpr int kS = static_cast<int>(Action::kSit);
constexpr int kL = static_cast<int>(Action::kLieDown);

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
  // The goal-relative prediction's weight near the goal, ((k-6)/7)^(100 d^2)
  // x takeover (method.md step 4). With the shipped model it slides the
  // seated body into the backrest, so it is off.
  float takeover_sharpness = 100.0f;
  float takeover = 0.0f;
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
  float turn_above = 0.7854f;    // [Units: rad]
  float walk_within = 0.1745f;   // [Units: rad]
  float lookahead = 0.5f;        // [Units: m] pursuit point along the path
  float end_radius = 0.08f;      // [Units: m] at the path's end
  float settle_radius = 0.3f;    // [Units: m] turn to the final facing within
  float shuffle_rate = 1.5f;     // [Units: 1/s] settling: share of the rest per second
  float hold_radius = 0.3f;      // [Units: m] idle: walk back beyond this
  float locomote_reach = 20.0f;  // [Units: m] a locomote command's line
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
};
constexpr Control kControl;

float Clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }

Vec3 Horizontal(const Vec3& v) { return Vec3(v.x(), 0.0f, v.z()); }

float HorizontalDistance(const Vec3& a, const Vec3& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

Vec3 ForwardOf(const Rigid& frame) { return frame.linear() * Vec3::UnitZ(); }

Vec3 UnitHorizontal(const Vec3& v, const Vec3& fallback) {
  const Vec3 h = Horizontal(v);
  const float n = h.norm();
  return n > 1e-6f ? Vec3(h / n) : fallback;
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

enum class Mode { kIdle, kLocomote, kGoTo, kInteract, kStandUp };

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

  // The sensed object and how far its grid has glided in (0 .. 1).
  const scene::SceneObject* grid_object = nullptr;
  float grid_alpha = 0.0f;
  // An object left behind by a command change, sensed until the sit/lie
  // weight falls below kControl.release_weight.
  const scene::SceneObject* lingering_object = nullptr;

  // The running command.
  Mode mode = Mode::kIdle;
  double time_budget = kDefaultTaskBudgetSeconds;
  Vec3 locomote_direction = Vec3::UnitZ();
  float speed = kWalkSpeed;
  clip::Action locomotion_action = Action::kWalk;
  TaskPlan plan;
  size_t next_waypoint = 1;
  bool path_failed_at_end = false;  // a partial path: fails at its end
  float path_shortfall = 0.0f;      // its end's distance from the target
  const scene::SceneObject* target_object = nullptr;
  clip::Goal static_goal;
  bool approaching = false;
  // A stalled lie being given up (kControl.stall_*): standing up to the
  // stand point before approaching again.
  bool retrying = false;
  int retries = 0;
  float stall_best = 0.0f;               // [Units: m] nearest pelvis-goal distance since
  double stall_since = 0.0;              // [Units: s] it last improved
  double settled_seconds = 0.0;          // near the approach point, facing out
  Vec3 approach_point = Vec3::Zero();    // where the approach's walk ends
  Vec3 approach_facing = Vec3::UnitZ();  // and the way the body turns there
  // Where the last sitting down or lying down began: standing up returns there.
  bool has_exit = false;
  Vec3 exit_point = Vec3::Zero();
  Vec3 exit_facing = Vec3::UnitZ();
  Vec3 idle_spot = Vec3::Zero();
  Vec3 idle_forward = Vec3::UnitZ();
  TaskStatus task;
  Phase phase = Phase::kIdle;

  double time = 0.0;
  CharacterFrame current;
  bool prepared = false;

  // Step()'s batch of one.
  nn::Matrix x, i, z, y;

  float ActionWeight(int a) const { return trajectory[kNow].actions[static_cast<size_t>(a)]; }
  float SeatedWeight() const { return ActionWeight(kS) + ActionWeight(kL); }

  void RefreshKeys() {
    for (int k = 0; k < FeatureLayout::kWindowSamples; ++k) {
      state.trajectory[k] = trajectory[kStep * k];
      state.goals[k] = goals[kStep * k];
    }
  }

  void FillFrame() {
    current.time = time;
    current.root = root;
    // Clients play the rotations (BVH, game engines), so the frame's
    // positions are their forward kinematics: the network's rotations are
    // aimed at its positions, which stay the state's (they feed the next
    // frame's input); the pelvis, and so the root, is unchanged.
    const skeleton::JointRotations fitted =
        skeleton::FitRotationsToPositions(skeleton, state.pose.positions, state.pose.rotations);
    const skeleton::Pose local = skeleton::ToLocal(fitted, state.pose.positions[0]);
    current.local_rotations = local.local_rotations;
    current.global_positions = skeleton::ForwardKinematics(skeleton, local).positions;
    current.contacts = state.contacts;
    current.actions = trajectory[kNow].actions;
    current.phase = phase;
  }

  // Why a task ran out of time, for people: how far from what it was
  // heading for, and where it got stuck. A distance that is not finite
  // (a body that diverged) is said so rather than printed as "inf".
  std::string BudgetFailure(const Vec3& pelvis, const Vec3& here) const {
    std::string where;
    float distance = 0.0f;
    switch (mode) {
      case Mode::kInteract:
        distance = (pelvis - static_goal.position).norm();
        where = absl::StrCat(" from the goal (", PhaseName(phase));
        if (!approaching && !retrying) {
          absl::StrAppend(&where, absl::StrFormat(", %.2f m from the stand point",
                                                  HorizontalDistance(here, approach_point)));
        }
        if (retries > 0) absl::StrAppend(&where, ", after ", retries, " retried approach");
        where += ")";
        break;
      case Mode::kGoTo:
        distance = plan.waypoints.empty() ? 0.0f : HorizontalDistance(here, plan.waypoints.back());
        where = " from the goal";
        break;
      case Mode::kStandUp:
        return absl::StrFormat(
            "time budget of %g s exhausted still seated or lying (sit + lie weight %.2f)",
            time_budget, SeatedWeight());
      case Mode::kIdle:
      case Mode::kLocomote:
        break;
    }
    if (!std::isfinite(distance)) {
      return absl::StrCat("time budget of ", absl::StrFormat("%g", time_budget),
                          " s exhausted; the body's position is not finite");
    }
    return absl::StrFormat("time budget of %g s exhausted %.2f m%s", time_budget, distance, where);
  }

  const scene::SceneObject* DesiredGridObject() const {
    if (mode == Mode::kInteract && approaching) return target_object;
    return lingering_object;
  }

  // ---- The desired motion: a kinematic stand-in for the person the data
  // recorded (studio/root_motion.cc's rules), simulated over the next 2 s
  // along a polyline so that the trajectory and goal series the network is
  // shown look like the data's: walk forward when the way ahead is within
  // kControl.turn_above of the heading, else stop and turn on the spot
  // until within kControl.walk_within; ease into
  // and out of the cruise speed; stop at the polyline's end and turn to
  // `final_facing` there.
  void BuildPolyline(const Vec3& here) {
    polyline_count = 0;
    polyline[polyline_count++] = Horizontal(here);
    float length = 0.0f;
    for (size_t w = next_waypoint; w < plan.waypoints.size() && polyline_count < kMaxPolyline;
         ++w) {
      const Vec3 p = Horizontal(plan.waypoints[w]);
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

Character::Character(std::unique_ptr<State> state) : state_(std::move(state)) {}
Character::~Character() = default;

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
  if (!std::isfinite(options.goal_tolerance_m) || options.goal_tolerance_m <= 0.0f ||
      options.goal_tolerance_m > 5.0f) {
    return absl::InvalidArgumentError(
        absl::StrFormat("goal_tolerance_m: must be in (0, 5] m, got %g", options.goal_tolerance_m));
  }
  if (!std::isfinite(options.reached_action_weight) || options.reached_action_weight < 0.0f ||
      options.reached_action_weight > 1.0f) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "reached_action_weight: must be in [0, 1], got %g", options.reached_action_weight));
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
  Vec3 start = options.start_position;
  start.y() = s->world->floor->HeightAt(start.x(), start.z());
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
  s->idle_spot = sample.position;
  s->idle_forward = sample.direction;
  s->RefreshKeys();
  s->FillFrame();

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
  Mode mode = Mode::kIdle;
  TaskPlan plan;
  Vec3 direction = Vec3::UnitZ();
  float speed = kWalkSpeed;
  Action gait = Action::kWalk;
  const scene::SceneObject* object = nullptr;
  clip::Goal static_goal;
  TaskStatus task;
  task.started_at = s.time;
  task.state = TaskState::kRunning;
  bool fail_at_end = false;
  float shortfall = 0.0f;
  Vec3 approach_point = here;
  Vec3 approach_facing = ForwardOf(s.root);

  auto plan_path = [&](const Vec3& target, float tolerance) {
    absl::StatusOr<nav::Path> path = navmesh.FindPath(here, target);
    if (!path.ok()) {
      task.state = TaskState::kFailed;
      task.detail = absl::StrCat("no path: ", path.status().message());
      plan.waypoints = {here};
      plan.partial = true;
      return;
    }
    plan.waypoints = path->waypoints;
    plan.partial = path->partial && path->goal_distance > tolerance;
    fail_at_end = plan.partial;
    shortfall = path->goal_distance;
  };

  if (std::holds_alternative<IdleCommand>(command.kind)) {
    mode = Mode::kIdle;
    task.state = TaskState::kNone;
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
    mode = Mode::kLocomote;
    direction = Horizontal(c->direction).normalized();
    gait = c->run ? Action::kRun : Action::kWalk;
    speed = c->speed > 0.0f ? c->speed : (c->run ? kRunSpeed : kWalkSpeed);
    if (c->speed > 0.0f && !c->run && c->speed > 2.0f) gait = Action::kRun;
    task.state = TaskState::kNone;
    plan.action = gait;
  } else if (const auto* c = std::get_if<GoToCommand>(&command.kind)) {
    const geometry::Aabb& b = scene.bounds();
    if (!FiniteVec(c->target) ||
        (!b.Empty() && (c->target.x() < b.min.x() - 0.5f || c->target.x() > b.max.x() + 0.5f ||
                        c->target.z() < b.min.z() - 0.5f || c->target.z() > b.max.z() + 0.5f))) {
      return absl::InvalidArgumentError(
          "go_to.target: must be finite and inside the scene's horizontal bounds");
    }
    mode = Mode::kGoTo;
    gait = c->run ? Action::kRun : Action::kWalk;
    speed = c->run ? kRunSpeed : kControl.navigation_speed;
    Vec3 target = c->target;
    target.y() = s.world->floor->HeightAt(target.x(), target.z());
    plan_path(target, s.options.arrive_tolerance_m);
    plan.action = gait;
  } else if (const auto* c = std::get_if<InteractCommand>(&command.kind)) {
    object = scene.FindObject(c->object_id);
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
    mode = Mode::kInteract;
    static_goal.position = goal.position;
    static_goal.forward = goal.forward;
    static_goal.action = OneHot(c->action == Action::kSit ? kS : kL);
    // Sitting, walk to the front of the seat; lying, to the navigable floor
    // nearest the goal (beside the bed), where the data's edge seats are.
    Vec3 approach = goal.position;
    if (c->action == Action::kSit) approach += kControl.stand_distance * goal.forward;
    approach.y() = s.world->floor->HeightAt(approach.x(), approach.z());
    plan_path(approach, kControl.partial_tolerance);
    if (task.state != TaskState::kFailed && plan.partial && c->action == Action::kSit) {
      // In front of the seat is blocked (a chair pushed under a table): the
      // nearest navigable floor beside it instead.
      Vec3 beside = goal.position;
      beside.y() = approach.y();
      plan_path(beside, kControl.partial_tolerance + 0.6f);
    }
    if (task.state != TaskState::kFailed && !plan.partial && c->action == Action::kSit &&
        HorizontalDistance(plan.waypoints.back(), approach) > 0.02f &&
        HorizontalDistance(plan.waypoints.back(), approach) < kControl.partial_tolerance) {
      // The navmesh keeps the agent's radius from the seat, but the studio's
      // people stand closer, with their calves near the seat's front: the
      // last step is taken off the mesh.
      plan.waypoints.push_back(approach);
    }
    plan.goal = goal;
    plan.action = c->action;
    gait = Action::kWalk;
    speed = kControl.navigation_speed;
    approach_point = plan.waypoints.back();
    if (c->action == Action::kSit) {
      approach_facing = goal.forward;
    } else {
      // Lying starts seated on the bed's edge facing out of it (the studio's
      // edge seats): out along the object's axis nearest the way from the
      // goal to where the walk ends.
      const Vec3 out = Horizontal(approach_point - goal.position);
      const Eigen::Matrix3f axes = object->pose.linear();
      float best = -2.0f;
      approach_facing = UnitHorizontal(out, goal.forward);
      for (int axis : {0, 2}) {
        for (float sign : {-1.0f, 1.0f}) {
          const Vec3 a = UnitHorizontal(sign * axes.col(axis), Vec3::UnitZ());
          const float c = a.dot(UnitHorizontal(out, a));
          if (c > best) {
            best = c;
            approach_facing = a;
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
        const float d = approach_facing[axis];
        if (std::fabs(d) < 1e-6f) continue;
        exit = std::min(exit, ((d > 0 ? b.max[axis] : b.min[axis]) - goal.position[axis]) / d);
      }
      if (task.state != TaskState::kFailed && std::isfinite(exit) && exit > kControl.edge_inset) {
        Vec3 stand = goal.position +
                     (exit - kControl.edge_inset + kControl.lie_stand_distance) * approach_facing;
        stand.y() = s.world->floor->HeightAt(stand.x(), stand.z());
        const TaskPlan first = plan;
        const TaskStatus first_task = task;
        const bool first_fail = fail_at_end;
        const float first_shortfall = shortfall;
        plan_path(stand, kControl.partial_tolerance);
        if (task.state == TaskState::kFailed || plan.partial) {
          // The edge seat's stand point is not reachable: keep the walk to
          // the navigable floor nearest the goal.
          task = first_task;
          plan = first;
          fail_at_end = first_fail;
          shortfall = first_shortfall;
        } else if (HorizontalDistance(plan.waypoints.back(), stand) > 0.02f) {
          plan.waypoints.push_back(stand);
        }
        plan.goal = goal;
        plan.action = c->action;
        approach_point = plan.waypoints.back();
      }
    }
  } else {
    mode = Mode::kStandUp;
    plan.action = Action::kIdle;
  }

  // Commit. The sensed object lingers while the body is still on it
  // (method.md: standing up keeps sensing it until the sit/lie weight falls
  // below 0.25).
  if (s.grid_object != nullptr && s.SeatedWeight() >= kControl.release_weight &&
      !(mode == Mode::kInteract && object == s.grid_object)) {
    s.lingering_object = s.grid_object;
  }
  s.mode = mode;
  s.time_budget = command.time_budget_s;
  s.locomote_direction = direction;
  s.speed = speed;
  s.locomotion_action = gait;
  s.plan = plan;
  s.next_waypoint = 1;
  s.path_failed_at_end = fail_at_end;
  s.path_shortfall = shortfall;
  s.target_object = object;
  s.static_goal = static_goal;
  s.approaching = false;
  s.retrying = false;
  s.retries = 0;
  s.stall_best = geometry::kInfinity;
  s.stall_since = s.time;
  s.settled_seconds = 0.0;
  s.approach_point = approach_point;
  s.approach_facing = approach_facing;
  s.task = task;
  if (mode == Mode::kIdle || mode == Mode::kStandUp) {
    s.idle_spot = here;
    s.idle_forward = ForwardOf(s.root);
    if (mode == Mode::kStandUp && s.SeatedWeight() >= kControl.release_weight) {
      // Stand where the sitting down began (the studio's people rise to
      // their stand point, facing out of the seat or bed); without one, in
      // front of the seated root.
      if (s.has_exit && HorizontalDistance(here, s.exit_point) < kControl.max_exit_distance) {
        s.idle_spot = s.exit_point;
        s.idle_forward = s.exit_facing;
      } else {
        s.idle_spot = here + kControl.stand_distance * s.idle_forward;
      }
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
  const Rigid old_root = s.root;
  const model::MotionState next = model::DecodeState(y, old_root);

  // ---- Pose (method.md step 3): the predicted positions averaged with the
  // old ones moved by the predicted velocities, rotations from the predicted
  // axes, the skeleton's bone lengths re-imposed.
  constexpr float kDt = static_cast<float>(kFrameSeconds);
  for (int j = 0; j < skeleton::kJointCount; ++j) {
    s.state.pose.positions[j] = 0.5f * (s.state.pose.positions[j] + next.velocities[j] * kDt) +
                                0.5f * next.pose.positions[j];
    s.state.pose.rotations[j] = next.pose.rotations[j];
  }
  skeleton::ImposeBoneLengths(s.skeleton, &s.state.pose.positions);
  s.state.velocities = next.velocities;
  s.state.future_positions = next.future_positions;
  for (int c = 0; c < clip::kContactCount; ++c) s.state.contacts[c] = Clamp01(next.contacts[c]);

  // ---- Root (step 4): predicted sample 6 is the new root, on the floor.
  Rigid root = model::TrajectoryFrame(next.trajectory[FeatureLayout::kCurrentSample]);
  const float floor = s.world->floor->HeightAt(root.translation().x(), root.translation().z());
  const float lift = floor - old_root.translation().y();
  root.translation().y() = floor;
  if (lift != 0.0f) {
    for (Vec3& p : s.state.pose.positions) p.y() += lift;
    for (Vec3& p : s.state.future_positions) p.y() += lift;
  }
  s.root = root;

  // Future keys from the prediction; near a static goal the goal-relative
  // prediction takes over, the more the nearer (weight ((k-6)/7)^(100 d^2)).
  model::Trajectory keys = next.trajectory;
  const bool static_goal = s.mode == Mode::kInteract && s.approaching;
  if (static_goal && kControl.takeover > 0.0f) {
    const float d = HorizontalDistance(root.translation(), s.static_goal.position);
    const float exponent = kControl.takeover_sharpness * d * d;
    const model::Trajectory relative =
        model::DecodeGoalTrajectory(y, model::GoalFrame(s.static_goal, old_root));
    for (int k = FeatureLayout::kCurrentSample + 1; k < FeatureLayout::kWindowSamples; ++k) {
      const float w = kControl.takeover * std::pow(static_cast<float>(k - 6) / 7.0f, exponent);
      keys[k].position = Lerp(keys[k].position, relative[k].position, w);
      keys[k].direction =
          UnitHorizontal(Lerp(keys[k].direction, relative[k].direction, w), keys[k].direction);
    }
  }
  for (auto& key : keys) {
    for (float& a : key.actions) a = Clamp01(a);
    key.position.y() = floor;
  }

  // ---- The window (step 6): the past shifts by one frame, the present is
  // the new root, the future is re-interpolated between the predicted keys.
  for (int i = 0; i < kDense - 1; ++i) {
    if (i < kNow) s.trajectory[i] = s.trajectory[i + 1];
    s.goals[i] = s.goals[i + 1];
  }
  s.trajectory[kNow].position = root.translation();
  s.trajectory[kNow].direction = ForwardOf(root);
  s.trajectory[kNow].actions = keys[FeatureLayout::kCurrentSample].actions;
  for (int i = kNow + 1; i < kDense; ++i) {
    const int k0 = i / kStep;
    const float t = static_cast<float>(i - k0 * kStep) / kStep;
    const TrajectorySample& a = k0 == FeatureLayout::kCurrentSample ? s.trajectory[kNow] : keys[k0];
    const TrajectorySample& b = keys[std::min(k0 + 1, FeatureLayout::kWindowSamples - 1)];
    TrajectorySample& out = s.trajectory[i];
    out.position = Lerp(a.position, b.position, t);
    out.direction = UnitHorizontal(Lerp(a.direction, b.direction, t), a.direction);
    out.actions = LerpActions(a.actions, b.actions, t);
  }

  // ---- Control (step 5).
  const Vec3 here = root.translation();
  const Vec3 facing = ForwardOf(root);
  // Path following: advance the waypoint within the radius.
  if (s.mode == Mode::kGoTo || s.mode == Mode::kInteract) {
    while (s.next_waypoint + 1 < s.plan.waypoints.size() &&
           HorizontalDistance(here, s.plan.waypoints[s.next_waypoint]) < kControl.waypoint_radius) {
      ++s.next_waypoint;
    }
  }
  float remaining = 0.0f;
  for (size_t w = s.next_waypoint; w < s.plan.waypoints.size(); ++w) {
    remaining += HorizontalDistance(w == s.next_waypoint ? here : s.plan.waypoints[w - 1],
                                    s.plan.waypoints[w]);
  }
  if (s.mode == Mode::kInteract && !s.approaching && s.task.state == TaskState::kRunning) {
    const bool last_leg = s.next_waypoint + 1 >= s.plan.waypoints.size();
    // At the stand point facing out of the seat (kControl.arrive_*).
    const bool lying = s.static_goal.action[kL] > 0.5f;
    const float arrive_radius = lying ? kControl.arrive_radius_lie : kControl.arrive_radius;
    const bool facing_out = facing.dot(s.approach_facing) > std::cos(kControl.arrive_facing);
    // Settled close by but short of the point (the network shuffles the
    // last few centimetres very slowly): after settle_timeout, close enough.
    if (last_leg && remaining < kControl.settle_radius && facing_out) {
      s.settled_seconds += kFrameSeconds;
    } else {
      s.settled_seconds = 0.0;
    }
    if (last_leg && facing_out &&
        (remaining < arrive_radius || s.settled_seconds > kControl.settle_timeout)) {
      if (!s.path_failed_at_end) {
        s.approaching = true;
        s.has_exit = true;
        s.exit_point = s.approach_point;
        s.exit_facing = s.approach_facing;
        if (s.lingering_object == s.target_object) s.lingering_object = nullptr;
      } else if (remaining < kControl.waypoint_radius) {
        s.task.state = TaskState::kFailed;
        s.task.detail = absl::StrFormat(
            "no path: the goal's floor is not reachable from here (the path ends %.2f m from "
            "where the approach begins)",
            s.path_shortfall);
      }
    }
  }

  enum class Drive { kHold, kLocomote, kPath, kApproach };
  Drive drive = Drive::kHold;
  float net_goal = kControl.net_goal_idle;
  float actions_weight = kControl.user_actions;
  clip::ActionWeights moving_action = OneHot(static_cast<int>(s.locomotion_action));
  switch (s.mode) {
    case Mode::kIdle:
      break;
    case Mode::kStandUp:
      actions_weight = s.ActionWeight(kL) > kControl.sit_up_weight ? kControl.sit_up_actions
                                                                   : kControl.stand_up_actions;
      break;
    case Mode::kLocomote:
      drive = Drive::kLocomote;
      net_goal = kControl.net_goal_walk;
      break;
    case Mode::kGoTo:
      if (s.task.state == TaskState::kRunning) {
        drive = Drive::kPath;
        net_goal = kControl.net_goal_walk;
      }
      break;
    case Mode::kInteract:
      if (s.task.state == TaskState::kFailed) break;
      if (s.retrying) {
        // Getting up as StandUp does (held on the stand point, through
        // sitting).
        actions_weight = s.ActionWeight(kL) > kControl.sit_up_weight ? kControl.sit_up_actions
                                                                     : kControl.stand_up_actions;
        break;
      }
      drive = s.approaching ? Drive::kApproach : Drive::kPath;
      net_goal = s.approaching ? 0.0f : kControl.net_goal_walk;
      moving_action = OneHot(kW);
      break;
  }
  switch (drive) {
    case Drive::kHold:
      if (s.mode == Mode::kStandUp || s.retrying) {
        s.polyline_count = 2;
        s.polyline[0] = Horizontal(here);
        s.polyline[1] = Horizontal(s.idle_spot);
        s.Simulate(here, facing, s.speed, &s.idle_forward);
        break;
      }
      s.polyline_count = 1;
      s.polyline[0] = HorizontalDistance(here, s.idle_spot) > kControl.hold_radius
                          ? Horizontal(s.idle_spot)
                          : Horizontal(here);
      s.Simulate(here, facing, s.speed, nullptr);
      break;
    case Drive::kLocomote:
      s.polyline_count = 2;
      s.polyline[0] = Horizontal(here);
      s.polyline[1] = Horizontal(here) + kControl.locomote_reach * s.locomote_direction;
      s.Simulate(here, facing, s.speed, nullptr);
      break;
    case Drive::kPath:
      s.BuildPolyline(here);
      s.Simulate(here, facing, s.speed, s.mode == Mode::kInteract ? &s.approach_facing : nullptr);
      break;
    case Drive::kApproach:
      s.BuildPolyline(here);
      s.Simulate(here, facing, s.speed, &s.approach_facing);
      break;
  }

  // Network goal corrections (future sub-samples, interpolated keys).
  if (net_goal > 0.0f) {
    for (int i = kNow; i < kDense; ++i) {
      const int k0 = i / kStep;
      const float t = static_cast<float>(i - k0 * kStep) / kStep;
      const clip::Goal& a = next.goals[k0];
      const clip::Goal& b = next.goals[std::min(k0 + 1, FeatureLayout::kWindowSamples - 1)];
      clip::Goal& g = s.goals[i];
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
      s.ActionWeight(kL) > kControl.sit_up_weight ? OneHot(kS) : OneHot(kA);
  auto action_at = [&](int m) {
    return s.desired_speed[m] > kControl.moving_speed || s.desired_turning[m] ? moving_action
                                                                              : resting;
  };
  if (drive == Drive::kApproach) {
    // The static goal, blended over the whole window with ((i+1)/61)^2 x 0.25.
    for (int i = 0; i < kDense; ++i) {
      const float r = static_cast<float>(i + 1) / kDense;
      const float w = r * r * kControl.static_goal;
      clip::Goal& g = s.goals[i];
      g.position = Lerp(g.position, s.static_goal.position, w);
      g.forward = UnitHorizontal(Lerp(g.forward, s.static_goal.forward, w), g.forward);
      g.action = LerpActions(g.action, s.static_goal.action, w);
    }
  } else {
    // The data's walking goal is the root 1 s ahead: sub-sample i wants the
    // stand-in at (i - 30) / 30 + 1 s, which is desired index i.
    for (int i = kNow; i < kDense; ++i) {
      clip::Goal& g = s.goals[i];
      const float w = kControl.user_goal;
      g.position = Lerp(g.position, s.desired_position[i], w);
      g.forward = UnitHorizontal(Lerp(g.forward, s.desired_direction[i], w), g.forward);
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
  if (drive == Drive::kApproach) {
    const bool lie = s.static_goal.action[kL] > 0.5f;
    const bool on_seat =
        s.state.contacts[static_cast<int>(clip::ContactPoint::kPelvis)] > kControl.seated_contact;
    if (lie && on_seat && s.ActionWeight(kS) + s.ActionWeight(kL) > 0.5f) {
      push = kControl.lie_push;
    }
  }
  // Lying, the turn out of the bed is carried on while the body is still
  // standing: left alone once the goal comes on, the network sits down
  // however far it has turned, and an edge seat taken turned toward the
  // bed's foot lies down skewed, short of the goal with the torso in the
  // mattress.
  float turn_on = 0.0f;
  if (drive == Drive::kApproach && s.static_goal.action[kL] > 0.5f &&
      s.SeatedWeight() < kControl.turn_on_below &&
      facing.dot(s.approach_facing) < std::cos(kControl.turn_on_above)) {
    turn_on = kControl.approach_turn;
  }
  for (int i = kNow + 1; i < kDense; ++i) {
    const int m = i - kNow;
    const float ramp = static_cast<float>(m) / kNow;
    TrajectorySample& t = s.trajectory[i];
    if (drive == Drive::kHold && kControl.idle_hold > 0.0f) {
      t.position = Lerp(t.position, s.desired_position[m], kControl.idle_hold * ramp);
    }
    if (drive != Drive::kApproach) {
      const float wd = kControl.user_direction * ramp;
      t.direction = UnitHorizontal(Lerp(t.direction, s.desired_direction[m], wd), t.direction);
      t.actions = LerpActions(t.actions, action_at(m), actions_weight * ramp);
    } else if (push > 0.0f) {
      t.actions = LerpActions(t.actions, s.static_goal.action, std::min(1.0f, push * ramp));
    } else if (turn_on > 0.0f) {
      t.direction =
          UnitHorizontal(Lerp(t.direction, s.approach_facing, turn_on * ramp), t.direction);
    }
  }
  s.RefreshKeys();

  // ---- The task.
  s.time += kFrameSeconds;
  const float seated = s.SeatedWeight();
  if (s.lingering_object != nullptr && seated < kControl.release_weight) {
    s.lingering_object = nullptr;
  }
  const Vec3 pelvis = s.state.pose.positions[0];
  switch (s.mode) {
    case Mode::kIdle:
      s.phase = seated >= kControl.release_weight ? Phase::kStandingUp : Phase::kIdle;
      break;
    case Mode::kLocomote:
      s.phase = seated >= kControl.release_weight ? Phase::kStandingUp : Phase::kLocomoting;
      break;
    case Mode::kGoTo: {
      s.phase = Phase::kNavigating;
      if (s.task.state == TaskState::kRunning) {
        const Vec3& end = s.plan.waypoints.back();
        if (s.next_waypoint + 1 >= s.plan.waypoints.size() &&
            HorizontalDistance(here, end) < s.options.arrive_tolerance_m) {
          if (s.path_failed_at_end) {
            s.task.state = TaskState::kFailed;
            s.task.detail = absl::StrFormat(
                "no path: the target is not reachable from here (the nearest reachable floor "
                "is %.2f m from it)",
                s.path_shortfall);
          } else {
            s.task.state = TaskState::kReached;
          }
          s.idle_spot = here;
          s.idle_forward = facing;
        }
      }
      if (s.task.state != TaskState::kRunning) s.phase = Phase::kIdle;
      break;
    }
    case Mode::kInteract: {
      const bool lie = s.static_goal.action[kL] > 0.5f;
      const int action = lie ? kL : kS;
      if (s.task.state == TaskState::kFailed) {
        s.phase = Phase::kIdle;
      } else if (s.retrying) {
        s.phase = Phase::kStandingUp;
        const float standing = 0.85f * s.skeleton.RestPosition(Joint::kPelvis).y();
        if (seated < kControl.release_weight && pelvis.y() - floor > standing) {
          // Up: walk the last of the way to the stand point and approach
          // again from there.
          s.retrying = false;
          s.settled_seconds = 0.0;
          s.next_waypoint = std::max<size_t>(1, s.plan.waypoints.size() - 1);
        }
      } else if (!s.approaching) {
        s.phase = Phase::kNavigating;
      } else if (s.task.state == TaskState::kReached) {
        s.phase = lie ? Phase::kLying : Phase::kSeated;
      } else if (lie && s.ActionWeight(kL) > 0.25f) {
        s.phase = Phase::kLyingDown;
      } else if (s.ActionWeight(kS) > 0.25f || s.ActionWeight(kL) > 0.25f) {
        s.phase = Phase::kSittingDown;
      } else {
        s.phase = Phase::kApproaching;
      }
      if (s.task.state == TaskState::kRunning && s.approaching &&
          (pelvis - s.static_goal.position).norm() < s.options.goal_tolerance_m &&
          s.ActionWeight(action) > s.options.reached_action_weight) {
        s.task.state = TaskState::kReached;
        s.phase = lie ? Phase::kLying : Phase::kSeated;
      }
      if (s.task.state == TaskState::kRunning && s.approaching && lie) {
        const float d = (pelvis - s.static_goal.position).norm();
        if (s.ActionWeight(kL) < kControl.stall_lie_weight ||
            d < s.stall_best - kControl.stall_progress) {
          s.stall_best = d;
          s.stall_since = s.time;
        } else if (s.time - s.stall_since > kControl.stall_seconds &&
                   s.retries < kControl.max_retries && s.has_exit) {
          ++s.retries;
          s.approaching = false;
          s.retrying = true;
          s.lingering_object = s.target_object;
          s.idle_spot = s.exit_point;
          s.idle_forward = s.exit_facing;
          s.stall_best = geometry::kInfinity;
          s.stall_since = s.time;
          s.phase = Phase::kStandingUp;
        }
      }
      break;
    }
    case Mode::kStandUp: {
      const float standing = 0.85f * s.skeleton.RestPosition(Joint::kPelvis).y();
      const bool up = seated < kControl.release_weight && pelvis.y() - floor > standing;
      if (s.task.state == TaskState::kRunning && up) s.task.state = TaskState::kReached;
      s.phase = s.task.state == TaskState::kReached ? Phase::kIdle : Phase::kStandingUp;
      break;
    }
  }
  if (s.task.state == TaskState::kRunning && s.time - s.task.started_at > s.time_budget) {
    s.task.state = TaskState::kFailed;
    s.task.detail = s.BudgetFailure(pelvis, here);
    s.idle_spot = here;
    s.idle_forward = facing;
  }
  s.FillFrame();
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
const TaskStatus& Character::task() const { return state_->task; }
Phase Character::phase() const { return state_->phase; }
double Character::time() const { return state_->time; }
const skeleton::Skeleton& Character::skeleton() const { return state_->skeleton; }
const CharacterFrame& Character::current() const { return state_->current; }

}  // namespace samp::motion
