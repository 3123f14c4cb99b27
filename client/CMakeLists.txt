# client/: the thin C++ client library (samp::client, shared), its CMake
# package (find_package(samp CONFIG)), and the `samp` command-line tool.
include(GNUInstallDirs)
include(GenerateExportHeader)
include(CMakePackageConfigHelpers)

set(SAMP_CLIENT_GEN_INCLUDE "${CMAKE_CURRENT_BINARY_DIR}/include")
configure_file(cmake/version.h.in "${SAMP_CLIENT_GEN_INCLUDE}/samp/client/version.h" @ONLY)

add_library(samp_client SHARED client.cc convert.cc)
add_library(samp::client ALIAS samp_client)
generate_export_header(samp_client
  BASE_NAME SAMP_CLIENT
  EXPORT_FILE_NAME "${SAMP_CLIENT_GEN_INCLUDE}/samp/client/export.h")
target_include_directories(samp_client
  PUBLIC
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
    "$<BUILD_INTERFACE:${SAMP_CLIENT_GEN_INCLUDE}>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(samp_client
  PRIVATE samp::proto
  PRIVATE gRPC::grpc++)
# Exported: the samp::client API (SAMP_CLIENT_EXPORT) and, through the version
# script, the embedded samp.v1 wire code. The latter must stay interposable:
# a process that links its own copy of samp.v1 (an in-process server, as in
# the integration tests) would otherwise register samp/v1/samp.proto twice in
# protobuf's generated pool, which aborts. Everything else is local.
target_link_options(samp_client
  PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/samp_client.map")
set_target_properties(samp_client PROPERTIES
  OUTPUT_NAME samp_client
  EXPORT_NAME client
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmake/samp_client.map")

install(TARGETS samp_client EXPORT sampTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT client
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT client
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT client)
install(FILES
    include/samp/client/client.h
    "${SAMP_CLIENT_GEN_INCLUDE}/samp/client/export.h"
    "${SAMP_CLIENT_GEN_INCLUDE}/samp/client/version.h"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/samp/client COMPONENT client)

set(SAMP_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/samp")
install(EXPORT sampTargets
  NAMESPACE samp::
  DESTINATION ${SAMP_CMAKE_DIR}
  COMPONENT client)
configure_package_config_file(cmake/sampConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/sampConfig.cmake"
  INSTALL_DESTINATION ${SAMP_CMAKE_DIR})
# find_package(samp 0.1) accepts any 0.y.z >= 0.1 and rejects 1.x. Caveat
# while the major version is 0: a minor release may still break the API, and
# the SOVERSION (the major) does not change with it.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/sampConfigVersion.cmake"
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES
    "${CMAKE_CURRENT_BINARY_DIR}/sampConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/sampConfigVersion.cmake"
  DESTINATION ${SAMP_CMAKE_DIR} COMPONENT client)

add_subdirectory(cli)
