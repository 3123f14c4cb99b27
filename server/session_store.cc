#include "server/session_store.h"

#include <openssl/rand.h>

#include <cstdlib>
#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"

namespace samp::server {

std::string NewSessionId() {
  unsigned char bytes[16];
  // The kernel's random source cannot run dry once the system has booted; if
  // OpenSSL still fails, ids could collide or be guessed, and no session
  // could be kept apart from another.
  if (RAND_bytes(bytes, sizeof(bytes)) != 1) std::abort();
  return absl::StrCat("se_", absl::BytesToHexString(
                                 absl::string_view(reinterpret_cast<char*>(bytes), sizeof(bytes))));
}

Session::Session(std::string id, std::string tenant, std::shared_ptr<const StoredScene> scene,
                 std::shared_ptr<const motion::World> world,
                 std::unique_ptr<motion::Character> character)
    : id_(std::move(id)),
      tenant_(std::move(tenant)),
      scene_(std::move(scene)),
      world_(std::move(world)),
      character_(std::move(character)) {}

bool Session::closed() const {
  absl::MutexLock lock(&mu_);
  return closed_;
}

SessionStore::SessionStore(size_t max_sessions, size_t max_sessions_per_tenant, absl::Duration ttl,
                           Clock clock)
    : max_sessions_(max_sessions),
      max_sessions_per_tenant_(max_sessions_per_tenant),
      ttl_(ttl),
      clock_(std::move(clock)) {}

absl::StatusOr<std::shared_ptr<Session>> SessionStore::Create(
    std::string tenant, std::shared_ptr<const StoredScene> scene,
    std::shared_ptr<const motion::World> world, std::unique_ptr<motion::Character> character) {
  const absl::Time now = clock_();
  absl::MutexLock lock(&mu_);
  ExpireLocked(now);
  if (sessions_.size() >= max_sessions_) {
    return absl::ResourceExhaustedError(
        absl::StrCat("sessions: ", sessions_.size(), " open, the server's limit (", max_sessions_,
                     "); close sessions that are no longer needed"));
  }
  if (!tenant.empty()) {
    auto it = per_tenant_.find(tenant);
    if (it != per_tenant_.end() && it->second >= max_sessions_per_tenant_) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "sessions: ", it->second, " open for tenant '", tenant,
          "', the server's limit per tenant (--max_sessions_per_tenant); close sessions that "
          "are no longer needed"));
    }
    ++per_tenant_[tenant];
  }
  auto session = std::make_shared<Session>(NewSessionId(), std::move(tenant), std::move(scene),
                                           std::move(world), std::move(character));
  {
    absl::MutexLock session_lock(&session->mu_);
    session->last_used_ = now;
  }
  sessions_.emplace(session->id(), session);
  return session;
}

std::shared_ptr<Session> SessionStore::Get(std::string_view tenant, std::string_view id) {
  const absl::Time now = clock_();
  absl::MutexLock lock(&mu_);
  auto it = sessions_.find(std::string(id));
  if (it == sessions_.end() || it->second->tenant() != tenant) return nullptr;
  if (ExpiredLocked(*it->second, now)) {
    RemoveLocked(it);
    return nullptr;
  }
  std::shared_ptr<Session> session = it->second;
  absl::MutexLock session_lock(&session->mu_);
  session->last_used_ = now;
  return session;
}

bool SessionStore::Close(std::string_view tenant, std::string_view id) {
  const absl::Time now = clock_();
  absl::MutexLock lock(&mu_);
  auto it = sessions_.find(std::string(id));
  if (it == sessions_.end() || it->second->tenant() != tenant) return false;
  const bool expired = ExpiredLocked(*it->second, now);
  RemoveLocked(it);
  return !expired;
}

absl::Status SessionStore::Drive(Session& session) {
  const absl::Time now = clock_();
  absl::MutexLock lock(&mu_);
  auto it = sessions_.find(session.id());
  if (it == sessions_.end() || it->second.get() != &session || ExpiredLocked(session, now)) {
    if (it != sessions_.end() && it->second.get() == &session) RemoveLocked(it);
    return absl::NotFoundError(
        absl::StrCat("session_id: session '", session.id(), "' was closed or expired"));
  }
  absl::MutexLock session_lock(&session.mu_);
  if (session.driven_) {
    return absl::FailedPreconditionError(absl::StrCat(
        "session_id: session '", session.id(),
        "' is already being driven by another StepFrames stream; one stream drives a session at "
        "a time (cancel the other, or wait for its end)"));
  }
  session.driven_ = true;
  session.last_used_ = now;
  return absl::OkStatus();
}

void SessionStore::EndDrive(Session& session) {
  const absl::Time now = clock_();
  absl::MutexLock session_lock(&session.mu_);
  session.driven_ = false;
  session.last_used_ = now;
}

size_t SessionStore::size() const {
  absl::MutexLock lock(&mu_);
  return sessions_.size();
}

bool SessionStore::ExpiredLocked(const Session& session, absl::Time now) const {
  absl::MutexLock session_lock(&session.mu_);
  return !session.driven_ && now - session.last_used_ > ttl_;
}

void SessionStore::ExpireLocked(absl::Time now) {
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    auto next = std::next(it);
    if (ExpiredLocked(*it->second, now)) RemoveLocked(it);
    it = next;
  }
}

void SessionStore::RemoveLocked(
    std::unordered_map<std::string, std::shared_ptr<Session>>::iterator it) {
  {
    absl::MutexLock session_lock(&it->second->mu_);
    it->second->closed_ = true;
  }
  if (const std::string& tenant = it->second->tenant(); !tenant.empty()) {
    auto count = per_tenant_.find(tenant);
    if (count != per_tenant_.end() && --count->second == 0) per_tenant_.erase(count);
  }
  sessions_.erase(it);
}

}  // namespace samp::server
