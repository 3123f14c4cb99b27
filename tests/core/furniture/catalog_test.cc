// Catalog: opening libraries and loading models, on small zips made here and
// on Debian's CC0 library when it is installed.
#include "core/furniture/catalog.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/furniture/test_zip.h"

namespace samp::furniture {
namespace {

using geometry::Vec3;
using ::testing::HasSubstr;
using testing::TempPath;
using testing::WriteZip;
using testing::ZipFileSpec;

// An axis-aligned box OBJ from `min` to `max`, as quads (the importer
// triangulates), with the statements a real OBJ carries around them.
std::string BoxObj(const Vec3& min, const Vec3& max) {
  std::string obj = "# box\nmtllib box.mtl\no box\n";
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string((i & 1) ? max.x() : min.x()) + " " +
           std::to_string((i & 2) ? max.y() : min.y()) + " " +
           std::to_string((i & 4) ? max.z() : min.z()) + "\n";
  }
  obj += "vn 0 0 1\nvt 0 0\nusemtl wood\ns off\n";
  obj += "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n";
  return obj;
}

std::string Properties(const std::string& model, const std::string& extra = "") {
  return "# test library\nid=Test\nname=Test library\n"
         "id#1=Test#box\nname#1=Box\ncategory#1=Misc\nmodel#1=" +
         model + "\nwidth#1=50\ndepth#1=80\nheight#1=30\n" + extra;
}

void ExpectBounds(const scene::TriangleMesh& mesh, const Vec3& min, const Vec3& max,
                  float tolerance) {
  const geometry::Aabb b = mesh.Bounds();
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(b.min[axis], min[axis], tolerance) << "axis " << axis;
    EXPECT_NEAR(b.max[axis], max[axis], tolerance) << "axis " << axis;
  }
}

TEST(CatalogTest, OpensSmallLibraryAndReadsItsFiles) {
  const std::string path = TempPath("lib.sh3f");
  const std::string obj = BoxObj(Vec3(0, 0, 0), Vec3(1, 1, 1));
  WriteZip(path, {{"PluginFurnitureCatalog.properties", Properties("/lib/box/box.obj")},
                  {"lib/box/box.obj", obj},
                  {"lib/box/box.mtl", "newmtl wood\n"}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  ASSERT_EQ((*catalog)->entries().size(), 1u);
  const CatalogEntry* box = (*catalog)->Find("box");
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->model, "lib/box/box.obj");
  EXPECT_EQ((*catalog)->Find("Test#box"), nullptr);
  EXPECT_EQ((*catalog)->Find("nope"), nullptr);
  absl::StatusOr<std::string> bytes = (*catalog)->ReadFile("lib/box/box.obj");
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  EXPECT_EQ(*bytes, obj);
  EXPECT_EQ((*catalog)->ReadFile("lib/box/other.obj").status().code(), absl::StatusCode::kNotFound);
}

TEST(CatalogTest, LoadModelRescalesPerAxisToCatalogSizeOnTheFloor) {
  const std::string path = TempPath("lib.sh3f");
  // Arbitrary units and an offset origin: only the catalog size matters.
  WriteZip(path, {{"PluginFurnitureCatalog.properties", Properties("/box.obj")},
                  {"box.obj", BoxObj(Vec3(10, 5, -3), Vec3(12, 6, 1))}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  absl::StatusOr<scene::TriangleMesh> mesh = (*catalog)->LoadModel(*(*catalog)->Find("box"));
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->triangles.size(), 12u);
  ExpectBounds(*mesh, Vec3(-0.25f, 0, -0.4f), Vec3(0.25f, 0.3f, 0.4f), 1e-6f);
}

TEST(CatalogTest, LoadModelAppliesModelRotationBeforeRescaling) {
  const std::string path = TempPath("lib.sh3f");
  // A Z-up tetrahedron: apex (0, 0, 2) above a base in the z = 0 plane.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 2\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  // (x, y, z) -> (x, z, -y): Z-up to Y-up.
  WriteZip(path, {{"PluginFurnitureCatalog.properties",
                   Properties("/t.obj", "modelRotation#1=1 0 0 0 0 1 0 -1 0\n")},
                  {"t.obj", obj}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  absl::StatusOr<scene::TriangleMesh> mesh = (*catalog)->LoadModel(*(*catalog)->Find("box"));
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  ExpectBounds(*mesh, Vec3(-0.25f, 0, -0.4f), Vec3(0.25f, 0.3f, 0.4f), 1e-6f);
  // The apex is the only vertex at the top.
  int at_top = 0;
  for (const Vec3& v : mesh->vertices) at_top += v.y() > 0.3f - 1e-5f;
  EXPECT_EQ(at_top, 1);
  // The base's +y corner (0, 1, 0) becomes the -z extreme.
  EXPECT_NEAR(mesh->vertices[2].z(), -0.4f, 1e-6f);
}

TEST(CatalogTest, FlatModelCannotBeScaled) {
  const std::string path = TempPath("lib.sh3f");
  WriteZip(path, {{"PluginFurnitureCatalog.properties", Properties("/flat.obj")},
                  {"flat.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\n"}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  absl::StatusOr<scene::TriangleMesh> mesh = (*catalog)->LoadModel(*(*catalog)->Find("box"));
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(), HasSubstr("flat along y"));
  EXPECT_THAT(mesh.status().message(), HasSubstr("'Test#box'"));
}

TEST(CatalogTest, MalformedModelErrorNamesTheEntry) {
  const std::string path = TempPath("lib.sh3f");
  WriteZip(path, {{"PluginFurnitureCatalog.properties", Properties("/bad.obj")},
                  {"bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n"}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  absl::StatusOr<scene::TriangleMesh> mesh = (*catalog)->LoadModel(*(*catalog)->Find("box"));
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(), HasSubstr("model of entry 1 ('Test#box')"));
}

TEST(CatalogTest, ModelOverFileLimitIsResourceExhausted) {
  const std::string path = TempPath("lib.sh3f");
  std::string obj = BoxObj(Vec3(0, 0, 0), Vec3(1, 1, 1));
  obj += std::string(4096, '#') + "\n";
  WriteZip(path, {{"PluginFurnitureCatalog.properties", Properties("/box.obj")}, {"box.obj", obj}});
  CatalogLimits limits;
  limits.zip.max_file_bytes = 2048;
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path, limits);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  EXPECT_EQ((*catalog)->LoadModel(*(*catalog)->Find("box")).status().code(),
            absl::StatusCode::kResourceExhausted);
}

TEST(CatalogTest, MissingFileIsNotFound) {
  EXPECT_EQ(Catalog::Open(TempPath("missing.sh3f")).status().code(), absl::StatusCode::kNotFound);
}

TEST(CatalogTest, NonZipBytesAreInvalidArgument) {
  const std::string path = TempPath("text.sh3f");
  std::ofstream(path, std::ios::binary) << Properties("/box.obj");
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  EXPECT_EQ(catalog.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(catalog.status().message(), HasSubstr("not a zip"));
}

TEST(CatalogTest, ZipWithoutCatalogIsInvalidArgument) {
  const std::string path = TempPath("lib.sh3f");
  WriteZip(path, {{"box.obj", BoxObj(Vec3(0, 0, 0), Vec3(1, 1, 1))}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  EXPECT_EQ(catalog.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(catalog.status().message(), HasSubstr("PluginFurnitureCatalog.properties"));
}

TEST(CatalogTest, ModelMissingFromZipNamesEntryAndKey) {
  const std::string path = TempPath("lib.sh3f");
  WriteZip(path, {{"PluginFurnitureCatalog.properties", Properties("/lib/gone.obj")}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  EXPECT_EQ(catalog.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(catalog.status().message(),
              HasSubstr("entry 1 ('Test#box'): model#1 'lib/gone.obj' is not in the library"));
}

TEST(CatalogTest, MalformedEntryNamesFileEntryAndKey) {
  const std::string path = TempPath("lib.sh3f");
  std::string text = Properties("/box.obj");
  text.replace(text.find("height#1=30"), 11, "height#1=tall");
  WriteZip(path, {{"PluginFurnitureCatalog.properties", text},
                  {"box.obj", BoxObj(Vec3(0, 0, 0), Vec3(1, 1, 1))}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  EXPECT_EQ(catalog.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(catalog.status().message(), HasSubstr("PluginFurnitureCatalog.properties"));
  EXPECT_THAT(catalog.status().message(), HasSubstr("entry 1 ('Test#box'): height#1"));
}

// Debian's CC0 library (package sweethome3d-furniture).
class Cc0LibraryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::ifstream(std::string(kDefaultCc0Library)).good()) return;
    absl::StatusOr<std::unique_ptr<Catalog>> catalog =
        Catalog::Open(std::string(kDefaultCc0Library));
    ASSERT_TRUE(catalog.ok()) << catalog.status();
    catalog_ = std::move(catalog).value().release();
  }
  static void TearDownTestSuite() {
    delete catalog_;
    catalog_ = nullptr;
  }
  void SetUp() override {
    if (catalog_ == nullptr) GTEST_SKIP() << kDefaultCc0Library << " is not installed";
  }
  static const Catalog* catalog_;
};
const Catalog* Cc0LibraryTest::catalog_ = nullptr;

TEST_F(Cc0LibraryTest, HasAllItsEntries) {
  EXPECT_EQ(catalog_->entries().size(), 175u);
  for (const char* id : {"sofa2", "sofa", "L_shaped_sofa", "bed2", "chair2", "oakTable"}) {
    EXPECT_NE(catalog_->Find(id), nullptr) << id;
  }
  const CatalogEntry* sofa2 = catalog_->Find("sofa2");
  ASSERT_NE(sofa2, nullptr);
  EXPECT_EQ(sofa2->id, "Blend Swap CC-0#sofa2");
  EXPECT_EQ(sofa2->name, "Sofa");
  EXPECT_EQ(sofa2->category, "Living room");
  EXPECT_EQ(sofa2->model, "blendswap-cc-0/sofa2/sofa2.obj");
  const CatalogEntry* iphone = catalog_->Find("iphone");
  ASSERT_NE(iphone, nullptr);
  EXPECT_FALSE(iphone->model_rotation.isIdentity());
}

TEST_F(Cc0LibraryTest, Sofa2LoadsAtItsCatalogSize) {
  const CatalogEntry* sofa2 = catalog_->Find("sofa2");
  ASSERT_NE(sofa2, nullptr);
  absl::StatusOr<scene::TriangleMesh> mesh = catalog_->LoadModel(*sofa2);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_GT(mesh->triangles.size(), 1000u);
  ExpectBounds(*mesh, Vec3(-1.669f / 2, 0, -0.747f / 2), Vec3(1.669f / 2, 0.848f, 0.747f / 2),
               1e-3f);
}

TEST_F(Cc0LibraryTest, EveryModelLoadsAtItsCatalogSize) {
  // These two OBJs hold 2-vertex "f" statements, which scene::ImportMeshFile
  // refuses; if it ever accepts them, they must load at their size too.
  const std::set<std::string> known_two_vertex_faces = {"desk", "kitchenaid"};
  for (const CatalogEntry& entry : catalog_->entries()) {
    absl::StatusOr<scene::TriangleMesh> mesh = catalog_->LoadModel(entry);
    if (!mesh.ok() && known_two_vertex_faces.count(entry.short_id)) {
      EXPECT_THAT(mesh.status().message(), HasSubstr("2 vertices")) << entry.short_id;
      continue;
    }
    ASSERT_TRUE(mesh.ok()) << mesh.status();
    const Vec3 size = mesh->Bounds().Size();
    const Vec3 expected(entry.width, entry.height, entry.depth);
    EXPECT_LT((size - expected).cwiseAbs().maxCoeff(), 1e-3f * std::max(1.0f, expected.maxCoeff()))
        << entry.short_id << ": " << size.transpose() << " vs " << expected.transpose();
    EXPECT_NEAR(mesh->Bounds().min.y(), 0.0f, 1e-5f) << entry.short_id;
    EXPECT_NEAR(mesh->Bounds().Centre().x(), 0.0f, 1e-4f) << entry.short_id;
    EXPECT_NEAR(mesh->Bounds().Centre().z(), 0.0f, 1e-4f) << entry.short_id;
  }
}

}  // namespace
}  // namespace samp::furniture
