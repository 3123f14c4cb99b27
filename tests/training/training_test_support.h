// What the tests of training/ share: temporary files per test process and
// running the samp-train binary (SAMP_TRAIN_BINARY, defined by each test
// target in tests/training/CMakeLists.txt).
#ifndef SAMP_TESTS_TRAINING_TRAINING_TEST_SUPPORT_H_
#define SAMP_TESTS_TRAINING_TRAINING_TEST_SUPPORT_H_

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/command_run.h"

namespace samp::training::testing {

// `name` in a folder of this process's own: ctest runs each test case in
// its own process, maybe several at once.
inline std::string TempPath(const std::string& suite, const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/samp_" + suite + "_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

inline std::string WriteFile(const std::string& suite, const std::string& name,
                             const std::string& text) {
  const std::string path = TempPath(suite, name);
  std::ofstream(path) << text;
  return path;
}

#ifdef SAMP_TRAIN_BINARY
inline ::samp::testing::CommandRun RunTrain(const std::string& arguments) {
  return ::samp::testing::RunCommand(SAMP_TRAIN_BINARY, arguments);
}

// `samp-train arguments` is refused as a usage error (exit status 2) whose
// message contains `named` (the flag or value at fault).
inline void ExpectUsageError(const std::string& arguments, const std::string& named) {
  SCOPED_TRACE("samp-train " + arguments);
  const ::samp::testing::CommandRun run = RunTrain(arguments);
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_THAT(run.output, ::testing::HasSubstr(named));
}
#endif

}  // namespace samp::training::testing

#endif  // SAMP_TESTS_TRAINING_TRAINING_TEST_SUPPORT_H_
