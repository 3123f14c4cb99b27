// The BVH parser. The hierarchy is read token by token with an explicit stack
// (no recursion, so a deeply nested hostile file cannot overflow the call
// stack); the motion is read line by line so that an error names the frame.
#include <cmath>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/bvh/bvh.h"

namespace samp::bvh {
namespace {

// Debian's Abseil has its own string_view type, distinct from std::string_view.
using Sv = absl::string_view;
Sv A(std::string_view s) { return Sv(s.data(), s.size()); }

constexpr size_t kMaxNameLength = 256;
// Error messages quote at most this much of a bad token, never a whole line.
constexpr size_t kMaxQuoted = 32;

std::string Quote(Sv token) {
  if (token.size() > kMaxQuoted) {
    return absl::StrCat("\"", absl::CEscape(token.substr(0, kMaxQuoted)), "...\"");
  }
  return absl::StrCat("\"", absl::CEscape(token), "\"");
}

struct Token {
  Sv text;  // empty at end of input
  int line = 0;
};

class Lexer {
 public:
  explicit Lexer(Sv text) : text_(text) {}

  Token Next() {
    SkipSpace();
    size_t start = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    return {text_.substr(start, pos_ - start), line_};
  }

  // The rest of the current line after the last token, then moves to the
  // start of the next line. Used after "Frame Time: t".
  void SkipRestOfLine(int* line, bool* only_space) {
    *line = line_;
    *only_space = true;
    while (pos_ < text_.size() && text_[pos_] != '\n') {
      if (!IsSpace(text_[pos_])) *only_space = false;
      ++pos_;
    }
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
  }

  bool AtEnd() const { return pos_ >= text_.size(); }

  // The next line (without its '\n' and any '\r'), and its number.
  Sv NextLine(int* line) {
    *line = line_;
    size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    Sv out = text_.substr(start, pos_ - start);
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    return out;
  }

 private:
  static bool IsSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  void SkipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  Sv text_;
  size_t pos_ = 0;
  int line_ = 1;
};

absl::Status Error(int line, Sv message) {
  return absl::InvalidArgumentError(absl::StrCat("line ", line, ": ", message));
}

absl::StatusOr<float> ParseFloat(const Token& token, Sv what) {
  float value = 0.0f;
  if (token.text.empty()) return Error(token.line, absl::StrCat("missing ", what));
  if (!absl::SimpleAtof(token.text, &value) || !std::isfinite(value)) {
    return Error(token.line, absl::StrCat(what, " is not a finite number: ", Quote(token.text)));
  }
  return value;
}

absl::Status Expect(const Token& token, Sv expected) {
  if (token.text != expected) {
    return Error(token.line, absl::StrCat("expected \"", expected, "\", found ",
                                          token.text.empty() ? "end of file" : Quote(token.text)));
  }
  return absl::OkStatus();
}

absl::StatusOr<geometry::Vec3> ParseOffset(Lexer& lexer) {
  SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "OFFSET"));
  geometry::Vec3 v;
  for (int i = 0; i < 3; ++i) {
    SAMP_ASSIGN_OR_RETURN(v[i], ParseFloat(lexer.Next(), "OFFSET component"));
  }
  return v;
}

std::optional<Channel> ParseChannel(Sv s) {
  for (Channel c : {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                    Channel::kXrotation, Channel::kYrotation, Channel::kZrotation}) {
    if (s == A(ChannelName(c))) return c;
  }
  return std::nullopt;
}

absl::Status ParseChannels(Lexer& lexer, const BvhLimits& limits, BvhJoint& joint) {
  SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "CHANNELS"));
  Token count_token = lexer.Next();
  int count = 0;
  if (!absl::SimpleAtoi(count_token.text, &count) || count < 0) {
    return Error(count_token.line, absl::StrCat("CHANNELS count is not a non-negative integer: ",
                                                Quote(count_token.text)));
  }
  if (count > limits.max_channels_per_joint || count > 6) {
    return Error(count_token.line, absl::StrCat("CHANNELS count ", count, " exceeds the limit ",
                                                std::min(limits.max_channels_per_joint, 6)));
  }
  for (int i = 0; i < count; ++i) {
    Token t = lexer.Next();
    std::optional<Channel> c = ParseChannel(t.text);
    if (!c) {
      return Error(
          t.line, absl::StrCat("unknown channel ", t.text.empty() ? "end of file" : Quote(t.text)));
    }
    for (Channel seen : joint.channels) {
      if (seen == *c) {
        return Error(t.line, absl::StrCat("channel ", A(ChannelName(*c)), " repeated in joint ",
                                          Quote(joint.name)));
      }
    }
    joint.channels.push_back(*c);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> ParseName(const Token& token) {
  if (token.text.empty()) return Error(token.line, "missing joint name");
  if (token.text.size() > kMaxNameLength) {
    return Error(token.line, absl::StrCat("joint name longer than ", kMaxNameLength, " bytes"));
  }
  if (token.text == "{" || token.text == "}") {
    return Error(token.line, "missing joint name before brace");
  }
  return std::string(token.text);
}

// Parses from after "HIERARCHY" up to and including the root's closing brace.
absl::Status ParseHierarchy(Lexer& lexer, const BvhLimits& limits, Bvh& bvh) {
  SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "ROOT"));
  // The joints whose braces are open, innermost last.
  std::vector<int> open;
  auto begin_joint = [&](int parent) -> absl::Status {
    if (static_cast<int>(bvh.joints.size()) >= limits.max_joints) {
      return absl::ResourceExhaustedError(
          absl::StrCat("BVH has more than max_joints = ", limits.max_joints, " joints"));
    }
    BvhJoint joint;
    SAMP_ASSIGN_OR_RETURN(joint.name, ParseName(lexer.Next()));
    joint.parent = parent;
    SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "{"));
    SAMP_ASSIGN_OR_RETURN(joint.offset, ParseOffset(lexer));
    SAMP_RETURN_IF_ERROR(ParseChannels(lexer, limits, joint));
    open.push_back(static_cast<int>(bvh.joints.size()));
    bvh.joints.push_back(std::move(joint));
    return absl::OkStatus();
  };
  SAMP_RETURN_IF_ERROR(begin_joint(-1));
  while (!open.empty()) {
    Token t = lexer.Next();
    BvhJoint& current = bvh.joints[open.back()];
    if (t.text == "JOINT") {
      if (current.end_site) {
        return Error(t.line, absl::StrCat("joint ", Quote(current.name),
                                          " has both an End Site and child joints"));
      }
      SAMP_RETURN_IF_ERROR(begin_joint(open.back()));
    } else if (t.text == "End") {
      SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "Site"));
      if (current.end_site) {
        return Error(t.line, absl::StrCat("joint ", Quote(current.name), " has two End Sites"));
      }
      if (open.back() + 1 < static_cast<int>(bvh.joints.size())) {
        return Error(t.line, absl::StrCat("joint ", Quote(current.name),
                                          " has both child joints and an End Site"));
      }
      SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "{"));
      SAMP_ASSIGN_OR_RETURN(geometry::Vec3 tip, ParseOffset(lexer));
      SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "}"));
      current.end_site = tip;
    } else if (t.text == "}") {
      open.pop_back();
    } else if (t.text == "ROOT") {
      return Error(t.line, "a second ROOT inside a joint");
    } else {
      return Error(t.line, absl::StrCat("expected JOINT, End Site or \"}\", found ",
                                        t.text.empty() ? "end of file" : Quote(t.text)));
    }
  }
  return absl::OkStatus();
}

absl::Status ParseMotion(Lexer& lexer, const BvhLimits& limits, Bvh& bvh) {
  SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "Frames:"));
  Token frames_token = lexer.Next();
  int64_t frames = 0;
  if (!absl::SimpleAtoi(frames_token.text, &frames) || frames < 0) {
    return Error(frames_token.line,
                 absl::StrCat("Frames is not a non-negative integer: ", Quote(frames_token.text)));
  }
  if (frames > limits.max_frames) {
    return absl::ResourceExhaustedError(absl::StrCat("line ", frames_token.line, ": Frames ",
                                                     frames,
                                                     " exceeds max_frames = ", limits.max_frames));
  }
  const int64_t channels = bvh.NumChannels();
  if (frames * channels > limits.max_values) {
    return absl::ResourceExhaustedError(
        absl::StrCat("line ", frames_token.line, ": ", frames, " frames x ", channels,
                     " channels exceeds max_values = ", limits.max_values));
  }
  SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "Frame"));
  SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "Time:"));
  Token time_token = lexer.Next();
  double frame_time = 0.0;
  if (!absl::SimpleAtod(time_token.text, &frame_time) || !std::isfinite(frame_time) ||
      frame_time <= 0.0 || frame_time > limits.max_frame_time) {
    return Error(time_token.line,
                 absl::StrCat("Frame Time must be a number in (0, ", limits.max_frame_time,
                              "] seconds, found ", Quote(time_token.text)));
  }
  int line = 0;
  bool only_space = true;
  lexer.SkipRestOfLine(&line, &only_space);
  if (!only_space) return Error(line, "unexpected text after Frame Time");

  bvh.num_frames = static_cast<int>(frames);
  bvh.frame_time = frame_time;
  bvh.motion.clear();
  bvh.motion.reserve(static_cast<size_t>(frames * channels));
  int frame = 0;
  while (!lexer.AtEnd()) {
    Sv text = lexer.NextLine(&line);
    if (static_cast<int64_t>(text.size()) > limits.max_line_length) {
      return absl::ResourceExhaustedError(
          absl::StrCat("line ", line, ": longer than max_line_length = ", limits.max_line_length));
    }
    if (absl::StripAsciiWhitespace(text).empty()) continue;
    if (frame >= frames) {
      return Error(line, absl::StrCat("more motion lines than Frames: ", frames));
    }
    Lexer values(text);
    for (int64_t c = 0; c < channels; ++c) {
      Token t = values.Next();
      t.line = line;
      if (t.text.empty()) {
        return Error(line,
                     absl::StrCat("frame ", frame, " has ", c, " values, expected ", channels));
      }
      SAMP_ASSIGN_OR_RETURN(float v, ParseFloat(t, "channel value"));
      bvh.motion.push_back(v);
    }
    if (!values.Next().text.empty()) {
      return Error(line, absl::StrCat("frame ", frame, " has more than ", channels, " values"));
    }
    ++frame;
  }
  if (frame != frames) {
    return Error(line, absl::StrCat("file ends after ", frame, " frames, Frames: says ", frames));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Bvh> ParseBvh(std::string_view text, const BvhLimits& limits) {
  Lexer lexer(A(text));
  Bvh bvh;
  SAMP_RETURN_IF_ERROR(Expect(lexer.Next(), "HIERARCHY"));
  SAMP_RETURN_IF_ERROR(ParseHierarchy(lexer, limits, bvh));
  Token t = lexer.Next();
  if (t.text == "ROOT") return Error(t.line, "more than one ROOT is not supported");
  SAMP_RETURN_IF_ERROR(Expect(t, "MOTION"));
  SAMP_RETURN_IF_ERROR(ParseMotion(lexer, limits, bvh));
  return bvh;
}

absl::StatusOr<Bvh> ReadBvhFile(const std::string& path, const BvhLimits& limits) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open BVH file ", path));
  const std::streamoff size = in.tellg();
  if (size < 0 || size > limits.max_file_bytes) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "BVH file ", path, " is larger than max_file_bytes = ", limits.max_file_bytes));
  }
  in.seekg(0);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return absl::DataLossError(absl::StrCat("cannot read BVH file ", path));
  return ParseBvh(buffer.str(), limits);
}

}  // namespace samp::bvh
