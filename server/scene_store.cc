#include "server/scene_store.h"

#include <openssl/evp.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/io/coded_stream.h"
#include "google/protobuf/io/zero_copy_stream_impl_lite.h"

namespace samp::server {
namespace {

// Changes whenever the meaning of a stored scene changes for the same request
// bytes (a different build pipeline), so that old and new replicas never
// share an id for different content.
constexpr std::string_view kIdFormat = "samp.v1.SetSceneRequest/1\n";
constexpr size_t kIdHexDigits = 32;  // 128 bits: collisions are not a concern

std::string DeterministicBytes(const samp::v1::SetSceneRequest& request) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream coded(&raw);
    // Map fields and unknown-field order would otherwise be unspecified.
    coded.SetSerializationDeterministic(true);
    request.SerializeToCodedStream(&coded);
  }  // the coded stream flushes into `bytes` when destroyed
  return bytes;
}

}  // namespace

std::string SceneIdFor(const samp::v1::SetSceneRequest& request) {
  const std::string bytes = DeterministicBytes(request);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int digest_size = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  // SHA-256 cannot fail on valid in-memory input; a failure here means a
  // broken OpenSSL installation, which no request can fix.
  if (ctx == nullptr || EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) != 1 ||
      EVP_DigestUpdate(ctx, kIdFormat.data(), kIdFormat.size()) != 1 ||
      EVP_DigestUpdate(ctx, bytes.data(), bytes.size()) != 1 ||
      EVP_DigestFinal_ex(ctx, digest, &digest_size) != 1) {
    EVP_MD_CTX_free(ctx);
    std::abort();
  }
  EVP_MD_CTX_free(ctx);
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

size_t MemoryBytesOf(const StoredScene& stored) {
  size_t bytes = sizeof(StoredScene) + stored.id.size();
  if (stored.scene != nullptr) bytes += stored.scene->MemoryBytes();
  if (stored.navmeshes != nullptr) bytes += stored.navmeshes->MemoryBytes();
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
