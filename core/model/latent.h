// Latent codes for MotionNet and GoalNet: z ~ N(0, sigma^2 I), drawn from a
// per-character (or per-request) seeded source.
//
// A code depends only on its source's seed and on how many codes that source
// has produced, never on the batch it is evaluated in: column b of a batch is
// filled from sources[b] alone, in row order. Together with the engine's
// per-column arithmetic (core/model/packed_layer.h) a character's frames are
// the same whether it is evaluated alone or among 200 others.
//
// Thread safety: free functions; a SeededRandom belongs to one thread at a
// time.
#ifndef SAMP_CORE_MODEL_LATENT_H_
#define SAMP_CORE_MODEL_LATENT_H_

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/base/seeded_random.h"
#include "core/nn/layers.h"

namespace samp::model {

// The authors' demo draws MotionNet's z with sigma 0.1 (method.md; the
// paper speaks of a standard normal); GoalNet's z is standard normal.
inline constexpr float kMotionNetLatentSigma = 0.1f;
inline constexpr float kGoalNetLatentSigma = 1.0f;
inline constexpr float kMaxLatentSigma = 10.0f;

// OK when sigma is finite and in [0, kMaxLatentSigma] (0 gives the mean
// code, z = 0). Errors: InvalidArgument naming `field`.
absl::Status ValidateLatentSigma(float sigma, const char* field = "sigma");

// z[j] = sigma * random->Normal() for j = 0, 1, ... in order.
// Precondition: random != nullptr.
void DrawLatent(float sigma, base::SeededRandom* random, Eigen::Ref<nn::Vector> z);

// Column b of `z` (resized to latent_size x sources.size()) from sources[b].
void DrawLatentBatch(float sigma, int latent_size, absl::Span<base::SeededRandom* const> sources,
                     nn::Matrix* z);

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_LATENT_H_
