// The server's characters: one Session per CreateSession, found by an
// unguessable id, closed by CloseSession or after an idle time, and driven by
// at most one StepFrames stream at a time. Each belongs to the tenant that
// created it (server/tenants.h); to any other tenant it does not exist.
#ifndef SAMP_SERVER_SESSION_STORE_H_
#define SAMP_SERVER_SESSION_STORE_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/motion/character.h"
#include "core/motion/world.h"
#include "server/scene_store.h"

namespace samp::server {

// A new session id: "se_" + 32 hex digits from the operating system's random
// source (128 bits: ids cannot be guessed or enumerated). Thread-safe.
std::string NewSessionId();

class SessionStore;

// One character in one scene. The scene and world are shared_ptrs so that a
// scene evicted from the SceneStore stays valid for the sessions in it.
//
// Thread safety: id, scene and world are immutable. The character belongs to
// whoever drives the session (SessionStore::Drive .. EndDrive): one thread at
// a time.
class Session {
 public:
  Session(std::string id, std::string tenant, std::shared_ptr<const StoredScene> scene,
          std::shared_ptr<const motion::World> world, std::unique_ptr<motion::Character> character);

  const std::string& id() const { return id_; }
  // "" on a server without tenants.
  const std::string& tenant() const { return tenant_; }
  const StoredScene& scene() const { return *scene_; }
  const motion::World& world() const { return *world_; }
  // Only while driving it.
  motion::Character& character() { return *character_; }

  // True once CloseSession removed it or it expired; a stream driving it then
  // ends (SESSION_CLOSED).
  bool closed() const;

 private:
  friend class SessionStore;
  const std::string id_;
  const std::string tenant_;
  const std::shared_ptr<const StoredScene> scene_;
  const std::shared_ptr<const motion::World> world_;
  const std::unique_ptr<motion::Character> character_;

  mutable absl::Mutex mu_;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  bool driven_ ABSL_GUARDED_BY(mu_) = false;
  absl::Time last_used_ ABSL_GUARDED_BY(mu_);
};

// Thread-safe. Expiry is lazy: every Create first closes the sessions idle
// for longer than the TTL, and Get / Drive treat an expired session as
// absent, so no timer thread is needed and the count never exceeds the limit.
class SessionStore {
 public:
  using Clock = std::function<absl::Time()>;

  // [Limit: max_sessions > 0, max_sessions_per_tenant > 0 (applies to named
  // tenants; the unnamed tenant "" has all of max_sessions), ttl > 0]
  SessionStore(size_t max_sessions, size_t max_sessions_per_tenant, absl::Duration ttl,
               Clock clock = absl::Now);

  // Stores a new session of `tenant` with a fresh id. Errors:
  // ResourceExhausted when max_sessions are open, or max_sessions_per_tenant
  // of this named tenant (after expiring idle ones).
  absl::StatusOr<std::shared_ptr<Session>> Create(std::string tenant,
                                                  std::shared_ptr<const StoredScene> scene,
                                                  std::shared_ptr<const motion::World> world,
                                                  std::unique_ptr<motion::Character> character);

  // `tenant`'s session `id`, its idle time restarted; nullptr if unknown,
  // closed, expired or another tenant's.
  std::shared_ptr<Session> Get(std::string_view tenant, std::string_view id);

  // Removes `tenant`'s session `id` and marks it closed (a stream driving it
  // ends). False if it was unknown, closed, expired or another tenant's
  // (which stays open).
  bool Close(std::string_view tenant, std::string_view id);

  // Takes the right to step `session`'s character. Errors: NotFound when it
  // was closed or expired meanwhile; FailedPrecondition when a stream drives
  // it already. A driven session never expires.
  absl::Status Drive(Session& session);
  // Gives the right back; the idle time starts now.
  void EndDrive(Session& session);

  // Open sessions (expired ones still count until the next Create or Get).
  size_t size() const;
  size_t max_sessions() const { return max_sessions_; }

 private:
  // True if `session` was idle for longer than the TTL at `now`.
  bool ExpiredLocked(const Session& session, absl::Time now) const
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void ExpireLocked(absl::Time now) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Removes `it` and marks its session closed.
  void RemoveLocked(std::unordered_map<std::string, std::shared_ptr<Session>>::iterator it)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const size_t max_sessions_;
  const size_t max_sessions_per_tenant_;
  const absl::Duration ttl_;
  const Clock clock_;
  // Lock order: mu_ before any Session::mu_.
  mutable absl::Mutex mu_;
  std::unordered_map<std::string, std::shared_ptr<Session>> sessions_ ABSL_GUARDED_BY(mu_);
  // Open sessions of each named tenant.
  std::unordered_map<std::string, size_t> per_tenant_ ABSL_GUARDED_BY(mu_);
};

}  // namespace samp::server

#endif  // SAMP_SERVER_SESSION_STORE_H_
