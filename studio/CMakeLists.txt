# samp::studio_checks: quality checks over recorded clips; samp-studio: the
# studio's command line (`samp-studio check CLIP...`).
add_library(samp_studio_checks checks.cc)
add_library(samp::studio_checks ALIAS samp_studio_checks)
target_link_libraries(samp_studio_checks
  PUBLIC samp::clip samp::skeleton
  PRIVATE absl::strings)

add_executable(samp-studio studio_main.cc)
target_link_libraries(samp-studio
  PRIVATE samp::studio_checks samp::clip
  PRIVATE absl::strings)
