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
#include <functional>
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

// ---------------------------------------------------------------------------
// Sessions and motion (see samp.v1 "Sessions and motion")
// ---------------------------------------------------------------------------

// Mirrors samp.v1.Action.
enum class Action { kIdle, kWalk, kRun, kSit, kLieDown };

// "idle", "walk", "run", "sit", "lie_down".
SAMP_CLIENT_EXPORT const char* ActionName(Action action);

// Where the pelvis rests for an interaction and which way the person faces.
struct Goal {
  Vec3 position;          // world, metres
  Vec3 forward{0, 0, 1};  // horizontal unit vector
};

// A character's start (see samp.v1.CreateSessionRequest).
struct SessionOptions {
  // Its y is the floor's; off the navigable floor (in furniture, against a
  // wall) the server moves it to the nearest navigable point within 1 m.
  Vec3 start_position;
  float start_heading = 0;  // [Units: rad] about +Y; 0 faces +Z
  uint64_t seed = 0;        // the character's random source
  // Standard deviation of MotionNet's latent code [Limit: 0 .. 10]; unset:
  // the server's default (0.1).
  std::optional<float> latent_sigma;
  Agent agent;  // the body the paths are planned for
};

// A session the server created and where its character stands (the start,
// moved onto the navigable floor when it lay off it).
struct SessionInfo {
  std::string session_id;
  Vec3 start_position;
};

// Commands, one per samp.v1.Command kind. Continue (the default) sends no
// command: the session goes on with what it was doing (stays seated after a
// reached sit; a new session idles).
struct Continue {};
struct Idle {};
// Walk or run freely in a world direction (horizontal; normalised by the
// server); no end condition.
struct Locomote {
  Vec3 direction{0, 0, 1};
  float speed = 0;  // [Units: m/s] 0: 1 (walk) or 3 (run)
  bool run = false;
};
// Walk (or run) along a planned path to a point on the floor.
struct GoTo {
  Vec3 target;
  bool run = false;
};
// Walk to an object along a planned path and sit or lie on it.
// When an interaction counts as reached (samp.v1.Command.ReachTolerance);
// 0 keeps the server's default (0.08 m, 15 degrees, 0.03 m).
struct ReachTolerance {
  float position = 0;        // [Units: m] pelvis to goal, horizontal
  float facing_degrees = 0;  // [Units: degrees]
  float penetration = 0;     // [Units: m] deepest joint inside furniture
};
struct Interact {
  std::string object_id;
  Action action = Action::kSit;  // kSit or kLieDown
  std::optional<Goal> goal;      // unset: sampled by the server's GoalNet
  ReachTolerance tolerance;
};
struct StandUp {};

struct Command {
  std::variant<Continue, Idle, Locomote, GoTo, Interact, StandUp> kind;
  // Motion time after which a task (GoTo, Interact, StandUp) fails
  // [Units: s] [Limit: 0 .. 3600]; 0: the server's default (60 s). A task
  // that makes no progress for 5 s of motion fails earlier.
  float time_budget_seconds = 0;
};

// Mirrors samp.v1.Pacing.
enum class Pacing {
  kRealTime,  // one frame every 1/30 s
  kAsFastAsPossible,
};

// The character's body, sent first on every stream. Joints are in the
// order of Frame's per-joint arrays; a parent precedes its children.
struct Skeleton {
  std::vector<std::string> joint_names;
  std::vector<int> parents;        // -1 for the root joint
  std::vector<Vec3> rest_offsets;  // from the parent, metres
};

// Mirrors samp.v1.Phase.
enum class Phase {
  kUnspecified,
  kIdle,
  kNavigating,
  kApproaching,
  kSittingDown,
  kSeated,
  kLyingDown,
  kLying,
  kStandingUp,
  kLocomoting,
};

// "idle", "navigating", ..., "locomoting"; "unspecified" otherwise.
SAMP_CLIENT_EXPORT const char* PhaseName(Phase phase);

// What the character is about to do, sent after the skeleton when the
// stream's command plans a route (GoTo, Interact).
struct TaskPlan {
  std::vector<Vec3> waypoints;    // start, corners, end; on the floor
  bool partial = false;           // the goal's floor cannot be reached
  std::optional<Goal> goal;       // Interact: the pelvis goal (given or sampled)
  Action action = Action::kIdle;  // Interact: kSit or kLieDown
};

// One pose, 1/30 s after the previous one.
struct Frame {
  double time = 0;                          // [Units: s] since the session was created
  Vec3 root_translation;                    // the root on the floor...
  Quaternion root_rotation;                 // ...facing its forward (+Z of this rotation)
  std::vector<Quaternion> local_rotations;  // per joint, relative to the parent
  std::vector<Vec3> global_positions;       // per joint, world (may be empty)
  std::vector<float> contacts;        // pelvis, right_wrist, left_wrist, right_ankle, left_ankle
  std::vector<float> action_weights;  // idle, walk, run, sit, lie_down
  Phase phase = Phase::kUnspecified;
};

// Mirrors samp.v1.EndReason.
enum class EndReason {
  kUnspecified,
  kBudgetExhausted,  // the frame budget was used up
  kTaskReached,
  kTaskFailed,     // see StreamEnd::detail
  kSessionClosed,  // CloseSession, or the server is shutting down
};

// "budget_exhausted", "task_reached", ...; "unspecified" otherwise.
SAMP_CLIENT_EXPORT const char* EndReasonName(EndReason reason);

struct StreamEnd {
  EndReason reason = EndReason::kUnspecified;
  std::string detail;  // for people, e.g. why a task failed
};

// One message of a stream in order: the Skeleton, then a TaskPlan (only
// when the command plans a route), then Frames.
using StreamEvent = std::variant<Skeleton, TaskPlan, Frame>;

// How a stream ended.
struct StreamSummary {
  // The server's last message. Left kUnspecified when `cancelled`.
  StreamEnd end;
  // The caller stopped the stream (callback returned false, or
  // FrameStream::Cancel) before the server's end arrived.
  bool cancelled = false;
  uint32_t frames = 0;  // frames received
};

struct ClientOptions {
  // Deadline of each call, from its start [Units: s] [Limit: 0.001 .. 86400,
  // values outside are clamped]. Covers
  // connecting too: an unreachable server fails with kUnavailable (or
  // kDeadlineExceeded) no later than this.
  // A stream (StepFrames, OpenFrameStream) gets this plus the time its frame
  // budget takes in real time (frame_budget / 30 s), whatever the pacing: a
  // stream of 900 frames with the default 30 s has 60 s in all. Reading
  // slower than that (a callback that blocks) ends the stream with
  // kDeadlineExceeded.
  double timeout_seconds = 30.0;
  // Largest request or response [Units: bytes]; keep it at or below the
  // server's --max_message_bytes. Values over 2 GiB are clamped.
  size_t max_message_bytes = 256u << 20;

  // Connect over TLS, verifying the server's certificate. Unset: plaintext.
  struct Tls {
    // PEM certificates the server's chain must lead to; empty: the system's
    // trusted roots.
    std::string root_certificates_pem;
    // The name the server's certificate must carry, when it is not the
    // address's host (e.g. the address is an IP, or 127.0.0.1 inside a pod);
    // empty: the address's host.
    std::string server_name;
  };
  std::optional<Tls> tls;
  // For a server with tenants: sent with every call as "authorization:
  // Bearer <token>". Empty: sent no token (a server with tenants then
  // answers kUnauthenticated). Send it over TLS only, unless the network
  // is trusted.
  std::string bearer_token;
};

class FrameStream;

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

  // A character standing idle at options.start_position in a scene returned
  // by SetScene; returns its session id and where it stands. Sessions
  // expire after the server's idle time. Errors: kNotFound for an unknown
  // scene, kInvalidArgument naming the field (a start outside the scene or
  // with no navigable floor within 1 m, a bad sigma).
  Result<SessionInfo> CreateSession(const std::string& scene_id, const SessionOptions& options);

  // Ends a session; a stream running on it ends with kSessionClosed.
  // Errors: kNotFound for an unknown (or expired, or closed) session.
  Result<std::monostate> CloseSession(const std::string& session_id);

  // `count` goals from GoalNet on the object `object_id` of the scene, for
  // `action` (kSit or kLieDown), drawn from `seed` (same seed, same goals).
  // Errors: kNotFound (scene, object), kInvalidArgument (an action the
  // object does not afford, count 0), kResourceExhausted (count over the
  // server's limit).
  Result<std::vector<Goal>> SampleGoals(const std::string& scene_id, const std::string& object_id,
                                        Action action, uint32_t count, uint64_t seed);

  // Runs `command` on the session (see Command; Continue sends none) for up
  // to `frame_budget` frames and calls `on_event` for each message in order,
  // on the calling thread, before this returns. Returning false from
  // `on_event` cancels the stream: the result is then a summary with
  // `cancelled` set, and the session stays usable (its character keeps the
  // last frame it produced; a new stream may be refused with
  // kFailedPrecondition for the moment the server takes to notice). Errors:
  // kNotFound (session), kInvalidArgument naming the field (e.g.
  // "command.interact.object_id"), kFailedPrecondition (another stream
  // drives the session), kDeadlineExceeded (see ClientOptions), and errors
  // that end the stream midway after some events were delivered.
  Result<StreamSummary> StepFrames(const std::string& session_id, const Command& command,
                                   uint32_t frame_budget, Pacing pacing,
                                   const std::function<bool(const StreamEvent&)>& on_event);

  // The same stream, pulled: see FrameStream. Never returns nullptr; errors
  // show up in FrameStream::Finish. The stream must not outlive this Client.
  std::unique_ptr<FrameStream> OpenFrameStream(const std::string& session_id,
                                               const Command& command, uint32_t frame_budget,
                                               Pacing pacing);

  struct Impl;

 private:
  explicit Client(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A StepFrames stream read one event at a time:
//
//   auto stream = client->OpenFrameStream(session, command, 300, Pacing::kRealTime);
//   while (std::optional<StreamEvent> event = stream->Next()) { ... }
//   Result<StreamSummary> summary = stream->Finish();
//
// Thread safety: one thread at a time calls Next and Finish; Cancel may be
// called from any thread. Destroying an unfinished stream cancels it.
class SAMP_CLIENT_EXPORT FrameStream {
 public:
  ~FrameStream();
  FrameStream(const FrameStream&) = delete;
  FrameStream& operator=(const FrameStream&) = delete;

  // Blocks for the next event; nullopt once the stream has ended (the
  // server's end, an error or a cancel): then call Finish.
  std::optional<StreamEvent> Next();

  // Stops the stream; Next then returns nullopt and Finish reports
  // `cancelled` (unless the server's end arrived first).
  void Cancel();

  // How the stream ended; reads and drops any events not yet taken by Next.
  // Call once.
  Result<StreamSummary> Finish();

  struct Impl;

 private:
  friend class Client;
  explicit FrameStream(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The library's version, "MAJOR.MINOR.PATCH" (e.g. "0.2.0"); equals
// SAMP_CLIENT_VERSION of the headers it was built with.
SAMP_CLIENT_EXPORT const char* Version();

}  // namespace samp::client

#endif  // SAMP_CLIENT_CLIENT_H_
