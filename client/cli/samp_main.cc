// The `samp` command-line tool: set-scene, plan, step and demo against a server.
// Exit status: 0 success, 1 RPC or I/O error, 2 usage error.
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "client/cli/args.h"
#include "client/cli/demo.h"
#include "client/cli/print.h"
#include "client/cli/step.h"
#include "samp/client/client.h"

namespace samp::cli {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

// A client for `connection`; nullptr, after saying why, when its TLS roots
// or token cannot be read.
std::unique_ptr<client::Client> Connect(const Connection& connection) {
  absl::StatusOr<client::ClientOptions> options = ToClientOptions(connection);
  if (!options.ok()) {
    std::cerr << "samp: " << options.status().message() << "\n";
    return nullptr;
  }
  return client::Client::Connect(connection.server, *options);
}

int RunSetScene(const SetSceneArgs& args) {
  client::SceneSpec scene;
  for (const ObjectArg& object : args.objects) {
    std::ifstream in(object.file, std::ios::binary);
    std::ostringstream bytes;
    if (in.is_open()) bytes << in.rdbuf();
    if (!in.is_open() || in.bad()) {
      std::cerr << "samp: cannot read '" << object.file << "' (object '" << object.id << "')\n";
      return kExitError;
    }
    client::ObjectSpec& spec = scene.objects.emplace_back();
    spec.id = object.id;
    spec.category = object.category;
    spec.mesh = client::MeshFile{object.format, bytes.str()};
    spec.unit_scale = object.unit_scale;
    spec.up_axis = object.up_axis;
    spec.translation = object.at;
    spec.rotation = YawQuaternion(object.yaw_deg);
    spec.scale = object.scale;
  }
  const std::unique_ptr<client::Client> client = Connect(args.connection);
  if (client == nullptr) return kExitError;
  const client::Result<client::SceneInfo> info = client->SetScene(scene);
  if (!info.ok()) {
    PrintError(info.error(), std::cerr);
    return kExitError;
  }
  PrintSceneInfo(info.value(), std::cout);
  return kExitOk;
}

int RunPlan(const PlanArgs& args) {
  const std::unique_ptr<client::Client> client = Connect(args.connection);
  if (client == nullptr) return kExitError;
  const client::Result<client::Path> path =
      client->PlanPath(args.scene_id, args.from, args.to, args.agent);
  if (!path.ok()) {
    PrintError(path.error(), std::cerr);
    return kExitError;
  }
  PrintPath(path.value(), std::cout);
  return kExitOk;
}

int Main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  absl::StatusOr<Command> command = ParseCommandLine(args);
  if (!command.ok()) {
    std::cerr << "samp: " << command.status().message() << "\n\n" << kUsage;
    return kExitUsage;
  }
  if (std::holds_alternative<HelpArgs>(*command)) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (const auto* set_scene = std::get_if<SetSceneArgs>(&*command)) return RunSetScene(*set_scene);
  if (const auto* plan = std::get_if<PlanArgs>(&*command)) return RunPlan(*plan);
  if (const auto* step = std::get_if<StepArgs>(&*command)) {
    const std::unique_ptr<client::Client> client = Connect(step->connection);
    return client == nullptr ? kExitError : RunStep(*client, *step, std::cout, std::cerr);
  }
  const auto& demo = std::get<DemoArgs>(*command);
  const std::unique_ptr<client::Client> client = Connect(demo.connection);
  return client == nullptr ? kExitError : RunDemo(*client, demo, std::cout, std::cerr);
}

}  // namespace
}  // namespace samp::cli

int main(int argc, char** argv) { return samp::cli::Main(argc, argv); }
