#include "core/scene/mesh_import.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/scene/test_meshes.h"

namespace samp::scene {
namespace {

using testing::AppendRaw;
using testing::FaceNormal;
using ::testing::HasSubstr;
using testing::MakeGlb;

absl::StatusOr<TriangleMesh> Import(MeshFormat format, std::string_view bytes,
                                    const ImportLimits& limits = {}) {
  return ImportMeshFile(format, bytes, limits);
}

void ExpectInvalid(const absl::StatusOr<TriangleMesh>& result, std::string_view message_part) {
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument) << result.status();
  EXPECT_THAT(result.status().message(), HasSubstr(std::string(message_part)));
}

void ExpectExhausted(const absl::StatusOr<TriangleMesh>& result) {
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kResourceExhausted) << result.status();
}

// ---------------------------------------------------------------- OBJ

TEST(ImportObjTest, FanTriangulatesPolygons) {
  const auto mesh = Import(MeshFormat::kObj,
                           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\n"
                           "f 1 2 3 4\nf 4 3 5\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  ASSERT_EQ(mesh->vertices.size(), 5u);
  ASSERT_EQ(mesh->triangles.size(), 3u);
  EXPECT_EQ(mesh->triangles[0], (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(mesh->triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(mesh->triangles[2], (std::array<uint32_t, 3>{3, 2, 4}));
  EXPECT_EQ(mesh->vertices[4], Vec3(0.5f, 2.0f, 0.0f));
}

TEST(ImportObjTest, IgnoresMaterialsTexturesNormalsAndPolylines) {
  const auto mesh = Import(MeshFormat::kObj,
                           "# exported\r\nmtllib a.mtl\r\no Sofa\r\n"
                           "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvt 0 0\r\nvt 1 0\r\nvt 0 1\r\n"
                           "vn 0 0 1\r\ng seat\r\nusemtl Fabric\r\ns 1\r\n"
                           "f 1/1/1\t2/2/1  3/3/1\r\nl 1 2\r\nf 1//1 2//1 3//1 # again\r\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->triangles.size(), 2u);
}

TEST(ImportObjTest, SkipsFacesWithFewerThanThreeVertices) {
  // Loose edges written as faces, as in the CC0 library's desk.obj.
  const auto mesh = Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nf 1 2 3\nf 3\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->triangles.size(), 1u);
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nf 1 2\n"), "no triangles");
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nf 1 3\n"), "out of range");
}

TEST(ImportObjTest, ResolvesNegativeIndicesRelativeToTheLastVertex) {
  const auto mesh = Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->triangles[0], (std::array<uint32_t, 3>{0, 1, 2}));
}

TEST(ImportObjTest, RejectsIndexOnePastTheLastVertex) {
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
                "OBJ line 4: face vertex index 4 out of range");
}

TEST(ImportObjTest, RejectsIndexZeroAndTooNegativeIndices) {
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "index 0");
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n"), "out of range");
}

TEST(ImportObjTest, RejectsMalformedFaceTokensInsteadOfTruncatingTheFace) {
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x3\n"),
                "'x3' does not start with an integer");
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n"),
                "does not start with an integer");
}

TEST(ImportObjTest, RejectsMalformedVertices) {
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0\nf 1 1 1\n"), "OBJ line 1: vertex needs 3");
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 1e\n"), "not a number");
}

TEST(ImportObjTest, RejectsNonFiniteCoordinates) {
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 nan 0\n"), "non-finite");
  ExpectInvalid(Import(MeshFormat::kObj, "v inf 0 0\n"), "non-finite");
  // Finite as a double, infinite as a float.
  ExpectInvalid(Import(MeshFormat::kObj, "v 1e39 0 0\n"), "non-finite");
}

TEST(ImportObjTest, RejectsFilesWithoutTriangles) {
  ExpectInvalid(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\n"), "no triangles");
  ExpectInvalid(Import(MeshFormat::kObj, ""), "no triangles");
  ExpectInvalid(Import(MeshFormat::kObj, std::string("\x00\xff\x13garbage", 10)), "no triangles");
}

TEST(ImportObjTest, EnforcesVertexAndTriangleLimits) {
  ImportLimits limits;
  limits.max_vertices = 3;
  ExpectExhausted(Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\n", limits));
  limits = {};
  limits.max_triangles = 1;
  ExpectExhausted(
      Import(MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3 4\n", limits));
}

TEST(ImportTest, RejectsFilesOverTheByteLimitBeforeParsing) {
  ImportLimits limits;
  limits.max_file_bytes = 8;
  for (MeshFormat format :
       {MeshFormat::kObj, MeshFormat::kPly, MeshFormat::kOff, MeshFormat::kGlb}) {
    ExpectExhausted(Import(format, "123456789", limits));
  }
}

// The Sweet Home 3D CC0 library (Debian package sweethome3d-furniture),
// unpacked at configure time by tests/core/scene/CMakeLists.txt.
const std::string kLibraryRoot = SAMP_CC0_MODELS_DIR;

std::string ReadLibraryFile(const std::string& relative) {
  std::ifstream in(kLibraryRoot + "/" + relative, std::ios::binary);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ImportObjTest, ReadsTheSweetHome3dSofa) {
  const std::string bytes = ReadLibraryFile("sofa2/sofa2.obj");
  if (bytes.empty()) GTEST_SKIP() << kLibraryRoot << "/sofa2/sofa2.obj not present";
  const auto mesh = Import(MeshFormat::kObj, bytes);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  // 6138 `v` lines; 6585 triangles and 1961 quads (two triangles each).
  EXPECT_EQ(mesh->vertices.size(), 6138u);
  EXPECT_EQ(mesh->triangles.size(), 6585u + 2u * 1961u);
  const geometry::Aabb box = mesh->Bounds();
  EXPECT_NEAR(box.min.y(), 0.0f, 0.1f);  // centimetres, resting on y = 0
  EXPECT_GT(box.Size().x(), 100.0f);     // a sofa is wider than a metre
}

TEST(ImportObjTest, ReadsLibraryModelsThatContainPolylines) {
  const std::string bytes = ReadLibraryFile("pianoBench/pianoBench.obj");
  if (bytes.empty()) GTEST_SKIP() << kLibraryRoot << "/pianoBench not present";
  const auto mesh = Import(MeshFormat::kObj, bytes);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->vertices.size(), 9554u);
  EXPECT_GT(mesh->triangles.size(), 9104u);  // 9104 faces, some of them quads
}

TEST(ImportObjTest, ReadsEveryModelOfTheCc0Library) {
  const std::filesystem::path root = kLibraryRoot;
  if (!std::filesystem::is_directory(root)) GTEST_SKIP() << root << " not present";
  int models = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".obj") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const auto mesh = Import(MeshFormat::kObj, ss.str());
    EXPECT_TRUE(mesh.ok()) << entry.path() << ": " << mesh.status();
    ++models;
  }
  EXPECT_GT(models, 100);
}

// ---------------------------------------------------------------- OFF

TEST(ImportOffTest, ReadsAsciiOffWithCommentsAndColours) {
  const auto mesh = Import(MeshFormat::kOff,
                           "# a square\nCOFF\n\n4 2 0 # counts\n"
                           "0 0 0 255 0 0\n1 0 0 255 0 0\n1 1 0 0 255 0\n0 1 0 0 0 255\n"
                           "3 0 1 2\n3 0 2 3 0.5 0.5 0.5\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->vertices.size(), 4u);
  ASSERT_EQ(mesh->triangles.size(), 2u);
  EXPECT_EQ(mesh->triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
}

TEST(ImportOffTest, AcceptsCountsOnTheKeywordLineAndFanTriangulates) {
  const auto mesh = Import(MeshFormat::kOff, "OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->triangles.size(), 2u);
}

TEST(ImportOffTest, DividesHomogeneousCoordinates) {
  const auto mesh = Import(MeshFormat::kOff, "4OFF\n3 1 0\n2 0 0 2\n0 4 0 2\n0 0 6 2\n3 0 1 2\n");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->vertices[0], Vec3(1, 0, 0));
  EXPECT_EQ(mesh->vertices[2], Vec3(0, 0, 3));
}

TEST(ImportOffTest, RejectsHeadersClaimingMoreThanTheLimits) {
  ExpectExhausted(Import(MeshFormat::kOff, "OFF\n1000000000 1 0\n0 0 0\n"));
  ExpectExhausted(Import(MeshFormat::kOff, "OFF\n3 1000000000 0\n0 0 0\n"));
}

TEST(ImportOffTest, RejectsMalformedFaces) {
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  ExpectInvalid(Import(MeshFormat::kOff, head + "3 0 1 3\n"), "index 3 out of range");
  ExpectInvalid(Import(MeshFormat::kOff, head + "3 0 1 2.7\n"), "'2.7' is not a non-negative");
  ExpectInvalid(Import(MeshFormat::kOff, head + "3 0 1 -1\n"), "not a non-negative");
  ExpectInvalid(Import(MeshFormat::kOff, head + "1e30 0 1 2\n"), "vertex count");
  ExpectInvalid(Import(MeshFormat::kOff, head + "-1 0 1 2\n"), "vertex count");
  ExpectInvalid(Import(MeshFormat::kOff, head + "4 0 1 2\n"), "declares 4 vertices but lists 3");
  ExpectInvalid(Import(MeshFormat::kOff, head + "2 0 1\n"), "at least 3");
}

TEST(ImportOffTest, RejectsTruncatedAndNonOffInput) {
  ExpectInvalid(Import(MeshFormat::kOff, "OFF\n3 1 0\n0 0 0\n1 0 0\n"), "after 2 of 3 vertices");
  ExpectInvalid(Import(MeshFormat::kOff, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n"), "after 0 of 1");
  ExpectInvalid(Import(MeshFormat::kOff, "PLY\n3 1 0\n"), "OFF keyword");
  ExpectInvalid(Import(MeshFormat::kOff, "OFF BINARY\n"), "binary OFF");
  ExpectInvalid(Import(MeshFormat::kOff, "OFF\n3 x 0\n"), "counts");
  ExpectInvalid(Import(MeshFormat::kOff, "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no triangles");
}

TEST(ImportOffTest, RejectsNonFiniteCoordinates) {
  ExpectInvalid(Import(MeshFormat::kOff, "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
                "non-finite");
  ExpectInvalid(Import(MeshFormat::kOff, "4OFF\n3 1 0\n0 0 0 1\n1 0 0 0\n0 1 0 1\n3 0 1 2\n"),
                "non-finite");
}

// ---------------------------------------------------------------- PLY

constexpr char kAsciiPly[] =
    "ply\nformat ascii 1.0\ncomment a unit square\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

TEST(ImportPlyTest, ReadsAsciiPly) {
  const auto mesh = Import(MeshFormat::kPly, kAsciiPly);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->vertices.size(), 4u);
  ASSERT_EQ(mesh->triangles.size(), 2u);
  EXPECT_EQ(mesh->vertices[2], Vec3(1, 1, 0));
}

std::string BinaryPly(bool big_endian, float nan_or_value = 1.0f, int32_t last_index = 2) {
  std::string out = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar red\nproperty uchar green\n"
                    "property uchar blue\nelement face 1\n"
                    "property list uchar uint vertex_indices\nend_header\n";
  std::string data;
  auto add = [&](const auto& value) {
    std::string raw;
    AppendRaw(&raw, {value});
    if (big_endian) raw = std::string(raw.rbegin(), raw.rend());
    data += raw;
  };
  const float xyz[3][3] = {{0, 0, 0}, {nan_or_value, 0, 0}, {0, 2, 0}};
  for (const auto& v : xyz) {
    for (float c : v) add(c);
    for (int i = 0; i < 3; ++i) add(static_cast<uint8_t>(200));
  }
  add(static_cast<uint8_t>(3));
  for (int32_t i : {0, 1, last_index}) add(static_cast<uint32_t>(i));
  return out + data;
}

TEST(ImportPlyTest, ReadsBinaryPlyInBothByteOrders) {
  for (bool big : {false, true}) {
    const auto mesh = Import(MeshFormat::kPly, BinaryPly(big));
    ASSERT_TRUE(mesh.ok()) << "big_endian=" << big << ": " << mesh.status();
    ASSERT_EQ(mesh->vertices.size(), 3u);
    EXPECT_EQ(mesh->vertices[1], Vec3(1, 0, 0));
    EXPECT_EQ(mesh->vertices[2], Vec3(0, 2, 0));
    EXPECT_EQ(mesh->triangles.size(), 1u);
  }
}

TEST(ImportPlyTest, RejectsNaNAndOutOfRangeIndicesInBinaryData) {
  ExpectInvalid(Import(MeshFormat::kPly, BinaryPly(false, std::nanf(""))), "non-finite");
  ExpectInvalid(Import(MeshFormat::kPly, BinaryPly(false, 1.0f, 3)), "PLY face 0");
  ExpectInvalid(Import(MeshFormat::kPly, BinaryPly(true, 1.0f, -1)), "out of range");
}

TEST(ImportPlyTest, RejectsHeadersClaimingMoreThanTheLimits) {
  std::string ply = kAsciiPly;
  ply.replace(ply.find("vertex 4"), 8, "vertex 1000000000");
  ExpectExhausted(Import(MeshFormat::kPly, ply));
  ply = kAsciiPly;
  ply.replace(ply.find("face 1"), 6, "face 1000000000");
  ExpectExhausted(Import(MeshFormat::kPly, ply));
}

TEST(ImportPlyTest, RejectsHeadersClaimingMoreItemsThanTheDataHolds) {
  std::string ply = kAsciiPly;
  ply.replace(ply.find("vertex 4"), 8, "vertex 400");
  ExpectInvalid(Import(MeshFormat::kPly, ply), "more than the");
}

// CGAL sizes a list by its count before reading the entries: a count the
// data cannot hold is refused before CGAL sees it.
TEST(ImportPlyTest, RejectsListCountsLargerThanTheirEntries) {
  std::string ascii = kAsciiPly;
  ascii.replace(ascii.find("4 0 1 2 3"), 9, "200 0 1 2 3");
  ExpectInvalid(Import(MeshFormat::kPly, ascii), "it ends inside 'face' item 0");
  std::string binary = BinaryPly(false);
  binary[binary.size() - 13] = static_cast<char>(200);  // the face's uchar count, was 3
  ExpectInvalid(Import(MeshFormat::kPly, binary),
                "it ends inside 'face' item 0, property 'vertex_indices'");
  // A count that is not a number.
  ascii = kAsciiPly;
  ascii.replace(ascii.find("4 0 1 2 3"), 9, "x 0 1 2 3");
  ExpectInvalid(Import(MeshFormat::kPly, ascii), "not a whole number");
}

TEST(ImportPlyTest, RejectsHeadersThatCgalWouldMisread) {
  auto with = [](std::string_view from, std::string_view to) {
    std::string ply = kAsciiPly;
    ply.replace(ply.find(from), from.size(), to);
    return ply;
  };
  ExpectInvalid(Import(MeshFormat::kPly, with("list uchar int", "list int int")),
                "only uchar and ushort");
  ExpectInvalid(Import(MeshFormat::kPly, with("float x", "int x")), "float or double property 'x'");
  ExpectInvalid(Import(MeshFormat::kPly, with("float y", "fancy y")), "unknown type 'fancy'");
  ExpectInvalid(Import(MeshFormat::kPly, with("list uchar int", "list uchar float")),
                "vertex_indices");
  ExpectInvalid(Import(MeshFormat::kPly, with("element vertex 4\n",
                                              "property float w\n"
                                              "element vertex 4\n")),
                "property before any element");
  ExpectInvalid(Import(MeshFormat::kPly, "ply\nformat ascii 1.0\nelement vertex 1\n"),
                "no 'end_header' line");
  ExpectInvalid(Import(MeshFormat::kPly, with("element face 1\n",
                                              "element face 1\nproperty uchar red\n"
                                              "property uchar red\n")),
                "two properties named 'red'");
  ExpectInvalid(
      Import(MeshFormat::kPly,
             with("element face 1\nproperty list uchar int vertex_indices\n", "element face 1\n")),
      "needs a list property");
  ExpectInvalid(
      Import(MeshFormat::kPly, "ply\nformat ascii 1.0\nelement edge 1000000\nend_header\n1"),
      "no properties");
}

TEST(ImportPlyTest, RejectsTruncatedOrMistypedData) {
  std::string ply = kAsciiPly;
  ExpectInvalid(Import(MeshFormat::kPly, ply.substr(0, ply.size() - 4)), "does not match");
  std::string binary = BinaryPly(false);
  ExpectInvalid(Import(MeshFormat::kPly, binary.substr(0, binary.size() - 3)), "");
  ply.replace(ply.find("1 1 0"), 5, "1 x 0");
  ExpectInvalid(Import(MeshFormat::kPly, ply), "does not match");
}

TEST(ImportPlyTest, RejectsFilesThatAreNotPly) {
  ExpectInvalid(Import(MeshFormat::kPly, "OFF\n"), "does not start with 'ply'");
  ExpectInvalid(Import(MeshFormat::kPly, "ply\nformat utf16 1.0\nend_header\n"), "unknown format");
  ExpectInvalid(Import(MeshFormat::kPly, "ply\nformat ascii 1.0\nend_header\n"), "no vertices");
}

// ---------------------------------------------------------------- GLB

// One triangle (0,0,0) (1,0,0) (0,1,0), indexed by uint16; `nodes` is the
// JSON of the node array, which refers to mesh 0 and may add transforms.
std::string TriangleGlb(std::string_view nodes, std::string_view scene_nodes = "[0]",
                        std::string_view primitive_extra = "", int last_index = 2) {
  std::string bin;
  AppendRaw<float>(&bin, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  AppendRaw<uint16_t>(&bin, {0, 1, static_cast<uint16_t>(last_index), 0});
  const std::string json =
      std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":)") +
      std::string(scene_nodes) + R"(}],"nodes":)" + std::string(nodes) +
      R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1)" +
      std::string(primitive_extra) +
      R"(}]}],"buffers":[{"byteLength":44}],)"
      R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},)"
      R"({"buffer":0,"byteOffset":36,"byteLength":6}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
      R"({"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  return MakeGlb(json, bin);
}

TEST(ImportGlbTest, ReadsAnIndexedTriangle) {
  const auto mesh = Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0}])"));
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  ASSERT_EQ(mesh->vertices.size(), 3u);
  EXPECT_EQ(mesh->vertices[1], Vec3(1, 0, 0));
  EXPECT_EQ(mesh->triangles[0], (std::array<uint32_t, 3>{0, 1, 2}));
}

TEST(ImportGlbTest, AppliesNodeTransformsOfTheDefaultScene) {
  // Parent translates by (10, 0, 0); the child scales by 2 and holds the
  // mesh. Node 2 is not in the scene and must not be read.
  const auto mesh =
      Import(MeshFormat::kGlb,
             TriangleGlb(R"([{"children":[1],"translation":[10,0,0]},{"mesh":0,"scale":[2,2,2]},)"
                         R"({"mesh":0}])"));
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  ASSERT_EQ(mesh->vertices.size(), 3u);
  EXPECT_TRUE(mesh->vertices[0].isApprox(Vec3(10, 0, 0)));
  EXPECT_TRUE(mesh->vertices[1].isApprox(Vec3(12, 0, 0)));
  EXPECT_TRUE(mesh->vertices[2].isApprox(Vec3(10, 2, 0)));
}

TEST(ImportGlbTest, AppliesMatrixAndRotationTransforms) {
  // 90 degrees about +Z: (1,0,0) -> (0,1,0). Quaternion (x, y, z, w).
  const auto rotated = Import(
      MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0,"rotation":[0,0,0.70710678,0.70710678]}])"));
  ASSERT_TRUE(rotated.ok()) << rotated.status();
  EXPECT_TRUE(rotated->vertices[1].isApprox(Vec3(0, 1, 0), 1e-5f));
  // Column-major matrix translating by (0, 0, 5).
  const auto moved = Import(
      MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0,"matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,5,1]}])"));
  ASSERT_TRUE(moved.ok()) << moved.status();
  EXPECT_TRUE(moved->vertices[1].isApprox(Vec3(1, 0, 5)));
}

TEST(ImportGlbTest, MirroringNodeKeepsFacesPointingTheSameWayOut) {
  const auto plain = Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0}])"));
  const auto mirrored = Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0,"scale":[-1,1,1]}])"));
  ASSERT_TRUE(plain.ok() && mirrored.ok());
  // +Z normal stays +Z: the mirror in x reverses winding, and import undoes it.
  EXPECT_GT(FaceNormal(*plain, 0).z(), 0.0f);
  EXPECT_GT(FaceNormal(*mirrored, 0).z(), 0.0f);
}

TEST(ImportGlbTest, SkipsNonTrianglePrimitivesAndFailsIfNothingIsLeft) {
  ExpectInvalid(Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0}])", "[0]", R"(,"mode":1)")),
                "no TRIANGLES primitive");
}

TEST(ImportGlbTest, UsesRootNodesWhenThereIsNoScene) {
  std::string glb = TriangleGlb(R"([{"mesh":0,"translation":[0,3,0]}])");
  // Same byte length: replace the scene references with spaces.
  const std::string scene = R"("scene":0,"scenes":[{"nodes":[0]}],)";
  const size_t at = glb.find(scene);
  ASSERT_NE(at, std::string::npos);
  glb.replace(at, scene.size(), std::string(scene.size(), ' '));
  const auto mesh = Import(MeshFormat::kGlb, glb);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_TRUE(mesh->vertices[0].isApprox(Vec3(0, 3, 0)));
}

TEST(ImportGlbTest, RejectsIndexOutOfRange) {
  ExpectInvalid(Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0}])", "[0]", "", 3)),
                "out of range (3 positions)");
}

TEST(ImportGlbTest, RejectsAccessorsReadingPastTheirBufferView) {
  std::string glb = TriangleGlb(R"([{"mesh":0}])");
  const std::string count = R"("count":3,"type":"VEC3")";
  glb.replace(glb.find(count), count.size(), R"("count":4,"type":"VEC3")");
  ExpectInvalid(Import(MeshFormat::kGlb, glb), "reads past the end of its bufferView");
}

TEST(ImportGlbTest, RejectsNodeCyclesAndMissingReferences) {
  ExpectInvalid(Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0,"children":[0]}])")),
                "reached twice");
  ExpectInvalid(Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0}])", "[5]")),
                "node 5 does not exist");
  ExpectInvalid(Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":7}])")), "missing mesh 7");
}

TEST(ImportGlbTest, RejectsNonFiniteTransforms) {
  ExpectInvalid(Import(MeshFormat::kGlb, TriangleGlb(R"([{"mesh":0,"scale":[1e300,1e300,1]}])")),
                "non-finite");
}

TEST(ImportGlbTest, RejectsMalformedContainers) {
  const std::string good = TriangleGlb(R"([{"mesh":0}])");
  ExpectInvalid(Import(MeshFormat::kGlb, "glTF"), "too short");
  std::string bad = good;
  bad[0] = 'x';
  ExpectInvalid(Import(MeshFormat::kGlb, bad), "magic");
  ExpectInvalid(Import(MeshFormat::kGlb, good.substr(0, good.size() - 4)), "header says");
  // A BIN chunk length that overruns the file by its own 8-byte header.
  bad = good;
  const size_t bin_header = bad.size() - 44 - 8;
  const uint32_t overlong = 44 + 8;
  std::memcpy(&bad[bin_header], &overlong, 4);
  ExpectInvalid(Import(MeshFormat::kGlb, bad), "BIN chunk");
}

TEST(ImportGlbTest, RejectsDeeplyNestedJson) {
  std::string json = R"({"asset":{"version":"2.0"},"extras":)";
  json += std::string(1000, '[') + std::string(1000, ']') + "}";
  ExpectInvalid(Import(MeshFormat::kGlb, MakeGlb(json, "")), "nests deeper");
}

// The JSON's size and value count are bounded before tinygltf builds its
// tree (about 200 bytes a value): a chunk of small numbers would otherwise
// grow about 100-fold in memory.
TEST(ImportGlbTest, BoundsTheJsonChunkBeforeParsingIt) {
  ImportLimits limits;
  limits.max_glb_json_values = 1000;
  auto extras = [](int zeros) {
    std::string json = R"({"asset":{"version":"2.0"},"extras":[0)";
    for (int i = 1; i < zeros; ++i) json += ",0";
    return json + "]}";
  };
  // The outer object, "asset" and its object, "version", "2.0", "extras"
  // and its array: 7 values besides the zeros.
  const auto under = Import(MeshFormat::kGlb, MakeGlb(extras(1000 - 7), ""), limits);
  EXPECT_NE(under.status().code(), absl::StatusCode::kResourceExhausted) << under.status();
  const auto over = Import(MeshFormat::kGlb, MakeGlb(extras(1000 - 6), ""), limits);
  ExpectExhausted(over);
  EXPECT_THAT(over.status().message(), HasSubstr("1001 values"));
  // Strings count once, whatever they hold; bytes are bounded on their own.
  limits = ImportLimits();
  limits.max_glb_json_bytes = 1024;
  const auto long_string = Import(
      MeshFormat::kGlb,
      MakeGlb(R"({"asset":{"version":"2.0"},"extras":")" + std::string(2000, 'x') + R"("})", ""),
      limits);
  ExpectExhausted(long_string);
  EXPECT_THAT(long_string.status().message(), HasSubstr("JSON chunk is"));
}

TEST(ImportGlbTest, RefusesExternalBufferFiles) {
  const std::string json =
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":12,"uri":"/etc/hostname"}]})";
  ExpectInvalid(Import(MeshFormat::kGlb, MakeGlb(json, "")), "malformed glTF");
}

TEST(ImportGlbTest, RejectsInvalidJson) {
  ExpectInvalid(Import(MeshFormat::kGlb, MakeGlb("{\"asset\":", "")), "malformed glTF");
}

// ---------------------------------------------------------------- arrays

TEST(ImportTriangleArraysTest, BuildsTheMesh) {
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t indices[] = {0, 1, 2};
  const auto mesh = ImportTriangleArrays(positions, indices, {});
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->vertices[2], Vec3(0, 1, 0));
  EXPECT_EQ(mesh->triangles.size(), 1u);
}

TEST(ImportTriangleArraysTest, RejectsBadArraysNamingTheField) {
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t indices[] = {0, 1, 3};
  ExpectInvalid(ImportTriangleArrays(positions, indices, {}), "indices[2] = 3 is out of range");
  const float nan_positions[] = {0, 0, 0, 1, NAN, 0, 0, 1, 0};
  const uint32_t good[] = {0, 1, 2};
  ExpectInvalid(ImportTriangleArrays(nan_positions, good, {}), "positions[4] is not finite");
  ExpectInvalid(ImportTriangleArrays(absl::MakeConstSpan(positions, 8), good, {}),
                "not a multiple of 3");
  ExpectInvalid(ImportTriangleArrays(positions, absl::MakeConstSpan(good, 2), {}),
                "not a multiple of 3");
  ExpectInvalid(ImportTriangleArrays(positions, {}, {}), "no triangles");
  ImportLimits limits;
  limits.max_vertices = 2;
  ExpectExhausted(ImportTriangleArrays(positions, good, limits));
}

// ---------------------------------------------------------------- placement

TEST(MeshPlacementTest, ConvertsZUpCentimetresToYUpMetres) {
  MeshPlacement placement;
  placement.unit_scale = 0.01f;
  placement.up_axis = geometry::UpAxis::kZ;
  const Eigen::Affine3f t = LocalFromFile(placement);
  // 100 cm up along the file's +Z is 1 m up along +Y; the file's +Y points
  // away from the viewer (-Z).
  EXPECT_TRUE((t * Vec3(0, 0, 100)).isApprox(Vec3(0, 1, 0)));
  EXPECT_TRUE((t * Vec3(0, 100, 0)).isApprox(Vec3(0, 0, -1)));
  EXPECT_TRUE((t * Vec3(100, 0, 0)).isApprox(Vec3(1, 0, 0)));
}

TEST(MeshPlacementTest, ScalesPerAxisAfterTheUpAxisConversion) {
  MeshPlacement placement;
  placement.up_axis = geometry::UpAxis::kZ;
  placement.scale = Vec3(1, 3, 1);  // stretch the height
  EXPECT_TRUE((LocalFromFile(placement) * Vec3(0, 0, 1)).isApprox(Vec3(0, 3, 0)));
}

TEST(MeshPlacementTest, ValidatesEveryField) {
  MeshPlacement placement;
  EXPECT_TRUE(ValidatePlacement(placement).ok());
  placement.unit_scale = 0;
  EXPECT_THAT(ValidatePlacement(placement).message(), HasSubstr("unit_scale"));
  placement = {};
  placement.scale = Vec3(1, -1, 1);
  EXPECT_THAT(ValidatePlacement(placement).message(), HasSubstr("scale.y"));
  placement = {};
  placement.pose.translation().x() = NAN;
  EXPECT_THAT(ValidatePlacement(placement).message(), HasSubstr("pose"));
  placement = {};
  placement.pose.linear() *= 2.0f;
  EXPECT_THAT(ValidatePlacement(placement).message(), HasSubstr("pose is not a rotation"));
}

TEST(TransformedTest, MirrorReversesWindingSoNormalsStayOutward) {
  const TriangleMesh box = testing::Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  Eigen::Affine3f mirror = Eigen::Affine3f::Identity();
  mirror.linear() = Vec3(-1, 1, 1).asDiagonal();
  const TriangleMesh out = Transformed(box, mirror);
  const Vec3 centre = out.Bounds().Centre();
  for (size_t t = 0; t < out.triangles.size(); ++t) {
    const Vec3 face_centre =
        (out.vertices[out.triangles[t][0]] + out.vertices[out.triangles[t][1]] +
         out.vertices[out.triangles[t][2]]) /
        3.0f;
    EXPECT_GT(FaceNormal(out, t).dot(face_centre - centre), 0.0f) << "triangle " << t;
  }
  // Mirrored positions with the original winding would face inward.
  TriangleMesh unfixed = out;
  unfixed.triangles = box.triangles;
  const Vec3 c0 =
      (unfixed.vertices[unfixed.triangles[0][0]] + unfixed.vertices[unfixed.triangles[0][1]] +
       unfixed.vertices[unfixed.triangles[0][2]]) /
      3.0f;
  EXPECT_LT(FaceNormal(unfixed, 0).dot(c0 - centre), 0.0f);
}

}  // namespace
}  // namespace samp::scene
