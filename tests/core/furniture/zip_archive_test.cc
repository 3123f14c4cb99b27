#include "core/furniture/zip_archive.h"

#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/furniture/test_zip.h"

namespace samp::furniture {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::TempPath;
using testing::WriteZip;
using testing::ZipFileSpec;

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  ASSERT_TRUE(out.good()) << path;
}

TEST(ZipArchiveTest, ReadsStoredAndDeflatedFiles) {
  const std::string path = TempPath("a.zip");
  std::string big(200'000, 'x');
  for (size_t i = 0; i < big.size(); i += 7) big[i] = static_cast<char>('a' + i % 26);
  WriteZip(path, {{"dir/", ""}, {"dir/stored.txt", "hello", false}, {"big.bin", big, true}});
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path);
  ASSERT_TRUE(zip.ok()) << zip.status();
  EXPECT_THAT((*zip)->FileNames(), ElementsAre("big.bin", "dir/stored.txt"));
  EXPECT_TRUE((*zip)->Contains("dir/stored.txt"));
  EXPECT_FALSE((*zip)->Contains("dir/"));
  EXPECT_EQ((*zip)->DeclaredSize("big.bin"), big.size());

  absl::StatusOr<std::string> stored = (*zip)->ReadFile("dir/stored.txt");
  ASSERT_TRUE(stored.ok()) << stored.status();
  EXPECT_EQ(*stored, "hello");
  absl::StatusOr<std::string> deflated = (*zip)->ReadFile("big.bin");
  ASSERT_TRUE(deflated.ok()) << deflated.status();
  EXPECT_EQ(*deflated, big);
}

TEST(ZipArchiveTest, ReadsEmptyFile) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"empty", ""}});
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path);
  ASSERT_TRUE(zip.ok()) << zip.status();
  absl::StatusOr<std::string> bytes = (*zip)->ReadFile("empty");
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  EXPECT_EQ(*bytes, "");
}

TEST(ZipArchiveTest, MissingFileIsNotFound) {
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip =
      ZipArchive::Open(TempPath("does-not-exist.zip"));
  EXPECT_EQ(zip.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(zip.status().message(), HasSubstr("does-not-exist.zip"));
}

TEST(ZipArchiveTest, NonZipBytesAreInvalidArgument) {
  const std::string path = TempPath("not.zip");
  WriteBytes(path, "this is not a zip archive, just some text\n");
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path);
  EXPECT_EQ(zip.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(zip.status().message(), HasSubstr("not a zip"));
}

TEST(ZipArchiveTest, DirectoryIsInvalidArgument) {
  EXPECT_EQ(ZipArchive::Open(::testing::TempDir()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ZipArchiveTest, TruncatedArchiveIsInvalidArgument) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"a.txt", std::string(1000, 'a')}});
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = TempPath("truncated.zip");
  WriteBytes(truncated, bytes.substr(0, bytes.size() - 30));
  EXPECT_EQ(ZipArchive::Open(truncated).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ZipArchiveTest, UnknownEntryIsNotFound) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"a.txt", "a"}});
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path);
  ASSERT_TRUE(zip.ok()) << zip.status();
  EXPECT_EQ((*zip)->ReadFile("A.txt").status().code(), absl::StatusCode::kNotFound);
}

TEST(ZipArchiveTest, FileOverSizeLimitIsResourceExhausted) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"small", "1234"}, {"large", std::string(5000, 'z')}});
  ZipLimits limits;
  limits.max_file_bytes = 4096;
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path, limits);
  ASSERT_TRUE(zip.ok()) << zip.status();
  EXPECT_TRUE((*zip)->ReadFile("small").ok());
  absl::StatusOr<std::string> large = (*zip)->ReadFile("large");
  EXPECT_EQ(large.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(large.status().message(), HasSubstr("'large'"));
}

TEST(ZipArchiveTest, TooManyEntriesIsResourceExhausted) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"a", "1"}, {"b", "2"}, {"c", "3"}});
  ZipLimits limits;
  limits.max_entries = 2;
  EXPECT_EQ(ZipArchive::Open(path, limits).status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(ZipArchiveTest, LongNameIsResourceExhausted) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{std::string(40, 'n'), "1"}});
  ZipLimits limits;
  limits.max_name_bytes = 39;
  EXPECT_EQ(ZipArchive::Open(path, limits).status().code(), absl::StatusCode::kResourceExhausted);
  limits.max_name_bytes = 40;
  EXPECT_TRUE(ZipArchive::Open(path, limits).ok());
}

TEST(ZipArchiveTest, DuplicateEntryIsInvalidArgument) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"same", "1"}, {"same", "2"}});
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path);
  EXPECT_EQ(zip.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(zip.status().message(), HasSubstr("duplicate zip entry 'same'"));
}

TEST(ZipArchiveTest, CrcMismatchIsDataLoss) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"good", "fine"}, {"bad", "corrupted payload", false, true}});
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path);
  ASSERT_TRUE(zip.ok()) << zip.status();
  EXPECT_TRUE((*zip)->ReadFile("good").ok());
  absl::StatusOr<std::string> bad = (*zip)->ReadFile("bad");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(bad.status().message(), HasSubstr("CRC"));
}

TEST(ZipArchiveTest, ArchiveReplacedAfterOpenIsDataLoss) {
  const std::string path = TempPath("a.zip");
  WriteZip(path, {{"a.txt", "first version"}});
  absl::StatusOr<std::unique_ptr<const ZipArchive>> zip = ZipArchive::Open(path);
  ASSERT_TRUE(zip.ok()) << zip.status();
  WriteZip(path, {{"b.txt", "another file entirely"}});
  EXPECT_EQ((*zip)->ReadFile("a.txt").status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace samp::furniture
