#include "studio/scenarios.h"

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "studio/style.h"

namespace samp::studio {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDegrees = kPi / 180.0f;

struct NamedScenario {
  Scenario scenario;
  std::string_view name;
};
constexpr NamedScenario kScenarios[] = {
    {Scenario::kIdle, "idle"}, {Scenario::kWalk, "walk"},   {Scenario::kRun, "run"},
    {Scenario::kTurn, "turn"}, {Scenario::kMixed, "mixed"}, {Scenario::kRoom, "room"},
};

// Unit direction on the floor of heading `yaw` (0 = +Z, positive toward +X).
Vec2 Heading(float yaw) { return Vec2(std::sin(yaw), std::cos(yaw)); }

float YawOf(const Vec2& direction) { return std::atan2(direction.x(), direction.y()); }

// The shape of a random polyline route.
struct RouteShape {
  int min_legs;
  int max_legs;
  float min_leg_m;
  float max_leg_m;
  float max_turn_deg;  // between consecutive legs, either way
};

// Draws a route from `*position`, whose first leg heads `*heading`; leaves
// both at the route's end (the heading is that of the last leg). The first
// leg is not turned, so that callers choose how a route joins what came
// before.
std::vector<Vec2> DrawRoute(SeededRandom& rng, const RouteShape& shape, Vec2* position,
                            float* heading) {
  const int legs = rng.UniformInt(shape.min_legs, shape.max_legs);
  std::vector<Vec2> route;
  for (int leg = 0; leg < legs; ++leg) {
    if (leg > 0) *heading += rng.Uniform(-shape.max_turn_deg, shape.max_turn_deg) * kDegrees;
    *position += rng.Uniform(shape.min_leg_m, shape.max_leg_m) * Heading(*heading);
    route.push_back(*position);
  }
  return route;
}

LocomotionScript OpenScript(SeededRandom& rng) {
  LocomotionScript script;
  script.start = Vec2::Zero();
  script.start_yaw = rng.Uniform(-kPi, kPi);
  script.floor_height = 0.0f;
  return script;
}

// The first leg leaves within 45 degrees of where the character faces, so
// that it sets off walking (a wider angle would add a turn on the spot).
float FirstLegHeading(SeededRandom& rng, float start_yaw) {
  return start_yaw + rng.Uniform(-45.0f, 45.0f) * kDegrees;
}

LocomotionScript BuildIdle(SeededRandom& rng) {
  LocomotionScript script = OpenScript(rng);
  script.moves.push_back(IdleMove(8.0f));
  return script;
}

LocomotionScript BuildRoute(SeededRandom& rng, Gait gait, const RouteShape& shape) {
  LocomotionScript script = OpenScript(rng);
  Vec2 position = script.start;
  float heading = FirstLegHeading(rng, script.start_yaw);
  script.moves.push_back(IdleMove(1.0f));
  script.moves.push_back(FollowMove(DrawRoute(rng, shape, &position, &heading), gait));
  script.moves.push_back(IdleMove(1.5f));
  return script;
}

LocomotionScript BuildTurn(SeededRandom& rng) {
  constexpr int kTurns = 4;
  LocomotionScript script = OpenScript(rng);
  script.moves.push_back(IdleMove(1.0f));
  Vec2 position = script.start;
  float heading = script.start_yaw;
  // Alternating signs give both directions in every script. Turns stop short
  // of 180 degrees so that the way round is never ambiguous.
  float sign = rng.Uniform() < 0.5f ? -1.0f : 1.0f;
  for (int i = 0; i < kTurns; ++i) {
    heading += sign * rng.Uniform(90.0f, 175.0f) * kDegrees;
    sign = -sign;
    script.moves.push_back(TurnMove(heading));
    position += rng.Uniform(1.5f, 3.0f) * Heading(heading);
    script.moves.push_back(FollowMove({position}, Gait::kWalk));
  }
  script.moves.push_back(IdleMove(1.5f));
  return script;
}

LocomotionScript BuildMixed(SeededRandom& rng) {
  // Gentle turns: the point is the change of gait, not cornering at speed.
  constexpr RouteShape kWalkIn = {2, 2, 3.0f, 5.0f, 45.0f};
  constexpr RouteShape kRun = {2, 3, 4.0f, 7.0f, 45.0f};
  constexpr RouteShape kWalkOut = {1, 2, 2.0f, 4.0f, 45.0f};
  LocomotionScript script = OpenScript(rng);
  Vec2 position = script.start;
  float heading = FirstLegHeading(rng, script.start_yaw);
  script.moves.push_back(IdleMove(1.0f));
  script.moves.push_back(FollowMove(DrawRoute(rng, kWalkIn, &position, &heading), Gait::kWalk));
  heading += rng.Uniform(-45.0f, 45.0f) * kDegrees;
  script.moves.push_back(FollowMove(DrawRoute(rng, kRun, &position, &heading), Gait::kRun));
  heading += rng.Uniform(-45.0f, 45.0f) * kDegrees;
  script.moves.push_back(FollowMove(DrawRoute(rng, kWalkOut, &position, &heading), Gait::kWalk));
  script.moves.push_back(IdleMove(1.5f));
  return script;
}

// ---------------------------------------------------------------------------
// kRoom

nav::Vec3 OnFloor(const Vec2& p) { return nav::Vec3(p.x(), 0.0f, p.y()); }
Vec2 FloorPoint(const nav::Vec3& p) { return Vec2(p.x(), p.z()); }

// The point of the navmesh at `p`, if `p` is free floor: a navmesh point
// snaps onto itself, one on or under furniture or too close to a wall snaps
// elsewhere (or has no floor near it). Plans start and end at the snapped
// point, so that a path re-planned between a route's points is this one.
std::optional<Vec2> FreeFloorAt(const nav::NavMesh& navmesh, const Vec2& p) {
  constexpr float kSnapTolerance = 0.01f;  // [Units: m]
  absl::StatusOr<nav::Path> path = navmesh.FindPath(OnFloor(p), OnFloor(p));
  if (!path.ok()) return std::nullopt;
  const Vec2 snapped = FloorPoint(path->waypoints.front());
  if ((snapped - p).norm() >= kSnapTolerance) return std::nullopt;
  return snapped;
}

Vec2 DrawRoomPoint(SeededRandom& rng) {
  const float hx = furniture::kDemoRoomWidth / 2 - kRoomAgentRadius;
  const float hz = furniture::kDemoRoomDepth / 2 - kRoomAgentRadius;
  const float x = rng.Uniform(-hx, hx);
  const float z = rng.Uniform(-hz, hz);
  return Vec2(x, z);
}

// The path's waypoints after its start, less those within 1 cm of the
// point before them (legs of a route need a direction). The end point is
// always kept: it replaces a kept point it is too close to.
std::vector<Vec2> RouteOf(const nav::Path& path) {
  constexpr float kMinLeg = 0.01f;  // [Units: m]
  std::vector<Vec2> route;
  Vec2 last = FloorPoint(path.waypoints.front());
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const Vec2 p = FloorPoint(path.waypoints[i]);
    const bool is_end = i + 1 == path.waypoints.size();
    if ((p - last).norm() < kMinLeg) {
      if (is_end && !route.empty()) route.back() = p;
      continue;
    }
    route.push_back(p);
    last = p;
  }
  return route;
}

absl::StatusOr<std::unique_ptr<const nav::NavMesh>> BuildRoomNavMesh() {
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene = furniture::BuildDemoScene();
  if (!scene.ok()) return scene.status();
  nav::AgentParams agent;
  agent.radius = kRoomAgentRadius;
  return nav::NavMesh::Build(nav::NavInputFromScene(**scene), agent);
}

absl::StatusOr<LocomotionScript> BuildRoom(SeededRandom& rng, uint64_t route_seed) {
  absl::StatusOr<std::unique_ptr<const nav::NavMesh>> navmesh = BuildRoomNavMesh();
  if (!navmesh.ok()) return navmesh.status();
  const nav::NavMesh& nm = **navmesh;

  LocomotionScript script;
  script.floor_height = 0.0f;  // the demo room's floor top
  std::optional<Vec2> start;
  for (int draw = 0; draw < kRoomMaxDraws && !start; ++draw) {
    start = FreeFloorAt(nm, DrawRoomPoint(rng));
  }
  if (!start) {
    return absl::ResourceExhaustedError(absl::StrCat("room scenario, route seed ", route_seed,
                                                     ": no free floor point for the ", "start in ",
                                                     kRoomMaxDraws, " draws"));
  }

  script.start = *start;
  const int destinations = rng.UniformInt(2, 3);
  Vec2 from = script.start;
  script.moves.push_back(IdleMove(1.0f));
  for (int d = 0; d < destinations; ++d) {
    std::vector<Vec2> route;
    for (int draw = 0; draw < kRoomMaxDraws && route.empty(); ++draw) {
      const std::optional<Vec2> goal = FreeFloorAt(nm, DrawRoomPoint(rng));
      if (!goal) continue;
      absl::StatusOr<nav::Path> path = nm.FindPath(OnFloor(from), OnFloor(*goal));
      if (!path.ok() || path->partial || path->length < kRoomMinLegLength) continue;
      route = RouteOf(*path);
    }
    if (route.empty()) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "room scenario, route seed ", route_seed, ": no free floor point reachable by a path of ",
          kRoomMinLegLength, " m or more from (", from.x(), ", ", from.y(), ") in ", kRoomMaxDraws,
          " draws"));
    }
    if (d == 0) script.start_yaw = YawOf(route.front() - script.start);
    from = route.back();
    script.moves.push_back(FollowMove(std::move(route), Gait::kWalk));
    // A pause at each destination, as a person arriving somewhere would.
    script.moves.push_back(IdleMove(d + 1 < destinations ? rng.Uniform(0.8f, 1.5f) : 1.5f));
  }
  return script;
}

}  // namespace

absl::StatusOr<Scenario> ParseScenario(std::string_view name) {
  for (const NamedScenario& s : kScenarios) {
    if (s.name == name) return s.scenario;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("scenario: unknown name '", std::string(name),
                   "', must be one of idle, walk, run, turn, mixed, room"));
}

std::string_view ScenarioName(Scenario scenario) {
  for (const NamedScenario& s : kScenarios) {
    if (s.scenario == scenario) return s.name;
  }
  return "unknown";
}

absl::StatusOr<LocomotionScript> BuildScenario(Scenario scenario, uint64_t route_seed) {
  constexpr RouteShape kWalkShape = {3, 5, 2.0f, 5.0f, 120.0f};
  constexpr RouteShape kRunShape = {3, 5, 3.0f, 6.0f, 120.0f};
  SeededRandom rng(route_seed);
  absl::StatusOr<LocomotionScript> script;
  switch (scenario) {
    case Scenario::kIdle:
      script = BuildIdle(rng);
      break;
    case Scenario::kWalk:
      script = BuildRoute(rng, Gait::kWalk, kWalkShape);
      break;
    case Scenario::kRun:
      script = BuildRoute(rng, Gait::kRun, kRunShape);
      break;
    case Scenario::kTurn:
      script = BuildTurn(rng);
      break;
    case Scenario::kMixed:
      script = BuildMixed(rng);
      break;
    case Scenario::kRoom:
      script = BuildRoom(rng, route_seed);
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("scenario: unknown value ", static_cast<int>(scenario)));
  }
  if (!script.ok()) return script.status();
  script->sequence_id = absl::StrCat(std::string(ScenarioName(scenario)), "-route-", route_seed);
  // A scenario that breaks the script's limits is a bug here, not the
  // caller's: say so rather than hand Locomote something it refuses.
  if (absl::Status valid = ValidateScript(*script); !valid.ok()) {
    return absl::InternalError(absl::StrCat("scenario ", std::string(ScenarioName(scenario)),
                                            ", route seed ", route_seed, ": ", valid.message()));
  }
  return script;
}

}  // namespace samp::studio
