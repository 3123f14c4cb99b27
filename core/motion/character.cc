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

// Controller constants. method.md gives the blend weights; the rest were
// tuned with samp-motion-eval on the demo room (docs/quality.md).
struct Control {
  // Network goal corrections kept per frame (method.md run-time step 5).
  float net_goal_idle = 0.1f;
  float net_goal_walk = 0.25f;
  // The user's desired goal path blended in per frame while locomoting.
  float user_goal = 0.25f;
  // The desired root path blended into the future trajectory per frame,
  // scaled by how far ahead the sub-sample lies (0 now, 1 at +1 s).
  float user_trajectory = 0.5f;
  // The static goal's per-frame weight at sub-sample i: ((i+1)/61)^2 x this.
  float static_goal = 0.25f;
  // The desired actions blended into the future trajectory's labels.
  float user_actions = 0.5f;
  float stand_up_actions = 0.5f;
  // Path following (method.md: 0.3-0.5 m).
  float waypoint_radius = 0.4f;
  // The sit/lie goal and the object's grid come on for the final leg, or
  // when the path's end is closer than this.
  float approach_distance = 2.5f;
  // How far in front of a sit goal the character walks to (a thigh and a
  // little: where the studio's stand points lie).
  float stand_distance = 0.5f;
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
  Vec3 idle_spot = Vec3::Zero();
  Vec3 idle_forward = Vec3::UnitZ();
  TaskStatus task;
  Phase phase = Phase::kIdle;

  double time = 0.0;
  CharacterFrame current;
  bool prepared = false;
  std::array<float, FeatureLayout::kInteractionSize> grid_buffer;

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
    const skeleton::Pose local = skeleton::ToLocal(state.pose.rotations, state.pose.positions[0]);
    current.local_rotations = local.local_rotations;
    current.global_positions = state.pose.positions;
    current.contacts = state.contacts;
    current.actions = trajectory[kNow].actions;
    current.phase = phase;
  }

  const scene::SceneObject* DesiredGridObject() const {
    if (mode == Mode::kInteract && approaching) return target_object;
    return lingering_object;
  }

  // Remaining length of the path from the root's projection on the current
  // leg to the end, and the point `ahead` metres further along it.
  Vec3 PathAhead(float ahead, Vec3* direction, float* remaining) const {
    const std::vector<Vec3>& w = plan.waypoints;
    const Vec3 here = root.translation();
    if (w.size() < 2 || next_waypoint >= w.size()) {
      const Vec3 end = w.empty() ? here : w.back();
      *direction = UnitHorizontal(end - here, ForwardOf(root));
      *remaining = HorizontalDistance(end, here);
      return Vec3(end.x(), here.y(), end.z());
    }
    // Start at the root's projection onto the current leg (clamped), so the
    // desired path pulls the character back onto the route.
    const Vec3 a = Horizontal(w[next_waypoint - 1]);
    const Vec3 b = Horizontal(w[next_waypoint]);
    const Vec3 ab = b - a;
    const float len2 = ab.squaredNorm();
    float t = len2 > 1e-8f ? (Horizontal(here) - a).dot(ab) / len2 : 1.0f;
    t = std::clamp(t, 0.0f, 1.0f);
    Vec3 p = a + t * ab;
    float left = ahead;
    float total = 0.0f;
    Vec3 dir = UnitHorizontal(ab, ForwardOf(root));
    Vec3 out = p;
    bool placed = false;
    Vec3 cursor = p;
    for (size_t s = next_waypoint; s < w.size(); ++s) {
      const Vec3 target = Horizontal(w[s]);
      const float l = (target - cursor).norm();
      const Vec3 d = UnitHorizontal(target - cursor, dir);
      if (!placed) {
        if (left <= l) {
          out = cursor + left * d;
          dir = d;
          placed = true;
        } else {
          left -= l;
          out = target;
          dir = d;
        }
      }
      total += l;
      cursor = target;
    }
    *direction = dir;
    *remaining = total;
    return Vec3(out.x(), here.y(), out.z());
  }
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
    speed = c->run ? kRunSpeed : kWalkSpeed;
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
    plan.goal = goal;
    plan.action = c->action;
    gait = Action::kWalk;
    speed = kWalkSpeed;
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
  s.task = task;
  if (mode == Mode::kIdle || mode == Mode::kStandUp) {
    s.idle_spot = here;
    s.idle_forward = ForwardOf(s.root);
    if (mode == Mode::kStandUp && s.SeatedWeight() >= kControl.release_weight) {
      // Stand in front of the seat: the seated root (the pelvis on the
      // floor) plus the studio's stand distance along the facing.
      s.idle_spot = here + kControl.stand_distance * s.idle_forward;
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
  if (static_goal) {
    const float d = HorizontalDistance(root.translation(), s.static_goal.position);
    const float exponent = 100.0f * d * d;
    const model::Trajectory relative =
        model::DecodeGoalTrajectory(y, model::GoalFrame(s.static_goal, old_root));
    for (int k = FeatureLayout::kCurrentSample + 1; k < FeatureLayout::kWindowSamples; ++k) {
      const float w = std::pow(static_cast<float>(k - 6) / 7.0f, exponent);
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
  float net_goal = 0.0f;
  bool user_path = false;  // desired goal/trajectory path from speed and direction
  bool hold = false;       // desired: stand at idle_spot
  clip::ActionWeights desired_action = OneHot(kA);
  float action_weight = kControl.user_actions;
  float remaining = 0.0f;
  Vec3 path_direction = facing;

  // Path following: advance the waypoint within the radius.
  if (s.mode == Mode::kGoTo || (s.mode == Mode::kInteract && !s.approaching)) {
    while (s.next_waypoint + 1 < s.plan.waypoints.size() &&
           HorizontalDistance(here, s.plan.waypoints[s.next_waypoint]) < kControl.waypoint_radius) {
      ++s.next_waypoint;
    }
    s.PathAhead(0.0f, &path_direction, &remaining);
  }
  if (s.mode == Mode::kInteract && !s.approaching && s.task.state == TaskState::kRunning) {
    const bool last_leg = s.next_waypoint + 1 >= s.plan.waypoints.size();
    if (last_leg || remaining < kControl.approach_distance) {
      if (s.path_failed_at_end && remaining < kControl.waypoint_radius) {
        s.task.state = TaskState::kFailed;
        s.task.detail = absl::StrFormat(
            "no path: the goal's floor is not reachable from here (the path ends %.2f m from "
            "where the approach begins)",
            s.path_shortfall);
      } else if (!s.path_failed_at_end) {
        s.approaching = true;
        if (s.lingering_object == s.target_object) s.lingering_object = nullptr;
      }
    }
  }

  switch (s.mode) {
    case Mode::kIdle:
      net_goal = kControl.net_goal_idle;
      hold = true;
      break;
    case Mode::kStandUp:
      net_goal = kControl.net_goal_idle;
      hold = true;
      action_weight = kControl.stand_up_actions;
      break;
    case Mode::kLocomote:
      net_goal = kControl.net_goal_walk;
      user_path = true;
      path_direction = s.locomote_direction;
      desired_action = OneHot(static_cast<int>(s.locomotion_action));
      break;
    case Mode::kGoTo:
      if (s.task.state == TaskState::kRunning) {
        net_goal = kControl.net_goal_walk;
        user_path = true;
        desired_action = OneHot(static_cast<int>(s.locomotion_action));
      } else {
        net_goal = kControl.net_goal_idle;
        hold = true;
      }
      break;
    case Mode::kInteract:
      if (s.task.state == TaskState::kFailed) {
        net_goal = kControl.net_goal_idle;
        hold = true;
      } else if (!s.approaching) {
        net_goal = kControl.net_goal_walk;
        user_path = true;
        desired_action = OneHot(kW);
      }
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

  if (static_goal) {
    // The static goal, blended over the whole window with ((i+1)/61)^2 x 0.25.
    for (int i = 0; i < kDense; ++i) {
      const float r = static_cast<float>(i + 1) / kDense;
      const float w = r * r * kControl.static_goal;
      clip::Goal& g = s.goals[i];
      g.position = Lerp(g.position, s.static_goal.position, w);
      g.forward = UnitHorizontal(Lerp(g.forward, s.static_goal.forward, w), g.forward);
      g.action = LerpActions(g.action, s.static_goal.action, w);
    }
  } else if (user_path || hold) {
    // The desired path: the goal is the root 1 s ahead (the data's walking
    // goal), so sub-sample i wants the desired root at (i - 30) / 30 + 1 s;
    // the future trajectory is pulled toward the desired root at (i - 30) / 30 s.
    const bool along_path = s.mode == Mode::kGoTo || s.mode == Mode::kInteract;
    for (int i = kNow; i < kDense; ++i) {
      const float ahead_s = static_cast<float>(i - kNow) / FeatureLayout::kFrameRate;
      Vec3 goal_p, goal_d, traj_p, traj_d;
      clip::ActionWeights goal_a = desired_action;
      if (hold) {
        goal_p = traj_p = Vec3(s.idle_spot.x(), here.y(), s.idle_spot.z());
        goal_d = traj_d = s.idle_forward;
        goal_a = OneHot(kA);
      } else if (along_path) {
        float rem = 0.0f;
        goal_p = s.PathAhead(s.speed * (ahead_s + 1.0f), &goal_d, &rem);
        traj_p = s.PathAhead(s.speed * ahead_s, &traj_d, &rem);
        // Past the end of the path the goal stands still: idle there.
        if (s.speed * (ahead_s + 1.0f) > remaining + 0.05f && s.mode == Mode::kGoTo) {
          goal_a = OneHot(kA);
        }
      } else {
        goal_d = traj_d = path_direction;
        goal_p = here + s.speed * (ahead_s + 1.0f) * path_direction;
        traj_p = here + s.speed * ahead_s * path_direction;
      }
      clip::Goal& g = s.goals[i];
      const float wg = kControl.user_goal;
      g.position = Lerp(g.position, goal_p, wg);
      g.forward = UnitHorizontal(Lerp(g.forward, goal_d, wg), g.forward);
      g.action = LerpActions(g.action, goal_a, wg);
      if (i > kNow) {
        const float wt = kControl.user_trajectory * ahead_s;
        TrajectorySample& t = s.trajectory[i];
        t.position = Lerp(t.position, traj_p, wt);
        t.direction = UnitHorizontal(Lerp(t.direction, traj_d, wt), t.direction);
        t.actions = LerpActions(t.actions, hold ? OneHot(kA) : goal_a, action_weight * ahead_s);
      }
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
    float distance = 0.0f;
    if (s.mode == Mode::kInteract) {
      distance = (pelvis - s.static_goal.position).norm();
    } else if (s.mode == Mode::kGoTo && !s.plan.waypoints.empty()) {
      distance = HorizontalDistance(here, s.plan.waypoints.back());
    }
    s.task.detail = absl::StrFormat("time budget of %g s exhausted %.2f m from the goal",
                                    s.time_budget, distance);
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
