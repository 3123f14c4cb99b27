// SessionStore on its own, with a fake clock: ids, the session limit, idle
// expiry, and the one-driver rule. (The character is not touched by the
// store, so these sessions have none.)
#include "server/session_store.h"

#include <set>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/time/time.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::server {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

class FakeClock {
 public:
  absl::Time Now() const { return now_; }
  void Advance(absl::Duration d) { now_ += d; }

 private:
  absl::Time now_ = absl::FromUnixSeconds(1'000'000);
};

class SessionStoreTest : public ::testing::Test {
 protected:
  SessionStore MakeStore(size_t max_sessions, absl::Duration ttl,
                         size_t max_sessions_per_tenant = 1000) {
    return SessionStore(max_sessions, max_sessions_per_tenant, ttl,
                        [this] { return clock_.Now(); });
  }
  std::shared_ptr<Session> MustCreate(SessionStore& store) {
    absl::StatusOr<std::shared_ptr<Session>> session = store.Create("", nullptr, nullptr, nullptr);
    EXPECT_TRUE(session.ok()) << session.status();
    return session.ok() ? *session : nullptr;
  }
  FakeClock clock_;
};

TEST(SessionIdTest, IsSePrefixedHexAndDiffersEveryTime) {
  std::set<std::string> seen;
  for (int i = 0; i < 1000; ++i) {
    const std::string id = NewSessionId();
    ASSERT_THAT(id, StartsWith("se_"));
    ASSERT_EQ(id.size(), 3u + 32u);
    for (char c : id.substr(3)) ASSERT_TRUE(absl::ascii_isxdigit(c)) << id;
    seen.insert(id);
  }
  EXPECT_EQ(seen.size(), 1000u);
}

TEST_F(SessionStoreTest, GetFindsWhatCreateStoredAndCloseRemovesIt) {
  SessionStore store = MakeStore(10, absl::Minutes(10));
  std::shared_ptr<Session> session = MustCreate(store);
  ASSERT_NE(session, nullptr);
  EXPECT_EQ(store.Get("", session->id()), session);
  EXPECT_EQ(store.size(), 1u);
  EXPECT_FALSE(session->closed());
  EXPECT_TRUE(store.Close("", session->id()));
  EXPECT_TRUE(session->closed());
  EXPECT_EQ(store.Get("", session->id()), nullptr);
  EXPECT_FALSE(store.Close("", session->id()));
  EXPECT_EQ(store.size(), 0u);
}

TEST_F(SessionStoreTest, RefusesSessionsBeyondTheLimit) {
  SessionStore store = MakeStore(2, absl::Minutes(10));
  MustCreate(store);
  std::shared_ptr<Session> second = MustCreate(store);
  absl::StatusOr<std::shared_ptr<Session>> third = store.Create("", nullptr, nullptr, nullptr);
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(third.status().message(), HasSubstr("sessions: "));
  // Closing one makes room.
  EXPECT_TRUE(store.Close("", second->id()));
  EXPECT_TRUE(store.Create("", nullptr, nullptr, nullptr).ok());
}

TEST_F(SessionStoreTest, IdleSessionsExpireAfterTheTtl) {
  SessionStore store = MakeStore(10, absl::Seconds(60));
  std::shared_ptr<Session> kept = MustCreate(store);
  std::shared_ptr<Session> idle = MustCreate(store);
  clock_.Advance(absl::Seconds(40));
  ASSERT_NE(store.Get("", kept->id()), nullptr);  // restarts its idle time
  clock_.Advance(absl::Seconds(40));              // idle: 80 s, kept: 40 s
  EXPECT_EQ(store.Get("", idle->id()), nullptr);
  EXPECT_TRUE(idle->closed());
  EXPECT_NE(store.Get("", kept->id()), nullptr);
}

TEST_F(SessionStoreTest, ExpiredSessionsFreeTheirPlaceForNewOnes) {
  SessionStore store = MakeStore(1, absl::Seconds(60));
  std::shared_ptr<Session> old = MustCreate(store);
  EXPECT_FALSE(store.Create("", nullptr, nullptr, nullptr).ok());
  clock_.Advance(absl::Seconds(61));
  EXPECT_TRUE(store.Create("", nullptr, nullptr, nullptr).ok());
  EXPECT_TRUE(old->closed());
}

TEST_F(SessionStoreTest, OneDriverAtATime) {
  SessionStore store = MakeStore(10, absl::Minutes(10));
  std::shared_ptr<Session> session = MustCreate(store);
  ASSERT_TRUE(store.Drive(*session).ok());
  const absl::Status second = store.Drive(*session);
  EXPECT_EQ(second.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(second.message(), HasSubstr("already being driven"));
  store.EndDrive(*session);
  EXPECT_TRUE(store.Drive(*session).ok());
}

TEST_F(SessionStoreTest, ADrivenSessionNeverExpiresAndItsIdleTimeStartsAtTheEnd) {
  SessionStore store = MakeStore(10, absl::Seconds(60));
  std::shared_ptr<Session> session = MustCreate(store);
  ASSERT_TRUE(store.Drive(*session).ok());
  clock_.Advance(absl::Minutes(30));                              // a long stream
  ASSERT_TRUE(store.Create("", nullptr, nullptr, nullptr).ok());  // sweeps expired ones
  EXPECT_FALSE(session->closed());
  store.EndDrive(*session);
  clock_.Advance(absl::Seconds(59));
  EXPECT_NE(store.Get("", session->id()), nullptr);
  clock_.Advance(absl::Seconds(61));
  EXPECT_EQ(store.Get("", session->id()), nullptr);
}

TEST_F(SessionStoreTest, DrivingAClosedSessionIsNotFound) {
  SessionStore store = MakeStore(10, absl::Minutes(10));
  std::shared_ptr<Session> session = MustCreate(store);
  ASSERT_TRUE(store.Close("", session->id()));
  EXPECT_EQ(store.Drive(*session).code(), absl::StatusCode::kNotFound);
}

TEST_F(SessionStoreTest, ASessionDoesNotExistForAnotherTenant) {
  SessionStore store = MakeStore(10, absl::Minutes(10));
  absl::StatusOr<std::shared_ptr<Session>> mine = store.Create("alice", nullptr, nullptr, nullptr);
  ASSERT_TRUE(mine.ok()) << mine.status();
  EXPECT_EQ((*mine)->tenant(), "alice");
  EXPECT_EQ(store.Get("bob", (*mine)->id()), nullptr);
  EXPECT_EQ(store.Get("", (*mine)->id()), nullptr);
  EXPECT_FALSE(store.Close("bob", (*mine)->id()));
  EXPECT_FALSE((*mine)->closed());  // bob's close left it open
  EXPECT_EQ(store.Get("alice", (*mine)->id()), *mine);
  EXPECT_TRUE(store.Close("alice", (*mine)->id()));
}

TEST_F(SessionStoreTest, ANamedTenantGetsAtMostItsShareOfTheSessions) {
  SessionStore store = MakeStore(10, absl::Minutes(10), /*max_sessions_per_tenant=*/2);
  std::vector<std::shared_ptr<Session>> alice;
  for (int i = 0; i < 2; ++i) {
    absl::StatusOr<std::shared_ptr<Session>> s = store.Create("alice", nullptr, nullptr, nullptr);
    ASSERT_TRUE(s.ok()) << s.status();
    alice.push_back(*s);
  }
  const absl::StatusOr<std::shared_ptr<Session>> third =
      store.Create("alice", nullptr, nullptr, nullptr);
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(third.status().message(), HasSubstr("--max_sessions_per_tenant"));
  EXPECT_TRUE(store.Create("bob", nullptr, nullptr, nullptr).ok());
  // The unnamed tenant of a server without tenants has all of max_sessions.
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(store.Create("", nullptr, nullptr, nullptr).ok());
  // A closed session gives its tenant's slot back.
  ASSERT_TRUE(store.Close("alice", alice[0]->id()));
  EXPECT_TRUE(store.Create("alice", nullptr, nullptr, nullptr).ok());
}

}  // namespace
}  // namespace samp::server
