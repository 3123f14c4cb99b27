// Read-only access to the files of a zip archive (minizip underneath), with
// every size bounded before anything is allocated by it.
#ifndef SAMP_CORE_FURNITURE_ZIP_ARCHIVE_H_
#define SAMP_CORE_FURNITURE_ZIP_ARCHIVE_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace samp::furniture {

struct ZipLimits {
  size_t max_entries = 100'000;       // [Limit: > 0] entries in the central directory
  size_t max_file_bytes = 64u << 20;  // [Limit: > 0] uncompressed bytes of one file
  size_t max_name_bytes = 1024;       // [Limit: > 0] length of one entry name
};

class ZipArchive {
 public:
  // Reads the central directory of the zip at `path`. Directory entries
  // (names ending in '/') are skipped.
  // Errors: NotFound (no such file), InvalidArgument (not a regular file, not
  // a zip, a malformed or duplicate entry name), ResourceExhausted (over
  // `limits.max_entries` or `limits.max_name_bytes`).
  static absl::StatusOr<std::unique_ptr<const ZipArchive>> Open(const std::string& path,
                                                                const ZipLimits& limits = {});
  ~ZipArchive();

  // Names of the files, sorted.
  std::vector<std::string> FileNames() const;
  bool Contains(std::string_view name) const;
  // Uncompressed size the directory declares; 0 if absent.
  uint64_t DeclaredSize(std::string_view name) const;

  // The uncompressed bytes of file `name` (exact, case-sensitive match).
  // Opens the archive afresh for each call, so concurrent calls are safe.
  // Errors: NotFound (no such entry), ResourceExhausted (declared size over
  // `limits.max_file_bytes`), InvalidArgument (encrypted entry or an
  // unsupported compression method), DataLoss (the archive changed or the
  // data is corrupt: inflate or CRC error, size mismatch).
  absl::StatusOr<std::string> ReadFile(std::string_view name) const;

  const std::string& path() const { return path_; }

 private:
  struct EntryInfo {
    uint64_t pos_in_zip_directory = 0;
    uint64_t num_of_file = 0;
    uint64_t uncompressed_size = 0;
  };
  ZipArchive() = default;

  std::string path_;
  ZipLimits limits_;
  std::map<std::string, EntryInfo, std::less<>> entries_;
};

}  // namespace samp::furniture

#endif  // SAMP_CORE_FURNITURE_ZIP_ARCHIVE_H_
