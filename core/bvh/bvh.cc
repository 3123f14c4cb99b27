#include "core/bvh/bvh.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace samp::bvh {
namespace {

// Debian's Abseil has its own string_view type, distinct from std::string_view.
absl::string_view A(std::string_view s) { return absl::string_view(s.data(), s.size()); }

bool IsRotation(Channel c) {
  return c == Channel::kXrotation || c == Channel::kYrotation || c == Channel::kZrotation;
}

int Axis(Channel c) {
  switch (c) {
    case Channel::kXposition:
    case Channel::kXrotation:
      return 0;
    case Channel::kYposition:
    case Channel::kYrotation:
      return 1;
    case Channel::kZposition:
    case Channel::kZrotation:
      return 2;
  }
  return 0;
}

constexpr double kPi = 3.14159265358979323846;
constexpr float kDegToRad = static_cast<float>(kPi / 180.0);

// Wraps an angle in radians to (-pi, pi].
double Wrap(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

void WriteFloat(std::string& out, float v) {
  // %.9g reads back bit-exactly as a float; "-0" is normalised for readability.
  if (v == 0.0f) v = 0.0f;
  absl::StrAppendFormat(&out, "%.9g", v);
}

void WriteVec(std::string& out, const geometry::Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    out += ' ';
    WriteFloat(out, v[i]);
  }
}

bool ValidName(const std::string& name) {
  if (name.empty() || name.size() > 256 || name == "{" || name == "}") return false;
  for (char c : name) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') return false;
  }
  return true;
}

}  // namespace

std::string_view ChannelName(Channel channel) {
  switch (channel) {
    case Channel::kXposition:
      return "Xposition";
    case Channel::kYposition:
      return "Yposition";
    case Channel::kZposition:
      return "Zposition";
    case Channel::kXrotation:
      return "Xrotation";
    case Channel::kYrotation:
      return "Yrotation";
    case Channel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

int Bvh::NumChannels() const {
  int n = 0;
  for (const BvhJoint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

int Bvh::FindJoint(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

absl::Status ValidateBvh(const Bvh& bvh) {
  if (bvh.joints.empty()) return absl::InvalidArgumentError("joints: a BVH needs a root joint");
  for (size_t i = 0; i < bvh.joints.size(); ++i) {
    const BvhJoint& j = bvh.joints[i];
    const int index = static_cast<int>(i);
    if (!ValidName(j.name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("joints[", i, "].name must be one token without whitespace"));
    }
    if ((i == 0) != (j.parent == -1) || j.parent >= index) {
      return absl::InvalidArgumentError(absl::StrCat(
          "joints[", i, "].parent = ", j.parent, ": only joint 0 is the root, parents come first"));
    }
    if (!j.offset.allFinite() || (j.end_site && !j.end_site->allFinite())) {
      return absl::InvalidArgumentError(absl::StrCat("joints[", i, "] offsets must be finite"));
    }
    for (size_t a = 0; a < j.channels.size(); ++a) {
      for (size_t b = a + 1; b < j.channels.size(); ++b) {
        if (j.channels[a] == j.channels[b]) {
          return absl::InvalidArgumentError(
              absl::StrCat("joints[", i, "].channels repeats ", A(ChannelName(j.channels[a]))));
        }
      }
    }
    if (j.end_site && i + 1 < bvh.joints.size()) {
      // Depth-first order: a joint with children is followed by its first child.
      if (bvh.joints[i + 1].parent == index) {
        return absl::InvalidArgumentError(
            absl::StrCat("joints[", i, "] has both an End Site and children"));
      }
    }
  }
  // Depth-first order: each joint's parent is on the path from the root to
  // the joint before it (what the nested braces of the file can express).
  std::vector<int> path;
  for (size_t i = 0; i < bvh.joints.size(); ++i) {
    const int parent = bvh.joints[i].parent;
    while (!path.empty() && path.back() != parent) path.pop_back();
    if (i > 0 && path.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("joints[", i, "].parent breaks depth-first order"));
    }
    path.push_back(static_cast<int>(i));
  }
  if (!(bvh.frame_time > 0.0) || !std::isfinite(bvh.frame_time)) {
    return absl::InvalidArgumentError("frame_time must be finite and > 0");
  }
  if (bvh.num_frames < 0 ||
      bvh.motion.size() != static_cast<size_t>(bvh.num_frames) * bvh.NumChannels()) {
    return absl::InvalidArgumentError(absl::StrCat("motion has ", bvh.motion.size(),
                                                   " values, expected num_frames (", bvh.num_frames,
                                                   ") x channels (", bvh.NumChannels(), ")"));
  }
  for (float v : bvh.motion) {
    if (!std::isfinite(v)) return absl::InvalidArgumentError("motion values must be finite");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> WriteBvh(const Bvh& bvh) {
  SAMP_RETURN_IF_ERROR(ValidateBvh(bvh));
  std::string out = "HIERARCHY\n";
  std::vector<int> open;  // joints whose braces are open
  auto close_until = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      out += std::string(open.size(), '\t') + "}\n";
    }
  };
  for (size_t i = 0; i < bvh.joints.size(); ++i) {
    const BvhJoint& j = bvh.joints[i];
    close_until(j.parent);
    const std::string indent(open.size(), '\t');
    absl::StrAppend(&out, indent, i == 0 ? "ROOT " : "JOINT ", j.name, "\n", indent, "{\n");
    absl::StrAppend(&out, indent, "\tOFFSET");
    WriteVec(out, j.offset);
    absl::StrAppend(&out, "\n", indent, "\tCHANNELS ", j.channels.size());
    for (Channel c : j.channels) absl::StrAppend(&out, " ", A(ChannelName(c)));
    out += '\n';
    if (j.end_site) {
      absl::StrAppend(&out, indent, "\tEnd Site\n", indent, "\t{\n", indent, "\t\tOFFSET");
      WriteVec(out, *j.end_site);
      absl::StrAppend(&out, "\n", indent, "\t}\n");
    }
    open.push_back(static_cast<int>(i));
  }
  close_until(-1);
  absl::StrAppend(&out, "MOTION\nFrames: ", bvh.num_frames, "\n");
  absl::StrAppendFormat(&out, "Frame Time: %.9g\n", bvh.frame_time);
  const int channels = bvh.NumChannels();
  for (int f = 0; f < bvh.num_frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      if (c > 0) out += ' ';
      WriteFloat(out, bvh.Value(f, c));
    }
    out += '\n';
  }
  return out;
}

geometry::Quat EulerToQuat(const std::vector<Channel>& order, const std::vector<float>& degrees) {
  geometry::Quat q = geometry::Quat::Identity();
  for (size_t i = 0; i < order.size() && i < degrees.size(); ++i) {
    if (!IsRotation(order[i])) continue;
    q = q * geometry::Quat(
                Eigen::AngleAxisf(degrees[i] * kDegToRad, geometry::Vec3::Unit(Axis(order[i]))));
  }
  return q.normalized();
}

std::vector<float> QuatToEuler(const std::vector<Channel>& order, const geometry::Quat& q) {
  const int a0 = Axis(order[0]), a1 = Axis(order[1]), a2 = Axis(order[2]);
  // Double precision keeps round trips near gimbal lock within 1e-5 degrees.
  const Eigen::Matrix3d m = q.cast<double>().normalized().toRotationMatrix();
  Eigen::Vector3d e = m.eulerAngles(a0, a1, a2);
  // Eigen returns the first angle in [0, pi]; the equivalent triple
  // (e0 + pi, pi - e1, e2 + pi) puts the middle angle in [-pi/2, pi/2], which
  // is what animators expect to see in a BVH.
  if (std::abs(e[1]) > kPi / 2) {
    e = Eigen::Vector3d(e[0] + kPi, (e[1] > 0 ? kPi : -kPi) - e[1], e[2] + kPi);
  }
  std::vector<float> out(3);
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(Wrap(e[i]) * 180.0 / kPi);
  return out;
}

namespace {

BvhGlobalPose Evaluate(const Bvh& bvh, const float* values) {
  BvhGlobalPose pose;
  const size_t n = bvh.joints.size();
  pose.positions.resize(n);
  pose.rotations.resize(n);
  int channel = 0;
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& j = bvh.joints[i];
    geometry::Vec3 local = j.offset;
    geometry::Quat rotation = geometry::Quat::Identity();
    for (Channel c : j.channels) {
      const float v = values ? values[channel] : 0.0f;
      ++channel;
      if (IsRotation(c)) {
        rotation = rotation *
                   geometry::Quat(Eigen::AngleAxisf(v * kDegToRad, geometry::Vec3::Unit(Axis(c))));
      } else if (values) {
        local[Axis(c)] = v;
      }
    }
    if (j.parent < 0) {
      pose.positions[i] = local;
      pose.rotations[i] = rotation.normalized();
    } else {
      pose.positions[i] = pose.positions[j.parent] + pose.rotations[j.parent] * local;
      pose.rotations[i] = (pose.rotations[j.parent] * rotation).normalized();
    }
  }
  return pose;
}

}  // namespace

BvhGlobalPose EvaluateFrame(const Bvh& bvh, int frame) {
  return Evaluate(bvh, bvh.motion.data() + static_cast<size_t>(frame) * bvh.NumChannels());
}

BvhGlobalPose EvaluateRest(const Bvh& bvh) { return Evaluate(bvh, nullptr); }

}  // namespace samp::bvh
