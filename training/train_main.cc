// samp-train: trains the method's networks (docs/training.md).
//
//   samp-train goalnet --data=DIR/goalnet.sampds --out=DIR [--config=FILE] [--epochs=N]
//                      [--seed=N] [--batch_size=N] [--learning_rate=X] [--kl_weight=X]
//                      [--resume] [--condition_encoder=N,N,..] [--latent_size=N]
//                      [--decoder_hidden=N,..] [--encoder_hidden=N,..]
//   samp-train motionnet --data=DIR/motionnet.sampds --out=DIR [--config=FILE] [--resume]
//                      [--epochs=N] [--seed=N] [--threads=N] [--batch_size=N]
//                      [--learning_rate=X] [--max_windows_per_epoch=N]
// --config reads a JSON config (training/train_config.h) first; the other
// flags then override single fields of it. OUT/config.json records the
// config a run trained with.
//   samp-train evaluate-goalnet --model=FILE.safetensors --data=DIR/goalnet.sampds
//                      [--samples=N] [--seed=N]
//   samp-train evaluate-motionnet --model=FILE.safetensors --data=DIR/motionnet.sampds
//                      [--starts=N] [--rollouts=N] [--seconds=X] [--apd_seconds=X]
//                      [--max_test_frames=N] [--seed=N] [--sigma=X] [--threads=N]
//
// Exit status: 0 trained (and exported) / evaluated (the table printed); 1
// the data, the model, a checkpoint or an output file failed (the message
// names it); 2 bad command line or config.
#include <algorithm>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "core/model/dataset.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "training/goal_eval.h"
#include "training/goal_trainer.h"
#include "training/motion_eval.h"
#include "training/motion_trainer.h"
#include "training/train_config.h"

namespace {

constexpr int kUsageError = 2;
constexpr int kRunError = 1;

void PrintUsage(std::ostream& out) {
  out << "usage: samp-train goalnet --data=DIR/goalnet.sampds --out=DIR [--config=FILE]\n"
         "                  [--epochs=N] [--seed=N] [--batch_size=N] [--learning_rate=X]\n"
         "                  [--kl_weight=X] [--resume] [--condition_encoder=N,N,..]\n"
         "                  [--latent_size=N] [--decoder_hidden=N,..] [--encoder_hidden=N,..]\n"
         "Defaults: the authors' sizes (512,512,64 / 3 / 32,16,8 / 32,16,8), 100 epochs,\n"
         "batch 32, Adam 1e-3, KL weight 0.1, seed 1.\n"
         "Writes OUT/config.json, OUT/checkpoint.pt, OUT/losses.csv and OUT/losses.png (every\n"
         "epoch) and OUT/goalnet.safetensors.\n"
         "\n"
         "usage: samp-train motionnet --data=DIR/motionnet.sampds --out=DIR [--config=FILE]\n"
         "                  [--resume] [--epochs=N] [--seed=N] [--threads=N] [--batch_size=N]\n"
         "                  [--learning_rate=X] [--max_windows_per_epoch=N]\n"
         "Defaults: MotionTrainerConfig's, the authors' full size (as in\n"
         "training/configs/motionnet-full.json). Writes OUT/config.json, OUT/checkpoint.pt,\n"
         "OUT/losses.csv (every epoch) and OUT/motionnet.safetensors.\n"
         "--config=FILE: a JSON config read first; the other flags override its fields.\n"
         "\n"
         "usage: samp-train evaluate-goalnet --model=FILE.safetensors --data=DIR/goalnet.sampds\n"
         "                  [--samples=N] [--seed=N]\n"
         "Prints GoalNet's figures on the test split (held-out objects) beside the paper's:\n"
         "best-of-N and mean errors, APD over N goals from the prior (default 10, seed 1).\n"
         "\n"
         "usage: samp-train evaluate-motionnet --model=FILE.safetensors\n"
         "                  --data=DIR/motionnet.sampds [--starts=N] [--rollouts=N]\n"
         "                  [--seconds=X] [--apd_seconds=X] [--max_test_frames=N] [--seed=N]\n"
         "                  [--sigma=X] [--threads=N]\n"
         "Prints MotionNet's figures on the test split beside the paper's: teacher-forced\n"
         "reconstruction (all test frames, or --max_test_frames evenly spaced), stability of\n"
         "rollouts fed their own predictions (default 20 starts x 10 rollouts of 60 s) and\n"
         "the APD of the rollouts of each start over their first 10 s (sigma 0.1, seed 1).\n"
         "\n"
         "Exit status: 0 done, 1 data/model/checkpoint/output error, 2 usage or config error.\n";
}

// "512,512,64" -> {512, 512, 64}; an empty value is an empty list.
bool ParseSizes(const std::string& value, std::vector<int>* sizes) {
  sizes->clear();
  if (value.empty()) return true;
  for (absl::string_view part : absl::StrSplit(value, ',')) {
    int size = 0;
    if (!absl::SimpleAtoi(part, &size)) return false;
    sizes->push_back(size);
  }
  return true;
}

int UsageError(const std::string& message) {
  std::cerr << "samp-train: " << message << "\n";
  PrintUsage(std::cerr);
  return kUsageError;
}

// The value of the last --config=FILE in `args`, "" without one.
std::string ConfigPath(const std::vector<std::string>& args) {
  std::string path;
  for (const std::string& arg : args) {
    if (absl::StartsWith(arg, "--config=")) path = arg.substr(9);
  }
  return path;
}

// OUT/config.json, so that every model directory records its config.
int RecordConfig(const std::string& command, const std::string& out, const std::string& json) {
  const std::string path = out + "/" + std::string(samp::training::kConfigFileName);
  const absl::Status status = samp::training::WriteFileAtomically(path, json);
  if (!status.ok()) {
    std::cerr << "samp-train " << command << ": " << status << "\n";
    return kRunError;
  }
  return 0;
}

// The arguments both training commands require, and their config's
// validity: 0 when all is well, else the usage error's exit status.
int CheckTrainingArguments(const std::string& data, const std::string& out,
                           const absl::Status& validity) {
  if (data.empty()) return UsageError("--data=FILE is required");
  if (out.empty()) return UsageError("--out=DIR is required");
  if (!validity.ok()) return UsageError(std::string(validity.message()));
  return 0;
}

// What both training commands do once their flags are read: record the
// config, train, print one summary line. A fresh run records its config
// before training, so that an interrupted run has it too; a resumed one only
// once the checkpoint accepted it.
template <typename TrainFn, typename SummaryFn>
int Train(const std::string& command, const std::string& out, bool resume,
          const std::string& config_json, TrainFn train, SummaryFn summary) {
  if (!resume) {
    if (const int rc = RecordConfig(command, out, config_json); rc != 0) return rc;
  }
  const auto result = train();
  if (!result.ok()) {
    std::cerr << "samp-train " << command << ": " << result.status() << "\n";
    return kRunError;
  }
  if (resume) {
    if (const int rc = RecordConfig(command, out, config_json); rc != 0) return rc;
  }
  std::cout << absl::StrFormat("%s: %s; %.1f s this run; weights %s\n", command, summary(*result),
                               result->seconds, result->weights_path);
  return 0;
}

int RunGoalNet(const std::vector<std::string>& args) {
  samp::training::GoalTrainerConfig config;
  // The file first, so that the flags below override single fields of it.
  if (const std::string path = ConfigPath(args); !path.empty()) {
    absl::StatusOr<samp::training::GoalTrainerConfig> read =
        samp::training::ReadGoalTrainerConfig(path);
    if (!read.ok()) return UsageError(std::string(read.status().message()));
    config = *std::move(read);
  }
  std::string data, out;
  bool resume = false;
  for (const std::string& arg : args) {
    const size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    const bool has_value = eq != std::string::npos;
    auto parse_int = [&](int* field) {
      if (!has_value || !absl::SimpleAtoi(value, field)) return false;
      return true;
    };
    auto parse_double = [&](double* field) {
      if (!has_value || !absl::SimpleAtod(value, field)) return false;
      return true;
    };
    bool ok = true;
    if (name == "--data" && has_value) {
      data = value;
    } else if (name == "--out" && has_value) {
      out = value;
    } else if (name == "--config" && has_value) {
      // Read above.
    } else if (name == "--epochs") {
      ok = parse_int(&config.epochs);
    } else if (name == "--batch_size") {
      ok = parse_int(&config.batch_size);
    } else if (name == "--seed") {
      ok = has_value && absl::SimpleAtoi(value, &config.seed);
    } else if (name == "--learning_rate") {
      ok = parse_double(&config.learning_rate);
    } else if (name == "--kl_weight") {
      ok = parse_double(&config.kl_weight);
    } else if (name == "--condition_encoder") {
      ok = has_value && ParseSizes(value, &config.architecture.condition_encoder);
    } else if (name == "--decoder_hidden") {
      ok = has_value && ParseSizes(value, &config.architecture.decoder_hidden);
    } else if (name == "--encoder_hidden") {
      ok = has_value && ParseSizes(value, &config.encoder_hidden);
    } else if (name == "--latent_size") {
      ok = parse_int(&config.architecture.latent_size);
    } else if (arg == "--resume") {
      resume = true;
    } else {
      return UsageError(absl::StrFormat("unknown argument '%s'", arg));
    }
    if (!ok) return UsageError(absl::StrFormat("bad value in '%s'", arg));
  }
  if (const int rc = CheckTrainingArguments(data, out, config.Validate()); rc != 0) return rc;
  return Train(
      "goalnet", out, resume, samp::training::GoalTrainerConfigJson(config),
      [&] { return samp::training::TrainGoalNet(config, data, out, resume, &std::cerr); },
      [](const samp::training::GoalTrainingResult& result) {
        const samp::training::GoalEpochLosses& last = result.history.back();
        return absl::StrFormat(
            "%d epochs, last: train recon %.5f, train kl %.5f, test recon %.5f (%.2f cm, %.2f "
            "deg)",
            result.history.size(), last.train_recon, last.train_kl, last.test_recon,
            100 * last.test_position_m, last.test_angle_deg);
      });
}

int RunMotionNet(const std::vector<std::string>& args) {
  samp::training::MotionTrainerConfig config;
  if (const std::string path = ConfigPath(args); !path.empty()) {
    absl::StatusOr<samp::training::MotionTrainerConfig> read =
        samp::training::ReadMotionTrainerConfig(path);
    if (!read.ok()) return UsageError(std::string(read.status().message()));
    config = *std::move(read);
  }
  std::string data, out;
  bool resume = false;
  for (const std::string& arg : args) {
    const size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const bool has_value = eq != std::string::npos;
    const std::string value = has_value ? arg.substr(eq + 1) : "";
    bool ok = has_value;
    if (arg == "--resume") {
      resume = true;
      ok = true;
    } else if (name == "--data") {
      data = value;
    } else if (name == "--out") {
      out = value;
    } else if (name == "--config") {
      // Read above.
    } else if (name == "--epochs") {
      ok = ok && absl::SimpleAtoi(value, &config.epochs);
    } else if (name == "--seed") {
      ok = ok && absl::SimpleAtoi(value, &config.seed);
    } else if (name == "--threads") {
      ok = ok && absl::SimpleAtoi(value, &config.threads);
    } else if (name == "--batch_size") {
      ok = ok && absl::SimpleAtoi(value, &config.batch_size);
    } else if (name == "--learning_rate") {
      ok = ok && absl::SimpleAtod(value, &config.learning_rate);
    } else if (name == "--max_windows_per_epoch") {
      ok = ok && absl::SimpleAtoi(value, &config.max_windows_per_epoch);
    } else {
      return UsageError(absl::StrFormat("unknown argument '%s'", arg));
    }
    if (!ok) return UsageError(absl::StrFormat("bad value in '%s'", arg));
  }
  if (const int rc = CheckTrainingArguments(data, out, config.Validate()); rc != 0) return rc;
  return Train(
      "motionnet", out, resume, samp::training::MotionTrainerConfigJson(config),
      [&] { return samp::training::TrainMotionNet(config, data, out, resume, &std::cerr); },
      [](const samp::training::MotionTrainingResult& result) {
        const samp::training::MotionEpochLosses& last = result.history.back();
        return absl::StrFormat(
            "%d epochs, last: train recon %.4f, train kl %.4f, test recon %.4f (%.2f cm)",
            result.history.size(), last.train_recon, last.train_kl, last.test_recon,
            last.test_joint_cm);
      });
}

int RunEvaluateGoalNet(const std::vector<std::string>& args) {
  samp::training::GoalEvalConfig config;
  std::string model_path, data;
  for (const std::string& arg : args) {
    const size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const bool has_value = eq != std::string::npos;
    const std::string value = has_value ? arg.substr(eq + 1) : "";
    bool ok = has_value;
    if (name == "--model") {
      model_path = value;
    } else if (name == "--data") {
      data = value;
    } else if (name == "--samples") {
      ok = ok && absl::SimpleAtoi(value, &config.samples);
    } else if (name == "--seed") {
      ok = ok && absl::SimpleAtoi(value, &config.seed);
    } else {
      return UsageError(absl::StrFormat("unknown argument '%s'", arg));
    }
    if (!ok) return UsageError(absl::StrFormat("bad value in '%s'", arg));
  }
  if (model_path.empty()) return UsageError("--model=FILE.safetensors is required");
  if (data.empty()) return UsageError("--data=FILE is required");
  if (config.samples < 2 || config.samples > samp::model::GoalNetLimits::kMaxGoals) {
    return UsageError(absl::StrFormat("--samples: must be in [2, %d], got %d",
                                      samp::model::GoalNetLimits::kMaxGoals, config.samples));
  }
  const auto net = samp::model::GoalNet::Load(model_path);
  if (!net.ok()) {
    std::cerr << "samp-train evaluate-goalnet: " << model_path << ": " << net.status() << "\n";
    return kRunError;
  }
  const auto dataset = samp::model::GoalDatasetReader::Open(data);
  if (!dataset.ok()) {
    std::cerr << "samp-train evaluate-goalnet: " << data << ": " << dataset.status() << "\n";
    return kRunError;
  }
  const absl::StatusOr<samp::training::GoalEvalReport> report =
      samp::training::EvaluateGoalNet(**net, **dataset, config);
  if (!report.ok()) {
    std::cerr << "samp-train evaluate-goalnet: " << report.status() << "\n";
    return kRunError;
  }
  std::cout << samp::training::FormatGoalEvalReport(*report);
  return 0;
}

int RunEvaluateMotionNet(const std::vector<std::string>& args) {
  samp::training::MotionEvalConfig config;
  std::string model_path, data;
  bool apd_given = false;
  for (const std::string& arg : args) {
    const size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const bool has_value = eq != std::string::npos;
    const std::string value = has_value ? arg.substr(eq + 1) : "";
    bool ok = has_value;
    if (name == "--model") {
      model_path = value;
    } else if (name == "--data") {
      data = value;
    } else if (name == "--starts") {
      ok = ok && absl::SimpleAtoi(value, &config.starts);
    } else if (name == "--rollouts") {
      ok = ok && absl::SimpleAtoi(value, &config.rollouts);
    } else if (name == "--seconds") {
      ok = ok && absl::SimpleAtod(value, &config.rollout_seconds);
    } else if (name == "--apd_seconds") {
      ok = ok && absl::SimpleAtod(value, &config.apd_seconds);
      apd_given = true;
    } else if (name == "--max_test_frames") {
      ok = ok && absl::SimpleAtoi(value, &config.max_test_frames);
    } else if (name == "--seed") {
      ok = ok && absl::SimpleAtoi(value, &config.seed);
    } else if (name == "--sigma") {
      ok = ok && absl::SimpleAtof(value, &config.sigma);
    } else if (name == "--threads") {
      ok = ok && absl::SimpleAtoi(value, &config.threads);
    } else {
      return UsageError(absl::StrFormat("unknown argument '%s'", arg));
    }
    if (!ok) return UsageError(absl::StrFormat("bad value in '%s'", arg));
  }
  if (model_path.empty()) return UsageError("--model=FILE.safetensors is required");
  if (data.empty()) return UsageError("--data=FILE is required");
  // Rollouts shorter than the default APD window are measured whole.
  if (!apd_given) config.apd_seconds = std::min(config.apd_seconds, config.rollout_seconds);
  if (const absl::Status status = config.Validate(); !status.ok()) {
    return UsageError(std::string(status.message()));
  }
  const auto net = samp::model::MotionNet::Load(model_path);
  if (!net.ok()) {
    std::cerr << "samp-train evaluate-motionnet: " << model_path << ": " << net.status() << "\n";
    return kRunError;
  }
  const auto dataset = samp::model::MotionDatasetReader::Open(data);
  if (!dataset.ok()) {
    std::cerr << "samp-train evaluate-motionnet: " << data << ": " << dataset.status() << "\n";
    return kRunError;
  }
  config.progress = &std::cerr;
  const absl::StatusOr<samp::training::MotionEvalReport> report =
      samp::training::EvaluateMotionNet(**net, **dataset, config);
  if (!report.ok()) {
    std::cerr << "samp-train evaluate-motionnet: " << report.status() << "\n";
    return kRunError;
  }
  std::cout << samp::training::FormatMotionEvalReport(*report);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return UsageError("missing command");
  const std::string command = argv[1];
  if (command == "--help" || command == "help") {
    PrintUsage(std::cout);
    return 0;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "goalnet") return RunGoalNet(args);
  if (command == "motionnet") return RunMotionNet(args);
  if (command == "evaluate-goalnet") return RunEvaluateGoalNet(args);
  if (command == "evaluate-motionnet") return RunEvaluateMotionNet(args);
  return UsageError(
      absl::StrFormat("unknown command '%s' (commands: goalnet, motionnet, evaluate-goalnet, "
                      "evaluate-motionnet)",
                      command));
}
