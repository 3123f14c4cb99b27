#include "tests/core/model/torch_reference.h"

#include <dlfcn.h>
#include <torch/torch.h>

#include <vector>

#include "absl/strings/str_format.h"

namespace samp::model::torch_reference {
namespace {

// A column-major Eigen matrix is a row-major torch tensor of the transposed
// shape, without copying (the tensor must not outlive the matrix).
torch::Tensor View(const nn::Matrix& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.cols(), m.rows()});
}

torch::Tensor Copy(const float* data, std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<float*>(data), shape).clone();
}

torch::Tensor Activated(nn::Activation activation, torch::Tensor x) {
  switch (activation) {
    case nn::Activation::kLinear:
      return x;
    case nn::Activation::kElu:
      return torch::elu(x);
    case nn::Activation::kRelu:
      return torch::relu(x);
  }
  return x;
}

// x [batch, inputs] -> [batch, outputs]. The weight is stored transposed
// ([inputs, outputs]) so that addmm reads it without a transpose flag.
struct TorchDense {
  explicit TorchDense(const nn::Dense& d)
      : weight_t(Copy(d.weight.data(), {d.inputs(), d.outputs()})),
        bias(Copy(d.bias.data(), {d.outputs()})) {}
  torch::Tensor Forward(const torch::Tensor& x) const { return torch::addmm(bias, x, weight_t); }
  torch::Tensor weight_t, bias;
};

// All experts in one addmm: [batch, inputs] x [inputs, K * outputs] plus
// every expert's bias, then per character [1, K] x [K, outputs] (bmm).
struct TorchMixture {
  explicit TorchMixture(const nn::Mixture& m)
      : experts(m.experts()),
        outputs(m.outputs()),
        weight_t(Copy(m.stacked_weight.data(), {m.inputs(), int64_t{m.experts()} * m.outputs()})),
        bias(Copy(m.biases.data(), {int64_t{m.experts()} * m.outputs()})) {}
  torch::Tensor Forward(const torch::Tensor& x, const torch::Tensor& gating) const {
    const int64_t batch = x.size(0);
    const torch::Tensor all = torch::addmm(bias, x, weight_t).view({batch, experts, outputs});
    return torch::bmm(gating.unsqueeze(1), all).squeeze(1);
  }
  int64_t experts, outputs;
  torch::Tensor weight_t, bias;
};

torch::Tensor Stat(const nn::Vector& v) { return Copy(v.data(), {v.size()}); }

void ToMatrix(const torch::Tensor& t, nn::Matrix* m) {
  const torch::Tensor c = t.contiguous();
  m->resize(c.size(1), c.size(0));
  std::copy(c.data_ptr<float>(), c.data_ptr<float>() + c.numel(), m->data());
}

}  // namespace

std::string ConfigureTorchThreads(int torch_threads, int blas_threads) {
  torch::set_num_threads(torch_threads);
  // OpenBLAS is loaded by libtorch, not linked by us: look its controls up.
  using SetThreads = void (*)(int);
  using CoreName = char* (*)();
  auto set_threads = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  auto core_name = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (set_threads == nullptr) {
    return absl::StrFormat("torch %d thread(s), BLAS is not OpenBLAS (threads unchanged)",
                           torch::get_num_threads());
  }
  set_threads(blas_threads);
  return absl::StrFormat("torch %d thread(s), OpenBLAS %d thread(s) (%s kernels)",
                         torch::get_num_threads(), blas_threads,
                         core_name != nullptr ? core_name() : "unknown");
}

struct TorchMotionNet::Impl {
  MotionNetArchitecture architecture;
  std::vector<TorchDense> encoder, gating;
  std::vector<TorchMixture> prediction;
  torch::Tensor x_mean, x_std, y_mean, y_std, i_mean, i_std;
};

TorchMotionNet::TorchMotionNet(const MotionNet& net) : impl_(new Impl) {
  impl_->architecture = net.architecture();
  for (const nn::Dense& d : net.weights().interaction_encoder) impl_->encoder.emplace_back(d);
  for (const nn::Dense& d : net.weights().gating) impl_->gating.emplace_back(d);
  for (const nn::Mixture& m : net.weights().prediction) impl_->prediction.emplace_back(m);
  const MotionNetNormalization& n = net.normalization();
  impl_->x_mean = Stat(n.x_mean);
  impl_->x_std = Stat(n.x_std);
  impl_->y_mean = Stat(n.y_mean);
  impl_->y_std = Stat(n.y_std);
  impl_->i_mean = Stat(n.i_mean);
  impl_->i_std = Stat(n.i_std);
}

TorchMotionNet::~TorchMotionNet() = default;

void TorchMotionNet::Evaluate(const nn::Matrix& x_raw, const nn::Matrix& i_raw, const nn::Matrix& z,
                              nn::Matrix* y_raw) {
  torch::NoGradGuard no_grad;
  const Impl& m = *impl_;
  const MotionNetArchitecture& a = m.architecture;
  const torch::Tensor zt = View(z);
  const torch::Tensor x = (View(x_raw) - m.x_mean) / m.x_std;
  torch::Tensor e = (View(i_raw) - m.i_mean) / m.i_std;
  for (const TorchDense& layer : m.encoder) {
    e = Activated(a.interaction_encoder_activation, layer.Forward(e));
  }
  torch::Tensor g = torch::cat({zt, x}, 1);
  for (size_t l = 0; l < m.gating.size(); ++l) {
    g = m.gating[l].Forward(g);
    if (l + 1 < m.gating.size()) g = Activated(a.gating_activation, g);
  }
  g = torch::softmax(g, 1);
  torch::Tensor h = torch::cat({zt, x, e}, 1);
  for (size_t l = 0; l < m.prediction.size(); ++l) {
    h = m.prediction[l].Forward(h, g);
    if (l + 1 < m.prediction.size()) h = torch::cat({zt, Activated(a.expert_activation, h)}, 1);
  }
  ToMatrix(h * m.y_std + m.y_mean, y_raw);
}

struct TorchGoalNet::Impl {
  GoalNetArchitecture architecture;
  std::vector<TorchDense> encoder, decoder;
  torch::Tensor i_mean, i_std, goal_mean, goal_std;
};

TorchGoalNet::TorchGoalNet(const GoalNet& net) : impl_(new Impl) {
  impl_->architecture = net.architecture();
  for (const nn::Dense& d : net.weights().condition_encoder) impl_->encoder.emplace_back(d);
  for (const nn::Dense& d : net.weights().decoder) impl_->decoder.emplace_back(d);
  const GoalNetNormalization& n = net.normalization();
  impl_->i_mean = Stat(n.i_mean);
  impl_->i_std = Stat(n.i_std);
  impl_->goal_mean = Stat(n.goal_mean);
  impl_->goal_std = Stat(n.goal_std);
}

TorchGoalNet::~TorchGoalNet() = default;

void TorchGoalNet::Decode(const nn::Vector& grid, const nn::Matrix& z, nn::Matrix* goals) {
  torch::NoGradGuard no_grad;
  const Impl& m = *impl_;
  const int64_t count = z.cols();
  torch::Tensor c =
      (torch::from_blob(const_cast<float*>(grid.data()), {1, grid.size()}) - m.i_mean) / m.i_std;
  for (size_t l = 0; l < m.encoder.size(); ++l) {
    c = m.encoder[l].Forward(c);
    if (l + 1 < m.encoder.size()) c = Activated(m.architecture.activation, c);
  }
  torch::Tensor d = torch::cat({View(z), c.expand({count, c.size(1)})}, 1);
  for (size_t l = 0; l < m.decoder.size(); ++l) {
    d = m.decoder[l].Forward(d);
    if (l + 1 < m.decoder.size()) d = Activated(m.architecture.activation, d);
  }
  ToMatrix(d * m.goal_std + m.goal_mean, goals);
}

}  // namespace samp::model::torch_reference
