#include "training/torch_support.h"

#include <dlfcn.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "core/base/seeded_random.h"

namespace samp::training::internal {

void UseThreads(int torch_threads, int blas_threads) {
  torch::set_num_threads(torch_threads);
  using SetThreads = void (*)(int);
  auto set_threads = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set_threads != nullptr) set_threads(blas_threads);
}

uint64_t EpochSeed(uint64_t seed, int epoch) {
  base::SeededRandom mix(seed ^ (0xd1b54a32d192ed03ull * static_cast<uint64_t>(epoch + 1)));
  return mix.NextBits();
}

torch::Tensor Activated(nn::Activation activation, const torch::Tensor& x) {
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

int RegisterLinears(torch::nn::Module* module, const char* name, int inputs,
                    const std::vector<int>& sizes, Linears* linears) {
  torch::nn::ModuleList list = module->register_module(name, torch::nn::ModuleList());
  for (int size : sizes) {
    list->push_back(torch::nn::Linear(inputs, size));
    linears->push_back(list->ptr<torch::nn::LinearImpl>(list->size() - 1));
    inputs = size;
  }
  return inputs;
}

torch::Tensor RunLinears(const Linears& layers, nn::Activation activation, torch::Tensor x,
                         bool activate_last) {
  for (size_t l = 0; l < layers.size(); ++l) {
    x = layers[l]->forward(x);
    if (activate_last || l + 1 < layers.size()) x = Activated(activation, x);
  }
  return x;
}

nn::Dense ToDense(const torch::nn::LinearImpl& linear) {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const torch::Tensor w = linear.weight.detach().contiguous();
  const torch::Tensor b = linear.bias.detach().contiguous();
  nn::Dense dense;
  dense.weight = Eigen::Map<const RowMajor>(w.data_ptr<float>(), w.size(0), w.size(1));
  dense.bias = Eigen::Map<const nn::Vector>(b.data_ptr<float>(), b.size(0));
  return dense;
}

torch::Tensor ToTensor(const std::vector<float>& values) {
  return torch::tensor(torch::ArrayRef<float>(values.data(), values.size()));
}

nn::Vector ToVector(const std::vector<float>& values) {
  return Eigen::Map<const nn::Vector>(values.data(), static_cast<Eigen::Index>(values.size()));
}

std::string TorchMessage(const std::exception& e) {
  std::string message = e.what();
  const size_t newline = message.find('\n');
  return newline == std::string::npos ? message : message.substr(0, newline);
}

absl::Status WriteAtomically(const std::string& path,
                             const std::function<absl::Status(const std::string&)>& write) {
  const std::string partial = path + ".partial";
  if (absl::Status status = write(partial); !status.ok()) {
    std::remove(partial.c_str());
    return status;
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::remove(partial.c_str());
    return absl::InternalError(absl::StrCat(path, ": rename: ", error.message()));
  }
  return absl::OkStatus();
}

absl::Status WriteTextAtomically(const std::string& path,
                                 const std::function<void(std::ostream&)>& write) {
  return WriteAtomically(path, [&](const std::string& partial) {
    std::ofstream out(partial, std::ios::trunc);
    if (!out) return absl::InternalError(absl::StrCat(partial, ": cannot open for writing"));
    write(out);
    if (!out.flush()) return absl::InternalError(absl::StrCat(partial, ": write failed"));
    return absl::OkStatus();
  });
}

}  // namespace samp::training::internal
