// The SAMP client library: a thin C++ API for game engines and tools.
//
// Public headers hold no gRPC or protobuf types: link samp::client and include
// this file. Conventions as in the service: right-handed, +Y up, metres,
// seconds; characters face +Z.
//
// Thread safety: a Client may be used from several threads at once.
//
// Errors: every call returns a Result; a failed call carries the gRPC status
// code (as ErrorCode) and the server's message, which names the offending
// field for INVALID_ARGUMENT. Nothing throws.
#ifndef SAMP_CLIENT_CLIENT_H_
#define SAMP_CLIENT_CLIENT_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "samp/client/export.h"   // generated: SAMP_CLIENT_EXPORT
#include "samp/client/version.h"  // generated: SAMP_CLIENT_VERSION

namespace samp::client {

struct Vec3 {
  float x = 0, y = 0, z = 0;
};

struct Quaternion {
  float x = 0, y = 0, z = 0, w = 1;
};

// Mirrors samp.v1.ObjectCategory.
enum class ObjectCategory {
  kFloor,
  kWall,
  kObstacle,
  kChair,
  kArmchair,
  kStool,
  kBench,
  kSofa,
  kLShapedSofa,
  kBed,
  kTable,
};

enum class MeshFormat { kObj, kPly, kOff, kGlb };
enum class UpAxis { kY, kZ };

// Triangles given inline: x, y, z per vertex; three indices per triangle.
struct TriangleArrays {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
};

// A mesh file's bytes.
struct MeshFile {
  MeshFormat format = MeshFormat::kObj;
  std::string data;
};

struct ObjectSpec {
  std::string id;
  ObjectCategory category = ObjectCategory::kObstacle;
  std::variant<TriangleArrays, MeshFile> mesh;
  float unit_scale = 1.0f;  // e.g. 0.01 for centimetres
  UpAxis up_axis = UpAxis::kY;
  Vec3 translation;
  Quaternion rotation;
  Vec3 scale{1, 1, 1};
};

struct SceneSpec {
  std::vector<ObjectSpec> objects;
  float occupancy_cell_size = 0.05f;  // metres
};

struct RepairReport {
  std::string object_id;
  uint32_t input_triangles = 0, output_triangles = 0;
  uint32_t merged_vertices = 0, degenerate_faces = 0, duplicate_faces = 0, flipped_faces = 0;
  bool consistently_oriented = true;
};

struct SceneInfo {
  std::string scene_id;  // content hash: the same scene always gets the same id
  bool already_present = false;
  std::vector<RepairReport> repairs;
  uint32_t triangle_count = 0;
  Vec3 bounds_min, bounds_max;
  uint32_t interactable_objects = 0;
  double build_seconds = 0;
};

struct Agent {
  float radius = 0.25f;
  float height = 1.8f;
};

struct Path {
  std::vector<Vec3> waypoints;  // start, corners, end; on the floor
  float length = 0;
  bool partial = false;     // goal unreachable: ends at the nearest reachable point
  float goal_distance = 0;  // horizontal, requested goal -> end
};

// Mirrors the gRPC status codes this service uses.
enum class ErrorCode {
  kOk = 0,
  kCancelled = 1,
  kUnknown = 2,
  kInvalidArgument = 3,
  kDeadlineExceeded = 4,
  kNotFound = 5,
  kAlreadyExists = 6,
  kPermissionDenied = 7,
  kResourceExhausted = 8,
  kFailedPrecondition = 9,
  kAborted = 10,
  kOutOfRange = 11,
  kUnimplemented = 12,
  kInternal = 13,
  kUnavailable = 14,
  kDataLoss = 15,
  kUnauthenticated = 16,
};

// The upper-case gRPC name, e.g. "INVALID_ARGUMENT"; "UNKNOWN" for a value
// outside the enum.
SAMP_CLIENT_EXPORT const char* ErrorCodeName(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kUnknown;
  std::string message;
};

// A value or an Error.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : error_(std::move(error)) {}  // NOLINT
  bool ok() const { return value_.has_value(); }
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const Error& error() const { return error_; }

 private:
  std::optional<T> value_;
  Error error_;
};

struct ClientOptions {
  // Deadline of each call, from its start [Units: s] [Limit: 0.001 .. 86400,
  // values outside are clamped]. Covers
  // connecting too: an unreachable server fails with kUnavailable (or
  // kDeadlineExceeded) no later than this.
  double timeout_seconds = 30.0;
  // Largest request or response [Units: bytes]; keep it at or below the
  // server's --max_message_bytes. Values over 2 GiB are clamped.
  size_t max_message_bytes = 256u << 20;
};

class SAMP_CLIENT_EXPORT Client {
 public:
  // Creates a channel to `address` ("host:port", or any gRPC target such as
  // "dns:///name:port"); connects lazily, so this never fails and never
  // blocks: an unreachable or malformed address shows up as the first call's
  // error. Never returns nullptr.
  static std::unique_ptr<Client> Connect(const std::string& address,
                                         const ClientOptions& options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // Uploads a scene (see samp.v1.SetSceneRequest). The mesh data is copied
  // into the request; `scene` is not kept. Blocks until the server has built
  // the scene or the deadline passes.
  Result<SceneInfo> SetScene(const SceneSpec& scene);

  // A path for a walking `agent` from `start` to `goal` (metres, world
  // frame) in a scene returned by SetScene. An unreachable goal is not an
  // error: the path is then partial.
  Result<Path> PlanPath(const std::string& scene_id, const Vec3& start, const Vec3& goal,
                        const Agent& agent = {});

  struct Impl;

 private:
  explicit Client(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The library's version, "MAJOR.MINOR.PATCH" (e.g. "0.1.0"); equals
// SAMP_CLIENT_VERSION of the headers it was built with.
SAMP_CLIENT_EXPORT const char* Version();

}  // namespace samp::client

#endif  // SAMP_CLIENT_CLIENT_H_
