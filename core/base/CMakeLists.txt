add_library(samp_base INTERFACE)
add_library(samp::base ALIAS samp_base)
target_include_directories(samp_base INTERFACE "${PROJECT_SOURCE_DIR}")
target_link_libraries(samp_base INTERFACE absl::status absl::statusor absl::strings absl::str_format)
