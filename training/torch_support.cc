#include "training/torch_support.h"

#include <dlfcn.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/seeded_random.h"

namespace samp::training::internal {

absl::Status CheckLayerSizes(const std::vector<int>& sizes, const std::string& field,
                             int min_layers) {
  constexpr int kMaxLayers = 16, kMaxSize = 16384;
  if (static_cast<int>(sizes.size()) < min_layers || sizes.size() > kMaxLayers) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: must have %d to %d layers, got %d",
                                                      field, min_layers, kMaxLayers, sizes.size()));
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] < 1 || sizes[i] > kMaxSize) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s[%d]: must be in [1, %d], got %d", field, i, kMaxSize, sizes[i]));
    }
  }
  return absl::OkStatus();
}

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

std::vector<float> FlatParameters(const torch::nn::Module& module) {
  std::vector<float> values;
  for (const torch::Tensor& p : module.parameters()) {
    const torch::Tensor c = p.detach().contiguous();
    values.insert(values.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  }
  return values;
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

absl::Status SaveCheckpoint(const std::string& path, const torch::nn::Module& module,
                            const torch::optim::Optimizer& optimizer, int epochs_done,
                            const std::vector<std::vector<double>>& history, int columns,
                            const std::string& config_key) {
  return WriteAtomically(path, [&](const std::string& partial) -> absl::Status {
    try {
      torch::serialize::OutputArchive archive, module_archive, optimizer_archive;
      module.save(module_archive);
      optimizer.save(optimizer_archive);
      archive.write("module", module_archive);
      archive.write("optimizer", optimizer_archive);
      archive.write("epoch", torch::tensor(static_cast<int64_t>(epochs_done)));
      std::vector<double> flat;
      for (const std::vector<double>& row : history)
        flat.insert(flat.end(), row.begin(), row.end());
      archive.write("history", torch::tensor(flat, torch::kFloat64).reshape({-1, columns}));
      archive.write("config", c10::IValue(config_key));
      archive.save_to(partial);
    } catch (const std::exception& e) {
      return absl::InternalError(absl::StrCat("checkpoint ", path, ": ", TorchMessage(e)));
    }
    return absl::OkStatus();
  });
}

absl::StatusOr<std::vector<std::vector<double>>> LoadCheckpoint(
    const std::string& path, const std::string& config_key, int columns, torch::nn::Module* module,
    torch::optim::Optimizer* optimizer) {
  if (!std::filesystem::exists(path)) {
    return absl::NotFoundError(absl::StrCat("checkpoint ", path, ": no such file"));
  }
  std::vector<std::vector<double>> rows;
  try {
    torch::serialize::InputArchive archive, module_archive, optimizer_archive;
    archive.load_from(path);
    c10::IValue key;
    archive.read("config", key);
    if (!key.isString() || key.toStringRef() != config_key) {
      return absl::FailedPreconditionError(
          absl::StrCat("checkpoint ", path, ": made with another config (",
                       key.isString() ? key.toStringRef() : std::string("?"), "), this run has (",
                       config_key, ")"));
    }
    archive.read("module", module_archive);
    archive.read("optimizer", optimizer_archive);
    torch::Tensor epoch, history;
    archive.read("epoch", epoch);
    archive.read("history", history);
    module->load(module_archive);
    optimizer->load(optimizer_archive);
    if (history.dim() != 2 || history.size(1) != columns ||
        history.scalar_type() != torch::kFloat64) {
      return absl::DataLossError(absl::StrCat("checkpoint ", path, ": bad loss history"));
    }
    history = history.contiguous();
    const double* values = history.data_ptr<double>();
    for (int64_t r = 0; r < history.size(0); ++r) {
      rows.emplace_back(values + columns * r, values + columns * (r + 1));
    }
    const int64_t epochs_done = epoch.item<int64_t>();
    if (static_cast<int64_t>(rows.size()) != epochs_done) {
      return absl::DataLossError(absl::StrCat("checkpoint ", path, ": ", epochs_done,
                                              " epochs done but ", rows.size(), " history rows"));
    }
  } catch (const std::exception& e) {
    return absl::DataLossError(absl::StrCat("checkpoint ", path, ": ", TorchMessage(e)));
  }
  return rows;
}

}  // namespace samp::training::internal
