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
#include <functional>
#include <iostream>
#include <map>
#include <set>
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

// One command's flags: each `--name=VALUE` parsed into its field, each bare
// `--name` a switch. Parse reports the first argument that is no flag of the
// command or whose value does not parse.
class Flags {
 public:
  Flags& Text(const std::string& name, std::string* field) {
    return Valued(name, [field](const std::string& v) { return *field = v, true; });
  }
  Flags& Int(const std::string& name, int* field) {
    return Valued(name, [field](const std::string& v) { return absl::SimpleAtoi(v, field); });
  }
  Flags& Seed(const std::string& name, uint64_t* field) {
    return Valued(name, [field](const std::string& v) { return absl::SimpleAtoi(v, field); });
  }
  Flags& Double(const std::string& name, double* field) {
    return Valued(name, [field](const std::string& v) { return absl::SimpleAtod(v, field); });
  }
  Flags& Float(const std::string& name, float* field) {
    return Valued(name, [field](const std::string& v) { return absl::SimpleAtof(v, field); });
  }
  Flags& Sizes(const std::string& name, std::vector<int>* field) {
    return Valued(name, [field](const std::string& v) { return ParseSizes(v, field); });
  }
  Flags& Switch(const std::string& name, bool* field) {
    switches_[name] = field;
    return *this;
  }

  // 0 when every argument is one of the flags with a good value, else the
  // usage error's exit status (the message quotes the argument).
  int Parse(const std::vector<std::string>& args) {
    for (const std::string& arg : args) {
      const size_t eq = arg.find('=');
      if (eq == std::string::npos) {
        const auto sw = switches_.find(arg);
        if (sw != switches_.end()) {
          *sw->second = true;
          continue;
        }
        if (valued_.count(arg) == 0) {
          return UsageError(absl::StrFormat("unknown argument '%s'", arg));
        }
        return UsageError(absl::StrFormat("bad value in '%s'", arg));
      }
      const auto flag = valued_.find(arg.substr(0, eq));
      if (flag == valued_.end()) return UsageError(absl::StrFormat("unknown argument '%s'", arg));
      if (!flag->second(arg.substr(eq + 1))) {
        return UsageError(absl::StrFormat("bad value in '%s'", arg));
      }
      given_.insert(flag->first);
    }
    return 0;
  }
  // Whether Parse saw `--name=VALUE`.
  bool Given(const std::string& name) const { return given_.count(name) > 0; }

 private:
  Flags& Valued(const std::string& name, std::function<bool(const std::string&)> parse) {
    valued_[name] = std::move(parse);
    return *this;
  }
  std::map<std::string, std::function<bool(const std::string&)>> valued_;
  std::map<std::string, bool*> switches_;
  std::set<std::string> given_;
};

// The value of the last --config=FILE in `args`, "" without one.
std::string ConfigPath(const std::vector<std::string>& args) {
  std::string path;
  for (const std::string& arg : args) {
    if (absl::StartsWith(arg, "--config=")) path = arg.substr(9);
  }
  return path;
}

// The config file of --config=FILE, if given, into `config`: read before the
// other flags are parsed, so that they override single fields of it. 0, or
// the usage error's exit status.
template <typename Config>
int ReadConfigFile(const std::vector<std::string>& args,
                   absl::StatusOr<Config> (*read)(const std::string&), Config* config) {
  const std::string path = ConfigPath(args);
  if (path.empty()) return 0;
  absl::StatusOr<Config> file = read(path);
  if (!file.ok()) return UsageError(std::string(file.status().message()));
  *config = *std::move(file);
  return 0;
}

// The flags both training commands have (--config's file is read by
// ReadConfigFile first; Parse only accepts the flag).
Flags TrainingFlags(std::string* data, std::string* out, std::string* config_path, bool* resume) {
  Flags flags;
  flags.Text("--data", data)
      .Text("--out", out)
      .Text("--config", config_path)
      .Switch("--resume", resume);
  return flags;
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
  if (const int rc = ReadConfigFile(args, samp::training::ReadGoalTrainerConfig, &config);
      rc != 0) {
    return rc;
  }
  std::string data, out, config_path;
  bool resume = false;
  if (const int rc = TrainingFlags(&data, &out, &config_path, &resume)
                         .Int("--epochs", &config.epochs)
                         .Int("--batch_size", &config.batch_size)
                         .Seed("--seed", &config.seed)
                         .Double("--learning_rate", &config.learning_rate)
                         .Double("--kl_weight", &config.kl_weight)
                         .Sizes("--condition_encoder", &config.architecture.condition_encoder)
                         .Sizes("--decoder_hidden", &config.architecture.decoder_hidden)
                         .Sizes("--encoder_hidden", &config.encoder_hidden)
                         .Int("--latent_size", &config.architecture.latent_size)
                         .Parse(args);
      rc != 0) {
    return rc;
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
  if (const int rc = ReadConfigFile(args, samp::training::ReadMotionTrainerConfig, &config);
      rc != 0) {
    return rc;
  }
  std::string data, out, config_path;
  bool resume = false;
  if (const int rc = TrainingFlags(&data, &out, &config_path, &resume)
                         .Int("--epochs", &config.epochs)
                         .Seed("--seed", &config.seed)
                         .Int("--threads", &config.threads)
                         .Int("--batch_size", &config.batch_size)
                         .Double("--learning_rate", &config.learning_rate)
                         .Int("--max_windows_per_epoch", &config.max_windows_per_epoch)
                         .Parse(args);
      rc != 0) {
    return rc;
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
  if (const int rc = Flags()
                         .Text("--model", &model_path)
                         .Text("--data", &data)
                         .Int("--samples", &config.samples)
                         .Seed("--seed", &config.seed)
                         .Parse(args);
      rc != 0) {
    return rc;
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
  Flags flags;
  flags.Text("--model", &model_path)
      .Text("--data", &data)
      .Int("--starts", &config.starts)
      .Int("--rollouts", &config.rollouts)
      .Double("--seconds", &config.rollout_seconds)
      .Double("--apd_seconds", &config.apd_seconds)
      .Int("--max_test_frames", &config.max_test_frames)
      .Seed("--seed", &config.seed)
      .Float("--sigma", &config.sigma)
      .Int("--threads", &config.threads);
  if (const int rc = flags.Parse(args); rc != 0) return rc;
  if (model_path.empty()) return UsageError("--model=FILE.safetensors is required");
  if (data.empty()) return UsageError("--data=FILE is required");
  // Rollouts shorter than the default APD window are measured whole.
  if (!flags.Given("--apd_seconds"))
    config.apd_seconds = std::min(config.apd_seconds, config.rollout_seconds);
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
