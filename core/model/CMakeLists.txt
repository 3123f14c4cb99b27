# samp::model: MotionNet's and GoalNet's feature layout, building X from a
# character's state (shared by the studio, the trainer and the runtime), the
# training datasets' file formats (docs/datasets.md), and the run-time
# MotionNet and GoalNet decoders with their weight files (docs/weights.md).
add_library(samp_model
  dataset.cc
  feature_layout.cc
  goal_net.cc
  kernel_isa.cc
  latent.cc
  motion_net.cc
  motion_state.cc
  network_tensors.cc
  packed_layer.cc
  task_runner.cc
)
add_library(samp::model ALIAS samp_model)
target_link_libraries(samp_model
  PUBLIC samp::clip
  PUBLIC samp::skeleton
  PUBLIC samp::geometry
  PUBLIC samp::base
  PUBLIC samp::nn
  PUBLIC absl::function_ref
  PUBLIC Threads::Threads
  PUBLIC absl::span
  PUBLIC absl::status
  PUBLIC absl::statusor
  PRIVATE absl::flat_hash_map
  PRIVATE absl::flat_hash_set
  PRIVATE absl::strings
  PRIVATE absl::str_format)

# The packed kernel once per x86-64 level, whatever SAMP_ARCH is (a later
# -march overrides the directory's), and once more for x86-64-v4 with
# AVX512_BF16 (the reduced-precision variant, kernel_isa.h); packed_layer.cc
# picks one per layer at run time. kernel_impl.cc includes no inline library
# code, so none of its AVX-512 code can stand in for the portable program's
# (kernel_variants.h). -ffp-contract=off: the only fused multiply-adds are
# the kernel's own, the same for every column.
foreach(variant IN ITEMS v2 v3 v4 bf16)
  if(variant STREQUAL "bf16")
    set(flags -march=x86-64-v4 -mavx512bf16)
  else()
    string(REPLACE "v" "" level "${variant}")
    set(flags -march=x86-64-v${level})
  endif()
  set(kernel samp_model_kernel_${variant})
  add_library(${kernel} OBJECT kernel_impl.cc)
  target_compile_options(${kernel} PRIVATE ${flags} -ffp-contract=off)
  target_compile_definitions(${kernel} PRIVATE SAMP_KERNEL_NAMESPACE=${variant})
  target_include_directories(${kernel} PRIVATE "${PROJECT_SOURCE_DIR}")
  target_sources(samp_model PRIVATE $<TARGET_OBJECTS:${kernel}>)
endforeach()
