# Every third-party dependency, found once, as imported targets. All of them
# come from Debian 12 packages (scripts/install-deps.sh installs them).
find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
# Debian's protobuf 3.21 ships no CMake config: use CMake's FindProtobuf.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
# The safetensors header is JSON (core/nn); nlohmann-json is header-only.
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)

# CGAL is header-only; its TUs are heavy, so only a few .cc files include it.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL CONFIG REQUIRED)

# Recast/Detour: no CMake config in Debian; headers under recastnavigation/.
find_path(RECAST_INCLUDE_DIR recastnavigation/Recast.h REQUIRED)
find_library(RECAST_LIBRARY Recast REQUIRED)
find_library(DETOUR_LIBRARY Detour REQUIRED)
add_library(samp_recast INTERFACE)
target_include_directories(samp_recast SYSTEM INTERFACE "${RECAST_INCLUDE_DIR}/recastnavigation")
target_link_libraries(samp_recast INTERFACE "${DETOUR_LIBRARY}" "${RECAST_LIBRARY}")

if(SAMP_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  find_package(yaml-cpp CONFIG REQUIRED)
endif()
if(SAMP_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()

# libtorch (Debian's libtorch-dev, 1.13) is the reference our engine is checked
# and benchmarked against, and later the trainer. Optional: targets that need
# it are built only where it is installed (CI installs it). Torch's config
# adds its own flags and libraries to every target linking torch, so only a
# few test/bench programs link it.
option(SAMP_WITH_TORCH "Build the libtorch comparison test and benchmark" ON)
if(SAMP_WITH_TORCH)
  find_package(Torch CONFIG QUIET)
  if(Torch_FOUND)
    message(STATUS "libtorch found: the torch comparison test and benchmark are built")
  else()
    message(STATUS "libtorch not found (apt-get install libtorch-dev): torch comparisons skipped")
  endif()
endif()
