// Command-line parsing for the `samp` tool: strict, hand-written, no flags
// library (subcommands each take their own options). Parsing does no I/O;
// samp_main.cc reads the mesh files the arguments name.
#ifndef SAMP_CLIENT_CLI_ARGS_H_
#define SAMP_CLIENT_CLI_ARGS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "samp/client/client.h"

namespace samp::cli {

// The usage text printed by `samp help` and after a usage error.
extern const char kUsage[];

// Options every subcommand takes.
struct Connection {
  std::string server;             // --server host:port, required
  double timeout_seconds = 30.0;  // --timeout, per RPC [Limit: > 0]
  std::string tls_ca_file;        // --tls_ca_file: PEM roots or "system"; empty: plaintext
  std::string tls_server_name;    // --tls_server_name (with --tls_ca_file)
  std::string token_file;         // --token_file: a tenant's bearer token
};

// The client library's options for `connection`, its TLS roots and token
// read from their files. Errors name the option (--tls_ca_file, --token_file).
absl::StatusOr<client::ClientOptions> ToClientOptions(const Connection& connection);

// One --object value: id=ID,category=NAME,file=PATH[,format=obj|ply|off|glb]
// [,unit_scale=S][,up=y|z][,at=x,y,z][,yaw_deg=D][,scale=sx,sy,sz].
struct ObjectArg {
  std::string id;
  client::ObjectCategory category = client::ObjectCategory::kObstacle;
  std::string file;
  client::MeshFormat format = client::MeshFormat::kObj;  // given, or from the extension
  float unit_scale = 1.0f;
  client::UpAxis up_axis = client::UpAxis::kY;
  client::Vec3 at;
  float yaw_deg = 0;  // degrees about +Y
  client::Vec3 scale{1, 1, 1};
};

struct SetSceneArgs {
  Connection connection;
  std::vector<ObjectArg> objects;  // at least one
};

struct PlanArgs {
  Connection connection;
  std::string scene_id;
  client::Vec3 from, to;
  client::Agent agent;
};

inline constexpr char kDefaultLibrary[] = "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f";

struct DemoArgs {
  Connection connection;
  std::string library = kDefaultLibrary;
  std::string out_dir = "out/demo";  // --out_dir: demo.bvh and top_view.png go here
  uint64_t seed = 1;                 // --seed: the character's and GoalNet's draws
};

// One --command of `samp step`: NAME[:ARGS][@FRAMES].
//   idle | continue | stand-up | sit:OBJECT | lie:OBJECT
//   | walk-to:X,Z | walk-to:X,Y,Z | run-to:(same) | locomote:DX,DZ[,run]
struct StepCommandArg {
  std::string text;  // as given, for the report
  client::Command command;
  std::optional<uint32_t> frames;  // @FRAMES; unset: StepArgs::frames
};

// Frame budgets of one stream [Limit: 1 .. kMaxFrameBudget]: an hour at 30
// fps. The server may allow fewer (then it answers RESOURCE_EXHAUSTED).
inline constexpr uint32_t kMaxFrameBudget = 108000;

struct StepArgs {
  Connection connection;
  std::string library = kDefaultLibrary;  // --library: the demo room's furniture
  client::SessionOptions session;         // --start, --heading_deg, --seed, --sigma
  std::vector<StepCommandArg> commands;   // --command, repeatable, in order; at least one
  uint32_t frames = 1800;                 // --frames: budget per command (60 s)
  float time_budget_seconds = 0;          // --time_budget: per task; 0 = server default
  client::Pacing pacing = client::Pacing::kAsFastAsPossible;  // --pacing fast|realtime
  std::string out;                                            // --out FILE.bvh, required
  std::string top_view;                                       // --top_view FILE.png, optional
};

struct HelpArgs {};

using Command = std::variant<HelpArgs, SetSceneArgs, PlanArgs, DemoArgs, StepArgs>;

// Parses argv[1..] (without the program name). Errors are InvalidArgument
// with a message naming the offending argument; the caller prints it with
// kUsage and exits 2.
absl::StatusOr<Command> ParseCommandLine(const std::vector<std::string>& args);

// Parsers of single values, exposed for tests. Every number must be finite
// and use the whole text.
absl::StatusOr<float> ParseFloat(absl::string_view text);
absl::StatusOr<client::Vec3> ParseVec3(absl::string_view text);  // "x,y,z"
absl::StatusOr<ObjectArg> ParseObject(absl::string_view text);
// A --command value (see StepCommandArg); errors name the part at fault.
absl::StatusOr<StepCommandArg> ParseStepCommand(absl::string_view text);
// A whole non-negative decimal integer.
absl::StatusOr<uint64_t> ParseUint64(absl::string_view text);
// "sofa", "l_shaped_sofa", ... (the lower-case names of samp.v1.ObjectCategory).
absl::StatusOr<client::ObjectCategory> ParseCategory(absl::string_view name);
absl::string_view CategoryName(client::ObjectCategory category);
// From a file name's extension (case-insensitive): .obj .ply .off .glb.
absl::StatusOr<client::MeshFormat> FormatFromFileName(absl::string_view path);

// The rotation of `yaw_deg` degrees about +Y as a unit quaternion.
client::Quaternion YawQuaternion(float yaw_deg);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_ARGS_H_
