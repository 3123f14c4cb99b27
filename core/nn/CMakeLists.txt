# samp::nn: batched dense / mixture-of-experts layers and the safetensors
# weight container (docs/weights.md). No threads of its own: Eigen runs
# single-threaded here unless the final program enables OpenMP.
add_library(samp_nn
  layers.cc
  safetensors.cc
)
add_library(samp::nn ALIAS samp_nn)
target_link_libraries(samp_nn
  PUBLIC Eigen3::Eigen
  PUBLIC samp::base
  PUBLIC absl::status
  PUBLIC absl::statusor
  PRIVATE nlohmann_json::nlohmann_json
  PRIVATE absl::strings
  PRIVATE absl::str_format)
