// The realism picture (issue 17, part 5): knee flexion, thigh angle and foot
// pitch over the normalised gait cycle (0 % and 100 %: heel strikes of the
// same foot), one panel each, so that a person sees at a glance how a
// motion's gait differs from real people's. Each group (e.g. the real
// reference takes, then the measured files) is drawn in its own colour: a
// thin line per file (the mean of its strides) and a thick line for the
// group's mean, with a dashed mark at the group's mean toe off. Drawn with
// cairo; text in "DejaVu Sans".
//
// Errors: InvalidArgument when no group has a file with strides; Internal
// for cairo or writing the PNG. Thread safety: reentrant.
#ifndef SAMP_STUDIO_REALISM_PLOT_H_
#define SAMP_STUDIO_REALISM_PLOT_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "studio/realism/realism.h"

namespace samp::studio::realism {

struct PlotGroup {
  std::string name;
  std::vector<FileMeasure> files;  // their walk_cycles or run_cycles
};

// The mean of `cycles`; false when there are none.
bool MeanCurve(const std::vector<CycleCurves>& cycles, CycleCurves* mean);

absl::Status WriteGaitPlot(const std::vector<PlotGroup>& groups, const std::string& png_path);

}  // namespace samp::studio::realism

#endif  // SAMP_STUDIO_REALISM_PLOT_H_
