# Tests for core/model.
add_library(samp_model_test_clips STATIC test_clips.cc)
target_link_libraries(samp_model_test_clips
  PUBLIC samp::clip samp::skeleton)

samp_add_test(model_feature_layout_test
  SOURCES feature_layout_test.cc
  LIBS samp::model samp::scene)

samp_add_test(model_motion_state_test
  SOURCES motion_state_test.cc
  LIBS samp::model samp_model_test_clips)

samp_add_test(model_dataset_test
  SOURCES dataset_test.cc
  LIBS samp::model samp_model_test_clips)

# The neural engine (issue 5).
samp_add_test(model_task_runner_test
  SOURCES task_runner_test.cc
  LIBS samp::model)

samp_add_test(model_packed_layer_test
  SOURCES packed_layer_test.cc
  LIBS samp::model)
# The variant override (kernel_isa.h): the default follows SAMP_KERNEL.
add_test(NAME model_packed_layer_test.SampKernelV2
  COMMAND model_packed_layer_test --gtest_filter=KernelIsaTest.*)
set_tests_properties(model_packed_layer_test.SampKernelV2 PROPERTIES ENVIRONMENT SAMP_KERNEL=v2)

samp_add_test(model_motion_net_test
  SOURCES motion_net_test.cc
  LIBS samp::model)

samp_add_test(model_goal_net_test
  SOURCES goal_net_test.cc
  LIBS samp::model)

# Our decoders against libtorch on the same weights (where it is installed).
include("${PROJECT_SOURCE_DIR}/tests/core/model/torch_reference.cmake")
if(Torch_FOUND)
  samp_add_test(model_motion_net_torch_test
    SOURCES motion_net_torch_test.cc
    LIBS samp::model samp_model_torch_reference)
endif()

# The default models shipped in models/ (issue 6).
samp_add_test(model_shipped_models_test
  SOURCES shipped_models_test.cc
  LIBS samp::model)
target_compile_definitions(model_shipped_models_test PRIVATE SAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The kernel objects share no inline code with the rest of the program.
add_test(NAME model_kernel_objects_define_only_describe
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
    "-DOBJECTS=$<TARGET_OBJECTS:samp_model_kernel_v2>;$<TARGET_OBJECTS:samp_model_kernel_v3>;$<TARGET_OBJECTS:samp_model_kernel_v4>;$<TARGET_OBJECTS:samp_model_kernel_bf16>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_kernel_symbols.cmake)
