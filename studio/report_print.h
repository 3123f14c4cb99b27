// The studio's quality figures as text, one line per figure with its target
// and PASS or FAIL: shared by `samp-studio check` and `samp-studio generate`
// so the two print the same figures the same way.
#ifndef SAMP_STUDIO_REPORT_PRINT_H_
#define SAMP_STUDIO_REPORT_PRINT_H_

#include <cstdio>

#include "studio/checks.h"
#include "studio/penetration.h"

namespace samp::studio {

const char* Verdict(bool pass);

// Skating, bones, floor, joint limits, goals (when there were interactions)
// and pelvis jerk.
void PrintClipReport(std::FILE* out, const ClipReport& report, const CheckOptions& options);

// Penetration (share, worst capsule, the capsules that penetrate most often)
// and contact consistency, measured against the clip's scene.
void PrintSceneReport(std::FILE* out, const ClipPenetration& penetration,
                      const ContactConsistency& contacts);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_REPORT_PRINT_H_
