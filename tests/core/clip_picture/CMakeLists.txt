# Tests for core/clip_picture and the samp-clip-picture / samp-clip-to-bvh
# commands.
samp_add_test(clip_picture_test
  SOURCES clip_picture_test.cc
  LIBS samp::clip_picture)

add_executable(make_test_clip make_test_clip.cc)
target_link_libraries(make_test_clip PRIVATE samp::clip samp::skeleton)

if(TARGET samp-clip-picture AND TARGET samp-clip-to-bvh)
  add_test(NAME ClipCommands.ClipToBvhAndPictures
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_clip_commands_test.sh"
            $<TARGET_FILE:make_test_clip> $<TARGET_FILE:samp-clip-to-bvh>
            $<TARGET_FILE:samp-clip-picture>)
  set_tests_properties(ClipCommands.ClipToBvhAndPictures PROPERTIES TIMEOUT 60)
endif()

set(SAMP_CMU_01_01_BVH "/usr/share/assimp/models/BVH/01_01.bvh")
if(TARGET samp-clip-picture AND EXISTS "${SAMP_CMU_01_01_BVH}")
  add_test(NAME ClipPictureTool.DrawsACmuClip
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_clip_picture_tool_test.sh"
            $<TARGET_FILE:samp-clip-picture> "${SAMP_CMU_01_01_BVH}")
  set_tests_properties(ClipPictureTool.DrawsACmuClip PROPERTIES TIMEOUT 60)
endif()
