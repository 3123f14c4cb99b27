#include "core/model/kernel_isa.h"

#include <cpuid.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace samp::model {
namespace {

// The order SupportedKernelIsas promises: exact variants slowest first, then
// the reduced-precision one.
constexpr KernelIsa kAllIsas[] = {KernelIsa::kV2, KernelIsa::kV3, KernelIsa::kV4,
                                  KernelIsa::kV4Bf16};

struct CpuLevels {
  bool v3;
  bool v4;
  bool v4_bf16;
};

// CPUID.(EAX=7,ECX=1):EAX bit 5. It uses the AVX-512 registers, whose
// operating-system support the v4 check has already confirmed.
bool ReadAvx512Bf16() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid_count(7, 1, &eax, &ebx, &ecx, &edx) == 0) return false;
  return (eax & (1u << 5)) != 0;
}

// libgcc's (or compiler-rt's) CPUID reading, which also checks (XGETBV)
// that the operating system saves the AVX and AVX-512 registers. GCC 12
// knows the level names, which check every feature -march=x86-64-vN lets
// the compiler use (MOVBE, LZCNT, ... besides the vector units); clang 14
// does not, and gets the features a float kernel can be compiled to.
CpuLevels ReadCpu() {
  __builtin_cpu_init();
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
  const bool v3 = __builtin_cpu_supports("x86-64-v3") != 0;
  const bool v4 = __builtin_cpu_supports("x86-64-v4") != 0;
#else
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
#endif
  return CpuLevels{v3, v4, v4 && ReadAvx512Bf16()};
}

const CpuLevels& Cpu() {
  static const CpuLevels levels = ReadCpu();
  return levels;
}

std::string SupportedNames() {
  std::vector<std::string> names;
  for (KernelIsa isa : SupportedKernelIsas()) names.emplace_back(KernelIsaName(isa));
  return absl::StrJoin(names, ", ");
}

KernelIsa ReadDefault() {
  const char* text = std::getenv("SAMP_KERNEL");
  if (text == nullptr || *text == '\0') return BestKernelIsa();
  const absl::StatusOr<KernelIsa> isa = ParseKernelIsa(text);
  if (!isa.ok()) {
    std::fprintf(stderr, "SAMP_KERNEL: %s\n", std::string(isa.status().message()).c_str());
    std::abort();
  }
  if (!KernelIsaSupported(*isa)) {
    std::fprintf(stderr, "SAMP_KERNEL=%s: this CPU does not run it (it runs %s)\n", text,
                 SupportedNames().c_str());
    std::abort();
  }
  return *isa;
}

}  // namespace

absl::string_view KernelIsaName(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kV2:
      return "v2";
    case KernelIsa::kV3:
      return "v3";
    case KernelIsa::kV4:
      return "v4";
    case KernelIsa::kV4Bf16:
      return "bf16";
  }
  return "unknown";
}

absl::StatusOr<KernelIsa> ParseKernelIsa(absl::string_view name) {
  for (KernelIsa isa : kAllIsas) {
    if (name == KernelIsaName(isa)) return isa;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("kernel variant \"", name, "\" is none of v2, v3, v4, bf16"));
}

bool KernelIsaSupported(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kV2:
      return true;
    case KernelIsa::kV3:
      return Cpu().v3;
    case KernelIsa::kV4:
      return Cpu().v4;
    case KernelIsa::kV4Bf16:
      return Cpu().v4_bf16;
  }
  return false;
}

std::vector<KernelIsa> SupportedKernelIsas() {
  std::vector<KernelIsa> isas;
  for (KernelIsa isa : kAllIsas) {
    if (KernelIsaSupported(isa)) isas.push_back(isa);
  }
  return isas;
}

KernelIsa BestKernelIsa() {
  for (KernelIsa isa : {KernelIsa::kV4, KernelIsa::kV3}) {
    if (KernelIsaSupported(isa)) return isa;
  }
  return KernelIsa::kV2;
}

KernelIsa DefaultKernelIsa() {
  static const KernelIsa isa = ReadDefault();
  return isa;
}

}  // namespace samp::model
