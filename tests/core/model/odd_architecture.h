// A small MotionNet with odd sizes everywhere, so that partial row blocks,
// partial column groups and every concatenation offset are exercised; shared
// by the engine's tests and its libtorch comparison.
#ifndef SAMP_TESTS_CORE_MODEL_ODD_ARCHITECTURE_H_
#define SAMP_TESTS_CORE_MODEL_ODD_ARCHITECTURE_H_

#include "core/model/motion_net.h"

namespace samp::model::testing {

inline MotionNetArchitecture OddArchitecture() {
  MotionNetArchitecture a;
  a.state_size = 41;
  a.interaction_size = 67;
  a.latent_size = 5;
  a.experts = 4;
  a.interaction_encoder = {23, 19};
  a.gating_hidden = {17};
  a.expert_hidden = {37, 29};
  return a;
}

}  // namespace samp::model::testing

#endif  // SAMP_TESTS_CORE_MODEL_ODD_ARCHITECTURE_H_
