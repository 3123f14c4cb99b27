#include "tests/core/furniture/test_zip.h"

#include <zip.h>
#include <zlib.h>

#include "gtest/gtest.h"

namespace samp::furniture::testing {

void WriteZip(const std::string& path, const std::vector<ZipFileSpec>& files) {
  zipFile zip = zipOpen64(path.c_str(), APPEND_STATUS_CREATE);
  ASSERT_NE(zip, nullptr) << path;
  for (const ZipFileSpec& file : files) {
    zip_fileinfo info = {};
    const bool raw = file.corrupt_crc;
    const int method = (file.deflate && !raw) ? Z_DEFLATED : 0;
    ASSERT_EQ(zipOpenNewFileInZip2(zip, file.name.c_str(), &info, nullptr, 0, nullptr, 0, nullptr,
                                   method, Z_DEFAULT_COMPRESSION, raw ? 1 : 0),
              ZIP_OK)
        << file.name;
    ASSERT_EQ(zipWriteInFileInZip(zip, file.bytes.data(), static_cast<unsigned>(file.bytes.size())),
              ZIP_OK);
    if (raw) {
      const uLong right = crc32(0, reinterpret_cast<const Bytef*>(file.bytes.data()),
                                static_cast<uInt>(file.bytes.size()));
      ASSERT_EQ(zipCloseFileInZipRaw(zip, file.bytes.size(), right ^ 0x5A5A5A5Au), ZIP_OK);
    } else {
      ASSERT_EQ(zipCloseFileInZip(zip), ZIP_OK);
    }
  }
  ASSERT_EQ(zipClose(zip, nullptr), ZIP_OK);
}

std::string TempPath(const std::string& name) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "/samp_furniture_" + test->test_suite_name() + "_" + test->name() +
         "_" + name;
}

}  // namespace samp::furniture::testing
