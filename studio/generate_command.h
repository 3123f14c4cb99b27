// `samp-studio generate`: the command-line face of studio/generate.h.
#ifndef SAMP_STUDIO_GENERATE_COMMAND_H_
#define SAMP_STUDIO_GENERATE_COMMAND_H_

#include <string>
#include <vector>

namespace samp::studio {

// The usage text of the subcommand (part of samp-studio's --help).
extern const char kGenerateUsage[];

// Parses `args` (the words after "generate"), builds the furniture library,
// generates the datasets with a progress bar on stderr and prints their
// composition and quality on stdout. Exit status: 0 done and every quality
// target met, 3 done but a target missed, 2 usage error, 1 failure.
int RunGenerate(const std::vector<std::string>& args);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_GENERATE_COMMAND_H_
