#include "client/cli/args.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/base/read_file.h"
#include "core/base/status_macros.h"

namespace samp::cli {

const char kUsage[] =
    R"(Usage:
  samp set-scene --server ADDR --object SPEC [--object SPEC ...] [--timeout S]
      Uploads a scene; prints its id and the mesh repair report of each object.
      SPEC: id=ID,category=CATEGORY,file=PATH[,format=obj|ply|off|glb]
            [,unit_scale=S][,up=y|z][,at=X,Y,Z][,yaw_deg=D][,scale=SX,SY,SZ]
      CATEGORY: floor wall obstacle chair armchair stool bench sofa
                l_shaped_sofa bed table
      The format defaults from the file's extension; unit_scale 1 (0.01 for
      centimetres); up y; at 0,0,0 (metres); yaw_deg 0 (about +Y); scale 1,1,1.
  samp plan --server ADDR --scene ID --from X,Y,Z --to X,Y,Z
            [--radius M] [--height M] [--timeout S]
      Plans a walking path (agent radius 0.25 m, height 1.8 m by default);
      prints the waypoints, the length and whether the path is partial.
  samp demo --server ADDR [--library PATH] [--out_dir DIR] [--seed N] [--timeout S]
      Builds the demo room from a Sweet Home 3D furniture library (default
      /usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f), uploads it twice
      (the id is a content hash) and plans paths in it. Then a character
      walks to the sofa and sits on a GoalNet goal, stands up, walks to the
      bed and lies down; the motion goes to DIR/demo.bvh and a top view to
      DIR/top_view.png (DIR default out/demo).
  samp step --server ADDR --command CMD [--command CMD ...] --out FILE.bvh
            [--start X,Y,Z] [--heading_deg D] [--seed N] [--sigma S]
            [--frames N] [--time_budget S] [--pacing fast|realtime]
            [--top_view FILE.png] [--library PATH] [--timeout S]
      Uploads the demo room, creates a character at --start (default
      0,0,0, facing +Z turned by D degrees about +Y), runs the commands in
      order, each until its task is reached or failed or its frame budget
      (--frames, default 1800 = 60 s) is used, prints each command's phases
      and outcome, and writes the whole motion as BVH (and a top view).
      CMD: NAME[:ARGS][@FRAMES], one of
        idle | continue | stand-up | sit:OBJECT | lie:OBJECT
        | walk-to:X,Z | walk-to:X,Y,Z | run-to:X,Z | locomote:DX,DZ[,run]
      e.g. --command=sit:sofa --command=stand-up --command=lie:bed@3000
  samp help
Options are written --name VALUE or --name=VALUE. --timeout is the deadline
of each call in seconds (default 30); a motion stream gets its frame budget
in real time (frames / 30 s) on top. Every subcommand also takes
  --tls_ca_file FILE     connect over TLS, verifying the server's certificate
                         against these PEM roots ('system': the system's)
  --tls_server_name NAME the name the certificate carries, if not the host's
  --token_file FILE      send the bearer token in FILE (servers with tenants)
Exit status: 0 success, 1 RPC or I/O error, 2 usage error.
)";

namespace {

struct CategoryNameEntry {
  client::ObjectCategory category;
  absl::string_view name;
};

// The one table of category names at this boundary, in samp.v1 order.
constexpr CategoryNameEntry kCategoryNames[] = {
    {client::ObjectCategory::kFloor, "floor"},
    {client::ObjectCategory::kWall, "wall"},
    {client::ObjectCategory::kObstacle, "obstacle"},
    {client::ObjectCategory::kChair, "chair"},
    {client::ObjectCategory::kArmchair, "armchair"},
    {client::ObjectCategory::kStool, "stool"},
    {client::ObjectCategory::kBench, "bench"},
    {client::ObjectCategory::kSofa, "sofa"},
    {client::ObjectCategory::kLShapedSofa, "l_shaped_sofa"},
    {client::ObjectCategory::kBed, "bed"},
    {client::ObjectCategory::kTable, "table"},
};

// Options of one subcommand after the generic pass: name -> values in order.
using OptionMap = std::map<std::string, std::vector<std::string>, std::less<>>;

absl::StatusOr<OptionMap> CollectOptions(const std::vector<std::string>& args,
                                         const std::set<absl::string_view>& allowed,
                                         const std::set<absl::string_view>& repeatable) {
  OptionMap options;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (!absl::StartsWith(arg, "--") || arg.size() == 2) {
      return absl::InvalidArgumentError(absl::StrCat("unexpected argument '", arg, "'"));
    }
    std::string name;
    std::string value;
    const size_t eq = arg.find('=');
    if (eq != std::string::npos) {
      name = arg.substr(2, eq - 2);
      value = arg.substr(eq + 1);
    } else {
      name = arg.substr(2);
      if (i + 1 >= args.size() || absl::StartsWith(args[i + 1], "--")) {
        return absl::InvalidArgumentError(absl::StrCat("--", name, " needs a value"));
      }
      value = args[++i];
    }
    if (allowed.count(name) == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown option --", name, " for '", args[0], "'"));
    }
    std::vector<std::string>& values = options[name];
    if (!values.empty() && repeatable.count(name) == 0) {
      return absl::InvalidArgumentError(absl::StrCat("--", name, " given more than once"));
    }
    values.push_back(std::move(value));
  }
  return options;
}

const std::string* Single(const OptionMap& options, absl::string_view name) {
  const auto it = options.find(name);
  return it == options.end() ? nullptr : &it->second.front();
}

absl::StatusOr<std::string> Required(const OptionMap& options, absl::string_view name) {
  const std::string* value = Single(options, name);
  if (value == nullptr) return absl::InvalidArgumentError(absl::StrCat("--", name, " is required"));
  if (value->empty()) return absl::InvalidArgumentError(absl::StrCat("--", name, " is empty"));
  return *value;
}

// Prefixes a value parser's error with the option or key it came from.
absl::Status Named(absl::string_view name, const absl::Status& status) {
  return absl::InvalidArgumentError(absl::StrCat(name, ": ", status.message()));
}

absl::StatusOr<float> PositiveFloat(absl::string_view name, absl::string_view text) {
  absl::StatusOr<float> value = ParseFloat(text);
  if (!value.ok()) return Named(name, value.status());
  if (*value <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": must be > 0, got ", text));
  }
  return *value;
}

// A subcommand's own options plus those of the connection.
std::set<absl::string_view> WithConnection(std::set<absl::string_view> own) {
  own.insert({"server", "timeout", "tls_ca_file", "tls_server_name", "token_file"});
  return own;
}

absl::StatusOr<Connection> ParseConnection(const OptionMap& options) {
  Connection connection;
  SAMP_ASSIGN_OR_RETURN(connection.server, Required(options, "server"));
  if (const std::string* timeout = Single(options, "timeout")) {
    SAMP_ASSIGN_OR_RETURN(connection.timeout_seconds, PositiveFloat("--timeout", *timeout));
  }
  if (Single(options, "tls_ca_file") != nullptr) {
    SAMP_ASSIGN_OR_RETURN(connection.tls_ca_file, Required(options, "tls_ca_file"));
  }
  if (Single(options, "tls_server_name") != nullptr) {
    if (connection.tls_ca_file.empty()) {
      return absl::InvalidArgumentError("--tls_server_name needs --tls_ca_file");
    }
    SAMP_ASSIGN_OR_RETURN(connection.tls_server_name, Required(options, "tls_server_name"));
  }
  if (Single(options, "token_file") != nullptr) {
    SAMP_ASSIGN_OR_RETURN(connection.token_file, Required(options, "token_file"));
  }
  return connection;
}

absl::StatusOr<Command> ParseSetScene(const std::vector<std::string>& args) {
  SAMP_ASSIGN_OR_RETURN(const OptionMap options,
                        CollectOptions(args, WithConnection({"object"}), {"object"}));
  SetSceneArgs result;
  SAMP_ASSIGN_OR_RETURN(result.connection, ParseConnection(options));
  const auto objects = options.find("object");
  if (objects == options.end()) return absl::InvalidArgumentError("--object is required");
  std::set<std::string> ids;
  for (size_t i = 0; i < objects->second.size(); ++i) {
    absl::StatusOr<ObjectArg> object = ParseObject(objects->second[i]);
    if (!object.ok()) return Named(absl::StrCat("--object #", i + 1), object.status());
    if (!ids.insert(object->id).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("--object #", i + 1, ": id '", object->id, "' used twice"));
    }
    result.objects.push_back(*std::move(object));
  }
  return result;
}

absl::StatusOr<Command> ParsePlan(const std::vector<std::string>& args) {
  SAMP_ASSIGN_OR_RETURN(
      const OptionMap options,
      CollectOptions(args, WithConnection({"scene", "from", "to", "radius", "height"}), {}));
  PlanArgs result;
  SAMP_ASSIGN_OR_RETURN(result.connection, ParseConnection(options));
  SAMP_ASSIGN_OR_RETURN(result.scene_id, Required(options, "scene"));
  for (auto [name, target] : {std::pair{"from", &result.from}, std::pair{"to", &result.to}}) {
    SAMP_ASSIGN_OR_RETURN(const std::string text, Required(options, name));
    absl::StatusOr<client::Vec3> v = ParseVec3(text);
    if (!v.ok()) return Named(absl::StrCat("--", name), v.status());
    *target = *v;
  }
  if (const std::string* radius = Single(options, "radius")) {
    SAMP_ASSIGN_OR_RETURN(result.agent.radius, PositiveFloat("--radius", *radius));
  }
  if (const std::string* height = Single(options, "height")) {
    SAMP_ASSIGN_OR_RETURN(result.agent.height, PositiveFloat("--height", *height));
  }
  return result;
}

absl::StatusOr<Command> ParseDemo(const std::vector<std::string>& args) {
  SAMP_ASSIGN_OR_RETURN(const OptionMap options,
                        CollectOptions(args, WithConnection({"library", "out_dir", "seed"}), {}));
  DemoArgs result;
  SAMP_ASSIGN_OR_RETURN(result.connection, ParseConnection(options));
  if (Single(options, "library") != nullptr) {
    SAMP_ASSIGN_OR_RETURN(result.library, Required(options, "library"));
  }
  if (Single(options, "out_dir") != nullptr) {
    SAMP_ASSIGN_OR_RETURN(result.out_dir, Required(options, "out_dir"));
  }
  if (const std::string* seed = Single(options, "seed")) {
    absl::StatusOr<uint64_t> value = ParseUint64(*seed);
    if (!value.ok()) return Named("--seed", value.status());
    result.seed = *value;
  }
  return result;
}

absl::StatusOr<uint32_t> FrameBudget(absl::string_view name, absl::string_view text) {
  absl::StatusOr<uint64_t> value = ParseUint64(text);
  if (!value.ok()) return Named(name, value.status());
  if (*value < 1 || *value > kMaxFrameBudget) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": must be in [1, ", kMaxFrameBudget, "], got ", text));
  }
  return static_cast<uint32_t>(*value);
}

absl::StatusOr<Command> ParseStep(const std::vector<std::string>& args) {
  SAMP_ASSIGN_OR_RETURN(
      const OptionMap options,
      CollectOptions(args,
                     WithConnection({"library", "start", "heading_deg", "seed", "sigma", "command",
                                     "frames", "time_budget", "pacing", "out", "top_view"}),
                     {"command"}));
  StepArgs result;
  SAMP_ASSIGN_OR_RETURN(result.connection, ParseConnection(options));
  if (Single(options, "library") != nullptr) {
    SAMP_ASSIGN_OR_RETURN(result.library, Required(options, "library"));
  }
  SAMP_ASSIGN_OR_RETURN(result.out, Required(options, "out"));
  if (Single(options, "top_view") != nullptr) {
    SAMP_ASSIGN_OR_RETURN(result.top_view, Required(options, "top_view"));
  }
  if (const std::string* start = Single(options, "start")) {
    absl::StatusOr<client::Vec3> v = ParseVec3(*start);
    if (!v.ok()) return Named("--start", v.status());
    result.session.start_position = *v;
  }
  if (const std::string* heading = Single(options, "heading_deg")) {
    absl::StatusOr<float> degrees = ParseFloat(*heading);
    if (!degrees.ok()) return Named("--heading_deg", degrees.status());
    result.session.start_heading = static_cast<float>(*degrees * M_PI / 180.0);
  }
  if (const std::string* seed = Single(options, "seed")) {
    absl::StatusOr<uint64_t> value = ParseUint64(*seed);
    if (!value.ok()) return Named("--seed", value.status());
    result.session.seed = *value;
  }
  if (const std::string* sigma = Single(options, "sigma")) {
    absl::StatusOr<float> value = ParseFloat(*sigma);
    if (!value.ok()) return Named("--sigma", value.status());
    if (*value < 0 || *value > 10) {
      return absl::InvalidArgumentError(absl::StrCat("--sigma: must be in [0, 10], got ", *sigma));
    }
    result.session.latent_sigma = *value;
  }
  if (const std::string* frames = Single(options, "frames")) {
    SAMP_ASSIGN_OR_RETURN(result.frames, FrameBudget("--frames", *frames));
  }
  if (const std::string* budget = Single(options, "time_budget")) {
    absl::StatusOr<float> value = ParseFloat(*budget);
    if (!value.ok()) return Named("--time_budget", value.status());
    if (*value <= 0 || *value > 3600) {
      return absl::InvalidArgumentError(
          absl::StrCat("--time_budget: must be in (0, 3600], got ", *budget));
    }
    result.time_budget_seconds = *value;
  }
  if (const std::string* pacing = Single(options, "pacing")) {
    if (*pacing == "fast") {
      result.pacing = client::Pacing::kAsFastAsPossible;
    } else if (*pacing == "realtime") {
      result.pacing = client::Pacing::kRealTime;
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat("--pacing: '", *pacing, "' is not fast or realtime"));
    }
  }
  const auto commands = options.find("command");
  if (commands == options.end()) return absl::InvalidArgumentError("--command is required");
  for (size_t i = 0; i < commands->second.size(); ++i) {
    absl::StatusOr<StepCommandArg> command = ParseStepCommand(commands->second[i]);
    if (!command.ok()) return Named(absl::StrCat("--command #", i + 1), command.status());
    command->command.time_budget_seconds = result.time_budget_seconds;
    result.commands.push_back(*std::move(command));
  }
  return result;
}

// "X,Z" (on the floor, y = 0) or "X,Y,Z".
absl::StatusOr<client::Vec3> ParseFloorPoint(absl::string_view text) {
  const std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  if (parts.size() == 3) return ParseVec3(text);
  if (parts.size() != 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", text, "' is not x,z or x,y,z (", parts.size(), " components)"));
  }
  client::Vec3 v;
  SAMP_ASSIGN_OR_RETURN(v.x, ParseFloat(parts[0]));
  SAMP_ASSIGN_OR_RETURN(v.z, ParseFloat(parts[1]));
  return v;
}

}  // namespace

absl::StatusOr<client::ClientOptions> ToClientOptions(const Connection& connection) {
  client::ClientOptions options;
  options.timeout_seconds = connection.timeout_seconds;
  if (!connection.tls_ca_file.empty()) {
    client::ClientOptions::Tls tls;
    if (connection.tls_ca_file != "system") {
      SAMP_ASSIGN_OR_RETURN(tls.root_certificates_pem,
                            ReadSmallFile(connection.tls_ca_file, "--tls_ca_file"));
    }
    tls.server_name = connection.tls_server_name;
    options.tls = std::move(tls);
  }
  if (!connection.token_file.empty()) {
    SAMP_ASSIGN_OR_RETURN(options.bearer_token,
                          ReadTokenFile(connection.token_file, "--token_file"));
  }
  return options;
}

absl::StatusOr<Command> ParseCommandLine(const std::vector<std::string>& args) {
  if (args.empty()) return absl::InvalidArgumentError("no subcommand given");
  const std::string& sub = args[0];
  if (sub == "help" || sub == "--help" || sub == "-h") {
    if (args.size() > 1) return absl::InvalidArgumentError("help takes no arguments");
    return HelpArgs{};
  }
  if (sub == "set-scene") return ParseSetScene(args);
  if (sub == "plan") return ParsePlan(args);
  if (sub == "demo") return ParseDemo(args);
  if (sub == "step") return ParseStep(args);
  return absl::InvalidArgumentError(absl::StrCat("unknown subcommand '", sub, "'"));
}

absl::StatusOr<float> ParseFloat(absl::string_view text) {
  const std::string s(text);
  // strtof skips leading space; a number here is the whole token or nothing.
  if (s.empty() || absl::ascii_isspace(static_cast<unsigned char>(s.front()))) {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not a number"));
  }
  char* end = nullptr;
  errno = 0;
  const float value = std::strtof(s.c_str(), &end);
  if (end != s.c_str() + s.size()) {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not a number"));
  }
  if (errno == ERANGE || !std::isfinite(value)) {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not a finite float"));
  }
  return value;
}

absl::StatusOr<client::Vec3> ParseVec3(absl::string_view text) {
  const std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  if (parts.size() != 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", text, "' is not x,y,z (", parts.size(), " components)"));
  }
  client::Vec3 v;
  float* components[] = {&v.x, &v.y, &v.z};
  for (int i = 0; i < 3; ++i) {
    SAMP_ASSIGN_OR_RETURN(*components[i], ParseFloat(parts[i]));
  }
  return v;
}

absl::StatusOr<client::ObjectCategory> ParseCategory(absl::string_view name) {
  for (const CategoryNameEntry& entry : kCategoryNames) {
    if (entry.name == name) return entry.category;
  }
  std::vector<absl::string_view> names;
  for (const CategoryNameEntry& entry : kCategoryNames) names.push_back(entry.name);
  return absl::InvalidArgumentError(
      absl::StrCat("unknown category '", name, "' (one of ", absl::StrJoin(names, ", "), ")"));
}

absl::string_view CategoryName(client::ObjectCategory category) {
  for (const CategoryNameEntry& entry : kCategoryNames) {
    if (entry.category == category) return entry.name;
  }
  return "invalid";
}

absl::StatusOr<client::MeshFormat> FormatFromFileName(absl::string_view path) {
  const size_t dot = path.rfind('.');
  const size_t slash = path.rfind('/');
  if (dot == absl::string_view::npos || (slash != absl::string_view::npos && dot < slash)) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", path, "' has no extension; give format=obj|ply|off|glb"));
  }
  const std::string ext = absl::AsciiStrToLower(path.substr(dot + 1));
  if (ext == "obj") return client::MeshFormat::kObj;
  if (ext == "ply") return client::MeshFormat::kPly;
  if (ext == "off") return client::MeshFormat::kOff;
  if (ext == "glb") return client::MeshFormat::kGlb;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown extension '.", ext, "' of '", path, "'; give format=obj|ply|off|glb"));
}

absl::StatusOr<ObjectArg> ParseObject(absl::string_view text) {
  // Split on commas, then glue the components of x,y,z values back onto
  // their key: "at=1,0,2,yaw_deg=90" -> {at: "1,0,2", yaw_deg: "90"}.
  std::vector<std::pair<std::string, std::string>> pairs;
  for (absl::string_view token : absl::StrSplit(text, ',')) {
    const size_t eq = token.find('=');
    if (eq == absl::string_view::npos) {
      if (pairs.empty()) {
        return absl::InvalidArgumentError(absl::StrCat("'", token, "' is not key=value"));
      }
      absl::StrAppend(&pairs.back().second, ",", token);
      continue;
    }
    pairs.emplace_back(std::string(token.substr(0, eq)), std::string(token.substr(eq + 1)));
  }

  ObjectArg object;
  bool has_category = false, has_format = false;
  std::set<std::string> seen;
  for (const auto& [key, value] : pairs) {
    if (!seen.insert(key).second) {
      return absl::InvalidArgumentError(absl::StrCat("key '", key, "' given twice"));
    }
    if (key == "id") {
      if (value.empty()) return absl::InvalidArgumentError("id: is empty");
      object.id = value;
    } else if (key == "category") {
      absl::StatusOr<client::ObjectCategory> category = ParseCategory(value);
      if (!category.ok()) return Named("category", category.status());
      object.category = *category;
      has_category = true;
    } else if (key == "file") {
      if (value.empty()) return absl::InvalidArgumentError("file: is empty");
      object.file = value;
    } else if (key == "format") {
      absl::StatusOr<client::MeshFormat> format = FormatFromFileName(absl::StrCat(".", value));
      if (!format.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat("format: '", value, "' is not one of obj, ply, off, glb"));
      }
      object.format = *format;
      has_format = true;
    } else if (key == "unit_scale") {
      SAMP_ASSIGN_OR_RETURN(object.unit_scale, PositiveFloat("unit_scale", value));
    } else if (key == "up") {
      if (value == "y") {
        object.up_axis = client::UpAxis::kY;
      } else if (value == "z") {
        object.up_axis = client::UpAxis::kZ;
      } else {
        return absl::InvalidArgumentError(absl::StrCat("up: '", value, "' is not y or z"));
      }
    } else if (key == "at") {
      absl::StatusOr<client::Vec3> at = ParseVec3(value);
      if (!at.ok()) return Named("at", at.status());
      object.at = *at;
    } else if (key == "yaw_deg") {
      absl::StatusOr<float> yaw = ParseFloat(value);
      if (!yaw.ok()) return Named("yaw_deg", yaw.status());
      object.yaw_deg = *yaw;
    } else if (key == "scale") {
      absl::StatusOr<client::Vec3> scale = ParseVec3(value);
      if (!scale.ok()) return Named("scale", scale.status());
      if (scale->x <= 0 || scale->y <= 0 || scale->z <= 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("scale: every component must be > 0, got ", value));
      }
      object.scale = *scale;
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown key '", key, "'"));
    }
  }
  if (object.id.empty()) return absl::InvalidArgumentError("id is required");
  if (!has_category) return absl::InvalidArgumentError("category is required");
  if (object.file.empty()) return absl::InvalidArgumentError("file is required");
  if (!has_format) {
    absl::StatusOr<client::MeshFormat> format = FormatFromFileName(object.file);
    if (!format.ok()) return Named("format", format.status());
    object.format = *format;
  }
  return object;
}

absl::StatusOr<uint64_t> ParseUint64(absl::string_view text) {
  if (text.empty() || !std::all_of(text.begin(), text.end(), absl::ascii_isdigit)) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", text, "' is not a non-negative whole number"));
  }
  const std::string s(text);
  errno = 0;
  const unsigned long long value = std::strtoull(s.c_str(), nullptr, 10);
  if (errno == ERANGE) {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is too large"));
  }
  return static_cast<uint64_t>(value);
}

absl::StatusOr<StepCommandArg> ParseStepCommand(absl::string_view text) {
  StepCommandArg result;
  result.text = std::string(text);
  absl::string_view body = text;
  if (const size_t at = body.rfind('@'); at != absl::string_view::npos) {
    SAMP_ASSIGN_OR_RETURN(result.frames, FrameBudget("@FRAMES", body.substr(at + 1)));
    body = body.substr(0, at);
  }
  absl::string_view name = body;
  absl::string_view argument;
  bool has_argument = false;
  if (const size_t colon = body.find(':'); colon != absl::string_view::npos) {
    name = body.substr(0, colon);
    argument = body.substr(colon + 1);
    has_argument = true;
  }
  const auto no_argument = [&]() -> absl::Status {
    if (has_argument) return absl::InvalidArgumentError(absl::StrCat(name, " takes no argument"));
    return absl::OkStatus();
  };
  const auto needs_argument = [&](absl::string_view what) -> absl::Status {
    if (argument.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, " needs ", what, " (", name, ":", what, ")"));
    }
    return absl::OkStatus();
  };
  client::Command& command = result.command;
  if (name == "idle") {
    SAMP_RETURN_IF_ERROR(no_argument());
    command.kind = client::Idle{};
  } else if (name == "continue") {
    SAMP_RETURN_IF_ERROR(no_argument());
    command.kind = client::Continue{};
  } else if (name == "stand-up") {
    SAMP_RETURN_IF_ERROR(no_argument());
    command.kind = client::StandUp{};
  } else if (name == "sit" || name == "lie") {
    SAMP_RETURN_IF_ERROR(needs_argument("OBJECT"));
    client::Interact interact;
    interact.object_id = std::string(argument);
    interact.action = name == "sit" ? client::Action::kSit : client::Action::kLieDown;
    command.kind = std::move(interact);
  } else if (name == "walk-to" || name == "run-to") {
    SAMP_RETURN_IF_ERROR(needs_argument("X,Z"));
    absl::StatusOr<client::Vec3> target = ParseFloorPoint(argument);
    if (!target.ok()) return Named(name, target.status());
    command.kind = client::GoTo{*target, name == "run-to"};
  } else if (name == "locomote") {
    SAMP_RETURN_IF_ERROR(needs_argument("DX,DZ"));
    std::vector<absl::string_view> parts = absl::StrSplit(argument, ',');
    client::Locomote locomote;
    if (parts.size() == 3 && parts[2] == "run") {
      locomote.run = true;
      parts.pop_back();
    }
    if (parts.size() != 2) {
      return absl::InvalidArgumentError(
          absl::StrCat("locomote: '", argument, "' is not DX,DZ or DX,DZ,run"));
    }
    absl::StatusOr<float> dx = ParseFloat(parts[0]);
    absl::StatusOr<float> dz = ParseFloat(parts[1]);
    if (!dx.ok()) return Named("locomote", dx.status());
    if (!dz.ok()) return Named("locomote", dz.status());
    if (*dx == 0 && *dz == 0) {
      return absl::InvalidArgumentError("locomote: the direction 0,0 has no heading");
    }
    locomote.direction = {*dx, 0, *dz};
    command.kind = locomote;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown command '", name,
                     "' (one of idle, continue, stand-up, sit, lie, walk-to, run-to, locomote)"));
  }
  return result;
}

client::Quaternion YawQuaternion(float yaw_deg) {
  const double half = 0.5 * yaw_deg * M_PI / 180.0;
  client::Quaternion q;
  q.y = static_cast<float>(std::sin(half));
  q.w = static_cast<float>(std::cos(half));
  return q;
}

}  // namespace samp::cli
