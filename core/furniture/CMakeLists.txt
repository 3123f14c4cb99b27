# samp::furniture: Sweet Home 3D furniture libraries (a zip of OBJ models and a
# Java properties catalog), the demo room built from them, and the studio's
# furniture library (seats.h: categories, interaction goals, held-out set).
add_library(samp_furniture
  catalog.cc
  catalog_entries.cc
  demo_room.cc
  properties.cc
  seats.cc
  zip_archive.cc
)
add_library(samp::furniture ALIAS samp_furniture)
target_link_libraries(samp_furniture
  PUBLIC samp::scene
  PUBLIC samp::geometry
  PUBLIC samp::base
  PRIVATE PkgConfig::MINIZIP)
