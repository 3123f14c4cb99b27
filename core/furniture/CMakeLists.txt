# Sweet Home 3D furniture libraries (zip + Java properties) and the demo room.
set(SAMP_FURNITURE_SOURCES catalog_entries.cc properties.cc zip_archive.cc)
# TEMPORARY while core/scene is being written: the parts that need samp::scene
# join the target once it exists.
if(TARGET samp::scene)
  list(APPEND SAMP_FURNITURE_SOURCES catalog.cc)
endif()
add_library(samp_furniture ${SAMP_FURNITURE_SOURCES})
add_library(samp::furniture ALIAS samp_furniture)
target_link_libraries(samp_furniture
  PUBLIC samp::geometry samp::base
  PRIVATE PkgConfig::MINIZIP)
if(TARGET samp::scene)
  target_link_libraries(samp_furniture PUBLIC samp::scene)
endif()
