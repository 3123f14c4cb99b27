// Writes small zip archives for the furniture tests (minizip's writer).
#ifndef SAMP_TESTS_CORE_FURNITURE_TEST_ZIP_H_
#define SAMP_TESTS_CORE_FURNITURE_TEST_ZIP_H_

#include <string>
#include <vector>

namespace samp::furniture::testing {

struct ZipFileSpec {
  std::string name;
  std::string bytes;
  bool deflate = true;
  // Stores the bytes raw with this CRC instead of the right one.
  bool corrupt_crc = false;
};

// Writes the archive to `path` (overwriting it); aborts the test on failure.
void WriteZip(const std::string& path, const std::vector<ZipFileSpec>& files);

// A fresh path under the test's temporary directory.
std::string TempPath(const std::string& name);

}  // namespace samp::furniture::testing

#endif  // SAMP_TESTS_CORE_FURNITURE_TEST_ZIP_H_
