// Named recording scenarios: the commands `samp-studio record` performs.
// A scenario's route comes from a route seed and the character's style from
// a separate style seed, so that clips of one command (same scenario, same
// route seed) differ only by who performs them: the diversity figure of
// issue 3 compares exactly such clips.
//
// Routes are drawn with SeededRandom (studio/style.h), never the standard
// library's distributions, so a route seed gives the same script on every
// platform. Frames and units are those of studio/locomotion.h.
//
// Thread safety: pure functions (kRoom builds its own scene and navmesh).
#ifndef SAMP_STUDIO_SCENARIOS_H_
#define SAMP_STUDIO_SCENARIOS_H_

#include <cstdint>
#include <string_view>

#include "absl/status/statusor.h"
#include "studio/locomotion.h"

namespace samp::studio {

enum class Scenario {
  kIdle,   // stand 8 s
  kWalk,   // idle 1 s, walk a random 3-5 leg route (legs 2-5 m, turns up to
           // 120 deg), stop, idle 1.5 s
  kRun,    // the same route shape at running pace (legs 3-6 m)
  kTurn,   // four turns on the spot (90 to 175 deg, alternating ways), each
           // followed by a short straight walk (1.5-3 m)
  kMixed,  // idle, walk, speed up into a run, slow to a walk, stop, idle
  kRoom,   // walk between 2-3 random free points of the demo room
           // (core/furniture), pausing at each, along paths planned by core/nav
};

// "idle", "walk", "run", "turn", "mixed", "room". Errors: InvalidArgument
// listing the valid names.
absl::StatusOr<Scenario> ParseScenario(std::string_view name);
std::string_view ScenarioName(Scenario scenario);

// kRoom's navigation: the navmesh is nav::NavMesh::Build(NavInputFromScene
// of the demo room's scene, AgentParams with this radius and the other
// fields at their defaults, default NavBuildOptions), paths are FindPath
// with default PathLimits between points at y = 0 (the room's floor top).
// The radius is a little more than a person's half shoulder width because
// PlanRootMotion rounds corners, which can bring the root closer to an
// obstacle than the path does (by at most 0.25 m). [Units: m]
inline constexpr float kRoomAgentRadius = 0.3f;
// Every planned leg of kRoom is a complete path at least this long. [Units: m]
inline constexpr float kRoomMinLegLength = 1.5f;
// Random points drawn per destination before kRoom gives up.
inline constexpr int kRoomMaxDraws = 64;

// The script of `scenario` for `route_seed`; sequence_id is
// "<name>-route-<route_seed>". Every script passes ValidateScript. The same
// scenario and seed give the same script. Non-room scenarios start at the
// origin with a heading drawn from the seed; kRoom starts at a random free
// point facing its first leg, and its kFollow routes are the waypoints of
// the planned paths after their start, less any within 1 cm of the point
// kept before it (a leg needs a direction); the path's end is always kept,
// replacing a point within 1 cm before it. Every path starts and ends on the
// navmesh, so re-planning between a route's ends gives the same path.
// Errors: kRoom's catalog, scene or navmesh errors (e.g. NotFound when
// sweethome3d-furniture is not installed), ResourceExhausted when
// kRoomMaxDraws draws find no free point for a destination.
absl::StatusOr<LocomotionScript> BuildScenario(Scenario scenario, uint64_t route_seed);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_SCENARIOS_H_
