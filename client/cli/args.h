// Command-line parsing for the `samp` tool: strict, hand-written, no flags
// library (subcommands each take their own options). Parsing does no I/O;
// samp_main.cc reads the mesh files the arguments name.
#ifndef SAMP_CLIENT_CLI_ARGS_H_
#define SAMP_CLIENT_CLI_ARGS_H_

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
};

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

struct DemoArgs {
  Connection connection;
  std::string library = "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f";
};

struct HelpArgs {};

using Command = std::variant<HelpArgs, SetSceneArgs, PlanArgs, DemoArgs>;

// Parses argv[1..] (without the program name). Errors are InvalidArgument
// with a message naming the offending argument; the caller prints it with
// kUsage and exits 2.
absl::StatusOr<Command> ParseCommandLine(const std::vector<std::string>& args);

// Parsers of single values, exposed for tests. Every number must be finite
// and use the whole text.
absl::StatusOr<float> ParseFloat(absl::string_view text);
absl::StatusOr<client::Vec3> ParseVec3(absl::string_view text);  // "x,y,z"
absl::StatusOr<ObjectArg> ParseObject(absl::string_view text);
// "sofa", "l_shaped_sofa", ... (the lower-case names of samp.v1.ObjectCategory).
absl::StatusOr<client::ObjectCategory> ParseCategory(absl::string_view name);
absl::string_view CategoryName(client::ObjectCategory category);
// From a file name's extension (case-insensitive): .obj .ply .off .glb.
absl::StatusOr<client::MeshFormat> FormatFromFileName(absl::string_view path);

// The rotation of `yaw_deg` degrees about +Y as a unit quaternion.
client::Quaternion YawQuaternion(float yaw_deg);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_ARGS_H_
