#include "server/config.h"

#include <climits>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/model/kernel_isa.h"

namespace samp::server {
namespace {

absl::Status Positive(const char* field, size_t value) {
  if (value == 0) return absl::InvalidArgumentError(absl::StrCat(field, ": must be > 0, got 0"));
  return absl::OkStatus();
}

absl::Status InRange(const char* field, long long value, long long lo, long long hi) {
  if (value < lo || value > hi) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": must be in [", lo, ", ", hi, "], got ", value));
  }
  return absl::OkStatus();
}

}  // namespace

std::string DefaultModelsDir() { return SAMP_DEFAULT_MODELS_DIR; }

std::string ModelPath(const std::string& dir, const std::string& file) {
  if (dir.empty()) return file;
  if (dir.back() == '/') return absl::StrCat(dir, file);
  return absl::StrCat(dir, "/", file);
}

absl::Status ServerConfig::Validate() const {
  if (host.empty()) return absl::InvalidArgumentError("host: must not be empty");
  if (absl::Status s = InRange("port", port, 0, 65535); !s.ok()) return s;
  if (absl::Status s = InRange("worker_threads", worker_threads, 1, 256); !s.ok()) return s;
  if (absl::Status s = Positive("worker_queue_size", worker_queue_size); !s.ok()) return s;
  if (absl::Status s = Positive("scene_store_bytes", scene_store_bytes); !s.ok()) return s;
  if (!(shutdown_notice_seconds >= 0 && shutdown_notice_seconds <= 300)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "shutdown_notice_seconds: must be in [0, 300], got ", shutdown_notice_seconds));
  }
  if (!std::isfinite(shutdown_grace_seconds) || shutdown_grace_seconds < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "shutdown_grace_seconds: must be finite and >= 0, got ", shutdown_grace_seconds));
  }
  if (motionnet_path.empty())
    return absl::InvalidArgumentError("motionnet_path: must not be empty");
  if (goalnet_path.empty()) return absl::InvalidArgumentError("goalnet_path: must not be empty");
  if (absl::Status s = InRange("motion_threads", motion_threads, 1, 256); !s.ok()) return s;
  if (!motion_kernel.empty()) {
    if (absl::StatusOr<model::KernelIsa> isa = model::ParseKernelIsa(motion_kernel); !isa.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("motion_kernel: ", isa.status().message()));
    }
  }
  constexpr double kMaxTtl = 30 * 86400.0;
  if (!(session_ttl_seconds > 0 && session_ttl_seconds <= kMaxTtl)) {
    return absl::InvalidArgumentError(absl::StrCat("session_ttl_seconds: must be in (0, ", kMaxTtl,
                                                   "], got ", session_ttl_seconds));
  }
  if (!(stream_stall_seconds >= 0.1 && stream_stall_seconds <= 3600)) {
    return absl::InvalidArgumentError(
        absl::StrCat("stream_stall_seconds: must be in [0.1, 3600], got ", stream_stall_seconds));
  }
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        tls_cert_file.empty() ? "tls_cert_file" : "tls_key_file",
        ": TLS needs both tls_cert_file and tls_key_file (or neither, for plaintext)"));
  }
  if (!(limits.max_nav_build_seconds > 0 && limits.max_nav_build_seconds <= 3600)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "limits.max_nav_build_seconds: must be in (0, 3600], got ", limits.max_nav_build_seconds));
  }
  // gRPC takes the message size as an int.
  if (limits.max_message_bytes == 0 || limits.max_message_bytes > size_t{INT_MAX}) {
    return absl::InvalidArgumentError(absl::StrCat("limits.max_message_bytes: must be in [1, ",
                                                   INT_MAX, "], got ", limits.max_message_bytes));
  }
  const std::pair<const char*, size_t> sizes[] = {
      {"limits.max_objects", limits.max_objects},
      {"limits.max_file_bytes", limits.max_file_bytes},
      {"limits.max_object_triangles", limits.max_object_triangles},
      {"limits.max_scene_triangles", limits.max_scene_triangles},
      {"limits.max_occupancy_cells", limits.max_occupancy_cells},
      {"limits.max_nav_heightfield_cells", limits.max_nav_heightfield_cells},
      {"limits.max_agent_variants", limits.max_agent_variants},
      {"limits.max_nav_scene_columns", limits.max_nav_scene_columns},
      {"limits.max_nav_spans", limits.max_nav_spans},
      {"limits.max_nav_layer_work", limits.max_nav_layer_work},
      {"limits.max_sessions", limits.max_sessions},
      {"limits.max_streams", limits.max_streams},
      {"limits.max_streams_per_connection", limits.max_streams_per_connection},
      {"limits.max_sessions_per_tenant", limits.max_sessions_per_tenant},
      {"limits.max_streams_per_tenant", limits.max_streams_per_tenant},
  };
  for (const auto& [field, value] : sizes) {
    if (absl::Status s = Positive(field, value); !s.ok()) return s;
  }
  // The ranges Detour accepts (nav::PathLimits).
  if (absl::Status s =
          InRange("limits.max_path_search_nodes", limits.max_path_search_nodes, 4, 65535);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = InRange("limits.max_path_waypoints", limits.max_path_waypoints, 2, 65535);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = InRange("limits.max_frame_budget", limits.max_frame_budget, 1, INT_MAX);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = InRange("limits.max_goals", limits.max_goals, 1, kMaxGoalsLimit); !s.ok()) {
    return s;
  }
  return absl::OkStatus();
}

}  // namespace samp::server
