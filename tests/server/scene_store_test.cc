#include "server/scene_store.h"

#include <openssl/evp.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/escaping.h"
#include "core/motion/world.h"
#include "core/scene/mesh.h"
#include "core/scene/scene.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/test_scenes.h"

namespace samp::server {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

// The store only needs ids: the entries here carry no scene.
std::shared_ptr<const StoredScene> Entry(const std::string& id) {
  auto entry = std::make_shared<StoredScene>();
  entry->id = id;
  return entry;
}

TEST(SceneIdTest, IsShortHexOfTheContent) {
  EXPECT_THAT(SceneIdFor(testing::BoxRoom()), MatchesRegex("sc_[0-9a-f]{32}"));
}

// SHA-256 of the id's format tag and the request's serialization, the
// straightforward way.
std::string ReferenceId(const samp::v1::SetSceneRequest& request) {
  const std::string bytes = "samp.v1.SetSceneRequest/1\n" + request.SerializeAsString();
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EXPECT_EQ(EVP_Digest(bytes.data(), bytes.size(), digest, &size, EVP_sha256(), nullptr), 1);
  return "sc_" + absl::BytesToHexString(absl::string_view(reinterpret_cast<char*>(digest), size))
                     .substr(0, 32);
}

TEST(SceneIdTest, IsSha256OfTheSerializedRequest) {
  EXPECT_EQ(SceneIdFor(testing::BoxRoom()), ReferenceId(testing::BoxRoom()));
  // Larger than the hasher's 64 KiB chunks.
  samp::v1::SetSceneRequest big = testing::BoxRoom();
  samp::v1::TriangleArrays* t = big.mutable_objects(1)->mutable_mesh()->mutable_triangles();
  for (int i = 0; i < 100000; ++i) t->add_positions(0.001f * i);
  EXPECT_EQ(SceneIdFor(big), ReferenceId(big));
}

// Replicas of one version, and a rolling update that keeps the scheme, must
// agree on ids. This pins the scheme; change it (and kIdFormat) only on
// purpose.
TEST(SceneIdTest, IsPinnedForTheBoxRoom) {
  EXPECT_EQ(SceneIdFor(testing::BoxRoom()), "sc_0c3b8cd0f1aa63af38a1e66e8b19392d");
}

TEST(SceneIdTest, DiffersPerTenantAndIsUnchangedWithoutOne) {
  const samp::v1::SetSceneRequest room = testing::BoxRoom();
  EXPECT_EQ(SceneIdFor(room, ""), SceneIdFor(room));
  EXPECT_EQ(SceneIdFor(room, "alice"), SceneIdFor(room, "alice"));
  EXPECT_NE(SceneIdFor(room, "alice"), SceneIdFor(room));
  EXPECT_NE(SceneIdFor(room, "alice"), SceneIdFor(room, "bob"));
  EXPECT_NE(SceneIdFor(room, "alice"), SceneIdFor(room, "alice2"));
}

TEST(SceneIdTest, IsStableForEqualRequests) {
  // Built twice, independently: same bytes, same id.
  EXPECT_EQ(SceneIdFor(testing::BoxRoom()), SceneIdFor(testing::BoxRoom()));
  samp::v1::SetSceneRequest parsed;
  ASSERT_TRUE(parsed.ParseFromString(testing::BoxRoom().SerializeAsString()));
  EXPECT_EQ(SceneIdFor(parsed), SceneIdFor(testing::BoxRoom()));
}

TEST(SceneIdTest, ChangesWithAnyField) {
  const std::string base = SceneIdFor(testing::BoxRoom());
  samp::v1::SetSceneRequest cell = testing::BoxRoom();
  cell.set_occupancy_cell_size(0.1f);
  samp::v1::SetSceneRequest renamed = testing::BoxRoom();
  renamed.mutable_objects(1)->set_id("box");
  samp::v1::SetSceneRequest nudged = testing::BoxRoom();
  nudged.mutable_objects(1)->mutable_mesh()->mutable_triangles()->set_positions(0, -1.0001f);
  EXPECT_NE(SceneIdFor(cell), base);
  EXPECT_NE(SceneIdFor(renamed), base);
  EXPECT_NE(SceneIdFor(nudged), base);
}

TEST(SceneStoreTest, GetReturnsWhatWasInserted) {
  SceneStore store(100);
  EXPECT_EQ(store.Get("a"), nullptr);
  auto a = Entry("a");
  ASSERT_TRUE(store.Insert(a, 10).ok());
  EXPECT_EQ(store.Get("a"), a);
  EXPECT_EQ(store.used_bytes(), 10u);
  EXPECT_EQ(store.size(), 1u);
}

TEST(SceneStoreTest, EvictsLeastRecentlyUsedFirst) {
  SceneStore store(100);
  ASSERT_TRUE(store.Insert(Entry("a"), 40).ok());
  ASSERT_TRUE(store.Insert(Entry("b"), 40).ok());
  ASSERT_NE(store.Get("a"), nullptr);  // now b is the least recently used
  ASSERT_TRUE(store.Insert(Entry("c"), 40).ok());
  EXPECT_NE(store.Get("a"), nullptr);
  EXPECT_EQ(store.Get("b"), nullptr);
  EXPECT_NE(store.Get("c"), nullptr);
  EXPECT_EQ(store.used_bytes(), 80u);
  EXPECT_EQ(store.evictions(), 1u);

  // Order now (most recent first): c, a. A big scene evicts both, oldest
  // first, and stays.
  ASSERT_TRUE(store.Insert(Entry("d"), 100).ok());
  EXPECT_EQ(store.size(), 1u);
  EXPECT_NE(store.Get("d"), nullptr);
  EXPECT_EQ(store.evictions(), 3u);
}

TEST(SceneStoreTest, EvictsOnlyAsMuchAsNeeded) {
  SceneStore store(100);
  for (const char* id : {"a", "b", "c", "d"}) ASSERT_TRUE(store.Insert(Entry(id), 25).ok());
  ASSERT_TRUE(store.Insert(Entry("e"), 30).ok());  // needs 30: a and b go
  EXPECT_EQ(store.Get("a"), nullptr);
  EXPECT_EQ(store.Get("b"), nullptr);
  EXPECT_NE(store.Get("c"), nullptr);
  EXPECT_NE(store.Get("d"), nullptr);
  EXPECT_NE(store.Get("e"), nullptr);
  EXPECT_EQ(store.used_bytes(), 80u);
}

TEST(SceneStoreTest, SceneLargerThanCapacityIsRejectedWithoutEvicting) {
  SceneStore store(100);
  ASSERT_TRUE(store.Insert(Entry("a"), 60).ok());
  absl::StatusOr<std::shared_ptr<const StoredScene>> big = store.Insert(Entry("big"), 101);
  EXPECT_EQ(big.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(big.status().message(), HasSubstr("101 bytes"));
  EXPECT_NE(store.Get("a"), nullptr);
  EXPECT_EQ(store.Get("big"), nullptr);
}

TEST(SceneStoreTest, InsertingAPresentIdKeepsTheStoredScene) {
  SceneStore store(100);
  auto first = Entry("a");
  ASSERT_TRUE(store.Insert(first, 10).ok());
  absl::StatusOr<std::shared_ptr<const StoredScene>> again = store.Insert(Entry("a"), 10);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, first);
  EXPECT_EQ(store.used_bytes(), 10u);
}

// A scene a live session holds stays stored and counted: evicting it would
// free nothing (the session keeps it alive), so the store would hold more
// than its capacity while saying it does not.
TEST(SceneStoreTest, HeldScenesAreNotEvictedAndCountAgainstTheCapacity) {
  SceneStore store(100);
  ASSERT_TRUE(store.Insert(Entry("a"), 40).ok());
  std::shared_ptr<const StoredScene> held = store.Get("a");  // a session's
  ASSERT_TRUE(store.Insert(Entry("b"), 40).ok());
  // c evicts b, the idle one, although a is the least recently used.
  ASSERT_TRUE(store.Insert(Entry("c"), 40).ok());
  EXPECT_NE(store.Get("a"), nullptr);
  EXPECT_EQ(store.Get("b"), nullptr);
  EXPECT_EQ(store.used_bytes(), 80u);
  // Beside a and c, both held, d cannot fit: refused, nothing evicted.
  std::shared_ptr<const StoredScene> also_held = store.Get("c");
  absl::StatusOr<std::shared_ptr<const StoredScene>> d = store.Insert(Entry("d"), 40);
  EXPECT_EQ(d.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(d.status().message(), HasSubstr("live sessions"));
  EXPECT_EQ(store.size(), 2u);
  EXPECT_EQ(store.used_bytes(), 80u);
  // Once the sessions let go, their scenes are evictable again.
  held.reset();
  ASSERT_TRUE(store.Insert(Entry("d"), 40).ok());
  EXPECT_EQ(store.Get("a"), nullptr);
  EXPECT_NE(store.Get("c"), nullptr);
  EXPECT_EQ(store.used_bytes(), 80u);
}

TEST(SceneStoreTest, GrowingSceneEvictsOthersButNotItself) {
  SceneStore store(100);
  ASSERT_TRUE(store.Insert(Entry("a"), 30).ok());
  ASSERT_TRUE(store.Insert(Entry("b"), 30).ok());
  store.Resize("b", 80);  // b built a navmesh for a new agent size
  EXPECT_EQ(store.Get("a"), nullptr);
  EXPECT_NE(store.Get("b"), nullptr);
  EXPECT_EQ(store.used_bytes(), 80u);
  store.Resize("b", 120);  // over capacity on its own: kept, nothing else left
  EXPECT_NE(store.Get("b"), nullptr);
  EXPECT_EQ(store.used_bytes(), 120u);
  store.Resize("gone", 10);  // absent: no-op
  EXPECT_EQ(store.size(), 1u);
}

// The floor map is about 4 bytes per 5 cm cell: 160 KB for the 10 x 10 m
// BoxRoom, up to 66 MB for a large floor, and counts in the store's budget.
TEST(MemoryBytesOfTest, CountsTheFloorMap) {
  std::vector<scene::ObjectInput> objects(1);
  objects[0].id = "floor";
  objects[0].category = scene::ObjectCategory::kFloor;
  objects[0].local_mesh = scene::BoxMesh(geometry::Vec3(-5, -0.1f, -5), geometry::Vec3(5, 0, 5));
  absl::StatusOr<std::unique_ptr<const scene::Scene>> built =
      scene::Scene::Build(std::move(objects), scene::SceneBuildOptions{});
  ASSERT_TRUE(built.ok()) << built.status();
  auto stored = std::make_shared<StoredScene>();
  stored->id = "floored";
  stored->scene = *std::move(built);
  const size_t without = MemoryBytesOf(*stored);
  absl::StatusOr<std::unique_ptr<const motion::FloorMap>> floor =
      motion::FloorMap::Build(*stored->scene);
  ASSERT_TRUE(floor.ok()) << floor.status();
  stored->floor = *std::move(floor);
  EXPECT_EQ(MemoryBytesOf(*stored), without + stored->floor->MemoryBytes());
  EXPECT_GE(MemoryBytesOf(*stored) - without, size_t{201} * 201 * sizeof(float));
}

TEST(BuiltAgentsTest, MatchesSizesToTheCentimetre) {
  BuiltAgents built;
  nav::AgentParams agent;
  EXPECT_FALSE(built.Contains(agent));
  built.Add(agent);
  EXPECT_TRUE(built.Contains(agent));
  nav::AgentParams close = agent;
  close.radius += 0.001f;
  EXPECT_TRUE(built.Contains(close));
  nav::AgentParams wider = agent;
  wider.radius += 0.02f;
  EXPECT_FALSE(built.Contains(wider));
}

}  // namespace
}  // namespace samp::server
