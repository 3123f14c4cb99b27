// The Dockerfile and deploy/k8s agree with each other and with the server's
// defaults: a port, a probe service name or a user id changed in one place
// and not the others fails here instead of in a cluster.
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/config.h"

namespace {

using ::testing::HasSubstr;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One Dockerfile instruction: keyword and its arguments, continuation lines
// joined.
struct Instruction {
  std::string keyword;
  std::string args;
};

std::vector<Instruction> ParseDockerfile(const std::string& text) {
  std::vector<Instruction> out;
  std::string pending;
  for (absl::string_view raw : absl::StrSplit(text, '\n')) {
    absl::string_view line = absl::StripAsciiWhitespace(raw);
    if (pending.empty() && (line.empty() || absl::StartsWith(line, "#"))) continue;
    if (absl::ConsumeSuffix(&line, "\\")) {
      pending += std::string(line) + " ";
      continue;
    }
    pending += std::string(line);
    const size_t space = pending.find(' ');
    out.push_back(
        {pending.substr(0, space), space == std::string::npos ? "" : pending.substr(space + 1)});
    pending.clear();
  }
  return out;
}

// The instructions of the last build stage (what the image runs).
std::vector<Instruction> FinalStage(const std::vector<Instruction>& all) {
  std::vector<Instruction> stage;
  for (const auto& ins : all) {
    if (ins.keyword == "FROM") stage.clear();
    stage.push_back(ins);
  }
  return stage;
}

std::string FindArg(const std::string& args, const std::string& flag) {
  const size_t at = args.find(flag + "=");
  if (at == std::string::npos) return "";
  const size_t begin = at + flag.size() + 1;
  const size_t end = args.find_first_of("\" ,]", begin);
  return args.substr(begin, end - begin);
}

class DeployManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dockerfile_ = ParseDockerfile(ReadFile(std::string(SAMP_SOURCE_DIR) + "/Dockerfile"));
    for (const YAML::Node& doc :
         YAML::LoadAllFromFile(std::string(SAMP_SOURCE_DIR) + "/deploy/k8s/samp-server.yaml")) {
      docs_[doc["kind"].as<std::string>()] = doc;
    }
    ASSERT_TRUE(docs_.count("Deployment"));
    ASSERT_TRUE(docs_.count("Service"));
    container_ = docs_["Deployment"]["spec"]["template"]["spec"]["containers"][0];
    ASSERT_TRUE(container_.IsMap());
  }

  std::string Final(const std::string& keyword) const {
    std::string found;
    for (const auto& ins : FinalStage(dockerfile_)) {
      if (ins.keyword == keyword) found = ins.args;
    }
    return found;
  }
  // The value of `--flag=value` in the container's args, or "" if absent.
  std::string ContainerArg(const std::string& flag) const {
    for (const auto& arg : container_["args"]) {
      const std::string a = arg.as<std::string>();
      if (absl::StartsWith(a, flag + "=")) return a.substr(flag.size() + 1);
    }
    return "";
  }
  // The value of `--flag=value` in a probe's exec command, or "".
  std::string ProbeArg(const char* probe, const std::string& flag) const {
    for (const auto& arg : container_[probe]["exec"]["command"]) {
      const std::string a = arg.as<std::string>();
      if (absl::StartsWith(a, flag + "=")) return a.substr(flag.size() + 1);
    }
    return "";
  }
  // The mount path of the secret volume holding `path`, or "".
  std::string SecretMountOf(const std::string& path) const {
    const YAML::Node volumes = docs_.at("Deployment")["spec"]["template"]["spec"]["volumes"];
    for (const auto& mount : container_["volumeMounts"]) {
      const std::string dir = mount["mountPath"].as<std::string>();
      if (!absl::StartsWith(path, dir + "/") || !mount["readOnly"].as<bool>(false)) continue;
      for (const auto& volume : volumes) {
        if (volume["name"].as<std::string>() == mount["name"].as<std::string>() &&
            volume["secret"]["secretName"].IsDefined()) {
          return dir;
        }
      }
    }
    return "";
  }
  std::string Label(const std::string& key) const {
    const std::string label = Final("LABEL");
    const size_t at = label.find(key + "=\"");
    if (at == std::string::npos) return "";
    const size_t begin = at + key.size() + 2;
    return label.substr(begin, label.find('"', begin) - begin);
  }

  std::vector<Instruction> dockerfile_;
  std::map<std::string, YAML::Node> docs_;
  YAML::Node container_;
};

TEST_F(DeployManifestTest, DockerfileBuildsOnBookwormAndRunsOnSlim) {
  std::vector<std::string> froms;
  for (const auto& ins : dockerfile_) {
    if (ins.keyword == "FROM") froms.push_back(ins.args);
  }
  ASSERT_EQ(froms.size(), 2u);
  EXPECT_THAT(froms[0], HasSubstr("debian:bookworm AS"));
  EXPECT_EQ(froms[1], "debian:bookworm-slim");
  EXPECT_THAT(Final("RUN"), HasSubstr("runtime-packages.txt"));
}

TEST_F(DeployManifestTest, PortsAgreeWithTheServerDefault) {
  const int port = samp::server::kDefaultPort;
  EXPECT_EQ(Final("EXPOSE"), std::to_string(port));
  EXPECT_EQ(FindArg(Final("ENTRYPOINT"), "--port"), std::to_string(port));
  EXPECT_EQ(FindArg(Final("HEALTHCHECK"), "--address"), "127.0.0.1:" + std::to_string(port));

  EXPECT_EQ(container_["ports"][0]["containerPort"].as<int>(), port);
  EXPECT_EQ(ContainerArg("--port"), std::to_string(port));
  for (const char* probe : {"readinessProbe", "livenessProbe"}) {
    EXPECT_EQ(ProbeArg(probe, "--address"), "127.0.0.1:" + std::to_string(port)) << probe;
  }

  const YAML::Node service_port = docs_["Service"]["spec"]["ports"][0];
  EXPECT_EQ(service_port["port"].as<int>(), port);
  EXPECT_EQ(service_port["targetPort"].as<std::string>(),
            container_["ports"][0]["name"].as<std::string>());
}

TEST_F(DeployManifestTest, PodOutlivesTheServersDrain) {
  samp::server::ServerConfig defaults;
  double notice = defaults.shutdown_notice_seconds;
  double grace = defaults.shutdown_grace_seconds;
  if (const std::string a = ContainerArg("--shutdown_notice_seconds"); !a.empty()) {
    ASSERT_TRUE(absl::SimpleAtod(a, &notice)) << a;
  }
  if (const std::string a = ContainerArg("--shutdown_grace_seconds"); !a.empty()) {
    ASSERT_TRUE(absl::SimpleAtod(a, &grace)) << a;
  }
  EXPECT_GT(notice, 0) << "without a notice period, routers see refusals before NOT_SERVING";
  EXPECT_GT(
      docs_["Deployment"]["spec"]["template"]["spec"]["terminationGracePeriodSeconds"].as<double>(),
      notice + grace);
}

// The image must carry the networks where its entry point tells the server to
// look: the server refuses to start without them.
TEST_F(DeployManifestTest, ShipsTheModelsWhereTheServerLooks) {
  const std::string models_dir = FindArg(Final("ENTRYPOINT"), "--models_dir");
  ASSERT_FALSE(models_dir.empty()) << "the ENTRYPOINT must pass --models_dir";
  bool copied = false;
  for (const auto& ins : FinalStage(dockerfile_)) {
    if (ins.keyword == "COPY" && absl::StartsWith(ins.args, "--from=build") &&
        absl::EndsWith(ins.args, " " + models_dir)) {
      copied = true;
    }
  }
  EXPECT_TRUE(copied) << "no COPY --from=build ... " << models_dir;
  std::string build_runs;
  for (const auto& ins : dockerfile_) {
    if (ins.keyword == "RUN") build_runs += ins.args;
  }
  for (const char* file : {samp::server::kMotionNetFileName, samp::server::kGoalNetFileName}) {
    EXPECT_THAT(build_runs, HasSubstr(std::string("models/") + file));
  }
}

TEST_F(DeployManifestTest, ProbesAskForTheServiceName) {
  const std::string name = samp::server::kServiceName;
  for (const char* probe : {"readinessProbe", "livenessProbe"}) {
    EXPECT_EQ(ProbeArg(probe, "--service"), name) << probe;
    EXPECT_EQ(container_[probe]["exec"]["command"][0].as<std::string>(),
              "/usr/local/bin/samp-healthcheck")
        << probe;
  }
  EXPECT_EQ(FindArg(Final("HEALTHCHECK"), "--service"), name);
  EXPECT_THAT(Final("HEALTHCHECK"), HasSubstr("samp-healthcheck"));
}

// The server speaks TLS with tenants from mounted Secrets, and the probes
// trust the authority mounted beside the server's certificate.
TEST_F(DeployManifestTest, ServesTlsAndTenantsFromMountedSecrets) {
  const std::string cert = ContainerArg("--tls_cert_file");
  const std::string key = ContainerArg("--tls_key_file");
  const std::string tenants = ContainerArg("--tenants_file");
  ASSERT_FALSE(cert.empty());
  ASSERT_FALSE(key.empty());
  ASSERT_FALSE(tenants.empty());
  const std::string tls_dir = SecretMountOf(cert);
  EXPECT_FALSE(tls_dir.empty()) << cert << " is not in a read-only Secret mount";
  EXPECT_EQ(SecretMountOf(key), tls_dir);
  EXPECT_FALSE(SecretMountOf(tenants).empty()) << tenants;
  for (const char* probe : {"readinessProbe", "livenessProbe"}) {
    const std::string ca = ProbeArg(probe, "--tls_ca_file");
    EXPECT_EQ(SecretMountOf(ca), tls_dir) << probe << ": " << ca;
    EXPECT_FALSE(ProbeArg(probe, "--tls_server_name").empty()) << probe;
  }
}

TEST_F(DeployManifestTest, ImageNameAndVersionMatchTheDockerfile) {
  EXPECT_EQ(Label("org.opencontainers.image.version"), SAMP_PROJECT_VERSION);
  EXPECT_EQ(container_["image"].as<std::string>(),
            Label("org.opencontainers.image.title") + ":" + SAMP_PROJECT_VERSION);
}

TEST_F(DeployManifestTest, RunsAsTheImagesNonRootUser) {
  int uid = -1;
  ASSERT_TRUE(absl::SimpleAtoi(Final("USER"), &uid)) << "USER must be numeric for runAsNonRoot";
  EXPECT_NE(uid, 0);
  const YAML::Node pod_security =
      docs_["Deployment"]["spec"]["template"]["spec"]["securityContext"];
  EXPECT_TRUE(pod_security["runAsNonRoot"].as<bool>());
  EXPECT_EQ(pod_security["runAsUser"].as<int>(), uid);
  EXPECT_FALSE(container_["securityContext"]["allowPrivilegeEscalation"].as<bool>());
}

TEST_F(DeployManifestTest, RequestsResourcesAndSelectsItsPods) {
  EXPECT_TRUE(container_["resources"]["requests"]["cpu"].IsDefined());
  EXPECT_TRUE(container_["resources"]["requests"]["memory"].IsDefined());
  const YAML::Node spec = docs_["Deployment"]["spec"];
  for (const auto& kv : spec["selector"]["matchLabels"]) {
    const std::string key = kv.first.as<std::string>();
    EXPECT_EQ(spec["template"]["metadata"]["labels"][key].as<std::string>(),
              kv.second.as<std::string>());
    EXPECT_EQ(docs_["Service"]["spec"]["selector"][key].as<std::string>(),
              kv.second.as<std::string>());
  }
}

}  // namespace
