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
// problem (and the tensor), never a crash. Thread safety: free functions.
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
  int64_t max_header_bytes = 1 << 20;       // [Units: bytes]
  int64_t max_file_bytes = int64_t{1} << 30;  // [Units: bytes] 1 GiB
  int max_tensors = 4096;
  int max_rank = 4;
};

// Serialises `file` to bytes / writes it to `path` (atomically: a temporary
// file renamed into place). Errors: a tensor whose values do not match its
// shape, a non-finite value, an unwritable path.
absl::StatusOr<std::string> EncodeSafetensors(const TensorFile& file);
absl::Status WriteSafetensors(const std::string& path, const TensorFile& file);

absl::StatusOr<TensorFile> DecodeSafetensors(std::string_view bytes,
                                             const TensorFileLimits& limits = {});
absl::StatusOr<TensorFile> ReadSafetensors(const std::string& path,
                                           const TensorFileLimits& limits = {});

}  // namespace samp::nn

#endif  // SAMP_CORE_NN_SAFETENSORS_H_
