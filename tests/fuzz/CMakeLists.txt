# libFuzzer targets, configured by the `fuzz` preset (clang, SAMP_BUILD_FUZZERS=ON).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SAMP_BUILD_FUZZERS=ON needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

# The libraries under test get coverage instrumentation and the same
# sanitizers as the harness, so libFuzzer sees their branches and ASan/UBSan
# their bugs. Any undefined behaviour aborts, so the fuzzer reports it.
set(SAMP_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(lib samp_scene samp_geometry)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${SAMP_FUZZ_FLAGS})
endforeach()

add_executable(mesh_import_fuzzer mesh_import_fuzzer.cc)
target_compile_options(mesh_import_fuzzer PRIVATE -fsanitize=fuzzer ${SAMP_FUZZ_FLAGS})
target_link_options(mesh_import_fuzzer PRIVATE -fsanitize=fuzzer ${SAMP_FUZZ_FLAGS})
target_link_libraries(mesh_import_fuzzer PRIVATE samp::scene)
