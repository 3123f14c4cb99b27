// The shipped demo room (core/furniture/demo_room.h) from Debian's CC0
// furniture library, for the tests that drive characters in a real room:
// the SetScene request that uploads it, and the same room built locally as a
// scene::Scene (the one the server builds from that request) to measure the
// streamed motion against.
#ifndef SAMP_TESTS_SERVER_DEMO_ROOM_H_
#define SAMP_TESTS_SERVER_DEMO_ROOM_H_

#include <memory>
#include <string>
#include <vector>

#include "core/furniture/demo_room.h"
#include "core/geometry/geometry.h"
#include "core/scene/scene.h"
#include "samp/v1/samp.pb.h"

namespace samp::server::testing {

struct DemoRoom {
  std::vector<furniture::PlacedObject> objects;
  samp::v1::SetSceneRequest request;
  std::unique_ptr<const scene::Scene> scene;
};

// nullptr when the furniture package (sweethome3d-furniture) is not
// installed; a failure to build an installed one fails the calling test.
// Built on first use and kept for the process.
const DemoRoom* LoadDemoRoom();

// World bounds of an object of the room, by id (fails the test if absent).
geometry::Aabb WorldBoundsOf(const DemoRoom& room, const std::string& id);

}  // namespace samp::server::testing

#endif  // SAMP_TESTS_SERVER_DEMO_ROOM_H_
