// ParseCatalog: properties text -> catalog entries.
#include <string>

#include "core/furniture/catalog.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::furniture {
namespace {

using ::testing::HasSubstr;

// One complete entry, as Sweet Home 3D writes it.
std::string Entry(int n, const std::string& short_id, const std::string& extra = "") {
  const std::string i = std::to_string(n);
  return "id#" + i + "=Lib#" + short_id + "\n" +     //
         "name#" + i + "=Name " + short_id + "\n" +  //
         "category#" + i + "=Living room\n" +        //
         "tags#" + i + "=Blend Swap, Seat\n" +       //
         "icon#" + i + "=/lib/" + short_id + ".png\n" + "model#" + i + "=/lib/" + short_id + "/" +
         short_id + ".obj\n" +        //
         "width#" + i + "=166.9\n" +  //
         "depth#" + i + "=74.7\n" +   //
         "height#" + i + "=84.8\n" +  //
         "creator#" + i + "=Someone\n" + extra;
}

// Drops the line starting with `key=` from `text`.
std::string Without(std::string text, const std::string& key) {
  const size_t at = text.find(key + "=");
  EXPECT_NE(at, std::string::npos) << key;
  text.erase(at, text.find('\n', at) + 1 - at);
  return text;
}

// Replaces the value of `key`.
std::string With(std::string text, const std::string& key, const std::string& value) {
  const size_t at = text.find(key + "=");
  EXPECT_NE(at, std::string::npos) << key;
  const size_t begin = at + key.size() + 1;
  text.replace(begin, text.find('\n', at) - begin, value);
  return text;
}

TEST(ParseCatalogTest, ReadsEntriesInIndexOrderConvertingCentimetres) {
  const std::string text =
      "# header\nid=Lib\nname=Library\nversion=1.0\n" + Entry(2, "chair") + Entry(1, "sofa2");
  absl::StatusOr<std::vector<CatalogEntry>> entries = ParseCatalog(text);
  ASSERT_TRUE(entries.ok()) << entries.status();
  ASSERT_EQ(entries->size(), 2u);
  const CatalogEntry& e = (*entries)[0];
  EXPECT_EQ(e.index, 1);
  EXPECT_EQ(e.id, "Lib#sofa2");
  EXPECT_EQ(e.short_id, "sofa2");
  EXPECT_EQ(e.name, "Name sofa2");
  EXPECT_EQ(e.category, "Living room");
  EXPECT_EQ(e.tags, "Blend Swap, Seat");
  EXPECT_EQ(e.model, "lib/sofa2/sofa2.obj");
  EXPECT_EQ(e.creator, "Someone");
  EXPECT_FLOAT_EQ(e.width, 1.669f);
  EXPECT_FLOAT_EQ(e.depth, 0.747f);
  EXPECT_FLOAT_EQ(e.height, 0.848f);
  EXPECT_TRUE(e.model_rotation.isIdentity());
  EXPECT_EQ((*entries)[1].short_id, "chair");
  EXPECT_EQ((*entries)[1].index, 2);
}

TEST(ParseCatalogTest, OptionalFieldsMayBeAbsent) {
  std::string text = Without(Without(Entry(1, "a"), "tags#1"), "creator#1");
  absl::StatusOr<std::vector<CatalogEntry>> entries = ParseCatalog(text);
  ASSERT_TRUE(entries.ok()) << entries.status();
  EXPECT_EQ((*entries)[0].tags, "");
  EXPECT_EQ((*entries)[0].creator, "");
}

TEST(ParseCatalogTest, ModelPathWithoutLeadingSlashIsKept) {
  absl::StatusOr<std::vector<CatalogEntry>> entries =
      ParseCatalog(With(Entry(1, "a"), "model#1", "dir/a.obj"));
  ASSERT_TRUE(entries.ok()) << entries.status();
  EXPECT_EQ((*entries)[0].model, "dir/a.obj");
}

TEST(ParseCatalogTest, MissingRequiredFieldNamesEntryAndKey) {
  for (const std::string field : {"name", "category", "model", "width", "depth", "height"}) {
    const std::string text = Entry(1, "ok") + Without(Entry(7, "broken"), field + "#7");
    absl::StatusOr<std::vector<CatalogEntry>> entries = ParseCatalog(text);
    EXPECT_EQ(entries.status().code(), absl::StatusCode::kInvalidArgument) << field;
    EXPECT_THAT(entries.status().message(),
                HasSubstr("entry 7 ('Lib#broken'): " + field + "#7 is missing"))
        << field;
  }
}

TEST(ParseCatalogTest, MissingIdNamesEntryAndKey) {
  absl::StatusOr<std::vector<CatalogEntry>> entries = ParseCatalog(Without(Entry(3, "x"), "id#3"));
  EXPECT_EQ(entries.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(entries.status().message(), HasSubstr("entry 3: id#3 is missing"));
}

TEST(ParseCatalogTest, AnIndexSeenOnlyInOtherFieldsIsAnIncompleteEntry) {
  // A stray "width#9" must not be silently ignored: entry 9 lacks everything else.
  absl::StatusOr<std::vector<CatalogEntry>> entries = ParseCatalog(Entry(1, "a") + "width#9=10\n");
  EXPECT_EQ(entries.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(entries.status().message(), HasSubstr("entry 9: id#9 is missing"));
}

TEST(ParseCatalogTest, EmptyRequiredValueIsAnError) {
  absl::StatusOr<std::vector<CatalogEntry>> entries =
      ParseCatalog(With(Entry(1, "a"), "name#1", "  "));
  EXPECT_THAT(entries.status().message(), HasSubstr("name#1 is empty"));
}

TEST(ParseCatalogTest, MalformedSizesNameEntryAndKey) {
  for (const std::string value : {"abc", "-3", "0", "nan", "inf", "12cm", "1e9", ""}) {
    absl::StatusOr<std::vector<CatalogEntry>> entries =
        ParseCatalog(With(Entry(4, "t"), "depth#4", value));
    EXPECT_EQ(entries.status().code(), absl::StatusCode::kInvalidArgument) << value;
    EXPECT_THAT(entries.status().message(), HasSubstr("entry 4 ('Lib#t'): depth#4")) << value;
  }
}

TEST(ParseCatalogTest, UnsafeModelPathsAreRefused) {
  for (const std::string value :
       {"/", "/lib/../../etc/passwd", "lib//a.obj", "lib\\\\a.obj", "jar:file:/x.obj", "./a.obj"}) {
    absl::StatusOr<std::vector<CatalogEntry>> entries =
        ParseCatalog(With(Entry(1, "a"), "model#1", value));
    EXPECT_EQ(entries.status().code(), absl::StatusCode::kInvalidArgument) << value;
    EXPECT_THAT(entries.status().message(), HasSubstr("model#1")) << value;
  }
}

TEST(ParseCatalogTest, ReadsModelRotationRowMajor) {
  absl::StatusOr<std::vector<CatalogEntry>> entries =
      ParseCatalog(Entry(1, "a", "modelRotation#1=1 0 0 0 0 1 0 -1 0\n"));
  ASSERT_TRUE(entries.ok()) << entries.status();
  Eigen::Matrix3f expected;
  expected << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_TRUE((*entries)[0].model_rotation.isApprox(expected));
}

TEST(ParseCatalogTest, MalformedModelRotationIsAnError) {
  for (const std::string value :
       {"1 0 0 0 1 0 0 0", "1 0 0 0 1 0 0 0 x", "0 0 0 0 0 0 0 0 0", "1 0 0 0 1 0 0 0 1 0"}) {
    absl::StatusOr<std::vector<CatalogEntry>> entries =
        ParseCatalog(Entry(1, "a", "modelRotation#1=" + value + "\n"));
    EXPECT_EQ(entries.status().code(), absl::StatusCode::kInvalidArgument) << value;
    EXPECT_THAT(entries.status().message(), HasSubstr("modelRotation#1")) << value;
  }
}

TEST(ParseCatalogTest, DuplicateShortIdIsAnError) {
  absl::StatusOr<std::vector<CatalogEntry>> entries = ParseCatalog(Entry(1, "a") + Entry(2, "a"));
  EXPECT_EQ(entries.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(entries.status().message(), HasSubstr("repeats the short id 'a' of entry 1"));
}

TEST(ParseCatalogTest, KeysSweetHome3DNeverReadsAreIgnored) {
  absl::StatusOr<std::vector<CatalogEntry>> entries =
      ParseCatalog(Entry(1, "a") + "note#x=1\nwidth#01=5\n#width#2=5\n");
  ASSERT_TRUE(entries.ok()) << entries.status();
  EXPECT_EQ(entries->size(), 1u);
}

TEST(ParseCatalogTest, PropertiesErrorsPropagate) {
  EXPECT_THAT(ParseCatalog(Entry(1, "a") + "name#1=again\n").status().message(),
              HasSubstr("duplicate key 'name#1'"));
}

TEST(ParseCatalogTest, TooManyEntriesIsResourceExhausted) {
  CatalogLimits limits;
  limits.max_entries = 2;
  EXPECT_TRUE(ParseCatalog(Entry(1, "a") + Entry(2, "b"), limits).ok());
  EXPECT_EQ(ParseCatalog(Entry(1, "a") + Entry(2, "b") + Entry(3, "c"), limits).status().code(),
            absl::StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace samp::furniture
