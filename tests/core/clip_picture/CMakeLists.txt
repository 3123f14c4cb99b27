# Tests for core/clip_picture and the samp-clip-picture command.
samp_add_test(clip_picture_test
  SOURCES clip_picture_test.cc
  LIBS samp::clip_picture)

set(SAMP_CMU_01_01_BVH "/usr/share/assimp/models/BVH/01_01.bvh")
if(TARGET samp-clip-picture AND EXISTS "${SAMP_CMU_01_01_BVH}")
  add_test(NAME ClipPictureTool.DrawsACmuClip
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_clip_picture_tool_test.sh"
            $<TARGET_FILE:samp-clip-picture> "${SAMP_CMU_01_01_BVH}")
  set_tests_properties(ClipPictureTool.DrawsACmuClip PROPERTIES TIMEOUT 60)
endif()
