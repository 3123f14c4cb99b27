// Which instruction set the neural engine's packed kernel (packed_layer.h)
// runs with. The kernel is compiled three times, for the x86-64 levels below,
// whatever SAMP_ARCH the rest of the program is built for, and a PackedLayer
// picks one when it is built: by default the best one this CPU runs.
//
// Results are bit-identical across batch sizes, columns, threads and
// alignment within one variant; between variants they may differ by rounding
// (v2 rounds the product before the add, v3 and v4 fuse them).
//
// Thread safety: every function here may be called from any thread.
#ifndef SAMP_CORE_MODEL_KERNEL_ISA_H_
#define SAMP_CORE_MODEL_KERNEL_ISA_H_

#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace samp::model {

enum class KernelIsa {
  kV2,  // x86-64-v2: SSE4.2, 4-float registers, multiply then add
  kV3,  // x86-64-v3: AVX2 + FMA, 8-float registers
  kV4,  // x86-64-v4: AVX-512 (F, BW, CD, DQ, VL), 16-float registers, 32 of them
};

// "v2", "v3", "v4": the names SAMP_KERNEL takes.
absl::string_view KernelIsaName(KernelIsa isa);
// InvalidArgument naming the text and the valid names.
absl::StatusOr<KernelIsa> ParseKernelIsa(absl::string_view name);

// Whether this CPU (and its operating system, for the AVX register state)
// runs the variant; checked with CPUID once.
bool KernelIsaSupported(KernelIsa isa);
// The supported variants, slowest first (kV2 is always among them: the
// program as a whole needs x86-64-v2).
std::vector<KernelIsa> SupportedKernelIsas();
// The fastest supported variant.
KernelIsa BestKernelIsa();

// What a PackedLayer (and so a MotionNet) uses when not told otherwise:
// BestKernelIsa(), unless the environment variable SAMP_KERNEL names a
// variant ("v2", "v3" or "v4"), for tests and measurements of one variant on
// a machine that runs all three, like OpenBLAS's OPENBLAS_CORETYPE. Read
// once, at the first call. A SAMP_KERNEL that names no variant, or one this
// CPU cannot run, stops the process with a message naming the variable:
// running another kernel than the one asked for would make a measurement or
// a test lie, and running the one asked for would die of an illegal
// instruction at the first frame.
KernelIsa DefaultKernelIsa();

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_KERNEL_ISA_H_
