# Deployment checks: the Dockerfile and the Kubernetes manifests agree with
# each other and with the server's defaults; the image's runtime packages
# provide every shared library samp-server links.
samp_add_test(deploy_manifest_test
  SOURCES deploy_manifest_test.cc
  LIBS samp::base samp::server yaml-cpp)
target_compile_definitions(deploy_manifest_test PRIVATE
  SAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SAMP_PROJECT_VERSION="${PROJECT_VERSION}")

# What the image ships is a release build: a sanitizer build links its
# runtimes (libasan, libubsan), which the image rightly does not install.
if(NOT SAMP_SANITIZE)
add_test(NAME deploy.RuntimePackagesCoverServerLibraries
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_runtime_libs.sh"
          "$<TARGET_FILE:samp-server>" "${PROJECT_SOURCE_DIR}/scripts/runtime-packages.txt"
          "${PROJECT_SOURCE_DIR}/Dockerfile")
endif()
