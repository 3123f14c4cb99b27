// Who may touch a session (docs/reliability.md, "Tenants and TLS"): a real
// in-process server with TLS and a tenants file, reached over real TLS
// connections by the client library, the CLI's options, the health probe's
// channel and a raw stub. Certificates are made afresh for each run by
// scripts/make-test-certs.sh (openssl).
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "client/cli/args.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "samp/client/client.h"
#include "server/client_security.h"
#include "server/health_probe.h"
#include "server/server.h"
#include "tests/client/test_room.h"
#include "tests/server/server_fixture.h"

namespace samp::server::testing {
namespace {

using client::Client;
using client::ClientOptions;
using client::ErrorCode;
using ::testing::HasSubstr;

constexpr char kAliceToken[] = "alice-0123456789abcdef0123456789";
constexpr char kBobToken[] = "bob-fedcba9876543210fedcba987654";

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class TenantsTlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/samp_tls_test_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = new std::string(pattern);
    const std::string make = absl::StrCat("bash '", SAMP_MAKE_TEST_CERTS, "' '", *dir_, "'");
    ASSERT_EQ(std::system(make.c_str()), 0) << make;
    WriteFile(Path("tenants"),
              absl::StrCat("# test tenants\nalice ", kAliceToken, "\n\nbob\t", kBobToken, "\n"));
    WriteFile(Path("alice.token"), absl::StrCat(kAliceToken, "\n"));
  }
  static void TearDownTestSuite() {
    std::system(absl::StrCat("rm -rf '", *dir_, "'").c_str());
    delete dir_;
  }
  static std::string Path(const std::string& name) { return absl::StrCat(*dir_, "/", name); }

  void SetUp() override { Start(TestConfig()); }

  void Start(ServerConfig config) {
    server_.reset();
    config.tls_cert_file = Path("server.crt");
    config.tls_key_file = Path("server.key");
    config.tenants_file = Path("tenants");
    absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config, TestModels());
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
  }

  std::string Address() const { return absl::StrCat("127.0.0.1:", server_->port()); }

  // A client of the library: over TLS trusting `ca` (empty: plaintext),
  // sending `token`.
  std::unique_ptr<Client> Connect(const std::string& token, const std::string& ca = "ca.crt") {
    ClientOptions options;
    options.timeout_seconds = 30;
    if (!ca.empty()) options.tls = ClientOptions::Tls{ReadFile(Path(ca)), ""};
    options.bearer_token = token;
    return Client::Connect(Address(), options);
  }

  std::string Upload(Client& client) {
    const client::Result<client::SceneInfo> info =
        client.SetScene(client::testing::RoomWithObstacle());
    EXPECT_TRUE(info.ok()) << info.error().message;
    return info.ok() ? info.value().scene_id : "";
  }

  std::string NewSession(Client& client, const std::string& scene_id) {
    client::SessionOptions options;
    options.start_position = {-2, 0, 0};
    const client::Result<client::SessionInfo> session = client.CreateSession(scene_id, options);
    EXPECT_TRUE(session.ok()) << session.error().message;
    return session.ok() ? session.value().session_id : "";
  }

  static client::Result<client::StreamSummary> Step(Client& client, const std::string& session,
                                                    uint32_t frames) {
    return client.StepFrames(session, client::Command{}, frames, client::Pacing::kAsFastAsPossible,
                             [](const client::StreamEvent&) { return true; });
  }

  static std::string* dir_;
  std::unique_ptr<Server> server_;
};

std::string* TenantsTlsTest::dir_ = nullptr;

TEST_F(TenantsTlsTest, ATenantWorksOverTls) {
  std::unique_ptr<Client> alice = Connect(kAliceToken);
  const std::string scene = Upload(*alice);
  ASSERT_FALSE(scene.empty());
  const std::string session = NewSession(*alice, scene);
  const client::Result<client::StreamSummary> stepped = Step(*alice, session, 5);
  ASSERT_TRUE(stepped.ok()) << stepped.error().message;
  EXPECT_EQ(stepped.value().frames, 5u);
  EXPECT_TRUE(alice->CloseSession(session).ok());
}

TEST_F(TenantsTlsTest, PlaintextAndUntrustedClientsCannotConnect) {
  for (const char* ca : {"", "other_ca.crt"}) {
    SCOPED_TRACE(*ca == '\0' ? "plaintext" : ca);
    const client::Result<client::SceneInfo> info =
        Connect(kAliceToken, ca)->SetScene(client::testing::RoomWithObstacle());
    ASSERT_FALSE(info.ok());
    EXPECT_EQ(info.error().code, ErrorCode::kUnavailable) << info.error().message;
  }
}

TEST_F(TenantsTlsTest, CallsWithoutAKnownTokenAreUnauthenticated) {
  for (const char* token : {"", "not-a-token-of-this-server-at-all"}) {
    SCOPED_TRACE(token);
    std::unique_ptr<Client> stranger = Connect(token);
    const client::Result<client::SceneInfo> info =
        stranger->SetScene(client::testing::RoomWithObstacle());
    ASSERT_FALSE(info.ok());
    EXPECT_EQ(info.error().code, ErrorCode::kUnauthenticated);
    EXPECT_THAT(info.error().message, HasSubstr("authorization"));
    EXPECT_THAT(info.error().message, ::testing::Not(HasSubstr(token[0] ? token : "#")));
    const client::Result<std::monostate> closed = stranger->CloseSession("se_x");
    EXPECT_EQ(closed.error().code, ErrorCode::kUnauthenticated);
    const client::Result<client::StreamSummary> stepped = Step(*stranger, "se_x", 1);
    EXPECT_EQ(stepped.error().code, ErrorCode::kUnauthenticated);
  }
}

TEST_F(TenantsTlsTest, AnotherTenantsScenesAndSessionsAreNotFound) {
  std::unique_ptr<Client> alice = Connect(kAliceToken);
  std::unique_ptr<Client> bob = Connect(kBobToken);
  const std::string scene = Upload(*alice);
  const std::string session = NewSession(*alice, scene);
  ASSERT_FALSE(session.empty());

  EXPECT_EQ(bob->PlanPath(scene, {-2, 0, 0}, {2, 0, 0}).error().code, ErrorCode::kNotFound);
  client::SessionOptions start;
  start.start_position = {-2, 0, 0};
  EXPECT_EQ(bob->CreateSession(scene, start).error().code, ErrorCode::kNotFound);
  EXPECT_EQ(bob->SampleGoals(scene, "obstacle", client::Action::kSit, 1, 1).error().code,
            ErrorCode::kNotFound);
  EXPECT_EQ(Step(*bob, session, 3).error().code, ErrorCode::kNotFound);
  EXPECT_EQ(bob->CloseSession(session).error().code, ErrorCode::kNotFound);

  // Alice's session was neither closed nor driven by any of that.
  const client::Result<client::StreamSummary> stepped = Step(*alice, session, 3);
  ASSERT_TRUE(stepped.ok()) << stepped.error().message;
  EXPECT_EQ(stepped.value().frames, 3u);
}

TEST_F(TenantsTlsTest, AlreadyPresentIsVisibleOnlyWithinATenant) {
  std::unique_ptr<Client> alice = Connect(kAliceToken);
  std::unique_ptr<Client> bob = Connect(kBobToken);
  const client::Result<client::SceneInfo> first =
      alice->SetScene(client::testing::RoomWithObstacle());
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_FALSE(first.value().already_present);
  // The same bytes from bob: built for bob, under an id of bob's.
  const client::Result<client::SceneInfo> bobs = bob->SetScene(client::testing::RoomWithObstacle());
  ASSERT_TRUE(bobs.ok()) << bobs.error().message;
  EXPECT_FALSE(bobs.value().already_present);
  EXPECT_NE(bobs.value().scene_id, first.value().scene_id);
  const client::Result<client::SceneInfo> again =
      alice->SetScene(client::testing::RoomWithObstacle());
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_TRUE(again.value().already_present);
  EXPECT_EQ(again.value().scene_id, first.value().scene_id);
}

TEST_F(TenantsTlsTest, StreamsAndSessionsAreLimitedPerTenant) {
  ServerConfig config = TestConfig();
  config.limits.max_streams_per_tenant = 1;
  config.limits.max_sessions_per_tenant = 2;
  Start(config);
  std::unique_ptr<Client> alice = Connect(kAliceToken);
  std::unique_ptr<Client> bob = Connect(kBobToken);
  const std::string alice_scene = Upload(*alice);
  const std::string first = NewSession(*alice, alice_scene);
  const std::string second = NewSession(*alice, alice_scene);
  client::SessionOptions start;
  start.start_position = {-2, 0, 0};
  const client::Result<client::SessionInfo> third = alice->CreateSession(alice_scene, start);
  EXPECT_EQ(third.error().code, ErrorCode::kResourceExhausted);
  EXPECT_THAT(third.error().message, HasSubstr("--max_sessions_per_tenant"));

  // One real-time stream of alice's holds her one slot.
  std::unique_ptr<client::FrameStream> held =
      alice->OpenFrameStream(first, client::Command{}, 900, client::Pacing::kRealTime);
  ASSERT_TRUE(held->Next().has_value());  // the skeleton: the stream is open
  const client::Result<client::StreamSummary> refused = Step(*alice, second, 3);
  EXPECT_EQ(refused.error().code, ErrorCode::kResourceExhausted);
  EXPECT_THAT(refused.error().message, HasSubstr("--max_streams_per_tenant"));
  // Bob's share is his own.
  const std::string bob_session = NewSession(*bob, Upload(*bob));
  const client::Result<client::StreamSummary> bobs = Step(*bob, bob_session, 3);
  ASSERT_TRUE(bobs.ok()) << bobs.error().message;
  held->Cancel();
  (void)held->Finish();
}

TEST_F(TenantsTlsTest, TheHealthProbeNeedsTlsButNoToken) {
  absl::StatusOr<ClientSecurity> tls =
      LoadClientSecurity({Path("ca.crt"), /*tls_server_name=*/"localhost", /*token_file=*/""});
  ASSERT_TRUE(tls.ok()) << tls.status();
  absl::StatusOr<ServingStatus> status = CheckHealth(Address(), kServiceName, 10, *tls);
  ASSERT_TRUE(status.ok()) << status.status();
  EXPECT_EQ(*status, ServingStatus::kServing);
  // Plaintext against the TLS port fails.
  EXPECT_FALSE(CheckHealth(Address(), kServiceName, 2).ok());
}

// What the Kubernetes exec probes run (deploy/k8s/samp-server.yaml).
TEST_F(TenantsTlsTest, TheHealthcheckBinaryProbesOverTls) {
  const std::string probe = absl::StrCat("'", SAMP_HEALTHCHECK, "' --address=", Address(),
                                         " --service=", kServiceName, " >/dev/null 2>&1");
  EXPECT_EQ(std::system(absl::StrCat(probe, " --tls_ca_file='", Path("ca.crt"),
                                     "' --tls_server_name=localhost")
                            .c_str()),
            0);
  EXPECT_NE(std::system(probe.c_str()), 0);  // plaintext
  EXPECT_NE(std::system(absl::StrCat(probe, " --tls_ca_file='", Path("other_ca.crt"), "'").c_str()),
            0);
}

TEST_F(TenantsTlsTest, TheCliOptionsReachTheServer) {
  cli::Connection connection;
  connection.server = Address();
  connection.tls_ca_file = Path("ca.crt");
  connection.tls_server_name = "localhost";
  connection.token_file = Path("alice.token");
  absl::StatusOr<ClientOptions> options = cli::ToClientOptions(connection);
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->bearer_token, kAliceToken);  // the file's newline stripped
  const std::unique_ptr<Client> client = Client::Connect(connection.server, *options);
  EXPECT_FALSE(Upload(*client).empty());

  connection.token_file = Path("no-such-file");
  EXPECT_THAT(std::string(cli::ToClientOptions(connection).status().message()),
              HasSubstr("--token_file"));
}

TEST_F(TenantsTlsTest, ARawStubWithClientSecurityIsAdmitted) {
  absl::StatusOr<ClientSecurity> security =
      LoadClientSecurity({Path("ca.crt"), "", Path("alice.token")});
  ASSERT_TRUE(security.ok()) << security.status();
  auto stub = samp::v1::MotionService::NewStub(security->Channel(Address()));
  samp::v1::CloseSessionRequest request;
  request.set_session_id("se_00000000000000000000000000000000");
  samp::v1::CloseSessionResponse response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  security->Authorize(&context);
  // Admitted (the token is alice's), and the session is not hers.
  const grpc::Status status = stub->CloseSession(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND) << Describe(status);
}

TEST(ServerTlsConfigTest, MissingOrMalformedFilesAreErrorsNamingTheFlag) {
  ServerConfig config = TestConfig();
  config.tls_cert_file = "/no/such/cert.pem";
  config.tls_key_file = "/no/such/key.pem";
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config, TestModels());
  EXPECT_THAT(std::string(server.status().message()), HasSubstr("tls_cert_file"));

  config = TestConfig();
  config.tls_cert_file = "/no/such/cert.pem";
  EXPECT_THAT(std::string(config.Validate().message()), HasSubstr("tls_key_file"));

  config = TestConfig();
  config.tenants_file = "/no/such/tenants";
  server = Server::Start(config, TestModels());
  EXPECT_THAT(std::string(server.status().message()), HasSubstr("tenants_file"));
}

}  // namespace
}  // namespace samp::server::testing
