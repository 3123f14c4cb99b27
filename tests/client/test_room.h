// Scenes the client tests upload: a box mesh and the room with one obstacle
// that a path must go around. Shared by the path tests (client_test.cc) and
// the session and stream tests (client_motion_test.cc).
#ifndef SAMP_TESTS_CLIENT_TEST_ROOM_H_
#define SAMP_TESTS_CLIENT_TEST_ROOM_H_

#include <string>

#include "samp/client/client.h"

namespace samp::client::testing {

// A 6 x 6 m floor slab (top at y = 0) and, across its middle, a wall-like
// obstacle 0.5 m thick and 4 m long: walking from x = -2 to x = +2 at z = 0
// must go around one of its ends (|z| > 2).
inline constexpr float kHalfRoom = 3.0f;
inline constexpr Vec3 kObstacleMin{-0.25f, 0.0f, -2.0f};
inline constexpr Vec3 kObstacleMax{0.25f, 1.0f, 2.0f};

// An axis-aligned box [min, max] as 8 vertices and 12 outward-facing
// counter-clockwise triangles. Vertex i has x = max.x iff bit 0, y iff bit 1,
// z iff bit 2.
TriangleArrays Box(const Vec3& min, const Vec3& max);
ObjectSpec Object(std::string id, ObjectCategory category, TriangleArrays mesh);
ObjectSpec Floor();  // the room's floor slab
SceneSpec RoomWithObstacle();

}  // namespace samp::client::testing

#endif  // SAMP_TESTS_CLIENT_TEST_ROOM_H_
