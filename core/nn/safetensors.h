// safetensors: the ML ecosystem's plain weight-file format, readable from
// Python (`safetensors.numpy.load_file`) and from here. docs/weights.md.
//
// Layout: an 8-byte little-endian header length N, N bytes of JSON
//   {"__metadata__": {"key": "string value", ...},
//    "tensor name": {"dtype": "F32", "shape": [d0, d1, ...],
//                    "data_offsets": [begin, end]}, ...}
// then the raw little-endian tensor bytes; offsets are relative to the end of
// the header. We write and read only F32 tensors, row-major as the format
// defines (shape [rows, cols] = rows x cols, C order).
//
// Reading validates everything before it trusts anything: header size within
// limits, valid JSON, known dtype, offsets inside the file, contiguous and
// non-overlapping, byte counts equal to the product of the shape, sizes within
// limits, every value finite. A bad or truncated file is an error naming the
// problem (and the tensor), never a crash. Stricter than the format requires
// where that can only catch mistakes: a key repeated within a JSON object, a
// tensor entry with fields other than dtype/shape/data_offsets, and an empty
// tensor name are errors. Thread safety: free functions, no shared state.
//
// Errors: InvalidArgument for a bad file (or a `file` that cannot be encoded);
// NotFound when `path` does not exist; Internal for an I/O failure. Read and
// write errors start with the path.
#ifndef SAMP_CORE_NN_SAFETENSORS_H_
#define SAMP_CORE_NN_SAFETENSORS_H_

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace samp::nn {

struct Tensor {
  std::vector<int64_t> shape;  // row-major (C order) dimensions
  std::vector<float> values;   // product(shape) values, C order
};

struct TensorFile {
  std::map<std::string, std::string> metadata;  // the "__metadata__" strings
  std::map<std::string, Tensor> tensors;        // by name, sorted (the file's order)
};

struct TensorFileLimits {
  int64_t max_header_bytes = 1 << 20;         // [Units: bytes]
  int64_t max_file_bytes = int64_t{1} << 30;  // [Units: bytes] 1 GiB
  int max_tensors = 4096;
  int max_rank = 4;
};

// Serialises `file` to bytes / writes it to `path` (atomically: written to
// `path + ".tmp"`, then renamed into place). Tensors are stored in name order,
// the header is padded with spaces to a multiple of 8 bytes. Errors: a tensor
// whose values do not match its shape (or a negative dimension), a non-finite
// value, a name that is empty, "__metadata__" or not UTF-8, metadata that is
// not UTF-8, an unwritable path. Limits are not applied when writing.
absl::StatusOr<std::string> EncodeSafetensors(const TensorFile& file);
absl::Status WriteSafetensors(const std::string& path, const TensorFile& file);

absl::StatusOr<TensorFile> DecodeSafetensors(std::string_view bytes,
                                             const TensorFileLimits& limits = {});
// Reads the whole file into memory (after checking its size against
// limits.max_file_bytes) and decodes it.
absl::StatusOr<TensorFile> ReadSafetensors(const std::string& path,
                                           const TensorFileLimits& limits = {});

}  // namespace samp::nn

#endif  // SAMP_CORE_NN_SAFETENSORS_H_
