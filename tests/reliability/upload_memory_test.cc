// Peak memory of the worst GLB uploads the import limits allow, measured in
// a child process each (its peak resident set, less that of a child that
// only builds the same bytes), and printed for docs/reliability.md. The
// bound asserted is loose (the figure matters, not the machine's noise); an
// unbounded JSON chunk is measured too, with its limits lifted, to show
// what the bound prevents.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <string>

#include "core/scene/mesh_import.h"
#include "gtest/gtest.h"
#include "tests/core/scene/test_meshes.h"

namespace samp::scene {
namespace {

// The peak resident set of a child that runs `work`, in MiB.
double ChildPeakMiB(const std::function<void()>& work) {
  const pid_t pid = fork();
  if (pid == 0) {
    work();
    _exit(0);
  }
  int status = 0;
  rusage usage{};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status)) return -1.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
}

// A GLB whose JSON holds the asset and `zeros` numbers in `extras`.
std::string ZerosGlb(size_t zeros) {
  std::string json = R"({"asset":{"version":"2.0"},"extras":[0)";
  json.reserve(json.size() + 2 * zeros + 2);
  for (size_t i = 1; i < zeros; ++i) json += ",0";
  return testing::MakeGlb(json + "]}", "");
}

// A GLB whose JSON holds `count` one-key objects {"a":0} (3 values each).
std::string ObjectsGlb(size_t count) {
  std::string json = R"({"asset":{"version":"2.0"},"extras":[{"a":0})";
  for (size_t i = 1; i < count; ++i) json += R"(,{"a":0})";
  return testing::MakeGlb(json + "]}", "");
}

struct Measured {
  double peak_mib = 0;  // of the import, less the bytes' own
  double input_mib = 0;
  absl::StatusCode code = absl::StatusCode::kOk;
};

Measured MeasureImport(const std::function<std::string()>& make, const ImportLimits& limits) {
  Measured m;
  const std::string probe = make();
  m.input_mib = static_cast<double>(probe.size()) / (1 << 20);
  m.code = ImportMeshFile(MeshFormat::kGlb, probe, limits).status().code();
  const double bytes_only = ChildPeakMiB([&] {
    volatile size_t n = make().size();
    (void)n;
  });
  const double with_import = ChildPeakMiB([&] {
    const std::string bytes = make();
    (void)ImportMeshFile(MeshFormat::kGlb, bytes, limits);
  });
  m.peak_mib = with_import - bytes_only;
  return m;
}

TEST(UploadMemoryTest, TheWorstGlbJsonTheLimitsAllowStaysSmall) {
  const ImportLimits limits;
  // At the value limit (the 7 other values: see mesh_import_test.cc).
  const Measured zeros =
      MeasureImport([&] { return ZerosGlb(limits.max_glb_json_values - 7); }, limits);
  const Measured objects =
      MeasureImport([&] { return ObjectsGlb((limits.max_glb_json_values - 6) / 3); }, limits);
  // Before the bound: the whole 4 MiB chunk as small numbers (2 bytes a
  // value), the value limit lifted.
  ImportLimits unbounded = limits;
  unbounded.max_glb_json_values = size_t{1} << 40;
  const Measured before =
      MeasureImport([&] { return ZerosGlb(limits.max_glb_json_bytes / 2 - 64); }, unbounded);
  const Measured refused =
      MeasureImport([&] { return ZerosGlb(limits.max_glb_json_bytes / 2 - 64); }, limits);
  std::printf("GLB JSON, peak resident memory of the import (MiB), input (MiB), status:\n");
  std::printf("  %d zeros (at the value limit):   %7.1f  %5.2f  %d\n",
              static_cast<int>(limits.max_glb_json_values - 7), zeros.peak_mib, zeros.input_mib,
              static_cast<int>(zeros.code));
  std::printf("  {\"a\":0} objects (at the limit): %7.1f  %5.2f  %d\n", objects.peak_mib,
              objects.input_mib, static_cast<int>(objects.code));
  std::printf("  4 MiB of zeros, no value limit:  %7.1f  %5.2f  %d\n", before.peak_mib,
              before.input_mib, static_cast<int>(before.code));
  std::printf("  4 MiB of zeros, refused:         %7.1f  %5.2f  %d\n", refused.peak_mib,
              refused.input_mib, static_cast<int>(refused.code));
  // Parsed (then refused for holding no triangles), well under what a pod
  // leaves a build (deploy/k8s: 6 GiB beside the store).
  EXPECT_EQ(zeros.code, absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(objects.code, absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(refused.code, absl::StatusCode::kResourceExhausted);
  EXPECT_LT(zeros.peak_mib, 256.0);
  EXPECT_LT(objects.peak_mib, 256.0);
  EXPECT_LT(refused.peak_mib, 16.0);
  EXPECT_GT(before.peak_mib, 4 * zeros.peak_mib) << "the bound should matter";
}

}  // namespace
}  // namespace samp::scene
