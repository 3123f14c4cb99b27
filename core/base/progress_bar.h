// The progress bar of the long-running commands (samp-studio generate,
// samp-train): "[#########.....................]", `width` cells, the share
// done rounded down, so a bar is full only when the work is.
//
// Thread safety: a pure function.
#ifndef SAMP_CORE_BASE_PROGRESS_BAR_H_
#define SAMP_CORE_BASE_PROGRESS_BAR_H_

#include <algorithm>
#include <string>

namespace samp::base {

// `share` is clamped to [0, 1] (NaN counts as 0).
inline std::string ProgressBar(double share, int width = 30) {
  const double clamped = share >= 0 ? std::min(share, 1.0) : 0.0;
  const int filled = static_cast<int>(clamped * width);
  return "[" + std::string(static_cast<size_t>(filled), '#') +
         std::string(static_cast<size_t>(width - filled), '.') + "]";
}

}  // namespace samp::base

#endif  // SAMP_CORE_BASE_PROGRESS_BAR_H_
