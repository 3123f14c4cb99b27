# samp_model_torch_reference: libtorch evaluating core/model's weights, the
# reference of tests/core/model/motion_net_torch_test and the competitor in
# bench/motion_net_bench. Included by both CMakeLists (whichever comes
# first defines it), only where libtorch is installed; torch's headers stay
# in torch_reference.cc.
if(Torch_FOUND AND NOT TARGET samp_model_torch_reference)
  add_library(samp_model_torch_reference STATIC
    "${PROJECT_SOURCE_DIR}/tests/core/model/torch_reference.cc")
  target_link_libraries(samp_model_torch_reference
    PUBLIC samp::model
    PRIVATE ${TORCH_LIBRARIES}
    PRIVATE ${CMAKE_DL_LIBS}
    PRIVATE absl::str_format)
endif()
