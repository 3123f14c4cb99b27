# Tests for core/bvh.
samp_add_test(bvh_test
  SOURCES bvh_test.cc
  LIBS samp::bvh)
samp_add_test(bvh_export_test
  SOURCES export_test.cc
  LIBS samp::bvh)

# The CMU clips of Debian's assimp-testmodels (cgspeed BVH conversion).
set(SAMP_CMU_01_01_BVH "/usr/share/assimp/models/BVH/01_01.bvh")
if(EXISTS "${SAMP_CMU_01_01_BVH}")
  samp_add_test(bvh_retarget_test
    SOURCES retarget_test.cc
    LIBS samp::bvh)
  target_compile_definitions(bvh_retarget_test PRIVATE
    SAMP_CMU_01_01_BVH="${SAMP_CMU_01_01_BVH}")
else()
  message(STATUS "assimp-testmodels not installed: skipping the CMU BVH import test")
endif()
