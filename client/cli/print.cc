#include "client/cli/print.h"

#include "absl/strings/str_format.h"

namespace samp::cli {

std::string FormatVec3(const client::Vec3& v) {
  return absl::StrFormat("(%.3f, %.3f, %.3f)", v.x, v.y, v.z);
}

void PrintRepair(const client::RepairReport& r, std::ostream& out) {
  out << absl::StrFormat(
      "  %s: triangles %u -> %u, merged_vertices %u, degenerate_faces %u, duplicate_faces %u, "
      "flipped_faces %u, consistently_oriented %s\n",
      r.object_id, r.input_triangles, r.output_triangles, r.merged_vertices, r.degenerate_faces,
      r.duplicate_faces, r.flipped_faces, r.consistently_oriented ? "true" : "false");
}

void PrintSceneInfo(const client::SceneInfo& info, std::ostream& out) {
  out << "scene_id: " << info.scene_id << "\n"
      << "already_present: " << (info.already_present ? "true" : "false") << "\n"
      << "triangle_count: " << info.triangle_count << "\n"
      << "bounds: " << FormatVec3(info.bounds_min) << " .. " << FormatVec3(info.bounds_max) << "\n"
      << "interactable_objects: " << info.interactable_objects << "\n"
      << absl::StrFormat("build_seconds: %.3f\n", info.build_seconds)
      << "repairs: " << info.repairs.size() << "\n";
  for (const client::RepairReport& report : info.repairs) PrintRepair(report, out);
}

void PrintPath(const client::Path& path, std::ostream& out) {
  out << "waypoints: " << path.waypoints.size() << "\n";
  for (const client::Vec3& w : path.waypoints) out << "  " << FormatVec3(w) << "\n";
  out << absl::StrFormat("length: %.3f\n", path.length)
      << "partial: " << (path.partial ? "true" : "false") << "\n"
      << absl::StrFormat("goal_distance: %.3f\n", path.goal_distance);
}

void PrintError(const client::Error& error, std::ostream& out) {
  out << "error: " << client::ErrorCodeName(error.code) << ": " << error.message << "\n";
}

}  // namespace samp::cli
