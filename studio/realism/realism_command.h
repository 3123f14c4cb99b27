// `samp-studio realism`: the command line of studio/realism (issue 17).
#ifndef SAMP_STUDIO_REALISM_REALISM_COMMAND_H_
#define SAMP_STUDIO_REALISM_REALISM_COMMAND_H_

#include <string>
#include <vector>

namespace samp::studio::realism {

extern const char kRealismUsage[];

// Runs the command on its arguments (after "realism"). Exit status: 0 every
// figure inside its real range, 3 some figure outside, 2 usage error, 1 a
// file cannot be read or recognised, or the plot cannot be written.
int RunRealism(const std::vector<std::string>& args);

}  // namespace samp::studio::realism

#endif  // SAMP_STUDIO_REALISM_REALISM_COMMAND_H_
