// What the tests of training/ share: temporary files per test process and
// running the samp-train binary (SAMP_TRAIN_BINARY, defined by each test
// target in tests/training/CMakeLists.txt).
#ifndef SAMP_TESTS_TRAINING_TRAINING_TEST_SUPPORT_H_
#define SAMP_TESTS_TRAINING_TRAINING_TEST_SUPPORT_H_

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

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
#endif

}  // namespace samp::training::testing

#endif  // SAMP_TESTS_TRAINING_TRAINING_TEST_SUPPORT_H_
