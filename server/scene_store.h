// The server's scenes: content-addressed, shared, evicted least recently used
// under a memory limit.
#ifndef SAMP_SERVER_SCENE_STORE_H_
#define SAMP_SERVER_SCENE_STORE_H_

#include <cstddef>
#include <list>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "core/motion/world.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "samp/v1/samp.pb.h"

namespace samp::server {

// The id of the scene `request` describes for `tenant`: "sc_" + the first 32
// hex digits of SHA-256 over a format tag, the tenant's name (when not
// empty) and the request's deterministic protobuf serialization. Equal
// requests of one tenant get equal ids on every replica of the same version;
// requests that differ in any field (even an explicit default versus an
// unset one), or come from another tenant, get different ids: whether a
// scene is present says nothing about other tenants' uploads.
std::string SceneIdFor(const samp::v1::SetSceneRequest& request, std::string_view tenant = "");

// The agent sizes a scene has navmeshes for, rounded to 1 cm like
// nav::NavMeshSet rounds them, so PlanPath can tell a query that only reads a
// navmesh (microseconds) from one that must build it first (milliseconds or
// more). Rounding that disagreed with NavMeshSet's would only misroute a
// query, never change its answer. Thread-safe.
class BuiltAgents {
 public:
  bool Contains(const nav::AgentParams& agent) const;
  void Add(const nav::AgentParams& agent);
  // Radius and height in whole centimetres.
  static std::pair<long, long> Key(const nav::AgentParams& agent);

 private:
  mutable absl::Mutex mu_;
  std::set<std::pair<long, long>> keys_ ABSL_GUARDED_BY(mu_);  // radius, height in cm
};

// The motion::World of each agent size a scene has characters for, built
// once and shared by all its sessions. Keyed like BuiltAgents (1 cm).
// Thread-safe.
class SceneWorlds {
 public:
  // nullptr if none was added for this agent size.
  std::shared_ptr<const motion::World> Find(const nav::AgentParams& agent) const;
  // Keeps and returns the world already added for this size, if any (two
  // sessions may build one at the same time; both are equal).
  std::shared_ptr<const motion::World> Add(const nav::AgentParams& agent,
                                           std::shared_ptr<const motion::World> world);

 private:
  mutable absl::Mutex mu_;
  std::map<std::pair<long, long>, std::shared_ptr<const motion::World>> worlds_
      ABSL_GUARDED_BY(mu_);
};

// One stored scene. Immutable except for the navmesh set, which builds agent
// variants on demand, the record of them, and the worlds; all thread-safe.
struct StoredScene {
  std::string id;
  std::string tenant;  // who uploaded it (server/tenants.h); "" without tenants
  std::shared_ptr<const scene::Scene> scene;
  std::shared_ptr<nav::NavMeshSet> navmeshes;
  // The floor's heights, built with the scene (every character's world
  // shares it). Null only in tests that store bare scenes.
  std::shared_ptr<const motion::FloorMap> floor;
  mutable BuiltAgents built_agents;
  mutable SceneWorlds worlds;
};

// Bytes a stored scene occupies: the scene, every navmesh built so far and
// the floor map.
size_t MemoryBytesOf(const StoredScene& stored);

// Thread-safe. The mutex is held only for map operations; callers keep the
// shared_ptrs they got, so eviction never invalidates work in progress.
// Eviction spares scenes that someone else holds (a live session, a call in
// progress): evicting them would free nothing, so they stay stored and keep
// counting against the capacity until their last holder lets go.
class SceneStore {
 public:
  explicit SceneStore(size_t capacity_bytes);

  // The scene, marked most recently used; nullptr if absent (never stored, or
  // evicted).
  std::shared_ptr<const StoredScene> Get(std::string_view id);

  // Stores `scene` as `bytes` big and marks it most recently used, evicting
  // least recently used scenes nobody else holds until everything fits. If a
  // scene with the same id is already present, keeps and returns that one
  // instead (ids are content hashes, so both are the same scene). Error
  // ResourceExhausted when `bytes` exceeds the whole capacity, or when it
  // does not fit beside the scenes that are held (nothing is evicted then).
  absl::StatusOr<std::shared_ptr<const StoredScene>> Insert(
      std::shared_ptr<const StoredScene> scene, size_t bytes);

  // Records that scene `id` now occupies `bytes` (it built a navmesh for a
  // new agent size) and evicts other scenes nobody else holds, least
  // recently used first, until everything fits again (or only held scenes
  // are left: the navmesh exists already). The scene itself is never
  // evicted by its own growth. No-op if `id` is absent.
  void Resize(std::string_view id, size_t bytes);

  size_t capacity_bytes() const { return capacity_bytes_; }
  size_t used_bytes() const;
  size_t size() const;
  // Scenes evicted since construction.
  size_t evictions() const;

 private:
  struct Entry {
    std::shared_ptr<const StoredScene> scene;
    size_t bytes;
    std::list<std::string>::iterator lru_position;
  };

  // Evicts from the least recently used end, sparing `keep` and the scenes
  // held outside the store, until used <= capacity or none is left to evict.
  void EvictLocked(std::string_view keep) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Whether only the store holds `entry`'s scene.
  static bool Idle(const Entry& entry) { return entry.scene.use_count() == 1; }

  const size_t capacity_bytes_;
  mutable absl::Mutex mu_;
  std::unordered_map<std::string, Entry> entries_ ABSL_GUARDED_BY(mu_);
  std::list<std::string> lru_ ABSL_GUARDED_BY(mu_);  // front = most recently used
  size_t used_bytes_ ABSL_GUARDED_BY(mu_) = 0;
  size_t evictions_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace samp::server

#endif  // SAMP_SERVER_SCENE_STORE_H_
