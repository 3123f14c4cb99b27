// Placed furniture (core) -> the client library's scene description, for the
// tools that build scenes with core/furniture and upload them (`samp demo`,
// the benchmarks).
#ifndef SAMP_CLIENT_CLI_SCENE_SPEC_H_
#define SAMP_CLIENT_CLI_SCENE_SPEC_H_

#include <vector>

#include "core/furniture/demo_room.h"
#include "samp/client/client.h"

namespace samp::cli {

client::ObjectCategory ToClientCategory(scene::ObjectCategory category);

// The object's local mesh as inline triangles, placed by its pose.
client::ObjectSpec ToObjectSpec(const furniture::PlacedObject& object);

client::SceneSpec ToSceneSpec(const std::vector<furniture::PlacedObject>& objects);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_SCENE_SPEC_H_
