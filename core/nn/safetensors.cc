#include "core/nn/safetensors.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <system_error>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/base/status_macros.h"
#include "nlohmann/json.hpp"

namespace samp::nn {
namespace {

// The format stores little-endian floats; we copy them with memcpy.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "safetensors.cc copies float bytes directly: add a byte swap for big-endian hosts");
static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "F32 must be IEEE 754");

using Json = nlohmann::json;

constexpr const char* kMetadataKey = "__metadata__";
constexpr int64_t kLengthFieldBytes = 8;
constexpr int64_t kFloatBytes = 4;

std::string ShapeString(const std::vector<int64_t>& shape) {
  return absl::StrCat("[", absl::StrJoin(shape, ", "), "]");
}

absl::Status TensorError(const std::string& name, const std::string& message) {
  return absl::InvalidArgumentError(absl::StrCat("tensor \"", name, "\": ", message));
}

// product(shape), or an error if a dimension is negative or the product does
// not fit in int64 with room for the byte count (4 * product).
absl::StatusOr<int64_t> ElementCount(const std::string& name, const std::vector<int64_t>& shape) {
  constexpr int64_t kMaxElements = std::numeric_limits<int64_t>::max() / kFloatBytes;
  int64_t count = 1;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] < 0) {
      return TensorError(
          name, absl::StrFormat("shape[%d] is %d, not a non-negative integer", i, shape[i]));
    }
  }
  for (int64_t dimension : shape) {
    if (dimension == 0) return 0;
  }
  for (int64_t dimension : shape) {
    if (count > kMaxElements / dimension) {
      return TensorError(
          name, absl::StrCat("shape ", ShapeString(shape), " has too many elements to be stored"));
    }
    count *= dimension;
  }
  return count;
}

absl::Status CheckFinite(const std::string& name, const std::vector<float>& values) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return TensorError(name, absl::StrFormat("value %d (flat index, C order) is %s", i,
                                               std::isnan(values[i]) ? "NaN" : "infinite"));
    }
  }
  return absl::OkStatus();
}

// The JSON writer refuses ill-formed UTF-8 (by throwing); say which string
// is at fault instead. Well-formed per RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF.
bool IsValidUtf8(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char lead = static_cast<unsigned char>(text[i]);
    int length;
    uint32_t code_point;
    if (lead < 0x80) {
      ++i;
      continue;
    } else if ((lead & 0xE0) == 0xC0) {
      length = 2;
      code_point = lead & 0x1F;
    } else if ((lead & 0xF0) == 0xE0) {
      length = 3;
      code_point = lead & 0x0F;
    } else if ((lead & 0xF8) == 0xF0) {
      length = 4;
      code_point = lead & 0x07;
    } else {
      return false;
    }
    if (text.size() - i < static_cast<size_t>(length)) return false;
    for (int j = 1; j < length; ++j) {
      const unsigned char next = static_cast<unsigned char>(text[i + j]);
      if ((next & 0xC0) != 0x80) return false;
      code_point = (code_point << 6) | (next & 0x3F);
    }
    static constexpr uint32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code_point < kSmallest[length] || code_point > 0x10FFFF ||
        (code_point >= 0xD800 && code_point <= 0xDFFF)) {
      return false;
    }
    i += length;
  }
  return true;
}

// Describes a JSON value's kind for error messages without printing it (an
// adversarial value could be megabytes or deeply nested).
std::string Kind(const Json& value) {
  if (value.is_number_integer()) return "an integer";
  if (value.is_number_float()) return "a non-integer number";
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::boolean:
      return "a boolean";
    default:
      return "an unexpected value";
  }
}

// A JSON integer >= 0 as uint64, or nullopt-like false.
bool AsNonNegativeInteger(const Json& value, uint64_t* out) {
  if (value.is_number_unsigned()) {
    *out = value.get<uint64_t>();
    return true;
  }
  if (value.is_number_integer() && value.get<int64_t>() >= 0) {
    *out = static_cast<uint64_t>(value.get<int64_t>());
    return true;
  }
  return false;
}

struct Entry {
  std::string name;
  std::vector<int64_t> shape;
  uint64_t begin = 0;  // [Units: bytes] relative to the data section
  uint64_t end = 0;
};

absl::StatusOr<Entry> ParseEntry(const std::string& name, const Json& json, uint64_t data_bytes,
                                 const TensorFileLimits& limits) {
  if (name.empty()) {
    return absl::InvalidArgumentError("safetensors: a tensor has an empty name");
  }
  if (!json.is_object()) {
    return TensorError(name, absl::StrCat("entry is ", Kind(json), ", not an object"));
  }
  for (const auto& [field, unused] : json.items()) {
    if (field != "dtype" && field != "shape" && field != "data_offsets") {
      return TensorError(name, absl::StrCat("unknown field \"", field,
                                            "\" (expected dtype, shape, data_offsets)"));
    }
  }
  for (const char* field : {"dtype", "shape", "data_offsets"}) {
    if (json.find(field) == json.end()) {
      return TensorError(name, absl::StrCat("missing field \"", field, "\""));
    }
  }

  const Json& dtype = *json.find("dtype");
  if (!dtype.is_string()) {
    return TensorError(name, absl::StrCat("dtype is ", Kind(dtype), ", not a string"));
  }
  if (dtype.get_ref<const std::string&>() != "F32") {
    return TensorError(name, absl::StrCat("dtype \"", dtype.get_ref<const std::string&>(),
                                          "\" is not supported (only F32)"));
  }

  Entry entry;
  entry.name = name;
  const Json& shape = *json.find("shape");
  if (!shape.is_array()) {
    return TensorError(name, absl::StrCat("shape is ", Kind(shape), ", not an array"));
  }
  if (shape.size() > static_cast<size_t>(std::max(limits.max_rank, 0))) {
    return TensorError(name, absl::StrFormat("shape has rank %d, above the limit of %d",
                                             shape.size(), limits.max_rank));
  }
  for (size_t i = 0; i < shape.size(); ++i) {
    uint64_t dimension;
    if (!AsNonNegativeInteger(shape[i], &dimension) ||
        dimension > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      const std::string what =
          shape[i].is_number_integer() ? absl::StrCat(shape[i].get<int64_t>()) : Kind(shape[i]);
      return TensorError(name,
                         absl::StrFormat("shape[%d] is %s, not a non-negative integer", i, what));
    }
    entry.shape.push_back(static_cast<int64_t>(dimension));
  }
  SAMP_ASSIGN_OR_RETURN(const int64_t count, ElementCount(name, entry.shape));

  const Json& offsets = *json.find("data_offsets");
  if (!offsets.is_array() || offsets.size() != 2 ||
      !AsNonNegativeInteger(offsets[0], &entry.begin) ||
      !AsNonNegativeInteger(offsets[1], &entry.end)) {
    return TensorError(name, "data_offsets is not [begin, end] with two non-negative integers");
  }
  const std::string offsets_text = absl::StrFormat("data_offsets [%d, %d]", entry.begin, entry.end);
  if (entry.begin > entry.end) {
    return TensorError(name, absl::StrCat(offsets_text, " have begin after end"));
  }
  if (entry.end > data_bytes) {
    return TensorError(
        name, absl::StrFormat("%s end beyond the %d-byte data section", offsets_text, data_bytes));
  }
  const uint64_t bytes = entry.end - entry.begin;
  const uint64_t needed = static_cast<uint64_t>(count) * kFloatBytes;
  if (bytes != needed) {
    if (bytes % kFloatBytes == 0) {
      return TensorError(name,
                         absl::StrFormat("%s hold %d floats but shape %s needs %d", offsets_text,
                                         bytes / kFloatBytes, ShapeString(entry.shape), count));
    }
    return TensorError(
        name, absl::StrFormat("%s hold %d bytes but shape %s needs %d (%d floats)", offsets_text,
                              bytes, ShapeString(entry.shape), needed, count));
  }
  return entry;
}

// The format has no holes and no sharing: sorted by offset, each tensor
// starts where the previous one ended, and the last ends at the data's end.
absl::Status CheckCoverage(std::vector<Entry>& entries, uint64_t data_bytes) {
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.begin, a.end, a.name) < std::tie(b.begin, b.end, b.name);
  });
  uint64_t position = 0;
  const Entry* previous = nullptr;
  for (const Entry& entry : entries) {
    if (entry.begin != position) {
      const std::string range = absl::StrFormat("[%d, %d]", entry.begin, entry.end);
      if (previous == nullptr) {
        return TensorError(entry.name,
                           absl::StrFormat("data_offsets %s leave the first %d bytes of the data "
                                           "section unused (the format allows no holes)",
                                           range, entry.begin));
      }
      const std::string pair =
          absl::StrFormat("tensors \"%s\" [%d, %d] and \"%s\" %s", previous->name, previous->begin,
                          previous->end, entry.name, range);
      if (entry.begin < position) {
        return absl::InvalidArgumentError(absl::StrCat(pair, ": data_offsets overlap"));
      }
      return absl::InvalidArgumentError(
          absl::StrFormat("%s: data_offsets leave %d unused bytes between them (the format allows "
                          "no holes)",
                          pair, entry.begin - position));
    }
    position = entry.end;
    previous = &entry;
  }
  if (position != data_bytes) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "safetensors: the last %d bytes of the %d-byte data section belong to no tensor",
        data_bytes - position, data_bytes));
  }
  return absl::OkStatus();
}

absl::Status ParseMetadata(const Json& json, std::map<std::string, std::string>* metadata) {
  if (!json.is_object()) {
    return absl::InvalidArgumentError(absl::StrCat("safetensors: \"__metadata__\" is ", Kind(json),
                                                   ", not an object of strings"));
  }
  for (const auto& [key, value] : json.items()) {
    if (!value.is_string()) {
      return absl::InvalidArgumentError(absl::StrCat("safetensors: \"__metadata__\" entry \"", key,
                                                     "\" is ", Kind(value), ", not a string"));
    }
    (*metadata)[key] = value.get<std::string>();
  }
  return absl::OkStatus();
}

// Parses without exceptions; records a key that repeats within one object
// (nlohmann keeps the last silently, which would hide a tensor).
absl::StatusOr<Json> ParseHeader(std::string_view text) {
  std::vector<std::set<std::string>> open_objects;
  std::string duplicate;
  bool has_duplicate = false;
  Json::parser_callback_t callback = [&](int /*depth*/, nlohmann::json::parse_event_t event,
                                         Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        open_objects.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        if (!open_objects.empty()) open_objects.pop_back();
        break;
      case Json::parse_event_t::key:
        if (!open_objects.empty() && parsed.is_string() &&
            !open_objects.back().insert(parsed.get<std::string>()).second && !has_duplicate) {
          has_duplicate = true;
          duplicate = parsed.get<std::string>();
        }
        break;
      default:
        break;
    }
    return true;
  };
  Json header = Json::parse(text.begin(), text.end(), callback, /*allow_exceptions=*/false);
  if (header.is_discarded()) {
    return absl::InvalidArgumentError("safetensors: the header is not valid JSON");
  }
  if (has_duplicate) {
    return absl::InvalidArgumentError(
        absl::StrCat("safetensors: the header repeats the key \"", duplicate, "\""));
  }
  return header;
}

std::string ErrnoText(int error) { return std::generic_category().message(error); }

absl::Status WithPath(const std::string& path, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat(path, ": ", status.message()));
}

}  // namespace

absl::StatusOr<std::string> EncodeSafetensors(const TensorFile& file) {
  Json header = Json::object();
  if (!file.metadata.empty()) {
    Json metadata = Json::object();
    for (const auto& [key, value] : file.metadata) {
      if (!IsValidUtf8(key)) {
        return absl::InvalidArgumentError("safetensors: a metadata key is not valid UTF-8");
      }
      if (!IsValidUtf8(value)) {
        return absl::InvalidArgumentError(
            absl::StrCat("safetensors: metadata \"", key, "\" is not valid UTF-8"));
      }
      metadata[key] = value;
    }
    header[kMetadataKey] = std::move(metadata);
  }
  uint64_t offset = 0;
  for (const auto& [name, tensor] : file.tensors) {
    if (name.empty()) return absl::InvalidArgumentError("safetensors: a tensor has an empty name");
    if (name == kMetadataKey) {
      return TensorError(name, "the name is reserved for the metadata");
    }
    if (!IsValidUtf8(name)) {
      return absl::InvalidArgumentError("safetensors: a tensor name is not valid UTF-8");
    }
    SAMP_ASSIGN_OR_RETURN(const int64_t count, ElementCount(name, tensor.shape));
    if (static_cast<uint64_t>(count) != tensor.values.size()) {
      return TensorError(name,
                         absl::StrFormat("%d values but shape %s needs %d", tensor.values.size(),
                                         ShapeString(tensor.shape), count));
    }
    SAMP_RETURN_IF_ERROR(CheckFinite(name, tensor.values));
    const uint64_t end = offset + static_cast<uint64_t>(count) * kFloatBytes;
    Json entry = Json::object();
    entry["dtype"] = "F32";
    entry["shape"] = Json::array();
    for (int64_t dimension : tensor.shape) entry["shape"].push_back(dimension);
    entry["data_offsets"] = Json::array({offset, end});
    header[name] = std::move(entry);
    offset = end;
  }

  std::string json = header.dump();
  // Pad with spaces (JSON whitespace) so the data starts 8-byte aligned, as
  // the reference implementation does.
  json.append((kLengthFieldBytes - json.size() % kLengthFieldBytes) % kLengthFieldBytes, ' ');

  std::string bytes;
  bytes.reserve(kLengthFieldBytes + json.size() + offset);
  const uint64_t length = json.size();
  for (int i = 0; i < kLengthFieldBytes; ++i) {
    bytes.push_back(static_cast<char>((length >> (8 * i)) & 0xFF));
  }
  bytes += json;
  for (const auto& [name, tensor] : file.tensors) {
    bytes.append(reinterpret_cast<const char*>(tensor.values.data()),
                 tensor.values.size() * kFloatBytes);
  }
  return bytes;
}

absl::StatusOr<TensorFile> DecodeSafetensors(std::string_view bytes,
                                             const TensorFileLimits& limits) {
  const uint64_t size = bytes.size();
  if (size > static_cast<uint64_t>(std::max<int64_t>(limits.max_file_bytes, 0))) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "safetensors: the file is %d bytes, above the limit of %d", size, limits.max_file_bytes));
  }
  if (size < static_cast<uint64_t>(kLengthFieldBytes)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "safetensors: the file is %d bytes, shorter than the 8-byte header length", size));
  }
  uint64_t header_bytes = 0;
  for (int i = 0; i < kLengthFieldBytes; ++i) {
    header_bytes |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[i])) << (8 * i);
  }
  if (header_bytes > static_cast<uint64_t>(std::max<int64_t>(limits.max_header_bytes, 0))) {
    return absl::InvalidArgumentError(
        absl::StrFormat("safetensors: the header length %d is above the limit of %d bytes",
                        header_bytes, limits.max_header_bytes));
  }
  if (header_bytes > size - kLengthFieldBytes) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "safetensors: the header length %d is beyond the %d bytes after the length field "
        "(truncated file?)",
        header_bytes, size - kLengthFieldBytes));
  }
  const std::string_view header_text = bytes.substr(kLengthFieldBytes, header_bytes);
  const std::string_view data = bytes.substr(kLengthFieldBytes + header_bytes);

  SAMP_ASSIGN_OR_RETURN(const Json header, ParseHeader(header_text));
  if (!header.is_object()) {
    return absl::InvalidArgumentError(
        absl::StrCat("safetensors: the header is ", Kind(header), ", not a JSON object"));
  }

  TensorFile file;
  const size_t tensor_count = header.size() - (header.contains(kMetadataKey) ? 1 : 0);
  if (tensor_count > static_cast<size_t>(std::max(limits.max_tensors, 0))) {
    return absl::InvalidArgumentError(
        absl::StrFormat("safetensors: the header lists %d tensors, above the limit of %d",
                        tensor_count, limits.max_tensors));
  }
  std::vector<Entry> entries;
  entries.reserve(tensor_count);
  for (const auto& [key, value] : header.items()) {
    if (key == kMetadataKey) {
      SAMP_RETURN_IF_ERROR(ParseMetadata(value, &file.metadata));
      continue;
    }
    SAMP_ASSIGN_OR_RETURN(Entry entry, ParseEntry(key, value, data.size(), limits));
    entries.push_back(std::move(entry));
  }
  SAMP_RETURN_IF_ERROR(CheckCoverage(entries, data.size()));

  for (Entry& entry : entries) {
    Tensor tensor;
    tensor.values.resize((entry.end - entry.begin) / kFloatBytes);
    if (!tensor.values.empty()) {
      std::memcpy(tensor.values.data(), data.data() + entry.begin, entry.end - entry.begin);
    }
    SAMP_RETURN_IF_ERROR(CheckFinite(entry.name, tensor.values));
    tensor.shape = std::move(entry.shape);
    file.tensors.emplace(std::move(entry.name), std::move(tensor));
  }
  return file;
}

absl::Status WriteSafetensors(const std::string& path, const TensorFile& file) {
  SAMP_ASSIGN_OR_RETURN(const std::string bytes, EncodeSafetensors(file));
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      return absl::InternalError(
          absl::StrCat(temporary, ": cannot open for writing: ", ErrnoText(errno)));
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      const int error = errno;
      std::remove(temporary.c_str());
      return absl::InternalError(absl::StrCat(temporary, ": write failed: ", ErrnoText(error)));
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::remove(temporary.c_str());
    return absl::InternalError(
        absl::StrCat(path, ": cannot rename ", temporary, " into place: ", error.message()));
  }
  return absl::OkStatus();
}

absl::StatusOr<TensorFile> ReadSafetensors(const std::string& path,
                                           const TensorFileLimits& limits) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  }
  if (!std::filesystem::is_regular_file(status)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a regular file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InternalError(absl::StrCat(path, ": cannot open: ", ErrnoText(errno)));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return absl::InternalError(absl::StrCat(path, ": cannot determine the size"));
  // Checked before reading, so an oversized file is never loaded whole.
  if (size > limits.max_file_bytes) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: the file is %d bytes, above the limit of %d", path, size, limits.max_file_bytes));
  }
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  in.read(bytes.data(), size);
  if (in.gcount() != size) {
    return absl::InternalError(absl::StrCat(path, ": read failed: ", ErrnoText(errno)));
  }
  absl::StatusOr<TensorFile> file = DecodeSafetensors(bytes, limits);
  if (!file.ok()) return WithPath(path, file.status());
  return file;
}

}  // namespace samp::nn
