// Many characters' frames as one MotionNet batch (architecture.md,
// "Scheduling many characters"): every character writes its column of X, I
// and z, the network runs once for the whole batch (the engine's stacked
// path, split over the runner's threads), then every character applies its
// column of Y. Shared by the server's scheduler, the tests and the load
// benchmark.
//
// Determinism: each character's frame equals what Character::Step would give
// it alone (the engine is batch-invariant, core/model/motion_net.h).
//
// Thread safety: one BatchStepper per thread that steps; the characters of
// one Step call must be distinct and not used elsewhere during the call.
#ifndef SAMP_CORE_MOTION_BATCH_H_
#define SAMP_CORE_MOTION_BATCH_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/model/motion_net.h"
#include "core/model/task_runner.h"
#include "core/motion/character.h"
#include "core/nn/layers.h"

namespace samp::motion {

class BatchStepper {
 public:
  // One frame for each of `characters`, which must all share one MotionNet
  // (the same World::motion_net pointer; InvalidArgument otherwise). With a
  // runner, the per-character halves (PrepareFrame / FinishFrame) are also
  // spread over its threads. `frames` is resized to characters.size(),
  // frames[b] belonging to characters[b]. Reuses its buffers: after the
  // first call at a batch size it allocates only the frames' vector.
  absl::Status Step(absl::Span<Character* const> characters, model::TaskRunner* runner,
                    std::vector<CharacterFrame>* frames);

 private:
  nn::Matrix x_, i_, z_, y_;
  model::MotionNetScratch scratch_;
};

}  // namespace samp::motion

#endif  // SAMP_CORE_MOTION_BATCH_H_
