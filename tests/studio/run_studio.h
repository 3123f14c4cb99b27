// Runs the samp-studio binary for the command tests (tests/support/
// command_run.h). SAMP_STUDIO_BINARY is the binary's path, defined by each
// test target (tests/studio/CMakeLists.txt).
#ifndef SAMP_TESTS_STUDIO_RUN_STUDIO_H_
#define SAMP_TESTS_STUDIO_RUN_STUDIO_H_

#include <string>

#include "tests/support/command_run.h"

namespace samp::studio::testing {

using ::samp::testing::CommandRun;

inline CommandRun RunStudio(const std::string& arguments) {
  return ::samp::testing::RunCommand(SAMP_STUDIO_BINARY, arguments);
}

}  // namespace samp::studio::testing

#endif  // SAMP_TESTS_STUDIO_RUN_STUDIO_H_
