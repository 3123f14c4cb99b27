// Tiny hand-built scenes for the server tests, as samp.v1 requests.
#ifndef SAMP_TESTS_SERVER_TEST_SCENES_H_
#define SAMP_TESTS_SERVER_TEST_SCENES_H_

#include <string>

#include "samp/v1/samp.pb.h"

namespace samp::server::testing {

// An axis-aligned box [min, max] as 8 vertices and 12 outward-facing
// triangles.
samp::v1::TriangleArrays BoxTriangles(float min_x, float min_y, float min_z, float max_x,
                                      float max_y, float max_z);

// The same box as Wavefront OBJ text.
std::string BoxObj(float min_x, float min_y, float min_z, float max_x, float max_y, float max_z);

samp::v1::SceneObject BoxObject(const std::string& id, samp::v1::ObjectCategory category,
                                float min_x, float min_y, float min_z, float max_x, float max_y,
                                float max_z);

// A 10 x 10 m floor slab (top at y = 0, x and z in [-5, 5]) and one obstacle
// box x in [-1, 1], z in [-2, 2], 1 m tall: a path from (-3, 0, 0) to
// (3, 0, 0) must go around it.
samp::v1::SetSceneRequest BoxRoom();

// BoxRoom plus a closed ring of 2 m walls around the square x, z in
// [2.5, 4.5] (inner side 2 m), so that a goal at (3.5, 0, 3.5) is on the
// floor but unreachable from outside.
samp::v1::SetSceneRequest BoxRoomWithEnclosure();

samp::v1::Vec3 V(float x, float y, float z);

}  // namespace samp::server::testing

#endif  // SAMP_TESTS_SERVER_TEST_SCENES_H_
