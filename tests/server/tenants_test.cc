#include "server/tenants.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kFile[] =
    "# name token\n"
    "alice  0123456789abcdef0123\n"
    "\n"
    "   bob\tfedcba9876543210fedc   \n";

TEST(TenantsTest, WithoutAFileEveryCallIsTheUnnamedTenant) {
  const Tenants none;
  EXPECT_FALSE(none.enabled());
  absl::StatusOr<std::string> tenant = none.Authenticate(nullptr);
  ASSERT_TRUE(tenant.ok());
  EXPECT_EQ(*tenant, "");
}

TEST(TenantsTest, AKnownBearerTokenNamesItsTenant) {
  absl::StatusOr<Tenants> tenants = Tenants::Parse(kFile);
  ASSERT_TRUE(tenants.ok()) << tenants.status();
  EXPECT_EQ(tenants->size(), 2u);
  const std::string alice = "Bearer 0123456789abcdef0123";
  const std::string bob = "Bearer fedcba9876543210fedc";
  EXPECT_EQ(*tenants->Authenticate(&alice), "alice");
  EXPECT_EQ(*tenants->Authenticate(&bob), "bob");
}

TEST(TenantsTest, MissingMalformedOrUnknownTokensAreUnauthenticatedWithoutEchoingThem) {
  absl::StatusOr<Tenants> tenants = Tenants::Parse(kFile);
  ASSERT_TRUE(tenants.ok()) << tenants.status();
  EXPECT_EQ(tenants->Authenticate(nullptr).status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_THAT(std::string(tenants->Authenticate(nullptr).status().message()), HasSubstr("missing"));
  for (const std::string value :
       {"0123456789abcdef0123", "Basic 0123456789abcdef0123", "Bearer 0123456789abcdef012",
        "Bearer 0123456789abcdef01234", "bearer 0123456789abcdef0123", "Bearer "}) {
    SCOPED_TRACE(value);
    const absl::Status status = tenants->Authenticate(&value).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kUnauthenticated);
    EXPECT_THAT(std::string(status.message()), Not(HasSubstr("0123456789")));
  }
}

TEST(TenantsTest, BadFilesAreErrorsNamingTheLineButNeverTheToken) {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"", "no tenant"},
      {"# only a comment\n", "no tenant"},
      {"alice\n", "line 1: expected '<name> <token>', got 1 fields"},
      {"alice secret-secret-secret extra\n", "got 3 fields"},
      {"al/ice secret-secret-secret\n", "tenant name 'al/ice'"},
      {"alice short\n", "line 1: the token of tenant 'alice' must be 16 to 512"},
      {"alice secret-secret-secret\nalice other-other-other-other\n",
       "line 2: tenant 'alice' is listed twice"},
      {"alice secret-secret-secret\nbob secret-secret-secret\n",
       "line 2: the token of tenant 'bob' is another tenant's token too"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    absl::StatusOr<Tenants> tenants = Tenants::Parse(c.text);
    ASSERT_FALSE(tenants.ok());
    EXPECT_EQ(tenants.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(tenants.status().message()), HasSubstr(c.expected));
    EXPECT_THAT(std::string(tenants.status().message()), Not(HasSubstr("secret")));
    EXPECT_THAT(std::string(tenants.status().message()), Not(HasSubstr("short")));
  }
}

TEST(TenantsTest, AMissingFileIsNamed) {
  absl::StatusOr<Tenants> tenants = Tenants::FromFile("/no/such/tenants");
  EXPECT_EQ(tenants.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(tenants.status().message()), HasSubstr("tenants_file"));
}

}  // namespace
}  // namespace samp::server
