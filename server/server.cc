#include "server/server.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "core/base/quote.h"
#include "core/base/read_file.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "grpc/grpc.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server.h"
#include "grpcpp/server_builder.h"
#include "server/frame_scheduler.h"
#include "server/malformed_request.h"
#include "server/motion_service.h"
#include "server/scene_store.h"
#include "server/session_store.h"
#include "server/tenants.h"
#include "server/worker_pool.h"

namespace samp::server {
namespace {

// The reflection plugin registers a process-wide factory that every later
// ServerBuilder uses; registering it twice would add the service twice.
void EnableReflectionOnce() {
  static const bool enabled = [] {
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    return true;
  }();
  (void)enabled;
}

void LogToStderr(const std::string& line) {
  // One write per line, so lines from several threads do not interleave;
  // bounded and escaped, since lines may quote what clients sent.
  const std::string with_newline = BoundedLine(line) + "\n";
  std::fwrite(with_newline.data(), 1, with_newline.size(), stderr);
  std::fflush(stderr);
}

FrameScheduler::Options SchedulerOptions(const ServerConfig& config) {
  FrameScheduler::Options options;
  options.motion_threads = config.motion_threads;
  options.compute_ahead = config.compute_ahead;
  options.max_streams = config.limits.max_streams;
  options.max_streams_per_connection = config.limits.max_streams_per_connection;
  options.max_streams_per_tenant = config.limits.max_streams_per_tenant;
  options.stall_timeout = absl::Seconds(config.stream_stall_seconds);
  return options;
}

// The listening port's credentials: TLS from the config's PEM files, or
// plaintext. Errors name the flag whose file is missing or unreadable.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ListeningCredentials(
    const ServerConfig& config) {
  if (config.tls_cert_file.empty()) return grpc::InsecureServerCredentials();
  // Certificate chains and keys are kilobytes.
  constexpr size_t kMaxPemBytes = 1u << 20;
  absl::StatusOr<std::string> cert =
      ReadSmallFile(config.tls_cert_file, "tls_cert_file", kMaxPemBytes);
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key =
      ReadSmallFile(config.tls_key_file, "tls_key_file", kMaxPemBytes);
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back({*std::move(key), *std::move(cert)});
  return grpc::SslServerCredentials(options);
}

}  // namespace

struct Server::Impl {
  Impl(const ServerConfig& c, Tenants t, ServerModels models)
      : config(c),
        tenants(std::move(t)),
        pool(c.worker_threads, c.worker_queue_size),
        store(c.scene_store_bytes),
        sessions(c.limits.max_sessions, c.limits.max_sessions_per_tenant,
                 absl::Seconds(c.session_ttl_seconds)),
        scheduler(SchedulerOptions(c), &sessions, LogToStderr),
        service(c.limits, &tenants, &store, &pool, &sessions, &scheduler, std::move(models),
                LogToStderr) {}

  const ServerConfig config;
  const Tenants tenants;
  // Declaration order is destruction order reversed: the gRPC server goes
  // first, then the service it calls, then what the service uses.
  WorkerPool pool;
  SceneStore store;
  SessionStore sessions;
  FrameScheduler scheduler;
  MotionService service;
  std::unique_ptr<grpc::Server> server;
  int port = 0;

  absl::Mutex mu;
  bool shutdown_started ABSL_GUARDED_BY(mu) = false;
  bool shutdown_done ABSL_GUARDED_BY(mu) = false;
};

absl::StatusOr<std::unique_ptr<Server>> Server::Start(const ServerConfig& config) {
  if (absl::Status valid = config.Validate(); !valid.ok()) return valid;
  absl::StatusOr<ServerModels> models = LoadServerModels(config);
  if (!models.ok()) return models.status();
  return Start(config, *std::move(models));
}

absl::StatusOr<std::unique_ptr<Server>> Server::Start(const ServerConfig& config,
                                                      ServerModels models) {
  if (absl::Status valid = config.Validate(); !valid.ok()) return valid;
  if (models.motion_net == nullptr) {
    return absl::InvalidArgumentError("models.motion_net: must not be null");
  }
  if (models.goal_net == nullptr) {
    return absl::InvalidArgumentError("models.goal_net: must not be null");
  }
  Tenants tenants;
  if (!config.tenants_file.empty()) {
    absl::StatusOr<Tenants> loaded = Tenants::FromFile(config.tenants_file);
    if (!loaded.ok()) return loaded.status();
    tenants = *std::move(loaded);
  }
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      ListeningCredentials(config);
  if (!credentials.ok()) return credentials.status();
  LogToStderr(absl::StrCat(config.tls_cert_file.empty() ? "plaintext" : "TLS", ", ",
                           tenants.enabled()
                               ? absl::StrCat(tenants.size(), " tenants (bearer tokens)")
                               : std::string("no tenants (every call admitted)")));
  if (tenants.enabled() && config.tls_cert_file.empty()) {
    LogToStderr(
        "warning: tenants' tokens travel in plaintext; give --tls_cert_file and "
        "--tls_key_file unless TLS ends in front of this server on a trusted network");
  }
  LogToStderr(absl::StrCat("MotionNet: ", models.motion_net->architecture().ParameterCount(),
                           " parameters, kernel ",
                           model::KernelIsaName(models.motion_net->kernel()), ", ",
                           config.motion_threads, " motion threads"));
  auto impl = std::make_unique<Impl>(config, std::move(tenants), std::move(models));

  grpc::EnableDefaultHealthCheckService(true);
  EnableReflectionOnce();
  grpc::ServerBuilder builder;
  const std::string address = absl::StrCat(config.host, ":", config.port);
  builder.AddListeningPort(address, *credentials, &impl->port);
  // gRPC sets SO_REUSEPORT by default, which would let a second server (a
  // stale process, a typo in a port) share the port and take half the calls.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(static_cast<int>(config.limits.max_message_bytes));
  // gRPC inflates a compressed request before it checks the message limit:
  // 1 MB of gzip can become 1 GB. Compressed requests are refused
  // (UNIMPLEMENTED, "Compression algorithm 'gzip' is disabled") when their
  // headers arrive, before any inflation; scenes are uploaded uncompressed.
  builder.SetCompressionAlgorithmSupportStatus(GRPC_COMPRESS_DEFLATE, false);
  builder.SetCompressionAlgorithmSupportStatus(GRPC_COMPRESS_GZIP, false);
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(MalformedRequestInterceptors());
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  builder.RegisterService(&impl->service);
  impl->server = builder.BuildAndStart();
  if (impl->server == nullptr || impl->port == 0) {
    if (impl->server != nullptr) impl->server->Shutdown();
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", address, " (address in use, or not a local address?)"));
  }
  grpc::HealthCheckServiceInterface* health = impl->server->GetHealthCheckService();
  health->SetServingStatus(kServiceName, true);
  health->SetServingStatus("", true);
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Server::~Server() { Shutdown(impl_->config.shutdown_grace_seconds); }

int Server::port() const { return impl_->port; }

void Server::Shutdown(double grace_seconds) {
  {
    absl::MutexLock lock(&impl_->mu);
    if (impl_->shutdown_started) {
      auto done = [this]() ABSL_SHARED_LOCKS_REQUIRED(impl_->mu) { return impl_->shutdown_done; };
      impl_->mu.Await(absl::Condition(&done));
      return;
    }
    impl_->shutdown_started = true;
  }
  // Load balancers and Watch-ing clients see NOT_SERVING first; the freeze
  // (HealthCheckServiceInterface::Shutdown) keeps it from flipping back.
  grpc::HealthCheckServiceInterface* health = impl_->server->GetHealthCheckService();
  health->SetServingStatus(kServiceName, false);
  health->SetServingStatus("", false);
  // Still serving: whoever routes by health has this long to move away.
  absl::SleepFor(absl::Seconds(impl_->config.shutdown_notice_seconds));
  health->Shutdown();
  // Streams run for minutes and their sessions die with this process, so
  // they end now (SESSION_CLOSED) rather than at the grace's end: the
  // clients learn at once that they must start over elsewhere.
  impl_->scheduler.Drain(absl::ZeroDuration());
  // New calls get UNAVAILABLE from here on; calls in flight get the grace
  // period, then are cancelled. Calls still queued for the pool finish with
  // CANCELLED at once; a build already running finishes first.
  const auto grace = std::chrono::duration_cast<std::chrono::system_clock::duration>(
      std::chrono::duration<double>(grace_seconds > 0 ? grace_seconds : 0));
  impl_->server->Shutdown(std::chrono::system_clock::now() + grace);
  // Every call is done now, so no stream is left to the loop.
  impl_->scheduler.Stop();
  // Every queued task has an answered or cancelled call now; draining runs
  // them (they see the cancellation and return).
  impl_->pool.Shutdown();
  {
    absl::MutexLock lock(&impl_->mu);
    impl_->shutdown_done = true;
  }
}

StreamStats Server::stream_stats() const { return impl_->scheduler.stats(); }

uint64_t Server::builds_abandoned() const { return impl_->service.builds_abandoned(); }

size_t Server::open_sessions() const { return impl_->sessions.size(); }

void Server::Wait() {
  absl::MutexLock lock(&impl_->mu);
  auto done = [this]() ABSL_SHARED_LOCKS_REQUIRED(impl_->mu) { return impl_->shutdown_done; };
  impl_->mu.Await(absl::Condition(&done));
}

}  // namespace samp::server
