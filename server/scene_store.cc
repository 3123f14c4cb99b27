#include "server/scene_store.h"

#include <openssl/evp.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/io/coded_stream.h"
#include "google/protobuf/io/zero_copy_stream.h"

namespace samp::server {
namespace {

// Changes whenever the meaning of a stored scene changes for the same request
// bytes (a different build pipeline), so that old and new replicas never
// share an id for different content.
constexpr std::string_view kIdFormat = "samp.v1.SetSceneRequest/1\n";
constexpr size_t kIdHexDigits = 32;  // 128 bits: collisions are not a concern

// Feeds everything written to it into a digest, in chunks, so that hashing a
// request does not need a second copy of it (requests may be hundreds of MB).
class DigestStream final : public google::protobuf::io::ZeroCopyOutputStream {
 public:
  explicit DigestStream(EVP_MD_CTX* ctx) : ctx_(ctx) {}

  bool Next(void** data, int* size) override {
    Flush();
    *data = buffer_;
    *size = sizeof(buffer_);
    pending_ = sizeof(buffer_);
    return ok_;
  }
  void BackUp(int count) override { pending_ -= count; }
  int64_t ByteCount() const override { return static_cast<int64_t>(hashed_ + pending_); }

  // Hashes what is still buffered; false if any digest update failed.
  bool Flush() {
    if (pending_ > 0) {
      ok_ = ok_ && EVP_DigestUpdate(ctx_, buffer_, pending_) == 1;
      hashed_ += pending_;
      pending_ = 0;
    }
    return ok_;
  }

 private:
  EVP_MD_CTX* const ctx_;
  char buffer_[64 << 10];
  size_t pending_ = 0;  // bytes of buffer_ handed out and not backed up
  size_t hashed_ = 0;
  bool ok_ = true;
};

// SHA-256 over kIdFormat and the deterministic serialization of `request`.
bool Digest(const samp::v1::SetSceneRequest& request, std::string_view tenant, EVP_MD_CTX* ctx,
            unsigned char* digest, unsigned int* digest_size) {
  if (EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) != 1 ||
      EVP_DigestUpdate(ctx, kIdFormat.data(), kIdFormat.size()) != 1) {
    return false;
  }
  // The name's length first, so that no name and request can pass for
  // another name and request; no tenant hashes as before tenants existed.
  if (!tenant.empty()) {
    const std::string prefix = absl::StrCat("tenant:", tenant.size(), ":");
    if (EVP_DigestUpdate(ctx, prefix.data(), prefix.size()) != 1 ||
        EVP_DigestUpdate(ctx, tenant.data(), tenant.size()) != 1) {
      return false;
    }
  }
  auto stream = std::make_unique<DigestStream>(ctx);  // 64 KiB: not on the stack
  {
    google::protobuf::io::CodedOutputStream coded(stream.get());
    // Map fields and unknown-field order would otherwise be unspecified.
    coded.SetSerializationDeterministic(true);
    if (!request.SerializeToCodedStream(&coded)) return false;
  }  // the coded stream hands back its unused buffer when destroyed
  return stream->Flush() && EVP_DigestFinal_ex(ctx, digest, digest_size) == 1;
}

}  // namespace

std::string SceneIdFor(const samp::v1::SetSceneRequest& request, std::string_view tenant) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int digest_size = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx != nullptr && Digest(request, tenant, ctx, digest, &digest_size);
  EVP_MD_CTX_free(ctx);
  // SHA-256 of in-memory bytes cannot fail; if it does, OpenSSL is broken and
  // no request could be answered correctly.
  if (!ok) std::abort();
  const std::string hex =
      absl::BytesToHexString(absl::string_view(reinterpret_cast<const char*>(digest), digest_size));
  return absl::StrCat("sc_", hex.substr(0, kIdHexDigits));
}

bool BuiltAgents::Contains(const nav::AgentParams& agent) const {
  absl::MutexLock lock(&mu_);
  return keys_.count(Key(agent)) > 0;
}

void BuiltAgents::Add(const nav::AgentParams& agent) {
  absl::MutexLock lock(&mu_);
  keys_.insert(Key(agent));
}

std::pair<long, long> BuiltAgents::Key(const nav::AgentParams& agent) {
  return {std::lround(agent.radius * 100.0f), std::lround(agent.height * 100.0f)};
}

std::shared_ptr<const motion::World> SceneWorlds::Find(const nav::AgentParams& agent) const {
  absl::MutexLock lock(&mu_);
  auto it = worlds_.find(BuiltAgents::Key(agent));
  return it == worlds_.end() ? nullptr : it->second;
}

std::shared_ptr<const motion::World> SceneWorlds::Add(const nav::AgentParams& agent,
                                                      std::shared_ptr<const motion::World> world) {
  absl::MutexLock lock(&mu_);
  return worlds_.try_emplace(BuiltAgents::Key(agent), std::move(world)).first->second;
}

size_t MemoryBytesOf(const StoredScene& stored) {
  size_t bytes = sizeof(StoredScene) + stored.id.size();
  if (stored.scene != nullptr) bytes += stored.scene->MemoryBytes();
  if (stored.navmeshes != nullptr) bytes += stored.navmeshes->MemoryBytes();
  if (stored.floor != nullptr) bytes += stored.floor->MemoryBytes();
  return bytes;
}

SceneStore::SceneStore(size_t capacity_bytes) : capacity_bytes_(capacity_bytes) {}

std::shared_ptr<const StoredScene> SceneStore::Get(std::string_view id) {
  absl::MutexLock lock(&mu_);
  auto it = entries_.find(std::string(id));
  if (it == entries_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru_position);
  return it->second.scene;
}

absl::StatusOr<std::shared_ptr<const StoredScene>> SceneStore::Insert(
    std::shared_ptr<const StoredScene> scene, size_t bytes) {
  if (bytes > capacity_bytes_) {
    return absl::ResourceExhaustedError(
        absl::StrCat("scene needs ", bytes, " bytes of server memory, more than the whole scene ",
                     "store holds (", capacity_bytes_, " bytes)"));
  }
  absl::MutexLock lock(&mu_);
  auto it = entries_.find(scene->id);
  if (it != entries_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second.lru_position);
    return it->second.scene;
  }
  // Would it fit once every idle scene were gone?
  size_t held = 0;
  for (const auto& [id, entry] : entries_) held += Idle(entry) ? 0 : entry.bytes;
  if (held + bytes > capacity_bytes_) {
    return absl::ResourceExhaustedError(
        absl::StrCat("scene needs ", bytes, " bytes of server memory, but ", held,
                     " of the scene store's ", capacity_bytes_,
                     " bytes (--scene_store_mb) hold scenes that live sessions use; close "
                     "sessions (CloseSession) or retry on another replica"));
  }
  lru_.push_front(scene->id);
  const std::string& id = lru_.front();
  entries_.emplace(id, Entry{scene, bytes, lru_.begin()});
  used_bytes_ += bytes;
  EvictLocked(id);
  return scene;
}

void SceneStore::Resize(std::string_view id, size_t bytes) {
  absl::MutexLock lock(&mu_);
  auto it = entries_.find(std::string(id));
  if (it == entries_.end()) return;
  used_bytes_ = used_bytes_ - it->second.bytes + bytes;
  it->second.bytes = bytes;
  EvictLocked(id);
}

void SceneStore::EvictLocked(std::string_view keep) {
  auto victim = lru_.end();
  while (used_bytes_ > capacity_bytes_ && victim != lru_.begin()) {
    --victim;
    if (*victim == keep) continue;
    auto entry = entries_.find(*victim);
    if (!Idle(entry->second)) continue;  // evicting it would free nothing
    used_bytes_ -= entry->second.bytes;
    entries_.erase(entry);
    victim = lru_.erase(victim);
    ++evictions_;
  }
}

size_t SceneStore::used_bytes() const {
  absl::MutexLock lock(&mu_);
  return used_bytes_;
}

size_t SceneStore::size() const {
  absl::MutexLock lock(&mu_);
  return entries_.size();
}

size_t SceneStore::evictions() const {
  absl::MutexLock lock(&mu_);
  return evictions_;
}

}  // namespace samp::server
