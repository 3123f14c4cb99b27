#include "core/furniture/zip_archive.h"

#include <sys/stat.h>
#include <unzip.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace samp::furniture {
namespace {

// Owns an unzFile handle.
class UnzHandle {
 public:
  explicit UnzHandle(const std::string& path) : handle_(unzOpen64(path.c_str())) {}
  ~UnzHandle() {
    if (handle_ != nullptr) unzClose(handle_);
  }
  UnzHandle(const UnzHandle&) = delete;
  UnzHandle& operator=(const UnzHandle&) = delete;
  unzFile get() const { return handle_; }

 private:
  unzFile handle_;
};

// Closes the current file on scope exit unless Close() was called.
class CurrentFile {
 public:
  explicit CurrentFile(unzFile zip) : zip_(zip) {}
  ~CurrentFile() {
    if (open_) unzCloseCurrentFile(zip_);
  }
  CurrentFile(const CurrentFile&) = delete;
  CurrentFile& operator=(const CurrentFile&) = delete;
  void MarkOpen() { open_ = true; }
  int Close() {
    open_ = false;
    return unzCloseCurrentFile(zip_);
  }

 private:
  unzFile zip_;
  bool open_ = false;
};

}  // namespace

ZipArchive::~ZipArchive() = default;

absl::StatusOr<std::unique_ptr<const ZipArchive>> ZipArchive::Open(const std::string& path,
                                                                   const ZipLimits& limits) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    if (error == ENOENT || error == ENOTDIR) {
      return absl::NotFoundError(absl::StrCat("zip archive '", path, "' does not exist"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat("zip archive '", path, "' cannot be read: ", std::strerror(error)));
  }
  if (!S_ISREG(st.st_mode)) {
    return absl::InvalidArgumentError(absl::StrCat("'", path, "' is not a regular file"));
  }
  UnzHandle zip(path);
  if (zip.get() == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("'", path, "' is not a zip archive"));
  }
  unz_global_info64 global;
  if (unzGetGlobalInfo64(zip.get(), &global) != UNZ_OK) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", path, "': cannot read the zip central directory"));
  }
  if (global.number_entry > limits.max_entries) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("'%s' has %d entries, more than the limit of %d", path, global.number_entry,
                        limits.max_entries));
  }

  auto archive = std::unique_ptr<ZipArchive>(new ZipArchive());
  archive->path_ = path;
  archive->limits_ = limits;
  std::string name_buffer(limits.max_name_bytes + 1, '\0');
  uint64_t index = 0;
  for (int rc = unzGoToFirstFile(zip.get()); rc != UNZ_END_OF_LIST_OF_FILE;
       rc = unzGoToNextFile(zip.get()), ++index) {
    if (rc != UNZ_OK || index >= global.number_entry) {
      return absl::InvalidArgumentError(
          absl::StrFormat("'%s': malformed zip central directory at entry %d", path, index));
    }
    unz_file_info64 info;
    if (unzGetCurrentFileInfo64(zip.get(), &info, name_buffer.data(), name_buffer.size(), nullptr,
                                0, nullptr, 0) != UNZ_OK) {
      return absl::InvalidArgumentError(
          absl::StrFormat("'%s': cannot read zip entry %d", path, index));
    }
    if (info.size_filename > limits.max_name_bytes) {
      return absl::ResourceExhaustedError(
          absl::StrFormat("'%s': zip entry %d has a %d-byte name, more than the limit of %d", path,
                          index, info.size_filename, limits.max_name_bytes));
    }
    std::string name(name_buffer.data(), info.size_filename);
    if (name.empty() || name.find('\0') != std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrFormat("'%s': zip entry %d has an empty or NUL-containing name", path, index));
    }
    if (name.back() == '/') continue;  // a directory
    unz64_file_pos pos;
    if (unzGetFilePos64(zip.get(), &pos) != UNZ_OK) {
      return absl::InvalidArgumentError(
          absl::StrFormat("'%s': cannot locate zip entry %d", path, index));
    }
    EntryInfo entry{pos.pos_in_zip_directory, pos.num_of_file, info.uncompressed_size};
    if (!archive->entries_.emplace(name, entry).second) {
      return absl::InvalidArgumentError(
          absl::StrFormat("'%s': duplicate zip entry '%s'", path, name));
    }
  }
  return std::unique_ptr<const ZipArchive>(std::move(archive));
}

std::vector<std::string> ZipArchive::FileNames() const {
  std::vector<std::string> names;
  names.reserve(entries_.size());
  for (const auto& [name, entry] : entries_) names.push_back(name);
  return names;
}

bool ZipArchive::Contains(std::string_view name) const { return entries_.count(name) > 0; }

uint64_t ZipArchive::DeclaredSize(std::string_view name) const {
  const auto it = entries_.find(name);
  return it == entries_.end() ? 0 : it->second.uncompressed_size;
}

absl::StatusOr<std::string> ZipArchive::ReadFile(std::string_view std_name) const {
  // Debian's Abseil has its own string_view, which StrCat needs.
  const absl::string_view name(std_name.data(), std_name.size());
  const auto it = entries_.find(std_name);
  if (it == entries_.end()) {
    return absl::NotFoundError(absl::StrCat("'", path_, "' has no file '", name, "'"));
  }
  const EntryInfo& entry = it->second;
  if (entry.uncompressed_size > limits_.max_file_bytes) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("'%s' in '%s' has %d bytes, more than the limit of %d", name, path_,
                        entry.uncompressed_size, limits_.max_file_bytes));
  }
  auto data_loss = [&](absl::string_view why) {
    return absl::DataLossError(absl::StrCat("'", name, "' in '", path_, "': ", why));
  };
  UnzHandle zip(path_);
  if (zip.get() == nullptr) return data_loss("the archive can no longer be opened");
  const unz64_file_pos pos{entry.pos_in_zip_directory, entry.num_of_file};
  if (unzGoToFilePos64(zip.get(), &pos) != UNZ_OK) return data_loss("the entry moved");
  // The archive may have been replaced since Open: check the entry again.
  unz_file_info64 info;
  std::string current_name(limits_.max_name_bytes + 1, '\0');
  if (unzGetCurrentFileInfo64(zip.get(), &info, current_name.data(), current_name.size(), nullptr,
                              0, nullptr, 0) != UNZ_OK ||
      info.size_filename != name.size() ||
      current_name.compare(0, std_name.size(), std_name) != 0 ||
      info.uncompressed_size != entry.uncompressed_size) {
    return data_loss("the archive changed since it was opened");
  }
  if ((info.flag & 1u) != 0) {
    return absl::InvalidArgumentError(absl::StrCat("'", name, "' in '", path_, "' is encrypted"));
  }
  if (info.compression_method != 0 && info.compression_method != Z_DEFLATED) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "'%s' in '%s' uses compression method %d (only stored and deflate are supported)", name,
        path_, info.compression_method));
  }
  CurrentFile current(zip.get());
  if (unzOpenCurrentFile(zip.get()) != UNZ_OK) return data_loss("cannot open the entry");
  current.MarkOpen();

  std::string bytes(static_cast<size_t>(entry.uncompressed_size), '\0');
  size_t filled = 0;
  constexpr size_t kChunk = 1u << 20;
  while (filled < bytes.size()) {
    const unsigned want = static_cast<unsigned>(std::min(kChunk, bytes.size() - filled));
    const int got = unzReadCurrentFile(zip.get(), bytes.data() + filled, want);
    if (got < 0) return data_loss(absl::StrCat("read error ", got, " (corrupt data)"));
    if (got == 0) {
      return data_loss(absl::StrFormat("ends after %d of %d bytes", filled, bytes.size()));
    }
    filled += static_cast<size_t>(got);
  }
  char extra;
  if (unzReadCurrentFile(zip.get(), &extra, 1) != 0) {
    return data_loss("holds more bytes than its directory entry declares");
  }
  const int rc = current.Close();
  if (rc == UNZ_CRCERROR) return data_loss("CRC mismatch");
  if (rc != UNZ_OK) return data_loss(absl::StrCat("close error ", rc));
  return bytes;
}

}  // namespace samp::furniture
