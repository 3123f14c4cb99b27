#include "studio/room_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/base/status_macros.h"
#include "core/scene/object_category.h"
#include "studio/parametric/furniture.h"
#include "studio/parametric/library.h"

namespace samp::studio {
namespace {

using geometry::Vec3;

constexpr char kMagic[] = "samp-room 1";
// A piece's scale per axis (ScaleTarget's range, studio/augment.h).
constexpr float kMinPieceScale = 0.5f, kMaxPieceScale = 2.0f;

// Enough digits that every float reads back as itself.
std::string Num(float value) { return absl::StrFormat("%.9g", value); }

// The world-space box of a shell object, or an error if its mesh is not one.
absl::StatusOr<geometry::Aabb> ShellBox(const scene::ObjectInput& input) {
  geometry::Aabb box;
  for (const Vec3& v : input.local_mesh.vertices) box.Extend(input.pose * v);
  bool corners = input.local_mesh.vertices.size() == 8;
  for (const Vec3& v : input.local_mesh.vertices) {
    const Vec3 w = input.pose * v;
    for (int a = 0; a < 3 && corners; ++a) {
      corners = std::abs(w[a] - box.min[a]) < 1e-6f || std::abs(w[a] - box.max[a]) < 1e-6f;
    }
  }
  if (!corners) {
    return absl::InvalidArgumentError(absl::StrCat(
        "room object '", input.id, "': neither a catalog piece of the room nor a box"));
  }
  return box;
}

absl::Status LineError(size_t line, absl::string_view field, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat("room file line ", line, ": ", field, ": ", what));
}

absl::Status ParseFloats(const std::vector<absl::string_view>& fields, size_t first, size_t count,
                         size_t line, absl::string_view field, float* out) {
  for (size_t i = 0; i < count; ++i) {
    if (!absl::SimpleAtof(fields[first + i], &out[i]) || !std::isfinite(out[i])) {
      return LineError(line, field, absl::StrCat("not a finite number: '", fields[first + i], "'"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::string> FormatRoomFile(const Room& room) {
  std::map<std::string, const RoomPiece*> pieces;
  for (const RoomPiece& p : room.interactables) pieces[p.id] = &p;
  for (const RoomPiece& p : room.clutter) pieces[p.id] = &p;
  std::string text = absl::StrCat(kMagic, "\n# room seed ", room.seed, "\nsize ", Num(room.width),
                                  " ", Num(room.depth), "\n");
  for (const scene::ObjectInput& input : room.inputs) {
    const std::string category(scene::CategoryName(input.category));
    auto piece = pieces.find(input.id);
    if (piece != pieces.end()) {
      const Vec3 t = piece->second->pose.translation();
      absl::StrAppend(&text, "piece ", input.id, " ", category, " ", piece->second->short_id, " ",
                      Num(t.x()), " ", Num(t.y()), " ", Num(t.z()), " ", Num(piece->second->yaw));
      const Vec3& scale = piece->second->scale;
      if (scale != Vec3::Ones()) {
        absl::StrAppend(&text, " ", Num(scale.x()), " ", Num(scale.y()), " ", Num(scale.z()));
      }
      absl::StrAppend(&text, "\n");
      continue;
    }
    SAMP_ASSIGN_OR_RETURN(const geometry::Aabb box, ShellBox(input));
    absl::StrAppend(&text, "box ", input.id, " ", category);
    for (int a = 0; a < 3; ++a) absl::StrAppend(&text, " ", Num(box.min[a]));
    for (int a = 0; a < 3; ++a) absl::StrAppend(&text, " ", Num(box.max[a]));
    absl::StrAppend(&text, "\n");
  }
  return text;
}

absl::Status WriteRoomFile(const Room& room, const std::string& path) {
  SAMP_ASSIGN_OR_RETURN(const std::string text, FormatRoomFile(room));
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.good()) return absl::InternalError(absl::StrCat(path, ": cannot write"));
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) return absl::InternalError(absl::StrCat(path, ": ", error.message()));
  return absl::OkStatus();
}

absl::StatusOr<std::vector<scene::ObjectInput>> ParseRoomFile(std::string_view text,
                                                              const furniture::Catalog& catalog,
                                                              const RoomFileLimits& limits) {
  if (text.size() > limits.max_bytes) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "room file: ", text.size(), " bytes, more than the limit of ", limits.max_bytes));
  }
  std::vector<scene::ObjectInput> inputs;
  bool magic = false, size = false;
  size_t line_number = 0;
  for (absl::string_view line : absl::StrSplit(absl::string_view(text.data(), text.size()), '\n')) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    if (!magic) {
      if (line != kMagic) {
        return LineError(line_number, "header", absl::StrCat("expected '", kMagic, "'"));
      }
      magic = true;
      continue;
    }
    const std::vector<absl::string_view> fields = absl::StrSplit(line, ' ');
    const absl::string_view kind = fields[0];
    if (kind == "size") {
      float wd[2];
      if (fields.size() != 3) return LineError(line_number, "size", "needs WIDTH DEPTH");
      SAMP_RETURN_IF_ERROR(ParseFloats(fields, 1, 2, line_number, "size", wd));
      size = true;
      continue;
    }
    if (kind != "box" && kind != "piece") {
      return LineError(line_number, "record", absl::StrCat("unknown '", kind, "'"));
    }
    if (fields.size() < 3) return LineError(line_number, kind, "needs ID CATEGORY ...");
    if (inputs.size() >= limits.max_objects) {
      return absl::ResourceExhaustedError(
          absl::StrCat("room file: more than ", limits.max_objects, " objects"));
    }
    scene::ObjectInput input;
    input.id = std::string(fields[1]);
    if (!scene::ParseCategory(std::string_view(fields[2].data(), fields[2].size()),
                              &input.category)) {
      return LineError(line_number, "category", absl::StrCat("unknown '", fields[2], "'"));
    }
    if (kind == "box") {
      if (fields.size() != 9) {
        return LineError(line_number, "box", "needs ID CATEGORY MINX MINY MINZ MAXX MAXY MAXZ");
      }
      float v[6];
      SAMP_RETURN_IF_ERROR(ParseFloats(fields, 3, 6, line_number, "box", v));
      const Vec3 min(v[0], v[1], v[2]), max(v[3], v[4], v[5]);
      if ((min.array() >= max.array()).any()) {
        return LineError(line_number, "box", "min must be below max on every axis");
      }
      input.local_mesh = scene::BoxMesh(min, max);
    } else {
      if (fields.size() != 8 && fields.size() != 11) {
        return LineError(line_number, "piece", "needs ID CATEGORY SHORT_ID X Y Z YAW [SX SY SZ]");
      }
      float v[4];
      SAMP_RETURN_IF_ERROR(ParseFloats(fields, 4, 4, line_number, "piece", v));
      float scale[3] = {1.0f, 1.0f, 1.0f};
      if (fields.size() == 11) {
        SAMP_RETURN_IF_ERROR(ParseFloats(fields, 8, 3, line_number, "scale", scale));
        for (float s : scale) {
          if (!(s >= kMinPieceScale && s <= kMaxPieceScale)) {
            return LineError(
                line_number, "scale",
                absl::StrCat("must be in [", kMinPieceScale, ", ", kMaxPieceScale, "], got ", s));
          }
        }
      }
      const std::string_view short_id(fields[3].data(), fields[3].size());
      if (parametric::ParsePieceId(short_id).has_value()) {
        // A generated piece: rebuilt from its id (studio/parametric).
        SAMP_ASSIGN_OR_RETURN(furniture::FurnitureItem item, parametric::ParametricItem(short_id));
        input.local_mesh = std::move(item.mesh);
      } else {
        const furniture::CatalogEntry* entry = catalog.Find(short_id);
        if (entry == nullptr) {
          return absl::NotFoundError(absl::StrCat("room file line ", line_number, ": short_id: '",
                                                  fields[3], "' is not in the catalog"));
        }
        SAMP_ASSIGN_OR_RETURN(input.local_mesh, catalog.LoadModel(*entry));
      }
      const Vec3 factors(scale[0], scale[1], scale[2]);
      for (Vec3& vertex : input.local_mesh.vertices) vertex = vertex.cwiseProduct(factors);
      input.pose = geometry::YawTranslation(v[3], Vec3(v[0], v[1], v[2]));
    }
    inputs.push_back(std::move(input));
  }
  if (!magic) return LineError(line_number, "header", absl::StrCat("expected '", kMagic, "'"));
  if (!size) return absl::InvalidArgumentError("room file: no size record");
  return inputs;
}

absl::StatusOr<std::vector<scene::ObjectInput>> ReadRoomFile(const std::string& path,
                                                             const furniture::Catalog& catalog,
                                                             const RoomFileLimits& limits) {
  std::error_code error;
  const uintmax_t bytes = std::filesystem::file_size(path, error);
  if (error) return absl::NotFoundError(absl::StrCat(path, ": ", error.message()));
  if (bytes > limits.max_bytes) {
    return absl::ResourceExhaustedError(
        absl::StrCat(path, ": ", bytes, " bytes, more than the limit of ", limits.max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) return absl::InternalError(absl::StrCat(path, ": cannot read"));
  absl::StatusOr<std::vector<scene::ObjectInput>> inputs =
      ParseRoomFile(text.str(), catalog, limits);
  if (!inputs.ok()) {
    return absl::Status(inputs.status().code(),
                        absl::StrCat(path, ": ", inputs.status().message()));
  }
  return inputs;
}

absl::StatusOr<std::unique_ptr<const scene::Scene>> LoadRoomScene(
    const std::string& path, const furniture::Catalog& catalog,
    const scene::SceneBuildOptions& options, const RoomFileLimits& limits) {
  absl::StatusOr<std::vector<scene::ObjectInput>> inputs = ReadRoomFile(path, catalog, limits);
  if (!inputs.ok()) return inputs.status();
  return scene::Scene::Build(*std::move(inputs), options);
}

}  // namespace samp::studio
