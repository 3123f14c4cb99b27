// Which instruction set the neural engine's packed kernel (packed_layer.h)
// runs with. The kernel is compiled four times, for the variants below,
// whatever SAMP_ARCH the rest of the program is built for, and a PackedLayer
// picks one when it is built: by default the best exact one this CPU runs.
//
// Results are bit-identical across batch sizes, columns, threads and
// alignment within one variant; between the fp32 variants they differ by
// rounding only (v2 rounds the product before the add, v3 and v4 fuse them).
//
// kV4Bf16 is an opt-in, reduced-precision variant: it rounds the weights
// (once, when packing) and the layer inputs (at every layer) to bfloat16
// (8 significant bits, round to nearest even) and multiplies them with
// AVX512_BF16's dot product into fp32 sums; biases, the mixture's blend and
// the activations stay fp32. MotionNet's frames then differ from the fp32
// variants' by up to about 0.1 % of their largest value (0.05 to 0.12 % on
// random networks, tests/core/model/motion_net_test.cc; a trained network
// may differ), so it is never chosen unless asked for (SAMP_KERNEL=bf16, or
// MotionNet::WithKernel).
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
  // x86-64-v4 + AVX512_BF16 (CPUID.(EAX=7,ECX=1):EAX bit 5): v4's registers,
  // bf16 weights and inputs, fp32 sums. Reduced precision (see above).
  kV4Bf16,
};

// "v2", "v3", "v4", "bf16": the names SAMP_KERNEL takes.
absl::string_view KernelIsaName(KernelIsa isa);
// InvalidArgument naming the text and the valid names.
absl::StatusOr<KernelIsa> ParseKernelIsa(absl::string_view name);

// Whether this CPU (and its operating system, for the AVX register state)
// runs the variant; checked with CPUID once.
bool KernelIsaSupported(KernelIsa isa);
// The supported variants: the exact (fp32) ones slowest first (kV2 is
// always among them: the program as a whole needs x86-64-v2), then kV4Bf16
// where this CPU runs it.
std::vector<KernelIsa> SupportedKernelIsas();
// The fastest supported exact variant: never kV4Bf16, which changes results.
KernelIsa BestKernelIsa();

// What a PackedLayer (and so a MotionNet) uses when not told otherwise:
// BestKernelIsa(), unless the environment variable SAMP_KERNEL names a
// variant ("v2", "v3", "v4" or "bf16"), for tests and measurements of one
// variant on a machine that runs several, like OpenBLAS's
// OPENBLAS_CORETYPE, and to opt in to bf16's reduced precision. Read
// once, at the first call. A SAMP_KERNEL that names no variant, or one this
// CPU cannot run, stops the process with a message naming the variable:
// running another kernel than the one asked for would make a measurement or
// a test lie, and running the one asked for would die of an illegal
// instruction at the first frame.
KernelIsa DefaultKernelIsa();

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_KERNEL_ISA_H_
