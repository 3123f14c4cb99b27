// Runs a program for the command tests: a real process, its stdout and
// stderr together, its exit status. Test targets pass the binary's path as a
// compile definition (e.g. SAMP_STUDIO_BINARY="$<TARGET_FILE:samp-studio>").
#ifndef SAMP_TESTS_SUPPORT_COMMAND_RUN_H_
#define SAMP_TESTS_SUPPORT_COMMAND_RUN_H_

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace samp::testing {

struct CommandRun {
  int exit_status = -1;  // -1 when the process could not run or did not exit
  std::string output;    // stdout and stderr
};

// `binary arguments 2>&1` through the shell; arguments are passed as written.
inline CommandRun RunCommand(const std::string& binary, const std::string& arguments) {
  const std::string command = binary + " " + arguments + " 2>&1";
  CommandRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    run.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  if (WIFEXITED(status)) run.exit_status = WEXITSTATUS(status);
  return run;
}

}  // namespace samp::testing

#endif  // SAMP_TESTS_SUPPORT_COMMAND_RUN_H_
