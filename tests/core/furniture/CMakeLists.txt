# Tests for core/furniture. The ones on Debian's CC0 library skip when the
# package sweethome3d-furniture is not installed.
find_package(ZLIB REQUIRED)  # crc32, to write zips with a wrong CRC on purpose
add_library(samp_furniture_test_zip STATIC test_zip.cc)
target_link_libraries(samp_furniture_test_zip
  PUBLIC samp::base GTest::gtest
  PRIVATE PkgConfig::MINIZIP ZLIB::ZLIB)

samp_add_test(furniture_properties_test
  SOURCES properties_test.cc
  LIBS samp::furniture)
samp_add_test(furniture_zip_archive_test
  SOURCES zip_archive_test.cc
  LIBS samp::furniture samp_furniture_test_zip)
samp_add_test(furniture_catalog_entries_test
  SOURCES catalog_entries_test.cc
  LIBS samp::furniture)
samp_add_test(furniture_catalog_test
  SOURCES catalog_test.cc
  LIBS samp::furniture samp_furniture_test_zip)
samp_add_test(furniture_demo_room_test
  SOURCES demo_room_test.cc
  LIBS samp::furniture samp_furniture_test_zip)
samp_add_test(furniture_seats_test
  SOURCES seats_test.cc
  LIBS samp::furniture)
samp_add_test(furniture_object_frame_test
  SOURCES object_frame_test.cc
  LIBS samp::furniture samp::scene)
