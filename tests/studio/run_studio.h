// Runs the samp-studio binary for the command tests: a real process, its
// stdout and stderr together, its exit status. SAMP_STUDIO_BINARY is the
// binary's path, defined by each test target (tests/studio/CMakeLists.txt).
#ifndef SAMP_TESTS_STUDIO_RUN_STUDIO_H_
#define SAMP_TESTS_STUDIO_RUN_STUDIO_H_

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace samp::studio::testing {

struct CommandRun {
  int exit_status = -1;  // -1 when the process could not run or did not exit
  std::string output;    // stdout and stderr
};

inline CommandRun RunStudio(const std::string& arguments) {
  const std::string command = std::string(SAMP_STUDIO_BINARY) + " " + arguments + " 2>&1";
  CommandRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  if (WIFEXITED(status)) run.exit_status = WEXITSTATUS(status);
  return run;
}

}  // namespace samp::studio::testing

#endif  // SAMP_TESTS_STUDIO_RUN_STUDIO_H_
