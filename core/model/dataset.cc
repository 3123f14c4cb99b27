#include "core/model/dataset.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

#if !defined(__BYTE_ORDER__) || !defined(__ORDER_LITTLE_ENDIAN__)
#error "dataset.cc needs the compiler's byte-order macros"
#endif

namespace samp::model {

// ---------------------------------------------------------------------------
// Byte sources

namespace internal {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Reads exactly n bytes at offset. Errors: Internal / DataLoss with name().
  virtual absl::Status ReadAt(uint64_t offset, size_t n, char* out) const = 0;
  virtual const std::string& name() const = 0;
};

}  // namespace internal

namespace {

using internal::ByteSource;
using L = FeatureLayout;

// Debian's Abseil has its own string_view type.
absl::string_view A(std::string_view s) { return absl::string_view(s.data(), s.size()); }

class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::string bytes) : bytes_(std::move(bytes)) {}
  uint64_t size() const override { return bytes_.size(); }
  absl::Status ReadAt(uint64_t offset, size_t n, char* out) const override {
    if (offset > bytes_.size() || n > bytes_.size() - offset) {
      return absl::DataLossError(absl::StrCat(name_, ": read past the end"));
    }
    std::memcpy(out, bytes_.data() + offset, n);
    return absl::OkStatus();
  }
  const std::string& name() const override { return name_; }

 private:
  std::string bytes_;
  std::string name_ = "<memory>";
};

// pread keeps no file position, so concurrent reads need no lock.
class FileSource final : public ByteSource {
 public:
  static absl::StatusOr<std::unique_ptr<ByteSource>> Open(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      const int e = errno;
      const std::string message = absl::StrCat(path, ": cannot open: ", std::strerror(e));
      return e == ENOENT ? absl::NotFoundError(message) : absl::InternalError(message);
    }
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      return absl::InternalError(absl::StrCat(path, ": not a regular file"));
    }
    return std::unique_ptr<ByteSource>(new FileSource(fd, static_cast<uint64_t>(st.st_size), path));
  }
  ~FileSource() override { ::close(fd_); }
  uint64_t size() const override { return size_; }
  absl::Status ReadAt(uint64_t offset, size_t n, char* out) const override {
    while (n > 0) {
      const ssize_t got = ::pread(fd_, out, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) {
        return absl::InternalError(absl::StrCat(path_, ": read error: ", std::strerror(errno)));
      }
      if (got == 0) return absl::DataLossError(absl::StrCat(path_, ": unexpected end of file"));
      out += got;
      n -= static_cast<size_t>(got);
      offset += static_cast<uint64_t>(got);
    }
    return absl::OkStatus();
  }
  const std::string& name() const override { return path_; }

 private:
  FileSource(int fd, uint64_t size, std::string path)
      : fd_(fd), size_(size), path_(std::move(path)) {}
  int fd_;
  uint64_t size_;
  std::string path_;
};

// ---------------------------------------------------------------------------
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, the value zlib's
// crc32() gives), incremental so a streamed record can be summed as built.

// Eight tables, so the loop folds 8 bytes per step (a record is 13 KB; the
// byte-at-a-time loop made reading CRC-bound). Table k gives the CRC of a
// byte followed by k zero bytes.
using CrcTables = std::array<std::array<uint32_t, 256>, 8>;
constexpr CrcTables MakeCrcTables() {
  CrcTables t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (int k = 1; k < 8; ++k) {
    for (uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}
constexpr CrcTables kCrc = MakeCrcTables();

uint32_t Crc32(const char* data, size_t n) {
  const auto* p = reinterpret_cast<const unsigned char*>(data);
  uint32_t crc = 0xFFFFFFFFu;
  for (; n >= 8; n -= 8, p += 8) {
    const uint32_t lo =
        crc ^ (uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24);
    crc = kCrc[7][lo & 0xFFu] ^ kCrc[6][(lo >> 8) & 0xFFu] ^ kCrc[5][(lo >> 16) & 0xFFu] ^
          kCrc[4][lo >> 24] ^ kCrc[3][p[4]] ^ kCrc[2][p[5]] ^ kCrc[1][p[6]] ^ kCrc[0][p[7]];
  }
  for (; n > 0; --n, ++p) crc = kCrc[0][(crc ^ *p) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}
uint32_t Crc32(absl::string_view s) { return Crc32(s.data(), s.size()); }

// ---------------------------------------------------------------------------
// Little-endian encoding

void PutU8(std::string* out, uint8_t v) { out->push_back(static_cast<char>(v)); }
void PutU16(std::string* out, uint16_t v) {
  for (int i = 0; i < 2; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU64(std::string* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutF32s(std::string* out, const float* v, size_t n) {
  const size_t at = out->size();
  out->resize(at + 4 * n);
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(&(*out)[at], v, 4 * n);
#else
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &v[i], 4);
    for (int b = 0; b < 4; ++b) (*out)[at + 4 * i + b] = static_cast<char>((u >> (8 * b)) & 0xFF);
  }
#endif
}
void PutF32s(std::string* out, absl::Span<const float> v) { PutF32s(out, v.data(), v.size()); }

// Sequential little-endian reads from a buffer whose length the caller has
// already checked; an overrun sets !ok() and yields zeros, so a record is
// parsed first and checked once.
class Cursor {
 public:
  explicit Cursor(absl::string_view in) : in_(in) {}
  bool ok() const { return ok_; }
  size_t remaining() const { return ok_ ? in_.size() - pos_ : 0; }
  uint64_t Uint(int bytes) {
    if (!Need(bytes)) return 0;
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i)
      v |= uint64_t{static_cast<unsigned char>(in_[pos_ + i])} << (8 * i);
    pos_ += bytes;
    return v;
  }
  uint8_t U8() { return static_cast<uint8_t>(Uint(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Uint(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Uint(4)); }
  uint64_t U64() { return Uint(8); }
  void F32s(float* out, size_t n) {
    if (!Need(4 * n)) {
      std::fill(out, out + n, 0.0f);
      return;
    }
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    std::memcpy(out, in_.data() + pos_, 4 * n);
    pos_ += 4 * n;
#else
    for (size_t i = 0; i < n; ++i) {
      const uint32_t u = U32();
      std::memcpy(&out[i], &u, 4);
    }
#endif
  }
  absl::string_view Bytes(size_t n) {
    if (!Need(n)) return {};
    absl::string_view s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }

 private:
  bool Need(size_t n) {
    if (!ok_ || in_.size() - pos_ < n) ok_ = false;
    return ok_;
  }
  absl::string_view in_;
  size_t pos_ = 0;
  bool ok_ = true;
};

// ---------------------------------------------------------------------------
// Shared pieces of both formats

// File versions: the MotionNet format's 2 stores I as a grid index and
// the frame's root (version 1 stored I whole); the GoalNet format is at 1.
constexpr uint32_t kMotionVersion = 2;
constexpr uint32_t kGoalVersion = 1;
constexpr size_t kHeaderBytes = 64;
constexpr size_t kCrcBytes = 4;
constexpr char kMotionMagic[8] = {'S', 'A', 'M', 'P', 'M', 'O', 'T', 'N'};
constexpr char kGoalMagic[8] = {'S', 'A', 'M', 'P', 'G', 'O', 'A', 'L'};

constexpr uint64_t kFrameCap = uint64_t{1} << 26;
constexpr uint32_t kTableCap = uint32_t{1} << 24;

// MotionNet frame record: sequence, frame_in_sequence, X, Y, the grid
// index, the root frame (rotation column-major, then translation), CRC.
constexpr size_t kFrameFloats = 12;
constexpr size_t kMotionRecordBytes =
    4 + 4 + 4 * 2 * L::kMotionSize + 4 + 4 * kFrameFloats + kCrcBytes;  // 5,240
// The features the statistics cover: X, Y and I.
constexpr size_t kMotionFloats = 2 * L::kMotionSize + L::kInteractionSize;
// The grid section: a u32 count, the grids, a CRC of both.
constexpr size_t kGridBytes = 4 * L::kInteractionSize;
// GoalNet sample record: object, scale, grid, goal, CRC.
constexpr size_t kGoalFloats = 3 + L::kInteractionSize + L::kGoalNetGoalSize;
constexpr size_t kGoalRecordBytes = 4 + 4 * kGoalFloats + kCrcBytes;  // 8,236
// Statistics: the count, then mean and stddev per block, then the CRC.
constexpr size_t kMotionStatsBytes = 8 + 8 * kMotionFloats + kCrcBytes;
constexpr size_t kGoalStatsBytes = 8 + 8 * (L::kInteractionSize + L::kGoalNetGoalSize) + kCrcBytes;
// Table entries: id (u16 length + bytes), [object id], split u8, counts.
constexpr size_t kMotionEntryMin = 2 + 1 + 2 + 1 + 8 + 8;
constexpr size_t kMotionEntryMax = kMotionEntryMin - 1 + 2 * kMaxDatasetIdBytes;
constexpr size_t kGoalEntryMin = 2 + 1 + 1 + 8;
constexpr size_t kGoalEntryMax = kGoalEntryMin - 1 + kMaxDatasetIdBytes;

// Per-feature mean and deviation, accumulated in double around the first
// value seen (a shifted sum: no catastrophic cancellation for features with a
// large offset such as heights, and exactly zero variance for constants).
class RunningStats {
 public:
  explicit RunningStats(size_t n) : shift_(n), s1_(n), s2_(n) {}
  void Add(const float* v) {
    if (count_ == 0) {
      for (size_t i = 0; i < shift_.size(); ++i) shift_[i] = v[i];
    }
    for (size_t i = 0; i < shift_.size(); ++i) {
      const double d = static_cast<double>(v[i]) - shift_[i];
      s1_[i] += d;
      s2_[i] += d * d;
    }
    ++count_;
  }
  uint64_t count() const { return count_; }
  FeatureStats Finish() const {
    FeatureStats out;
    out.mean.resize(shift_.size());
    out.stddev.resize(shift_.size());
    for (size_t i = 0; i < shift_.size(); ++i) {
      if (count_ == 0) {
        out.mean[i] = 0.0f;
        out.stddev[i] = 1.0f;
        continue;
      }
      const double n = static_cast<double>(count_);
      const double m = s1_[i] / n;
      const double var = std::max(0.0, s2_[i] / n - m * m);
      out.mean[i] = static_cast<float>(shift_[i] + m);
      const float sd = static_cast<float>(std::sqrt(var));
      out.stddev[i] = sd < kMinStddev || !std::isfinite(sd) ? 1.0f : sd;
    }
    return out;
  }

 private:
  std::vector<double> shift_, s1_, s2_;
  uint64_t count_ = 0;
};

void PutStats(std::string* out, const FeatureStats& s) {
  PutF32s(out, s.mean.data(), s.mean.size());
  PutF32s(out, s.stddev.data(), s.stddev.size());
}

absl::Status ParseStats(Cursor* c, size_t n, absl::string_view what, FeatureStats* out) {
  out->mean.resize(n);
  out->stddev.resize(n);
  c->F32s(out->mean.data(), n);
  c->F32s(out->stddev.data(), n);
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(out->mean[i])) {
      return absl::InvalidArgumentError(absl::StrCat(what, ".mean[", i, "]: not finite"));
    }
    if (!std::isfinite(out->stddev[i]) || !(out->stddev[i] > 0.0f)) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, ".stddev[", i, "]: must be finite and > 0, got ", out->stddev[i]));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckId(absl::string_view id, bool may_be_empty, absl::string_view field) {
  if ((id.empty() && !may_be_empty) || id.size() > kMaxDatasetIdBytes) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": must have ", may_be_empty ? 0 : 1,
                                                   "..", kMaxDatasetIdBytes, " bytes, got ",
                                                   id.size()));
  }
  return absl::OkStatus();
}

// Finite everywhere; every fourth value (a cell's occupancy) in [0, 1].
template <typename NameFn>
absl::Status CheckValues(absl::Span<const float> v, absl::string_view prefix, NameFn name) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat(prefix, "[", i, "] (", name(static_cast<int>(i)), "): not finite"));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckGrid(absl::Span<const float> v, absl::string_view prefix) {
  SAMP_RETURN_IF_ERROR(CheckValues(v, prefix, InteractionFeatureName));
  for (int c = 0; c < L::kGridCells; ++c) {
    const int i = L::kInteraction.At(c, L::kCellOccupancy);
    if (!(v[i] >= 0.0f && v[i] <= 1.0f)) {
      return absl::InvalidArgumentError(absl::StrCat(
          prefix, "[", i, "] (", InteractionFeatureName(i), "): must be in [0, 1], got ", v[i]));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckSize(absl::Span<const float> v, int expected, absl::string_view field) {
  if (v.size() != static_cast<size_t>(expected)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": must have ", expected, " floats, got ", v.size()));
  }
  return absl::OkStatus();
}

// The fixed 64-byte header of both formats. Fields a format does not use
// are zero.
struct Header {
  uint64_t layout_hash = 0;
  uint32_t size_a = 0;  // MotionNet: X size; GoalNet: grid size
  uint32_t size_b = 0;  // MotionNet: Y size; GoalNet: goal size
  uint32_t size_c = 0;  // MotionNet: I size; GoalNet: 0
  uint32_t table_count = 0;
  uint64_t record_count = 0;
  uint64_t table_bytes = 0;
  uint32_t stats_bytes = 0;
};

std::string EncodeHeader(const char (&magic)[8], uint32_t version, const Header& h) {
  std::string out(magic, 8);
  PutU32(&out, version);
  PutU32(&out, kHeaderBytes);
  PutU64(&out, h.layout_hash);
  PutU32(&out, h.size_a);
  PutU32(&out, h.size_b);
  PutU32(&out, h.size_c);
  PutU32(&out, h.table_count);
  PutU64(&out, h.record_count);
  PutU64(&out, h.table_bytes);
  PutU32(&out, h.stats_bytes);
  PutU32(&out, Crc32(out));
  return out;
}

absl::StatusOr<Header> ReadHeader(const ByteSource& src, const char (&magic)[8],
                                  uint32_t expected_version, absl::string_view kind) {
  const std::string& name = src.name();
  if (src.size() < kHeaderBytes) {
    return absl::DataLossError(absl::StrCat(name, ": ", src.size(), " bytes, shorter than the ",
                                            kHeaderBytes, "-byte ", kind, " header"));
  }
  char bytes[kHeaderBytes];
  SAMP_RETURN_IF_ERROR(src.ReadAt(0, kHeaderBytes, bytes));
  Cursor c(absl::string_view(bytes, kHeaderBytes));
  if (c.Bytes(8) != absl::string_view(magic, 8)) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": not a ", kind, " (magic is not \"",
                                                   absl::string_view(magic, 8), "\")"));
  }
  const uint32_t version = c.U32();
  if (version != expected_version) {
    return absl::InvalidArgumentError(absl::StrCat(
        name, ": ", kind, " version ", version, " is not supported (only ", expected_version, ")"));
  }
  const uint32_t crc = [&] {
    Cursor t(absl::string_view(bytes + kHeaderBytes - kCrcBytes, kCrcBytes));
    return t.U32();
  }();
  if (crc != Crc32(bytes, kHeaderBytes - kCrcBytes)) {
    return absl::DataLossError(absl::StrCat(name, ": header checksum mismatch"));
  }
  const uint32_t header_bytes = c.U32();
  if (header_bytes != kHeaderBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": header_bytes must be ", kHeaderBytes, ", got ", header_bytes));
  }
  Header h;
  h.layout_hash = c.U64();
  h.size_a = c.U32();
  h.size_b = c.U32();
  h.size_c = c.U32();
  h.table_count = c.U32();
  h.record_count = c.U64();
  h.table_bytes = c.U64();
  h.stats_bytes = c.U32();
  SAMP_RETURN_IF_ERROR(CheckLayoutHash(h.layout_hash, name));
  return h;
}

absl::Status CheckSizeField(const std::string& name, absl::string_view field, uint64_t got,
                            uint64_t expected) {
  if (got != expected) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": ", field, " must be ", expected, ", got ", got));
  }
  return absl::OkStatus();
}

absl::Status CheckCount(const std::string& name, absl::string_view field, uint64_t got,
                        uint64_t limit) {
  if (got > limit) {
    return absl::ResourceExhaustedError(
        absl::StrCat(name, ": ", field, " ", got, " exceeds the limit ", limit));
  }
  return absl::OkStatus();
}

// Checks the section sizes against each other and the file, then returns the
// table bytes (CRC verified) and the statistics bytes (CRC verified).
struct Sections {
  std::string table;         // without its CRC
  std::string stats;         // without its CRC
  std::vector<float> grids;  // the MotionNet grid section's grids (CRC verified)
};
// `max_grids` > 0: the file ends with a grid section of at most that many
// grids (MotionNet version 2).
absl::StatusOr<Sections> ReadSections(const ByteSource& src, const Header& h, size_t record_bytes,
                                      size_t entry_min, size_t entry_max, size_t stats_bytes,
                                      uint32_t max_grids = 0) {
  const std::string& name = src.name();
  SAMP_RETURN_IF_ERROR(CheckSizeField(name, "stats_bytes", h.stats_bytes, stats_bytes));
  const uint64_t table_min = uint64_t{h.table_count} * entry_min + kCrcBytes;
  const uint64_t table_max = uint64_t{h.table_count} * entry_max + kCrcBytes;
  if (h.table_bytes < table_min || h.table_bytes > table_max) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": table_bytes ", h.table_bytes,
                                                   " impossible for ", h.table_count, " entries (",
                                                   table_min, "..", table_max, ")"));
  }
  // Counts are capped (2^26 records, 2^24 entries), so none of this overflows.
  const uint64_t records_end = kHeaderBytes + h.record_count * record_bytes;
  const uint64_t grids_at = records_end + h.table_bytes + stats_bytes;
  uint32_t grid_count = 0;
  if (max_grids > 0) {
    if (src.size() < grids_at + 4) {
      return absl::DataLossError(absl::StrCat(name, ": ", src.size(),
                                              " bytes, but the grid "
                                              "section starts at ",
                                              grids_at, " (truncated)"));
    }
    char count[4];
    SAMP_RETURN_IF_ERROR(src.ReadAt(grids_at, 4, count));
    grid_count = Cursor(absl::string_view(count, 4)).U32();
    SAMP_RETURN_IF_ERROR(CheckCount(name, "grid_count", grid_count, max_grids));
  }
  const uint64_t grid_section =
      max_grids > 0 ? 4 + uint64_t{grid_count} * kGridBytes + kCrcBytes : 0;
  const uint64_t expected = grids_at + grid_section;
  if (src.size() != expected) {
    return absl::DataLossError(
        absl::StrCat(name, ": ", src.size(), " bytes, but the header needs ", expected,
                     src.size() < expected ? " (truncated)" : " (trailing bytes)"));
  }
  Sections out;
  std::string crc(kCrcBytes, '\0');
  out.table.resize(h.table_bytes - kCrcBytes);
  SAMP_RETURN_IF_ERROR(src.ReadAt(records_end, out.table.size(), out.table.data()));
  SAMP_RETURN_IF_ERROR(src.ReadAt(records_end + out.table.size(), kCrcBytes, crc.data()));
  if (Cursor(crc).U32() != Crc32(out.table)) {
    return absl::DataLossError(absl::StrCat(name, ": table checksum mismatch"));
  }
  out.stats.resize(stats_bytes - kCrcBytes);
  const uint64_t stats_at = records_end + h.table_bytes;
  SAMP_RETURN_IF_ERROR(src.ReadAt(stats_at, out.stats.size(), out.stats.data()));
  SAMP_RETURN_IF_ERROR(src.ReadAt(stats_at + out.stats.size(), kCrcBytes, crc.data()));
  if (Cursor(crc).U32() != Crc32(out.stats)) {
    return absl::DataLossError(absl::StrCat(name, ": statistics checksum mismatch"));
  }
  if (max_grids > 0) {
    std::string bytes(grid_section - kCrcBytes, '\0');
    SAMP_RETURN_IF_ERROR(src.ReadAt(grids_at, bytes.size(), bytes.data()));
    SAMP_RETURN_IF_ERROR(src.ReadAt(grids_at + bytes.size(), kCrcBytes, crc.data()));
    if (Cursor(crc).U32() != Crc32(bytes)) {
      return absl::DataLossError(absl::StrCat(name, ": grid section checksum mismatch"));
    }
    Cursor c(absl::string_view(bytes).substr(4));
    out.grids.resize(uint64_t{grid_count} * L::kInteractionSize);
    c.F32s(out.grids.data(), out.grids.size());
    for (uint32_t g = 0; g < grid_count; ++g) {
      SAMP_RETURN_IF_ERROR(
          CheckGrid(absl::MakeConstSpan(out.grids.data() + uint64_t{g} * L::kInteractionSize,
                                        L::kInteractionSize),
                    absl::StrCat(name, ": grids[", g, "]")));
    }
  }
  return out;
}

// A frame as the record stores it: rotation column-major, translation.
void PutFrame(std::string* out, const geometry::Rigid& frame) {
  float v[kFrameFloats];
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) v[3 * c + r] = frame.linear()(r, c);
  }
  for (int r = 0; r < 3; ++r) v[9 + r] = frame.translation()(r);
  PutF32s(out, v, kFrameFloats);
}

geometry::Rigid ParseFrame(Cursor* c) {
  float v[kFrameFloats];
  c->F32s(v, kFrameFloats);
  geometry::Rigid frame = geometry::Rigid::Identity();
  for (int col = 0; col < 3; ++col) {
    for (int r = 0; r < 3; ++r) frame.linear()(r, col) = v[3 * col + r];
  }
  for (int r = 0; r < 3; ++r) frame.translation()(r) = v[9 + r];
  return frame;
}

// A frame's I from the grid table (grids x 2048): grid `grid` expressed
// in `frame`, or all zeros for kNoGrid. Precondition: the index is in the
// table.
void FrameInteraction(const std::vector<float>& grids, uint32_t grid, const geometry::Rigid& frame,
                      absl::Span<float> out) {
  if (grid == kNoGrid) {
    std::fill(out.begin(), out.end(), 0.0f);
    return;
  }
  ExpressGrid(
      absl::MakeConstSpan(grids.data() + uint64_t{grid} * L::kInteractionSize, L::kInteractionSize),
      frame, out);
}

// Finite, with an orthonormal right-handed rotation (to float noise).
bool IsRigid(const geometry::Rigid& frame) {
  if (!frame.matrix().allFinite()) return false;
  const Eigen::Matrix3f r = frame.linear();
  return (r.transpose() * r - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff() < 1e-3f &&
         r.determinant() > 0.0f;
}

// Reads record `index` into `buffer` and checks its CRC.
absl::Status ReadRecord(const ByteSource& src, uint64_t index, size_t record_bytes,
                        absl::string_view kind, char* buffer) {
  SAMP_RETURN_IF_ERROR(src.ReadAt(kHeaderBytes + index * record_bytes, record_bytes, buffer));
  Cursor crc(absl::string_view(buffer + record_bytes - kCrcBytes, kCrcBytes));
  if (crc.U32() != Crc32(buffer, record_bytes - kCrcBytes)) {
    return absl::DataLossError(
        absl::StrCat(src.name(), ": ", kind, " ", index, ": checksum mismatch"));
  }
  return absl::OkStatus();
}

absl::StatusOr<Split> ParseSplit(uint8_t v, absl::string_view field) {
  if (v > 1) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".split: must be 0 or 1, got ", v));
  }
  return static_cast<Split>(v);
}

// ---------------------------------------------------------------------------
// The streamed output file.

class OutputFile {
 public:
  static absl::StatusOr<OutputFile> Create(const std::string& path) {
    OutputFile f;
    f.path_ = path;
    f.partial_ = path + ".partial";
    f.file_ = std::fopen(f.partial_.c_str(), "wb");
    if (f.file_ == nullptr) {
      return absl::InternalError(
          absl::StrCat(f.partial_, ": cannot create: ", std::strerror(errno)));
    }
    // Room for the header, written last when the counts are known.
    SAMP_RETURN_IF_ERROR(f.Write(std::string(kHeaderBytes, '\0')));
    return absl::StatusOr<OutputFile>(std::move(f));
  }
  OutputFile() = default;
  OutputFile(OutputFile&& o) noexcept { *this = std::move(o); }
  OutputFile& operator=(OutputFile&& o) noexcept {
    std::swap(file_, o.file_);
    std::swap(path_, o.path_);
    std::swap(partial_, o.partial_);
    std::swap(bytes_, o.bytes_);
    return *this;
  }
  ~OutputFile() { Abandon(); }

  uint64_t bytes() const { return bytes_; }
  absl::Status Write(absl::string_view data) {
    if (std::fwrite(data.data(), 1, data.size(), file_) != data.size()) {
      return absl::InternalError(absl::StrCat(partial_, ": write error: ", std::strerror(errno)));
    }
    bytes_ += data.size();
    return absl::OkStatus();
  }
  // Writes the header, closes and renames to the final path.
  absl::Status Commit(absl::string_view header) {
    if (std::fseek(file_, 0, SEEK_SET) != 0 ||
        std::fwrite(header.data(), 1, header.size(), file_) != header.size()) {
      return absl::InternalError(absl::StrCat(partial_, ": write error: ", std::strerror(errno)));
    }
    const int closed = std::fclose(file_);
    file_ = nullptr;
    if (closed != 0) {
      return absl::InternalError(absl::StrCat(partial_, ": close error: ", std::strerror(errno)));
    }
    if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
      return absl::InternalError(
          absl::StrCat(partial_, ": cannot rename to ", path_, ": ", std::strerror(errno)));
    }
    partial_.clear();
    return absl::OkStatus();
  }
  void Abandon() {
    if (file_ != nullptr) {
      std::fclose(file_);
      file_ = nullptr;
    }
    if (!partial_.empty()) {
      std::remove(partial_.c_str());
      partial_.clear();
    }
  }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string partial_;
  uint64_t bytes_ = 0;
};

// Writer state shared by both formats: sticky failure and finish flags.
absl::Status UsableWriter(const absl::Status& failure, bool finished) {
  if (finished) return absl::FailedPreconditionError("dataset writer: already finished");
  if (!failure.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("dataset writer: an earlier write failed: ", failure.message()));
  }
  return absl::OkStatus();
}

}  // namespace

std::string_view SplitName(Split split) { return split == Split::kTrain ? "train" : "test"; }

absl::Status ValidateDatasetLimits(const DatasetLimits& limits) {
  auto check = [](absl::string_view field, uint64_t v, uint64_t cap) -> absl::Status {
    if (v == 0 || v > cap) {
      return absl::InvalidArgumentError(
          absl::StrCat("dataset_limits.", field, ": must be in [1, ", cap, "], got ", v));
    }
    return absl::OkStatus();
  };
  SAMP_RETURN_IF_ERROR(check("max_frames", limits.max_frames, kFrameCap));
  SAMP_RETURN_IF_ERROR(check("max_sequences", limits.max_sequences, kTableCap));
  SAMP_RETURN_IF_ERROR(check("max_goal_samples", limits.max_goal_samples, kFrameCap));
  SAMP_RETURN_IF_ERROR(check("max_objects", limits.max_objects, kTableCap));
  return absl::OkStatus();
}

// ===========================================================================
// MotionNet writer

struct MotionDatasetWriter::State {
  DatasetLimits limits;
  OutputFile file;
  std::vector<MotionSequence> sequences;
  absl::flat_hash_set<std::string> ids;
  absl::flat_hash_map<std::string, Split> object_split;
  RunningStats x_stats{L::kMotionSize};
  RunningStats y_stats{L::kMotionSize};
  RunningStats i_stats{L::kInteractionSize};
  uint64_t frames = 0;
  std::vector<float> grids;  // the grid table, grids x 2048
  std::string record;
  std::vector<float> expressed;  // a training frame's I, for the statistics
  absl::Status failure;
  bool finished = false;
  uint32_t grid_count() const { return static_cast<uint32_t>(grids.size() / L::kInteractionSize); }
};

MotionDatasetWriter::MotionDatasetWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}
MotionDatasetWriter::~MotionDatasetWriter() = default;

absl::StatusOr<std::unique_ptr<MotionDatasetWriter>> MotionDatasetWriter::Create(
    const std::string& path, const DatasetLimits& limits) {
  SAMP_RETURN_IF_ERROR(ValidateDatasetLimits(limits));
  auto state = std::make_unique<State>();
  state->limits = limits;
  SAMP_ASSIGN_OR_RETURN(state->file, OutputFile::Create(path));
  state->record.reserve(kMotionRecordBytes);
  return std::unique_ptr<MotionDatasetWriter>(new MotionDatasetWriter(std::move(state)));
}

absl::StatusOr<uint32_t> MotionDatasetWriter::BeginSequence(std::string_view id_in,
                                                            std::string_view object_id_in,
                                                            Split split) {
  const absl::string_view id = A(id_in);
  const absl::string_view object_id = A(object_id_in);
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  SAMP_RETURN_IF_ERROR(CheckId(id, false, "sequence.id"));
  SAMP_RETURN_IF_ERROR(CheckId(object_id, true, "sequence.object_id"));
  if (s.sequences.size() >= s.limits.max_sequences) {
    return absl::ResourceExhaustedError(
        absl::StrCat("motion dataset: more than max_sequences = ", s.limits.max_sequences));
  }
  if (s.ids.contains(id)) {
    return absl::InvalidArgumentError(absl::StrCat("sequence.id: \"", id, "\" used twice"));
  }
  if (!object_id.empty()) {
    auto it = s.object_split.find(object_id);
    if (it != s.object_split.end() && it->second != split) {
      return absl::InvalidArgumentError(
          absl::StrCat("sequence \"", id, "\": object \"", object_id, "\" is already in the ",
                       A(SplitName(it->second)), " split (the split is by object)"));
    }
    s.object_split.emplace(std::string(object_id), split);
  }
  s.ids.emplace(id);
  MotionSequence seq;
  seq.id = std::string(id);
  seq.object_id = std::string(object_id);
  seq.split = split;
  seq.first_frame = s.frames;
  s.sequences.push_back(std::move(seq));
  return static_cast<uint32_t>(s.sequences.size() - 1);
}

absl::StatusOr<uint32_t> MotionDatasetWriter::AddGrid(absl::Span<const float> world_grid) {
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  SAMP_RETURN_IF_ERROR(CheckSize(world_grid, L::kInteractionSize, "grid"));
  SAMP_RETURN_IF_ERROR(CheckGrid(world_grid, absl::StrCat("grids[", s.grid_count(), "]")));
  if (s.grid_count() >= s.limits.max_grids) {
    return absl::ResourceExhaustedError(
        absl::StrCat("motion dataset: more than max_grids = ", s.limits.max_grids));
  }
  s.grids.insert(s.grids.end(), world_grid.begin(), world_grid.end());
  return s.grid_count() - 1;
}

absl::Status MotionDatasetWriter::AddFrame(absl::Span<const float> x, absl::Span<const float> y,
                                           uint32_t grid, const geometry::Rigid& frame) {
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  if (s.sequences.empty()) {
    return absl::FailedPreconditionError("motion dataset: AddFrame before BeginSequence");
  }
  SAMP_RETURN_IF_ERROR(CheckSize(x, L::kMotionSize, "x"));
  SAMP_RETURN_IF_ERROR(CheckSize(y, L::kMotionSize, "y"));
  if (s.frames >= s.limits.max_frames) {
    return absl::ResourceExhaustedError(
        absl::StrCat("motion dataset: more than max_frames = ", s.limits.max_frames));
  }
  const std::string prefix = absl::StrCat("frame ", s.frames, ": ");
  SAMP_RETURN_IF_ERROR(CheckValues(x, prefix + "x", MotionFeatureName));
  SAMP_RETURN_IF_ERROR(CheckValues(y, prefix + "y", MotionFeatureName));
  if (grid != kNoGrid && grid >= s.grid_count()) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "grid: ", grid, " is not one of the ", s.grid_count(), " grids"));
  }
  if (!IsRigid(frame)) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "frame: not finite and rigid"));
  }

  MotionSequence& seq = s.sequences.back();
  s.record.clear();
  PutU32(&s.record, static_cast<uint32_t>(s.sequences.size() - 1));
  PutU32(&s.record, static_cast<uint32_t>(seq.frame_count));
  PutF32s(&s.record, x);
  PutF32s(&s.record, y);
  PutU32(&s.record, grid);
  PutFrame(&s.record, frame);
  PutU32(&s.record, Crc32(s.record));
  s.failure = s.file.Write(s.record);
  SAMP_RETURN_IF_ERROR(s.failure);

  ++seq.frame_count;
  ++s.frames;
  if (seq.split == Split::kTrain) {
    s.x_stats.Add(x.data());
    s.y_stats.Add(y.data());
    s.expressed.resize(L::kInteractionSize);
    FrameInteraction(s.grids, grid, frame, absl::MakeSpan(s.expressed));
    s.i_stats.Add(s.expressed.data());
  }
  return absl::OkStatus();
}

absl::Status MotionDatasetWriter::AddFrame(absl::Span<const float> x, absl::Span<const float> y,
                                           absl::Span<const float> interaction) {
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  SAMP_RETURN_IF_ERROR(CheckSize(interaction, L::kInteractionSize, "interaction"));
  SAMP_RETURN_IF_ERROR(CheckGrid(interaction, absl::StrCat("frame ", s.frames, ": interaction")));
  uint32_t grid = kNoGrid;
  if (std::any_of(interaction.begin(), interaction.end(), [](float v) { return v != 0.0f; })) {
    const uint32_t last = s.grid_count();
    if (last > 0 &&
        std::equal(interaction.begin(), interaction.end(), s.grids.end() - L::kInteractionSize)) {
      grid = last - 1;
    } else {
      SAMP_ASSIGN_OR_RETURN(grid, AddGrid(interaction));
    }
  }
  return AddFrame(x, y, grid, geometry::Rigid::Identity());
}

absl::StatusOr<MotionDatasetSummary> MotionDatasetWriter::Finish() {
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  s.finished = true;

  std::string table;
  MotionDatasetSummary summary;
  for (const MotionSequence& seq : s.sequences) {
    PutU16(&table, static_cast<uint16_t>(seq.id.size()));
    table += seq.id;
    PutU16(&table, static_cast<uint16_t>(seq.object_id.size()));
    table += seq.object_id;
    PutU8(&table, static_cast<uint8_t>(seq.split));
    PutU64(&table, seq.first_frame);
    PutU64(&table, seq.frame_count);
    (seq.split == Split::kTrain ? summary.train_frames : summary.test_frames) += seq.frame_count;
  }
  PutU32(&table, Crc32(table));

  std::string stats;
  PutU64(&stats, s.x_stats.count());
  PutStats(&stats, s.x_stats.Finish());
  PutStats(&stats, s.y_stats.Finish());
  PutStats(&stats, s.i_stats.Finish());
  PutU32(&stats, Crc32(stats));

  Header h;
  h.layout_hash = LayoutHash();
  h.size_a = L::kMotionSize;
  h.size_b = L::kMotionSize;
  h.size_c = L::kInteractionSize;
  h.table_count = static_cast<uint32_t>(s.sequences.size());
  h.record_count = s.frames;
  h.table_bytes = table.size();
  h.stats_bytes = static_cast<uint32_t>(stats.size());
  std::string grids;
  PutU32(&grids, s.grid_count());
  PutF32s(&grids, s.grids.data(), s.grids.size());
  PutU32(&grids, Crc32(grids));
  absl::Status st = s.file.Write(table);
  if (st.ok()) st = s.file.Write(stats);
  if (st.ok()) st = s.file.Write(grids);
  if (st.ok()) st = s.file.Commit(EncodeHeader(kMotionMagic, kMotionVersion, h));
  if (!st.ok()) {
    s.failure = st;
    s.file.Abandon();
    return st;
  }
  summary.frames = s.frames;
  summary.sequences = h.table_count;
  summary.file_bytes = s.file.bytes();
  return summary;
}

// ===========================================================================
// MotionNet reader

MotionDatasetReader::~MotionDatasetReader() = default;

absl::StatusOr<std::unique_ptr<const MotionDatasetReader>> MotionDatasetReader::Open(
    const std::string& path, const DatasetLimits& limits) {
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<ByteSource> source, FileSource::Open(path));
  return OpenSource(std::move(source), limits);
}

absl::StatusOr<std::unique_ptr<const MotionDatasetReader>> MotionDatasetReader::FromBytes(
    std::string bytes, const DatasetLimits& limits) {
  return OpenSource(std::make_unique<MemorySource>(std::move(bytes)), limits);
}

absl::StatusOr<std::unique_ptr<const MotionDatasetReader>> MotionDatasetReader::OpenSource(
    std::unique_ptr<ByteSource> source, const DatasetLimits& limits) {
  SAMP_RETURN_IF_ERROR(ValidateDatasetLimits(limits));
  const std::string& name = source->name();
  SAMP_ASSIGN_OR_RETURN(const Header h,
                        ReadHeader(*source, kMotionMagic, kMotionVersion, "MotionNet dataset"));
  SAMP_RETURN_IF_ERROR(CheckSizeField(name, "x_size", h.size_a, L::kMotionSize));
  SAMP_RETURN_IF_ERROR(CheckSizeField(name, "y_size", h.size_b, L::kMotionSize));
  SAMP_RETURN_IF_ERROR(CheckSizeField(name, "interaction_size", h.size_c, L::kInteractionSize));
  SAMP_RETURN_IF_ERROR(CheckCount(name, "frame_count", h.record_count, limits.max_frames));
  SAMP_RETURN_IF_ERROR(CheckCount(name, "sequence_count", h.table_count, limits.max_sequences));
  SAMP_ASSIGN_OR_RETURN(Sections sections,
                        ReadSections(*source, h, kMotionRecordBytes, kMotionEntryMin,
                                     kMotionEntryMax, kMotionStatsBytes, limits.max_grids));

  std::unique_ptr<MotionDatasetReader> reader(new MotionDatasetReader());
  reader->frame_count_ = h.record_count;
  reader->sequences_.reserve(h.table_count);
  Cursor c(sections.table);
  absl::flat_hash_set<absl::string_view> ids;
  absl::flat_hash_map<absl::string_view, Split> object_split;
  uint64_t next_frame = 0;
  for (uint32_t i = 0; i < h.table_count; ++i) {
    const std::string field = absl::StrCat(name, ": sequences[", i, "]");
    MotionSequence seq;
    seq.id = std::string(c.Bytes(c.U16()));
    seq.object_id = std::string(c.Bytes(c.U16()));
    const uint8_t split = c.U8();
    seq.first_frame = c.U64();
    seq.frame_count = c.U64();
    if (!c.ok()) return absl::InvalidArgumentError(absl::StrCat(field, ": table ends early"));
    SAMP_RETURN_IF_ERROR(CheckId(seq.id, false, field + ".id"));
    SAMP_RETURN_IF_ERROR(CheckId(seq.object_id, true, field + ".object_id"));
    SAMP_ASSIGN_OR_RETURN(seq.split, ParseSplit(split, field));
    if (seq.first_frame != next_frame || seq.frame_count > h.record_count - next_frame) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": frames ", seq.first_frame, " + ", seq.frame_count,
                       " do not continue the previous sequence at frame ", next_frame, " within ",
                       h.record_count, " frames"));
    }
    next_frame += seq.frame_count;
    reader->sequences_.push_back(std::move(seq));
  }
  if (c.remaining() != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": ", c.remaining(), " bytes after the last sequence entry"));
  }
  if (next_frame != h.record_count) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": the sequences cover ", next_frame,
                                                   " frames, the header says ", h.record_count));
  }
  // Views into reader->sequences_, which no longer grows.
  for (const MotionSequence& seq : reader->sequences_) {
    if (!ids.insert(seq.id).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": sequence id \"", seq.id, "\" appears twice"));
    }
    if (seq.object_id.empty()) continue;
    auto [it, inserted] = object_split.emplace(seq.object_id, seq.split);
    if (!inserted && it->second != seq.split) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": object \"", seq.object_id,
                                                     "\" is in both the train and test splits"));
    }
  }

  Cursor sc(sections.stats);
  MotionStats& stats = reader->stats_;
  stats.frame_count = sc.U64();
  SAMP_RETURN_IF_ERROR(ParseStats(&sc, L::kMotionSize, name + ": stats.x", &stats.x));
  SAMP_RETURN_IF_ERROR(ParseStats(&sc, L::kMotionSize, name + ": stats.y", &stats.y));
  SAMP_RETURN_IF_ERROR(
      ParseStats(&sc, L::kInteractionSize, name + ": stats.interaction", &stats.interaction));
  if (stats.frame_count != reader->FrameCount(Split::kTrain)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": stats.frame_count ", stats.frame_count, " differs from the ",
                     reader->FrameCount(Split::kTrain), " training frames"));
  }
  reader->grids_ = std::move(sections.grids);
  reader->source_ = std::move(source);
  return std::unique_ptr<const MotionDatasetReader>(std::move(reader));
}

uint64_t MotionDatasetReader::FrameCount(Split split) const {
  uint64_t n = 0;
  for (const MotionSequence& seq : sequences_) {
    if (seq.split == split) n += seq.frame_count;
  }
  return n;
}

// A frame record's fields, checked against the sequence table and the grid
// table.
struct MotionDatasetReader::FrameFields {
  uint32_t sequence = 0;
  uint32_t frame_in_sequence = 0;
  uint32_t grid = kNoGrid;
  geometry::Rigid frame = geometry::Rigid::Identity();
};

absl::Status MotionDatasetReader::ReadRecordFields(uint64_t index, float* x, float* y,
                                                   FrameFields* out) const {
  if (index >= frame_count_) {
    return absl::OutOfRangeError(
        absl::StrCat(source_->name(), ": frame ", index, " of ", frame_count_));
  }
  char buffer[kMotionRecordBytes];
  SAMP_RETURN_IF_ERROR(ReadRecord(*source_, index, kMotionRecordBytes, "frame", buffer));
  Cursor c(absl::string_view(buffer, kMotionRecordBytes));
  out->sequence = c.U32();
  out->frame_in_sequence = c.U32();
  c.F32s(x, L::kMotionSize);
  c.F32s(y, L::kMotionSize);
  out->grid = c.U32();
  out->frame = ParseFrame(&c);
  const std::string prefix = absl::StrCat(source_->name(), ": frame ", index);
  if (out->sequence >= sequences_.size() ||
      sequences_[out->sequence].first_frame + out->frame_in_sequence != index ||
      out->frame_in_sequence >= sequences_[out->sequence].frame_count) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, ": sequence ", out->sequence, " frame ",
                                                   out->frame_in_sequence,
                                                   " disagrees with the sequence table"));
  }
  SAMP_RETURN_IF_ERROR(
      CheckValues(absl::MakeConstSpan(x, L::kMotionSize), prefix + ": x", MotionFeatureName));
  SAMP_RETURN_IF_ERROR(
      CheckValues(absl::MakeConstSpan(y, L::kMotionSize), prefix + ": y", MotionFeatureName));
  if (out->grid != kNoGrid && out->grid >= grid_count()) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, ": grid ", out->grid, " is not one of the ", grid_count(), " grids"));
  }
  if (!IsRigid(out->frame)) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, ": frame: not finite and rigid"));
  }
  return absl::OkStatus();
}

absl::Status MotionDatasetReader::ReadFrame(uint64_t index, MotionFrame* out) const {
  FrameFields fields;
  SAMP_RETURN_IF_ERROR(ReadRecordFields(index, out->x.data(), out->y.data(), &fields));
  out->sequence = fields.sequence;
  out->frame_in_sequence = fields.frame_in_sequence;
  FrameInteraction(grids_, fields.grid, fields.frame, absl::MakeSpan(out->interaction));
  return absl::OkStatus();
}

absl::StatusOr<MotionDatasetReader::Arrays> MotionDatasetReader::Load(
    std::optional<Split> split) const {
  Arrays out;
  for (const MotionSequence& seq : sequences_) {
    if (!split.has_value() || seq.split == *split) out.frames += seq.frame_count;
  }
  out.x.resize(out.frames * L::kMotionSize);
  out.y.resize(out.frames * L::kMotionSize);
  out.grid.resize(out.frames);
  out.frame.resize(out.frames);
  out.grids = grids_;
  out.sequence.resize(out.frames);
  out.frame_in_sequence.resize(out.frames);
  uint64_t row = 0;
  FrameFields fields;
  for (const MotionSequence& seq : sequences_) {
    if (split.has_value() && seq.split != *split) continue;
    for (uint64_t f = 0; f < seq.frame_count; ++f, ++row) {
      SAMP_RETURN_IF_ERROR(ReadRecordFields(seq.first_frame + f,
                                            out.x.data() + row * L::kMotionSize,
                                            out.y.data() + row * L::kMotionSize, &fields));
      out.grid[row] = fields.grid;
      out.frame[row] = fields.frame;
      out.sequence[row] = fields.sequence;
      out.frame_in_sequence[row] = fields.frame_in_sequence;
    }
  }
  return out;
}

void MotionDatasetReader::Arrays::Interaction(uint64_t row, absl::Span<float> out) const {
  if (row >= frames || out.size() != static_cast<size_t>(L::kInteractionSize)) std::abort();
  FrameInteraction(grids, grid[row], frame[row], out);
}

void ExpressGrid(absl::Span<const float> world_grid, const geometry::Rigid& frame,
                 absl::Span<float> out) {
  if (world_grid.size() != static_cast<size_t>(L::kInteractionSize) ||
      out.size() != static_cast<size_t>(L::kInteractionSize)) {
    std::abort();
  }
  // scene::InteractionGrid::Query's arithmetic, step for step.
  const Eigen::Matrix3f r = frame.linear().transpose();
  const geometry::Vec3 t = -(r * frame.translation());
  const float* w = world_grid.data();
  float* o = out.data();
  for (int c = 0; c < L::kGridCells; ++c, w += 4, o += 4) {
    const geometry::Vec3 p = r * geometry::Vec3(w[0], w[1], w[2]) + t;
    o[0] = p.x();
    o[1] = p.y();
    o[2] = p.z();
    o[3] = w[3];
  }
}

// ===========================================================================
// GoalNet writer

struct GoalDatasetWriter::State {
  DatasetLimits limits;
  OutputFile file;
  std::vector<GoalObject> objects;
  absl::flat_hash_set<std::string> ids;
  RunningStats grid_stats{L::kInteractionSize};
  RunningStats goal_stats{L::kGoalNetGoalSize};
  uint64_t samples = 0;
  std::string record;
  absl::Status failure;
  bool finished = false;
};

GoalDatasetWriter::GoalDatasetWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}
GoalDatasetWriter::~GoalDatasetWriter() = default;

absl::StatusOr<std::unique_ptr<GoalDatasetWriter>> GoalDatasetWriter::Create(
    const std::string& path, const DatasetLimits& limits) {
  SAMP_RETURN_IF_ERROR(ValidateDatasetLimits(limits));
  auto state = std::make_unique<State>();
  state->limits = limits;
  SAMP_ASSIGN_OR_RETURN(state->file, OutputFile::Create(path));
  state->record.reserve(kGoalRecordBytes);
  return std::unique_ptr<GoalDatasetWriter>(new GoalDatasetWriter(std::move(state)));
}

absl::StatusOr<uint32_t> GoalDatasetWriter::AddObject(std::string_view id_in, Split split) {
  const absl::string_view id = A(id_in);
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  SAMP_RETURN_IF_ERROR(CheckId(id, false, "object.id"));
  if (s.objects.size() >= s.limits.max_objects) {
    return absl::ResourceExhaustedError(
        absl::StrCat("goal dataset: more than max_objects = ", s.limits.max_objects));
  }
  if (!s.ids.emplace(id).second) {
    return absl::InvalidArgumentError(absl::StrCat("object.id: \"", id, "\" added twice"));
  }
  GoalObject object;
  object.id = std::string(id);
  object.split = split;
  s.objects.push_back(std::move(object));
  return static_cast<uint32_t>(s.objects.size() - 1);
}

namespace {

absl::Status CheckGoalSample(const geometry::Vec3& scale, absl::Span<const float> grid,
                             absl::Span<const float> goal, const std::string& prefix) {
  SAMP_RETURN_IF_ERROR(CheckSize(grid, L::kInteractionSize, "grid"));
  SAMP_RETURN_IF_ERROR(CheckSize(goal, L::kGoalNetGoalSize, "goal"));
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(scale[a]) || !(scale[a] > 0.0f)) {
      return absl::InvalidArgumentError(
          absl::StrCat(prefix, "scale[", a, "]: must be finite and > 0, got ", scale[a]));
    }
  }
  SAMP_RETURN_IF_ERROR(CheckGrid(grid, prefix + "grid"));
  SAMP_RETURN_IF_ERROR(CheckValues(goal, prefix + "goal", [](int i) {
    return std::string(i < L::kGoalNetForward ? "position" : "forward");
  }));
  const float n = geometry::Vec3(goal[L::kGoalNetForward], goal[L::kGoalNetForward + 1],
                                 goal[L::kGoalNetForward + 2])
                      .norm();
  if (std::fabs(n - 1.0f) > 1e-3f) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "goal forward: must be unit (within 1e-3), has length ", n));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status GoalDatasetWriter::AddSample(uint32_t object, const geometry::Vec3& scale,
                                          absl::Span<const float> grid,
                                          absl::Span<const float> goal) {
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  if (object >= s.objects.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sample.object: ", object, " of ", s.objects.size(), " registered objects"));
  }
  if (s.samples >= s.limits.max_goal_samples) {
    return absl::ResourceExhaustedError(
        absl::StrCat("goal dataset: more than max_goal_samples = ", s.limits.max_goal_samples));
  }
  SAMP_RETURN_IF_ERROR(
      CheckGoalSample(scale, grid, goal, absl::StrCat("sample ", s.samples, ": ")));

  s.record.clear();
  PutU32(&s.record, object);
  PutF32s(&s.record, scale.data(), 3);
  PutF32s(&s.record, grid);
  PutF32s(&s.record, goal);
  PutU32(&s.record, Crc32(s.record));
  s.failure = s.file.Write(s.record);
  SAMP_RETURN_IF_ERROR(s.failure);

  ++s.objects[object].sample_count;
  ++s.samples;
  if (s.objects[object].split == Split::kTrain) {
    s.grid_stats.Add(grid.data());
    s.goal_stats.Add(goal.data());
  }
  return absl::OkStatus();
}

absl::StatusOr<GoalDatasetSummary> GoalDatasetWriter::Finish() {
  State& s = *state_;
  SAMP_RETURN_IF_ERROR(UsableWriter(s.failure, s.finished));
  s.finished = true;

  std::string table;
  GoalDatasetSummary summary;
  for (const GoalObject& object : s.objects) {
    PutU16(&table, static_cast<uint16_t>(object.id.size()));
    table += object.id;
    PutU8(&table, static_cast<uint8_t>(object.split));
    PutU64(&table, object.sample_count);
    (object.split == Split::kTrain ? summary.train_samples : summary.test_samples) +=
        object.sample_count;
  }
  PutU32(&table, Crc32(table));

  std::string stats;
  PutU64(&stats, s.grid_stats.count());
  PutStats(&stats, s.grid_stats.Finish());
  PutStats(&stats, s.goal_stats.Finish());
  PutU32(&stats, Crc32(stats));

  Header h;
  h.layout_hash = LayoutHash();
  h.size_a = L::kInteractionSize;
  h.size_b = L::kGoalNetGoalSize;
  h.table_count = static_cast<uint32_t>(s.objects.size());
  h.record_count = s.samples;
  h.table_bytes = table.size();
  h.stats_bytes = static_cast<uint32_t>(stats.size());
  absl::Status st = s.file.Write(table);
  if (st.ok()) st = s.file.Write(stats);
  if (st.ok()) st = s.file.Commit(EncodeHeader(kGoalMagic, kGoalVersion, h));
  if (!st.ok()) {
    s.failure = st;
    s.file.Abandon();
    return st;
  }
  summary.samples = s.samples;
  summary.objects = h.table_count;
  summary.file_bytes = s.file.bytes();
  return summary;
}

// ===========================================================================
// GoalNet reader

GoalDatasetReader::~GoalDatasetReader() = default;

absl::StatusOr<std::unique_ptr<const GoalDatasetReader>> GoalDatasetReader::Open(
    const std::string& path, const DatasetLimits& limits) {
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<ByteSource> source, FileSource::Open(path));
  return OpenSource(std::move(source), limits);
}

absl::StatusOr<std::unique_ptr<const GoalDatasetReader>> GoalDatasetReader::FromBytes(
    std::string bytes, const DatasetLimits& limits) {
  return OpenSource(std::make_unique<MemorySource>(std::move(bytes)), limits);
}

absl::StatusOr<std::unique_ptr<const GoalDatasetReader>> GoalDatasetReader::OpenSource(
    std::unique_ptr<ByteSource> source, const DatasetLimits& limits) {
  SAMP_RETURN_IF_ERROR(ValidateDatasetLimits(limits));
  const std::string& name = source->name();
  SAMP_ASSIGN_OR_RETURN(const Header h,
                        ReadHeader(*source, kGoalMagic, kGoalVersion, "GoalNet dataset"));
  SAMP_RETURN_IF_ERROR(CheckSizeField(name, "grid_size", h.size_a, L::kInteractionSize));
  SAMP_RETURN_IF_ERROR(CheckSizeField(name, "goal_size", h.size_b, L::kGoalNetGoalSize));
  SAMP_RETURN_IF_ERROR(CheckSizeField(name, "reserved", h.size_c, 0));
  SAMP_RETURN_IF_ERROR(CheckCount(name, "sample_count", h.record_count, limits.max_goal_samples));
  SAMP_RETURN_IF_ERROR(CheckCount(name, "object_count", h.table_count, limits.max_objects));
  SAMP_ASSIGN_OR_RETURN(Sections sections, ReadSections(*source, h, kGoalRecordBytes, kGoalEntryMin,
                                                        kGoalEntryMax, kGoalStatsBytes));

  std::unique_ptr<GoalDatasetReader> reader(new GoalDatasetReader());
  reader->sample_count_ = h.record_count;
  reader->objects_.reserve(h.table_count);
  Cursor c(sections.table);
  uint64_t total = 0;
  for (uint32_t i = 0; i < h.table_count; ++i) {
    const std::string field = absl::StrCat(name, ": objects[", i, "]");
    GoalObject object;
    object.id = std::string(c.Bytes(c.U16()));
    const uint8_t split = c.U8();
    object.sample_count = c.U64();
    if (!c.ok()) return absl::InvalidArgumentError(absl::StrCat(field, ": table ends early"));
    SAMP_RETURN_IF_ERROR(CheckId(object.id, false, field + ".id"));
    SAMP_ASSIGN_OR_RETURN(object.split, ParseSplit(split, field));
    if (object.sample_count > h.record_count - total) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".sample_count: ", object.sample_count,
                                                     " exceeds the ", h.record_count - total,
                                                     " samples left"));
    }
    total += object.sample_count;
    reader->objects_.push_back(std::move(object));
  }
  if (c.remaining() != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": ", c.remaining(), " bytes after the last object entry"));
  }
  if (total != h.record_count) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": the objects count ", total,
                                                   " samples, the header says ", h.record_count));
  }
  absl::flat_hash_set<absl::string_view> ids;
  for (const GoalObject& object : reader->objects_) {
    if (!ids.insert(object.id).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": object id \"", object.id, "\" appears twice"));
    }
  }

  Cursor sc(sections.stats);
  GoalStats& stats = reader->stats_;
  stats.sample_count = sc.U64();
  SAMP_RETURN_IF_ERROR(ParseStats(&sc, L::kInteractionSize, name + ": stats.grid", &stats.grid));
  SAMP_RETURN_IF_ERROR(ParseStats(&sc, L::kGoalNetGoalSize, name + ": stats.goal", &stats.goal));
  if (stats.sample_count != reader->SampleCount(Split::kTrain)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": stats.sample_count ", stats.sample_count, " differs from the ",
                     reader->SampleCount(Split::kTrain), " training samples"));
  }
  reader->source_ = std::move(source);
  return std::unique_ptr<const GoalDatasetReader>(std::move(reader));
}

uint64_t GoalDatasetReader::SampleCount(Split split) const {
  uint64_t n = 0;
  for (const GoalObject& object : objects_) {
    if (object.split == split) n += object.sample_count;
  }
  return n;
}

absl::Status GoalDatasetReader::ReadSample(uint64_t index, GoalSample* out) const {
  if (index >= sample_count_) {
    return absl::OutOfRangeError(
        absl::StrCat(source_->name(), ": sample ", index, " of ", sample_count_));
  }
  char buffer[kGoalRecordBytes];
  SAMP_RETURN_IF_ERROR(ReadRecord(*source_, index, kGoalRecordBytes, "sample", buffer));
  Cursor c(absl::string_view(buffer, kGoalRecordBytes));
  out->object = c.U32();
  c.F32s(out->scale.data(), 3);
  c.F32s(out->grid.data(), out->grid.size());
  c.F32s(out->goal.data(), out->goal.size());
  const std::string prefix = absl::StrCat(source_->name(), ": sample ", index, ": ");
  if (out->object >= objects_.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "object ", out->object, " of ", objects_.size()));
  }
  return CheckGoalSample(out->scale, out->grid, out->goal, prefix);
}

absl::StatusOr<GoalDatasetReader::Arrays> GoalDatasetReader::Load(
    std::optional<Split> split) const {
  Arrays out;
  out.samples = split.has_value() ? SampleCount(*split) : sample_count_;
  out.grid.resize(out.samples * L::kInteractionSize);
  out.goal.resize(out.samples * L::kGoalNetGoalSize);
  out.scale.resize(out.samples * 3);
  out.object.resize(out.samples);
  std::vector<uint64_t> seen(objects_.size(), 0);
  auto sample = std::make_unique<GoalSample>();
  uint64_t row = 0;
  // Samples are not grouped by object, so every record is read (which also
  // verifies the per-object counts of the table).
  for (uint64_t i = 0; i < sample_count_; ++i) {
    SAMP_RETURN_IF_ERROR(ReadSample(i, sample.get()));
    ++seen[sample->object];
    if (split.has_value() && objects_[sample->object].split != *split) continue;
    if (row == out.samples) break;  // more than the table says: reported below
    std::copy(sample->grid.begin(), sample->grid.end(),
              out.grid.begin() + row * L::kInteractionSize);
    std::copy(sample->goal.begin(), sample->goal.end(),
              out.goal.begin() + row * L::kGoalNetGoalSize);
    std::copy(sample->scale.data(), sample->scale.data() + 3, out.scale.begin() + row * 3);
    out.object[row] = sample->object;
    ++row;
  }
  for (size_t o = 0; o < objects_.size(); ++o) {
    if (seen[o] != objects_[o].sample_count) {
      return absl::InvalidArgumentError(
          absl::StrCat(source_->name(), ": object \"", objects_[o].id, "\" has ", seen[o],
                       " samples, the table says ", objects_[o].sample_count));
    }
  }
  return out;
}

}  // namespace samp::model
