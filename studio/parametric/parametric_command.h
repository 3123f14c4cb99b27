// `samp-studio parametric`: lists parametric pieces and draws them with
// their goals on a picture sheet (docs/furniture.md, "Parametric
// furniture"), so that a person can look at what the generator makes.
#ifndef SAMP_STUDIO_PARAMETRIC_PARAMETRIC_COMMAND_H_
#define SAMP_STUDIO_PARAMETRIC_PARAMETRIC_COMMAND_H_

#include <string>
#include <vector>

namespace samp::studio::parametric {

extern const char kParametricUsage[];

// Runs the command on its arguments (after "parametric"). Exit status: 0
// listed (and drawn), 2 usage error, 1 a piece fails to build or the
// picture cannot be written.
int RunParametric(const std::vector<std::string>& args);

}  // namespace samp::studio::parametric

#endif  // SAMP_STUDIO_PARAMETRIC_PARAMETRIC_COMMAND_H_
