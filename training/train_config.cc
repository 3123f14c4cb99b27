#include "training/train_config.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/nn/layers.h"
#include "nlohmann/json.hpp"

namespace samp::training {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// The one schema of both files: each config's fields in declaration order,
// visited by the writer and the reader alike, so the two cannot disagree.
template <typename Visitor>
void VisitFields(Visitor& v, GoalTrainerConfig& c) {
  v.Tag("goalnet");
  v.BeginObject("architecture");
  v.Int("interaction_size", &c.architecture.interaction_size);
  v.Sizes("condition_encoder", &c.architecture.condition_encoder);
  v.Int("latent_size", &c.architecture.latent_size);
  v.Sizes("decoder_hidden", &c.architecture.decoder_hidden);
  v.Int("goal_size", &c.architecture.goal_size);
  v.Activation("activation", &c.architecture.activation);
  v.EndObject();
  v.Sizes("encoder_hidden", &c.encoder_hidden);
  v.Int("epochs", &c.epochs);
  v.Int("batch_size", &c.batch_size);
  v.Double("learning_rate", &c.learning_rate);
  v.Double("kl_weight", &c.kl_weight);
  v.UInt64("seed", &c.seed);
  v.Int("progress_every", &c.progress_every);
}

template <typename Visitor>
void VisitFields(Visitor& v, MotionTrainerConfig& c) {
  v.Tag("motionnet");
  v.BeginObject("architecture");
  v.Int("state_size", &c.architecture.state_size);
  v.Int("interaction_size", &c.architecture.interaction_size);
  v.Int("latent_size", &c.architecture.latent_size);
  v.Int("experts", &c.architecture.experts);
  v.Sizes("interaction_encoder", &c.architecture.interaction_encoder);
  v.Sizes("gating_hidden", &c.architecture.gating_hidden);
  v.Sizes("expert_hidden", &c.architecture.expert_hidden);
  v.Activation("interaction_encoder_activation", &c.architecture.interaction_encoder_activation);
  v.Activation("gating_activation", &c.architecture.gating_activation);
  v.Activation("expert_activation", &c.architecture.expert_activation);
  v.EndObject();
  v.Sizes("encoder_state_hidden", &c.encoder_state_hidden);
  v.Sizes("encoder_interaction_hidden", &c.encoder_interaction_hidden);
  v.Int("epochs", &c.epochs);
  v.Int("batch_size", &c.batch_size);
  v.Int("rollout_length", &c.rollout_length);
  v.Double("learning_rate", &c.learning_rate);
  v.Double("final_learning_rate_share", &c.final_learning_rate_share);
  v.Double("kl_weight", &c.kl_weight);
  v.Int("sampling_start_epoch", &c.sampling_start_epoch);
  v.Int("sampling_full_epoch", &c.sampling_full_epoch);
  v.Int("max_windows_per_epoch", &c.max_windows_per_epoch);
  v.Int("max_test_frames", &c.max_test_frames);
  v.Int("threads", &c.threads);
  v.UInt64("seed", &c.seed);
  v.Int("progress_every", &c.progress_every);
}

constexpr char kTrainerKey[] = "trainer";

// nlohmann's indented dump puts every number of a size list on its own
// line; a config reads better with objects indented and arrays on one line.
void Print(const OrderedJson& value, const std::string& indent, std::string* out) {
  if (value.is_object()) {
    if (value.empty()) {
      *out += "{}";
      return;
    }
    *out += "{\n";
    bool first = true;
    for (const auto& [key, item] : value.items()) {
      if (!first) *out += ",\n";
      first = false;
      *out += indent + "  " + OrderedJson(key).dump() + ": ";
      Print(item, indent + "  ", out);
    }
    *out += "\n" + indent + "}";
  } else if (value.is_array()) {
    *out += "[";
    for (size_t i = 0; i < value.size(); ++i) {
      if (i > 0) *out += ", ";
      Print(value[i], indent, out);
    }
    *out += "]";
  } else {
    *out += value.dump();
  }
}

class Writer {
 public:
  void Tag(const char* trainer) { Current()[kTrainerKey] = trainer; }
  void BeginObject(const char* name) { stack_.emplace_back(name, OrderedJson::object()); }
  void EndObject() {
    auto [name, object] = std::move(stack_.back());
    stack_.pop_back();
    Current()[name] = std::move(object);
  }
  void Int(const char* name, const int* value) { Current()[name] = *value; }
  void UInt64(const char* name, const uint64_t* value) { Current()[name] = *value; }
  void Double(const char* name, const double* value) { Current()[name] = *value; }
  void Sizes(const char* name, const std::vector<int>* sizes) { Current()[name] = *sizes; }
  void Activation(const char* name, const nn::Activation* activation) {
    Current()[name] = std::string(nn::ActivationName(*activation));
  }
  std::string Text() const {
    std::string text;
    Print(root_, "", &text);
    return text + "\n";
  }

 private:
  OrderedJson& Current() { return stack_.empty() ? root_ : stack_.back().second; }
  OrderedJson root_ = OrderedJson::object();
  std::vector<std::pair<std::string, OrderedJson>> stack_;
};

std::string TypeName(const Json& value) {
  if (value.is_number_integer()) return "an integer";
  if (value.is_number_float()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

// Reads the fields the visit names from a parsed document. The first error
// is kept and later calls do nothing; EndObject (and Finish, for the top
// level) reports any key of the object that no field consumed.
class Reader {
 public:
  Reader(const Json& root, const std::string& what) : what_(what) {
    frames_.push_back({&root, "", {}});
  }

  void Tag(const char* trainer) {
    const Json* value = Take(kTrainerKey);
    if (value == nullptr) return;
    if (!value->is_string()) return Fail(kTrainerKey, "must be a string, got " + TypeName(*value));
    if (value->get<std::string>() != trainer) {
      Fail(kTrainerKey, absl::StrFormat("is \"%s\": this is not a %s config",
                                        value->get<std::string>(), trainer));
    }
  }
  void BeginObject(const char* name) {
    const Json* value = Take(name);
    // A missing or rejected object still gets a frame (with no document), so
    // that BeginObject and EndObject stay paired.
    if (value != nullptr && !value->is_object()) {
      Fail(name, "must be an object, got " + TypeName(*value));
      value = nullptr;
    }
    frames_.push_back({value, Path(name), {}});
  }
  void EndObject() {
    CheckUnknownKeys();
    frames_.pop_back();
  }
  void Int(const char* name, int* field) {
    const Json* value = Take(name);
    if (value == nullptr) return;
    int64_t v = 0;
    if (ReadInteger(name, *value, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(),
                    &v)) {
      *field = static_cast<int>(v);
    }
  }
  void UInt64(const char* name, uint64_t* field) {
    const Json* value = Take(name);
    if (value == nullptr) return;
    const bool negative =
        value->is_number_integer() && !value->is_number_unsigned() && value->get<int64_t>() < 0;
    if (!value->is_number_integer() || negative) {
      return Fail(name, "must be a non-negative integer, got " + Describe(*value));
    }
    *field = value->get<uint64_t>();
  }
  void Double(const char* name, double* field) {
    const Json* value = Take(name);
    if (value == nullptr) return;
    if (!value->is_number()) return Fail(name, "must be a number, got " + TypeName(*value));
    *field = value->get<double>();
  }
  void Sizes(const char* name, std::vector<int>* field) {
    const Json* value = Take(name);
    if (value == nullptr) return;
    if (!value->is_array()) {
      return Fail(name, "must be an array of integers, got " + TypeName(*value));
    }
    std::vector<int> sizes;
    for (size_t i = 0; i < value->size(); ++i) {
      int64_t v = 0;
      if (!ReadInteger(absl::StrCat(name, "[", i, "]"), (*value)[i],
                       std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), &v)) {
        return;
      }
      sizes.push_back(static_cast<int>(v));
    }
    *field = std::move(sizes);
  }
  void Activation(const char* name, nn::Activation* field) {
    const Json* value = Take(name);
    if (value == nullptr) return;
    if (!value->is_string()) return Fail(name, "must be a string, got " + TypeName(*value));
    absl::StatusOr<nn::Activation> parsed = nn::ParseActivation(value->get<std::string>());
    if (!parsed.ok()) return Fail(name, std::string(parsed.status().message()));
    *field = *parsed;
  }

  absl::Status Finish() {
    CheckUnknownKeys();
    return status_;
  }

 private:
  struct Frame {
    const Json* object;  // null: absent (its fields keep their defaults)
    std::string path;    // "" at the top, "architecture" below it
    std::set<std::string> consumed;
  };

  std::string Path(const std::string& name) const {
    const std::string& parent = frames_.back().path;
    return parent.empty() ? name : absl::StrCat(parent, ".", name);
  }

  void Fail(const std::string& name, const std::string& message) {
    if (!status_.ok()) return;
    status_ = absl::InvalidArgumentError(
        absl::StrFormat("%s: key \"%s\" %s", what_, Path(name), message));
  }

  const Json* Take(const char* name) {
    Frame& frame = frames_.back();
    if (!status_.ok() || frame.object == nullptr) return nullptr;
    frame.consumed.insert(name);
    const auto found = frame.object->find(name);
    return found == frame.object->end() ? nullptr : &*found;
  }

  static std::string Describe(const Json& value) {
    return value.is_number() ? value.dump() : TypeName(value);
  }

  bool ReadInteger(const std::string& name, const Json& value, int64_t min, int64_t max,
                   int64_t* out) {
    if (!value.is_number_integer()) {
      Fail(name, "must be an integer, got " + Describe(value));
      return false;
    }
    if (value.is_number_unsigned() && value.get<uint64_t>() > static_cast<uint64_t>(max)) {
      Fail(name, absl::StrFormat("is %s, out of the range [%d, %d]", value.dump(), min, max));
      return false;
    }
    const int64_t v = value.get<int64_t>();
    if (v < min || v > max) {
      Fail(name, absl::StrFormat("is %d, out of the range [%d, %d]", v, min, max));
      return false;
    }
    *out = v;
    return true;
  }

  void CheckUnknownKeys() {
    const Frame& frame = frames_.back();
    if (!status_.ok() || frame.object == nullptr) return;
    for (const auto& [key, value] : frame.object->items()) {
      if (frame.consumed.count(key) == 0) {
        std::vector<std::string> known(frame.consumed.begin(), frame.consumed.end());
        Fail(key,
             absl::StrFormat("is not a config field (known here: %s)", absl::StrJoin(known, ", ")));
        return;
      }
    }
  }

  std::string what_;
  std::vector<Frame> frames_;
  absl::Status status_;
};

// A SAX pass before the DOM parse: nlohmann reports the error's position
// only through exceptions or SAX, and silently keeps the last of repeated
// keys, which would hide a misedit.
class CheckingSax {
 public:
  bool null() { return true; }
  bool boolean(bool) { return true; }
  bool number_integer(Json::number_integer_t) { return true; }
  bool number_unsigned(Json::number_unsigned_t) { return true; }
  bool number_float(Json::number_float_t, const Json::string_t&) { return true; }
  bool string(Json::string_t&) { return true; }
  bool binary(Json::binary_t&) { return true; }
  bool start_object(std::size_t) {
    keys_.emplace_back();
    return true;
  }
  bool key(Json::string_t& key) {
    if (!keys_.back().insert(key).second) {
      error_ = absl::StrFormat("repeats the key \"%s\"", key);
      return false;
    }
    return true;
  }
  bool end_object() {
    keys_.pop_back();
    return true;
  }
  bool start_array(std::size_t) { return true; }
  bool end_array() { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& error) {
    // what() is "[json.exception.parse_error.101] parse error at line 3,
    // column 7: syntax error ..."; the bracketed id means nothing to a user.
    std::string message = error.what();
    if (const size_t end = message.find("] ");
        message.rfind("[json.", 0) == 0 && end != std::string::npos) {
      message = message.substr(end + 2);
    }
    error_ = "is not valid JSON: " + message;
    return false;
  }
  const std::string& error() const { return error_; }

 private:
  std::vector<std::set<std::string>> keys_;
  std::string error_;
};

template <typename Config>
absl::StatusOr<Config> Parse(std::string_view json, const std::string& what) {
  if (static_cast<int64_t>(json.size()) > kMaxConfigFileBytes) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d bytes, more than the limit of %d",
                                                      what, json.size(), kMaxConfigFileBytes));
  }
  CheckingSax sax;
  if (!Json::sax_parse(json.begin(), json.end(), &sax) || !sax.error().empty()) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": ", sax.error()));
  }
  const Json root = Json::parse(json.begin(), json.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": is not valid JSON"));
  }
  if (!root.is_object()) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": must be a JSON object, got ", TypeName(root)));
  }
  Config config;
  Reader reader(root, what);
  VisitFields(reader, config);
  if (absl::Status status = reader.Finish(); !status.ok()) return status;
  if (absl::Status status = config.Validate(); !status.ok()) {
    return absl::Status(status.code(), absl::StrCat(what, ": ", status.message()));
  }
  return config;
}

template <typename Config>
absl::StatusOr<Config> Read(const std::string& path) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error) {
    if (error == std::errc::no_such_file_or_directory) {
      return absl::NotFoundError(absl::StrCat(path, ": no such file"));
    }
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", error.message()));
  }
  if (size > static_cast<uintmax_t>(kMaxConfigFileBytes)) {
    return absl::InvalidArgumentError(absl::StrFormat("%s: %d bytes, more than the limit of %d",
                                                      path, size, kMaxConfigFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(path, ": cannot open for reading"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::InvalidArgumentError(absl::StrCat(path, ": read failed"));
  return Parse<Config>(text.str(), path);
}

template <typename Config>
std::string ToJson(Config config) {
  Writer writer;
  VisitFields(writer, config);
  return writer.Text();
}

}  // namespace

absl::StatusOr<GoalTrainerConfig> ParseGoalTrainerConfig(std::string_view json,
                                                         std::string_view what) {
  return Parse<GoalTrainerConfig>(json, std::string(what));
}
absl::StatusOr<GoalTrainerConfig> ReadGoalTrainerConfig(const std::string& path) {
  return Read<GoalTrainerConfig>(path);
}
std::string GoalTrainerConfigJson(const GoalTrainerConfig& config) { return ToJson(config); }

absl::StatusOr<MotionTrainerConfig> ParseMotionTrainerConfig(std::string_view json,
                                                             std::string_view what) {
  return Parse<MotionTrainerConfig>(json, std::string(what));
}
absl::StatusOr<MotionTrainerConfig> ReadMotionTrainerConfig(const std::string& path) {
  return Read<MotionTrainerConfig>(path);
}
std::string MotionTrainerConfigJson(const MotionTrainerConfig& config) { return ToJson(config); }

absl::Status WriteFileAtomically(const std::string& path, std::string_view text) {
  std::error_code error;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) {
    std::filesystem::create_directories(parent, error);
    if (error) return absl::InternalError(absl::StrCat(parent.string(), ": ", error.message()));
  }
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) return absl::InternalError(absl::StrCat(partial, ": cannot open for writing"));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out.flush()) return absl::InternalError(absl::StrCat(partial, ": write failed"));
  }
  std::filesystem::rename(partial, path, error);
  if (error) return absl::InternalError(absl::StrCat(path, ": rename: ", error.message()));
  return absl::OkStatus();
}

}  // namespace samp::training
