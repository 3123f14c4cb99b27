#include "core/model/latent.h"

#include <cmath>

#include "absl/strings/str_format.h"

namespace samp::model {

absl::Status ValidateLatentSigma(float sigma, const char* field) {
  if (!std::isfinite(sigma) || sigma < 0.0f || sigma > kMaxLatentSigma) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s is %g, must be finite and in [0, %g]", field, sigma, kMaxLatentSigma));
  }
  return absl::OkStatus();
}

void DrawLatent(float sigma, base::SeededRandom* random, Eigen::Ref<nn::Vector> z) {
  for (Eigen::Index j = 0; j < z.size(); ++j) z[j] = sigma * random->Normal();
}

void DrawLatentBatch(float sigma, int latent_size, absl::Span<base::SeededRandom* const> sources,
                     nn::Matrix* z) {
  z->resize(latent_size, static_cast<Eigen::Index>(sources.size()));
  for (size_t b = 0; b < sources.size(); ++b) DrawLatent(sigma, sources[b], z->col(b));
}

}  // namespace samp::model
