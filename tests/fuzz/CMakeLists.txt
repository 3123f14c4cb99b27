# libFuzzer targets, configured by the `fuzz` preset (clang, SAMP_BUILD_FUZZERS=ON).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SAMP_BUILD_FUZZERS=ON needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

# The libraries under test get coverage instrumentation and the same
# sanitizers as the harness, so libFuzzer sees their branches and ASan/UBSan
# their bugs. Any undefined behaviour aborts, so the fuzzer reports it.
set(SAMP_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(lib samp_scene samp_geometry samp_bvh samp_skeleton samp_clip)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${SAMP_FUZZ_FLAGS})
endforeach()

add_executable(mesh_import_fuzzer mesh_import_fuzzer.cc)
target_compile_options(mesh_import_fuzzer PRIVATE -fsanitize=fuzzer ${SAMP_FUZZ_FLAGS})
target_link_options(mesh_import_fuzzer PRIVATE -fsanitize=fuzzer ${SAMP_FUZZ_FLAGS})
target_link_libraries(mesh_import_fuzzer PRIVATE samp::scene)

add_executable(bvh_parse_fuzzer bvh_parse_fuzzer.cc)
target_compile_options(bvh_parse_fuzzer PRIVATE -fsanitize=fuzzer ${SAMP_FUZZ_FLAGS})
target_link_options(bvh_parse_fuzzer PRIVATE -fsanitize=fuzzer ${SAMP_FUZZ_FLAGS})
target_link_libraries(bvh_parse_fuzzer PRIVATE samp::bvh)

# A bounded run for CI (scripts/test.sh): SAMP_FUZZ_SECONDS (default 60).
# New inputs go to a corpus in the build tree; the committed seeds stay as
# they are.
add_test(NAME fuzz.mesh_import
  COMMAND sh -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/corpus-work' && exec '$<TARGET_FILE:mesh_import_fuzzer>' -max_total_time=\${SAMP_FUZZ_SECONDS:-60} -rss_limit_mb=2048 -print_final_stats=1 -dict='${CMAKE_CURRENT_SOURCE_DIR}/mesh_import.dict' '${CMAKE_CURRENT_BINARY_DIR}/corpus-work' '${CMAKE_CURRENT_SOURCE_DIR}/corpus'")
set_tests_properties(fuzz.mesh_import PROPERTIES TIMEOUT 900)

add_test(NAME fuzz.bvh_parse
  COMMAND sh -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/bvh-corpus-work' && exec '$<TARGET_FILE:bvh_parse_fuzzer>' -max_total_time=\${SAMP_FUZZ_SECONDS:-60} -rss_limit_mb=2048 -print_final_stats=1 '${CMAKE_CURRENT_BINARY_DIR}/bvh-corpus-work' '${CMAKE_CURRENT_SOURCE_DIR}/bvh_corpus'")
set_tests_properties(fuzz.bvh_parse PROPERTIES TIMEOUT 900)
