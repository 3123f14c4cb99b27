#include "core/motion/batch.h"

#include <algorithm>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/model/feature_layout.h"

namespace samp::motion {
namespace {

using model::FeatureLayout;

// Per-character halves are a few microseconds each: below this many
// characters per task, spreading them costs more than it saves.
constexpr int kMinCharactersPerTask = 8;

template <typename Fn>
void ForEach(size_t count, model::TaskRunner* runner, Fn&& fn) {
  const int n = static_cast<int>(count);
  const int tasks =
      runner == nullptr ? 1 : std::clamp(n / kMinCharactersPerTask, 1, runner->parallelism());
  if (tasks <= 1) {
    for (int b = 0; b < n; ++b) fn(b);
    return;
  }
  runner->Run(tasks, [&](int task) {
    const int begin = static_cast<int>(static_cast<int64_t>(n) * task / tasks);
    const int end = static_cast<int>(static_cast<int64_t>(n) * (task + 1) / tasks);
    for (int b = begin; b < end; ++b) fn(b);
  });
}

}  // namespace

absl::Status BatchStepper::Step(absl::Span<Character* const> characters, model::TaskRunner* runner,
                                std::vector<CharacterFrame>* frames) {
  frames->resize(characters.size());
  if (characters.empty()) return absl::OkStatus();
  for (size_t b = 0; b < characters.size(); ++b) {
    if (characters[b] == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("characters[", b, "]: null"));
    }
  }
  const model::MotionNet* net = characters.front()->world().motion_net.get();
  for (size_t b = 1; b < characters.size(); ++b) {
    if (characters[b]->world().motion_net.get() != net) {
      return absl::InvalidArgumentError(
          absl::StrCat("characters[", b, "]: another MotionNet than characters[0]'s"));
    }
  }
  const Eigen::Index batch = static_cast<Eigen::Index>(characters.size());
  const Eigen::Index latent = net->architecture().latent_size;
  if (x_.cols() != batch) {
    x_.resize(FeatureLayout::kMotionSize, batch);
    i_.resize(FeatureLayout::kInteractionSize, batch);
    z_.resize(latent, batch);
  }
  if (z_.rows() != latent) z_.resize(latent, batch);
  ForEach(characters.size(), runner, [&](int b) {
    characters[b]->PrepareFrame(absl::MakeSpan(x_.col(b).data(), static_cast<size_t>(x_.rows())),
                                absl::MakeSpan(i_.col(b).data(), static_cast<size_t>(i_.rows())),
                                absl::MakeSpan(z_.col(b).data(), static_cast<size_t>(z_.rows())));
  });
  if (absl::Status s = net->Evaluate(x_, i_, z_, &scratch_, &y_, runner); !s.ok()) {
    for (Character* c : characters) c->AbandonFrame();
    return s;
  }
  ForEach(characters.size(), runner, [&](int b) {
    (*frames)[static_cast<size_t>(b)] = characters[b]->FinishFrame(
        absl::MakeConstSpan(y_.col(b).data(), static_cast<size_t>(y_.rows())));
  });
  return absl::OkStatus();
}

}  // namespace samp::motion
