// glTF 2.0 binary (.glb) through tinygltf. tinygltf parses the JSON and
// copies the buffers; everything we then read (scene graph, accessors,
// buffer views) is validated here, because tinygltf 2.7 leaves index
// ranges, strides and offsets to the caller. Two checks run before tinygltf
// sees the bytes: the GLB chunk layout (its BIN chunk check ignores the
// 8-byte chunk header, so a crafted length reads past the input), the JSON
// nesting depth (it converts `extras` recursively) and the JSON's size and
// value count (its JSON tree and model take about 200 bytes per value: an
// unbounded chunk of small numbers grows about 100-fold in memory).
#include <tiny_gltf.h>

#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/base/quote.h"
#include "core/scene/mesh_import_internal.h"

namespace samp::scene::internal {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;
constexpr int kMaxJsonDepth = 64;
constexpr size_t kMaxCount = std::numeric_limits<size_t>::max();
constexpr size_t kMaxQuotedError = 256;  // bytes of tinygltf's message kept

uint32_t ReadU32(std::string_view bytes, size_t offset) {
  uint32_t v;
  std::memcpy(&v, bytes.data() + offset, 4);  // GLB is little-endian, as are our targets
  return v;
}

absl::Status CheckContainer(std::string_view bytes, const ImportLimits& limits) {
  if (bytes.size() < 20) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%d bytes is too short for a GLB header", bytes.size()));
  }
  if (ReadU32(bytes, 0) != kGlbMagic) {
    return absl::InvalidArgumentError("missing the 'glTF' magic (only binary glTF is accepted)");
  }
  if (ReadU32(bytes, 4) != 2) {
    return absl::InvalidArgumentError(
        absl::StrFormat("GLB version %d, only version 2 is supported", ReadU32(bytes, 4)));
  }
  const uint64_t length = ReadU32(bytes, 8);
  if (length != bytes.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("the header says %d bytes but %d were given", length, bytes.size()));
  }
  const uint64_t json_length = ReadU32(bytes, 12);
  if (ReadU32(bytes, 16) != kChunkJson || json_length == 0 || 20 + json_length > length) {
    return absl::InvalidArgumentError("the first chunk is not a JSON chunk within the file");
  }
  const uint64_t bin_header = 20 + json_length;
  if (bin_header < length) {
    if (bin_header + 8 > length) {
      return absl::InvalidArgumentError("truncated BIN chunk header");
    }
    const uint64_t bin_length = ReadU32(bytes, bin_header);
    if (ReadU32(bytes, bin_header + 4) != kChunkBin || bin_header + 8 + bin_length > length) {
      return absl::InvalidArgumentError("the second chunk is not a BIN chunk within the file");
    }
  }
  if (json_length > limits.max_glb_json_bytes) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "the JSON chunk is %d bytes, more than the limit of %d (geometry belongs in the BIN "
        "chunk)",
        json_length, limits.max_glb_json_bytes));
  }
  // Deeply nested JSON would recurse deeply inside tinygltf; every value
  // costs memory there. A value starts at a bracket, a quote (keys too) or
  // the first character of a number or literal.
  const std::string_view json = bytes.substr(20, json_length);
  int depth = 0;
  size_t values = 0;
  bool in_string = false, escaped = false, in_scalar = false;
  for (char c : json) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    const bool delimiter = c == '[' || c == '{' || c == ']' || c == '}' || c == ',' || c == ':' ||
                           c == '"' || c == ' ' || c == '\t' || c == '\n' || c == '\r';
    if (!delimiter) {
      values += !in_scalar;
      in_scalar = true;
      continue;
    }
    in_scalar = false;
    if (c == '"') {
      in_string = true;
      ++values;
    } else if (c == '[' || c == '{') {
      ++values;
      if (++depth > kMaxJsonDepth) {
        return absl::InvalidArgumentError(
            absl::StrFormat("the JSON nests deeper than %d levels", kMaxJsonDepth));
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  if (values > limits.max_glb_json_values) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("the JSON chunk holds %d values (numbers, strings, keys, arrays, "
                        "objects), more than the limit of %d (geometry belongs in the BIN chunk)",
                        values, limits.max_glb_json_values));
  }
  return absl::OkStatus();
}

// tinygltf callbacks: never touch the file system, never decode images.
bool NoFileExists(const std::string&, void*) { return false; }
std::string KeepPath(const std::string& path, void*) { return path; }
bool NoReadFile(std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
  if (err != nullptr) *err += "external file '" + path + "' refused: only embedded data is read\n";
  return false;
}
bool NoWriteFile(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

// A validated view of an accessor's elements.
struct AccessorView {
  const unsigned char* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  int component_type = 0;
};

absl::Status ViewAccessor(const tinygltf::Model& model, int index, int want_type,
                          std::initializer_list<int> component_types, size_t max_count,
                          AccessorView* view) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("accessor %d does not exist", index));
  }
  const tinygltf::Accessor& a = model.accessors[index];
  auto error = [index](std::string_view what) {
    return absl::InvalidArgumentError(absl::StrFormat("accessor %d %s", index, what));
  };
  if (a.sparse.isSparse) return error("is sparse (not supported)");
  if (a.type != want_type) return error("has the wrong element type");
  bool type_ok = false;
  for (int t : component_types) type_ok |= a.componentType == t;
  if (!type_ok) return error(absl::StrFormat("has unsupported component type %d", a.componentType));
  if (a.count == 0) return error("is empty");
  if (a.count > max_count) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("accessor %d has %d elements, over the limit", index, a.count));
  }
  if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= model.bufferViews.size()) {
    return error("has no valid bufferView");
  }
  const tinygltf::BufferView& bv = model.bufferViews[a.bufferView];
  if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model.buffers.size()) {
    return error("refers to a missing buffer");
  }
  const std::vector<unsigned char>& data = model.buffers[bv.buffer].data;
  if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset) {
    return error("has a bufferView outside its buffer");
  }
  // Every element takes at least a byte; this also keeps the span below
  // from overflowing.
  if (a.count > bv.byteLength) return error("reads past the end of its bufferView");
  const size_t component_bytes = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                                 : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                                                                                             : 4;
  const size_t element_bytes = component_bytes * (want_type == TINYGLTF_TYPE_VEC3 ? 3 : 1);
  // The spec bounds byteStride to 252; anything else is malformed.
  if (bv.byteStride != 0 && (bv.byteStride < element_bytes || bv.byteStride > 252)) {
    return error(absl::StrFormat("has an invalid byteStride %d", bv.byteStride));
  }
  const size_t stride = bv.byteStride != 0 ? bv.byteStride : element_bytes;
  const uint64_t span = static_cast<uint64_t>(a.count - 1) * stride + element_bytes;
  if (a.byteOffset > bv.byteLength || span > bv.byteLength - a.byteOffset) {
    return error("reads past the end of its bufferView");
  }
  view->data = data.data() + bv.byteOffset + a.byteOffset;
  view->count = a.count;
  view->stride = stride;
  view->component_type = a.componentType;
  return absl::OkStatus();
}

absl::Status NodeTransform(const tinygltf::Node& node, Eigen::Matrix4d* local) {
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) return absl::InvalidArgumentError("matrix needs 16 numbers");
    *local = Eigen::Map<const Eigen::Matrix4d>(node.matrix.data());  // column-major, as glTF
  } else {
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (!node.translation.empty()) {
      if (node.translation.size() != 3) {
        return absl::InvalidArgumentError("translation needs 3 numbers");
      }
      t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    }
    if (!node.rotation.empty()) {
      if (node.rotation.size() != 4) return absl::InvalidArgumentError("rotation needs 4 numbers");
      Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
      if (!(q.norm() > 1e-12)) return absl::InvalidArgumentError("rotation is a zero quaternion");
      t.rotate(q.normalized());
    }
    if (!node.scale.empty()) {
      if (node.scale.size() != 3) return absl::InvalidArgumentError("scale needs 3 numbers");
      t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    }
    *local = t.matrix();
  }
  if (!local->allFinite()) return absl::InvalidArgumentError("the transform is not finite");
  return absl::OkStatus();
}

absl::Status AddPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                          const Eigen::Matrix4d& world, MeshBuilder* builder) {
  const auto position = primitive.attributes.find("POSITION");
  if (position == primitive.attributes.end()) return absl::OkStatus();  // nothing to draw
  const ImportLimits& limits = builder->limits();
  AccessorView positions;
  absl::Status s =
      ViewAccessor(model, position->second, TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT},
                   limits.max_vertices - builder->vertex_count(), &positions);
  if (!s.ok()) return WithContext(s, "POSITION");

  AccessorView indices;
  size_t index_count = positions.count;
  if (primitive.indices >= 0) {
    s = ViewAccessor(model, primitive.indices, TINYGLTF_TYPE_SCALAR,
                     {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                     limits.max_triangles > kMaxCount / 3 ? kMaxCount : 3 * limits.max_triangles,
                     &indices);
    if (!s.ok()) return WithContext(s, "indices");
    index_count = indices.count;
  }
  if (index_count % 3 != 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%d indices is not a multiple of 3", index_count));
  }
  if (s = builder->ReserveTriangles(index_count / 3); !s.ok()) return s;

  const size_t base = builder->vertex_count();
  for (size_t i = 0; i < positions.count; ++i) {
    float p[3];
    std::memcpy(p, positions.data + i * positions.stride, sizeof(p));
    const Eigen::Vector4d w = world * Eigen::Vector4d(p[0], p[1], p[2], 1.0);
    if (s = builder->AddVertex(w.x(), w.y(), w.z()); !s.ok()) return s;
  }
  // A mirroring node transform turns counter-clockwise faces clockwise.
  const bool mirrored = world.topLeftCorner<3, 3>().determinant() < 0.0;
  uint64_t tri[3];
  for (size_t i = 0; i < index_count; ++i) {
    uint64_t index = i;
    if (primitive.indices >= 0) {
      const unsigned char* e = indices.data + i * indices.stride;
      if (indices.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
        index = e[0];
      } else if (indices.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        uint16_t v;
        std::memcpy(&v, e, 2);
        index = v;
      } else {
        uint32_t v;
        std::memcpy(&v, e, 4);
        index = v;
      }
      if (index >= positions.count) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "index %d = %d is out of range (%d positions)", i, index, positions.count));
      }
    }
    tri[i % 3] = base + index;
    if (i % 3 == 2) {
      if (mirrored) std::swap(tri[1], tri[2]);
      if (s = builder->AddPolygon(tri); !s.ok()) return s;
    }
  }
  return absl::OkStatus();
}

absl::Status AddScene(const tinygltf::Model& model, MeshBuilder* builder) {
  std::vector<int> roots;
  const int scene = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
  if (scene >= 0) {
    if (static_cast<size_t>(scene) >= model.scenes.size()) {
      return absl::InvalidArgumentError(absl::StrFormat("scene %d does not exist", scene));
    }
    roots = model.scenes[scene].nodes;
  } else {
    // No scene: every node that is nobody's child is a root.
    std::vector<char> is_child(model.nodes.size(), 0);
    for (const tinygltf::Node& node : model.nodes) {
      for (int child : node.children) {
        if (child >= 0 && static_cast<size_t>(child) < is_child.size()) is_child[child] = 1;
      }
    }
    for (size_t i = 0; i < model.nodes.size(); ++i) {
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }
  }

  struct Pending {
    int node;
    Eigen::Matrix4d parent;
  };
  std::vector<Pending> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
    stack.push_back({*it, Eigen::Matrix4d::Identity()});
  }
  // Each node is expanded at most once, so cycles and shared children
  // cannot make the walk (or the output) grow without bound.
  std::vector<char> visited(model.nodes.size(), 0);
  while (!stack.empty()) {
    const Pending item = stack.back();
    stack.pop_back();
    if (item.node < 0 || static_cast<size_t>(item.node) >= model.nodes.size()) {
      return absl::InvalidArgumentError(absl::StrFormat("node %d does not exist", item.node));
    }
    if (visited[item.node]) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "node %d is reached twice (a cycle, or a node with two parents)", item.node));
    }
    visited[item.node] = 1;
    const tinygltf::Node& node = model.nodes[item.node];
    Eigen::Matrix4d local;
    absl::Status s = NodeTransform(node, &local);
    if (!s.ok()) return WithContext(s, absl::StrFormat("node %d", item.node));
    const Eigen::Matrix4d world = item.parent * local;
    if (!world.allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrFormat("node %d: the accumulated transform is not finite", item.node));
    }
    if (node.mesh >= 0) {
      if (static_cast<size_t>(node.mesh) >= model.meshes.size()) {
        return absl::InvalidArgumentError(
            absl::StrFormat("node %d refers to missing mesh %d", item.node, node.mesh));
      }
      const tinygltf::Mesh& mesh = model.meshes[node.mesh];
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const tinygltf::Primitive& primitive = mesh.primitives[p];
        if (primitive.mode != TINYGLTF_MODE_TRIANGLES) continue;  // points, lines, strips
        s = AddPrimitive(model, primitive, world, builder);
        if (!s.ok()) return WithContext(s, absl::StrFormat("mesh %d primitive %d", node.mesh, p));
      }
    } else if (node.mesh < -1) {
      return absl::InvalidArgumentError(
          absl::StrFormat("node %d has mesh %d", item.node, node.mesh));
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
      stack.push_back({*it, world});
    }
  }
  return absl::OkStatus();
}

absl::Status ParseGlb(std::string_view bytes, const ImportLimits& limits, MeshBuilder* builder) {
  if (absl::Status s = CheckContainer(bytes, limits); !s.ok()) return s;
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) {
    return absl::ResourceExhaustedError("GLB files of 4 GiB or more are not supported");
  }
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&NoFileExists, &KeepPath, &NoReadFile, &NoWriteFile, nullptr});
  loader.SetImageLoader(&SkipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn,
                                     reinterpret_cast<const unsigned char*>(bytes.data()),
                                     static_cast<unsigned int>(bytes.size()));
  } catch (const std::exception& e) {
    // tinygltf reports some malformed inputs by letting std::vector::at or
    // the JSON library throw.
    return absl::InvalidArgumentError(
        absl::StrFormat("malformed glTF (%s)", BoundedLine(e.what(), kMaxQuotedError)));
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    // tinygltf's messages quote the file (names, URIs, JSON excerpts).
    return absl::InvalidArgumentError(
        absl::StrFormat("malformed glTF: %s", BoundedLine(err, kMaxQuotedError)));
  }
  return AddScene(model, builder);
}

}  // namespace

absl::StatusOr<TriangleMesh> ReadGlb(std::string_view bytes, const ImportLimits& limits) {
  MeshBuilder builder(limits);
  if (absl::Status s = ParseGlb(bytes, limits, &builder); !s.ok()) return WithContext(s, "glTF");
  absl::StatusOr<TriangleMesh> mesh = std::move(builder).Finish();
  if (!mesh.ok()) {
    return absl::InvalidArgumentError("glTF: the default scene has no TRIANGLES primitive");
  }
  return mesh;
}

}  // namespace samp::scene::internal
