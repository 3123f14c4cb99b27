// Tiny hand-built meshes and files for the core/scene tests.
#ifndef SAMP_TESTS_CORE_SCENE_TEST_MESHES_H_
#define SAMP_TESTS_CORE_SCENE_TEST_MESHES_H_

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/scene/mesh.h"

namespace samp::scene::testing {

// Normal of triangle `t` of `mesh` (not normalised).
inline Vec3 FaceNormal(const TriangleMesh& mesh, size_t t) {
  const auto& f = mesh.triangles[t];
  return (mesh.vertices[f[1]] - mesh.vertices[f[0]])
      .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
}

// An axis-aligned box with 8 shared corners and 12 triangles, all
// counter-clockwise seen from outside (scene::BoxMesh).
inline TriangleMesh Box(const Vec3& min, const Vec3& max) { return BoxMesh(min, max); }

// Hand-built furniture in the catalog's frame: metres, +Y up, standing on
// y = 0, the front toward +Z (backs and headboards toward -Z), symmetric
// left-right (in x).

// Appends the closed box [min, max].
inline void AddBox(TriangleMesh* mesh, const Vec3& min, const Vec3& max) {
  mesh->Append(BoxMesh(min, max));
}

// Four 4 cm legs under the footprint [x0, x1] x [z0, z1], up to `top`.
inline void AddLegs(TriangleMesh* mesh, float x0, float x1, float z0, float z1, float top) {
  constexpr float kLeg = 0.04f;
  for (float x : {x0, x1 - kLeg}) {
    for (float z : {z0, z1 - kLeg}) AddBox(mesh, Vec3(x, 0, z), Vec3(x + kLeg, top, z + kLeg));
  }
}

// A sofa 2.3 x 0.75 m: seat top at 0.45 m, a back 0.15 m thick to 0.85 m,
// arms 0.15 m wide to 0.65 m.
inline TriangleMesh BoxSofa() {
  TriangleMesh mesh;
  AddBox(&mesh, Vec3(-1.0f, 0.10f, -0.30f), Vec3(1.0f, 0.45f, 0.30f));
  AddBox(&mesh, Vec3(-1.15f, 0.10f, -0.45f), Vec3(1.15f, 0.85f, -0.30f));
  AddBox(&mesh, Vec3(-1.15f, 0.10f, -0.30f), Vec3(-1.0f, 0.65f, 0.30f));
  AddBox(&mesh, Vec3(1.0f, 0.10f, -0.30f), Vec3(1.15f, 0.65f, 0.30f));
  AddLegs(&mesh, -1.15f, 1.15f, -0.45f, 0.30f, 0.10f);
  return mesh;
}

// A chair 0.44 x 0.47 m: seat top at 0.45 m, a back 3 cm thick to 0.9 m.
inline TriangleMesh BoxChair() {
  TriangleMesh mesh;
  AddLegs(&mesh, -0.22f, 0.22f, -0.25f, 0.22f, 0.40f);
  AddBox(&mesh, Vec3(-0.22f, 0.40f, -0.22f), Vec3(0.22f, 0.45f, 0.22f));
  AddBox(&mesh, Vec3(-0.22f, 0.40f, -0.25f), Vec3(0.22f, 0.90f, -0.22f));
  return mesh;
}

// A bed 1.6 x 2.1 m: a mattress to 0.5 m, a headboard 5 cm thick to 1.0 m
// at -z and two pillows 12 cm high at the head.
inline TriangleMesh BoxBed() {
  TriangleMesh mesh;
  AddBox(&mesh, Vec3(-0.8f, 0.0f, -1.0f), Vec3(0.8f, 0.5f, 1.05f));
  AddBox(&mesh, Vec3(-0.8f, 0.0f, -1.05f), Vec3(0.8f, 1.0f, -1.0f));
  AddBox(&mesh, Vec3(-0.7f, 0.5f, -0.95f), Vec3(-0.1f, 0.62f, -0.6f));
  AddBox(&mesh, Vec3(0.1f, 0.5f, -0.95f), Vec3(0.7f, 0.62f, -0.6f));
  return mesh;
}

// A bed 1.6 x 2.1 m with nothing on it: both ends equally high.
inline TriangleMesh PlainBed() {
  return BoxMesh(Vec3(-0.8f, 0.0f, -1.05f), Vec3(0.8f, 0.5f, 1.05f));
}

// A backless square stool 0.36 x 0.36 m, seat top at 0.45 m.
inline TriangleMesh BoxStool() {
  TriangleMesh mesh;
  AddLegs(&mesh, -0.18f, 0.18f, -0.18f, 0.18f, 0.42f);
  AddBox(&mesh, Vec3(-0.18f, 0.42f, -0.18f), Vec3(0.18f, 0.45f, 0.18f));
  return mesh;
}

// A backless bench 1.6 x 0.4 m, seat top at 0.45 m.
inline TriangleMesh BoxBench() {
  TriangleMesh mesh;
  AddLegs(&mesh, -0.8f, 0.8f, -0.2f, 0.2f, 0.40f);
  AddBox(&mesh, Vec3(-0.8f, 0.40f, -0.2f), Vec3(0.8f, 0.45f, 0.2f));
  return mesh;
}

// The closed upright prism of a regular `sides`-gon of circumradius
// `radius` about the y axis, from y0 to y1 (first corner on +x).
inline TriangleMesh Prism(float radius, float y0, float y1, int sides) {
  TriangleMesh mesh;
  for (float y : {y0, y1}) {
    for (int k = 0; k < sides; ++k) {
      const float a = 2.0f * static_cast<float>(M_PI) * k / sides;
      mesh.vertices.emplace_back(radius * std::cos(a), y, radius * std::sin(a));
    }
  }
  mesh.vertices.emplace_back(0, y0, 0);
  mesh.vertices.emplace_back(0, y1, 0);
  const uint32_t n = static_cast<uint32_t>(sides), bottom = 2 * n, top = 2 * n + 1;
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t next = (k + 1) % n;
    // Counter-clockwise seen from outside; the corners run from +x toward +z.
    mesh.triangles.push_back({k, n + next, next});
    mesh.triangles.push_back({k, n + k, n + next});
    mesh.triangles.push_back({bottom, k, next});
    mesh.triangles.push_back({top, n + next, n + k});
  }
  return mesh;
}

// A backless round stool: a seat of radius 0.18 m (48 sides), top at
// 0.45 m, on a post.
inline TriangleMesh RoundStool() {
  TriangleMesh mesh = Prism(0.18f, 0.42f, 0.45f, 48);
  mesh.Append(Prism(0.03f, 0.0f, 0.42f, 12));
  return mesh;
}

// An L-shaped corner sofa 2.4 x 1.7 m: a seat along x with its back at -z,
// and a chaise along -x with its back at -x; both backs to 0.85 m.
inline TriangleMesh CornerSofa() {
  TriangleMesh mesh;
  AddBox(&mesh, Vec3(-1.05f, 0.0f, -0.7f), Vec3(1.2f, 0.45f, 0.0f));    // seat
  AddBox(&mesh, Vec3(-1.05f, 0.0f, 0.0f), Vec3(-0.35f, 0.45f, 0.85f));  // chaise
  AddBox(&mesh, Vec3(-1.2f, 0.0f, -0.85f), Vec3(1.2f, 0.85f, -0.7f));   // long back
  AddBox(&mesh, Vec3(-1.2f, 0.0f, -0.7f), Vec3(-1.05f, 0.85f, 0.85f));  // short back
  return mesh;
}

// The 4-byte-aligned little-endian GLB container around `json` and `bin`
// (`bin` empty: no BIN chunk).
inline std::string MakeGlb(std::string json, std::string bin) {
  while (json.size() % 4 != 0) json.push_back(' ');
  while (bin.size() % 4 != 0) bin.push_back('\0');
  std::string out;
  auto u32 = [&out](uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    out.append(b, 4);
  };
  const uint32_t total =
      static_cast<uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size()));
  out.append("glTF", 4);
  u32(2);
  u32(total);
  u32(static_cast<uint32_t>(json.size()));
  u32(0x4E4F534A);
  out += json;
  if (!bin.empty()) {
    u32(static_cast<uint32_t>(bin.size()));
    u32(0x004E4942);
    out += bin;
  }
  return out;
}

// Appends the raw little-endian bytes of `values`.
template <typename T>
void AppendRaw(std::string* out, std::initializer_list<T> values) {
  for (T v : values) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out->append(b, sizeof(T));
  }
}

}  // namespace samp::scene::testing

#endif  // SAMP_TESTS_CORE_SCENE_TEST_MESHES_H_
