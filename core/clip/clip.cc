#include "core/clip/clip.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace samp::clip {
namespace {

using skeleton::kJointCount;

constexpr char kMagic[8] = {'S', 'A', 'M', 'P', 'C', 'L', 'I', 'P'};
constexpr uint32_t kVersion = 1;
constexpr float kUnitTolerance = 1e-3f;
// Bytes of a frame without a target: 22 joints x 7 floats, root 7, actions 5,
// contacts 5, goal 11, the has_target byte.
constexpr size_t kFixedFrameBytes = 4 * (kJointCount * 7 + 7 + 5 + 5 + 11) + 1;
constexpr size_t kHeaderBytes = 8 + 4 + 4 + 6 * 4 + 4 + 2;
constexpr size_t kCrcBytes = 4;

// CRC-32 (IEEE 802.3 polynomial, reflected; the value zlib's crc32 gives).
uint32_t Crc32(std::string_view data) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : data) crc = table[(crc ^ b) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

class ByteWriter {
 public:
  void U8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void U16(uint16_t v) {
    U8(v & 0xFF);
    U8(v >> 8);
  }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) U8((v >> (8 * i)) & 0xFF);
  }
  void F32(float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    U32(v);
  }
  void Bytes(std::string_view s) { out_.append(s.data(), s.size()); }
  void Vec(const Vec3& v) {
    for (int i = 0; i < 3; ++i) F32(v[i]);
  }
  void Rotation(const Quat& q) {
    F32(q.w());
    F32(q.x());
    F32(q.y());
    F32(q.z());
  }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// Reads little-endian values; after the first overrun every read fails and
// returns zero, so callers check ok() once per record.
class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  bool ok() const { return ok_; }
  size_t remaining() const { return in_.size() - pos_; }
  size_t position() const { return pos_; }
  bool Need(size_t n) {
    if (!ok_ || remaining() < n) ok_ = false;
    return ok_;
  }
  uint8_t U8() {
    if (!Need(1)) return 0;
    return static_cast<uint8_t>(in_[pos_++]);
  }
  uint16_t U16() {
    const uint16_t lo = U8();
    return static_cast<uint16_t>(lo | (U8() << 8));
  }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(U8()) << (8 * i);
    return v;
  }
  float F32() {
    const uint32_t v = U32();
    float f;
    std::memcpy(&f, &v, 4);
    return f;
  }
  std::string_view Bytes(size_t n) {
    if (!Need(n)) return {};
    std::string_view s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  Vec3 Vec() {
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = F32();
    return v;
  }
  Quat Rotation() {
    const float w = F32();
    const float x = F32();
    const float y = F32();
    const float z = F32();
    return Quat(w, x, y, z);
  }

 private:
  std::string_view in_;
  size_t pos_ = 0;
  bool ok_ = true;
};

absl::Status Invalid(const std::string& field, std::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", std::string(what)));
}

absl::Status CheckVec(const std::string& field, const Vec3& v) {
  if (!v.allFinite()) return Invalid(field, "not finite");
  return absl::OkStatus();
}

absl::Status CheckUnitQuat(const std::string& field, const Quat& q) {
  if (!q.coeffs().allFinite()) return Invalid(field, "not finite");
  if (std::abs(q.norm() - 1.0f) > kUnitTolerance) {
    return Invalid(field, absl::StrFormat("rotation must be a unit quaternion, norm %g", q.norm()));
  }
  return absl::OkStatus();
}

absl::Status CheckRigid(const std::string& field, const Rigid& r) {
  if (!r.matrix().allFinite()) return Invalid(field, "not finite");
  const Eigen::Matrix3f m = r.linear();
  if ((m.transpose() * m - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff() > kUnitTolerance ||
      m.determinant() <= 0.0f) {
    return Invalid(field, "not a rotation + translation");
  }
  const Eigen::RowVector4f last = r.matrix().row(3);
  if (!last.isApprox(Eigen::RowVector4f(0, 0, 0, 1))) return Invalid(field, "not rigid");
  return absl::OkStatus();
}

template <size_t N>
absl::Status CheckLabels(const std::string& field, const std::array<float, N>& labels) {
  for (size_t i = 0; i < N; ++i) {
    if (!(labels[i] >= 0.0f && labels[i] <= 1.0f)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s[%d]: must be in [0, 1], got %g", field, i, labels[i]));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateFrame(const std::string& f, const Frame& frame) {
  for (int j = 0; j < kJointCount; ++j) {
    const std::string name(skeleton::JointName(skeleton::JointAt(j)));
    SAMP_RETURN_IF_ERROR(
        CheckVec(absl::StrCat(f, ".joints.", name, ".position"), frame.joints.positions[j]));
    SAMP_RETURN_IF_ERROR(
        CheckUnitQuat(absl::StrCat(f, ".joints.", name, ".rotation"), frame.joints.rotations[j]));
  }
  SAMP_RETURN_IF_ERROR(CheckRigid(f + ".root", frame.root));
  SAMP_RETURN_IF_ERROR(CheckLabels(f + ".actions", frame.actions));
  SAMP_RETURN_IF_ERROR(CheckLabels(f + ".contacts", frame.contacts));
  SAMP_RETURN_IF_ERROR(CheckVec(f + ".goal.position", frame.goal.position));
  if (!frame.goal.forward.allFinite() ||
      std::abs(frame.goal.forward.norm() - 1.0f) > kUnitTolerance) {
    return Invalid(f + ".goal.forward", "must be a finite unit vector");
  }
  SAMP_RETURN_IF_ERROR(CheckLabels(f + ".goal.action", frame.goal.action));
  if (frame.target.has_value()) {
    const size_t n = frame.target->id.size();
    if (n < 1 || n > kMaxIdBytes) {
      return Invalid(f + ".target.id",
                     absl::StrFormat("must be 1..%d bytes, got %d", kMaxIdBytes, n));
    }
    SAMP_RETURN_IF_ERROR(CheckRigid(f + ".target.transform", frame.target->transform));
  }
  return absl::OkStatus();
}

Rigid MakeRigid(const Vec3& position, const Quat& rotation) {
  Rigid r = Rigid::Identity();
  r.linear() = rotation.normalized().toRotationMatrix();
  r.translation() = position;
  return r;
}

}  // namespace

skeleton::Joint JointOf(ContactPoint point) {
  switch (point) {
    case ContactPoint::kPelvis:
      return skeleton::Joint::kPelvis;
    case ContactPoint::kRightWrist:
      return skeleton::Joint::kRightWrist;
    case ContactPoint::kLeftWrist:
      return skeleton::Joint::kLeftWrist;
    case ContactPoint::kRightAnkle:
      return skeleton::Joint::kRightAnkle;
    case ContactPoint::kLeftAnkle:
      return skeleton::Joint::kLeftAnkle;
  }
  return skeleton::Joint::kPelvis;
}

absl::Status ValidateClip(const Clip& clip) {
  if (absl::Status s = skeleton::ValidateProportions(clip.proportions); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("clip.", s.message()));
  }
  if (!(clip.frame_rate > 0.0f && clip.frame_rate <= kMaxFrameRate)) {
    return absl::InvalidArgumentError(absl::StrFormat("clip.frame_rate: must be in (0, %g], got %g",
                                                      kMaxFrameRate, clip.frame_rate));
  }
  if (clip.sequence_id.size() > kMaxIdBytes) {
    return absl::InvalidArgumentError(absl::StrFormat("clip.sequence_id: at most %d bytes, got %d",
                                                      kMaxIdBytes, clip.sequence_id.size()));
  }
  if (clip.frames.size() > kMaxFrames) {
    return absl::InvalidArgumentError(
        absl::StrFormat("clip.frames: at most %d, got %d", kMaxFrames, clip.frames.size()));
  }
  for (size_t i = 0; i < clip.frames.size(); ++i) {
    SAMP_RETURN_IF_ERROR(ValidateFrame(absl::StrCat("clip.frames[", i, "]"), clip.frames[i]));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> WriteClip(const Clip& clip) {
  SAMP_RETURN_IF_ERROR(ValidateClip(clip));
  ByteWriter w;
  w.str().reserve(kHeaderBytes + clip.sequence_id.size() + kCrcBytes +
                  clip.frames.size() * (kFixedFrameBytes + 40));
  w.Bytes(std::string_view(kMagic, sizeof(kMagic)));
  w.U32(kVersion);
  w.F32(clip.frame_rate);
  const skeleton::Proportions& p = clip.proportions;
  for (float v : {p.height, p.leg_ratio, p.arm_ratio, p.torso_ratio, p.shoulder_width_ratio,
                  p.hip_width_ratio}) {
    w.F32(v);
  }
  w.U32(static_cast<uint32_t>(clip.frames.size()));
  w.U16(static_cast<uint16_t>(clip.sequence_id.size()));
  w.Bytes(clip.sequence_id);
  for (const Frame& frame : clip.frames) {
    for (int j = 0; j < kJointCount; ++j) {
      w.Vec(frame.joints.positions[j]);
      w.Rotation(frame.joints.rotations[j].normalized());
    }
    w.Vec(frame.root.translation());
    w.Rotation(Quat(frame.root.rotation()).normalized());
    for (float a : frame.actions) w.F32(a);
    for (float c : frame.contacts) w.F32(c);
    w.Vec(frame.goal.position);
    w.Vec(frame.goal.forward);
    for (float a : frame.goal.action) w.F32(a);
    w.U8(frame.target.has_value() ? 1 : 0);
    if (frame.target.has_value()) {
      w.U16(static_cast<uint16_t>(frame.target->id.size()));
      w.Bytes(frame.target->id);
      w.Vec(frame.target->transform.translation());
      w.Rotation(Quat(frame.target->transform.rotation()).normalized());
    }
  }
  w.U32(Crc32(w.str()));
  return std::move(w.str());
}

absl::StatusOr<Clip> ReadClip(std::string_view bytes) {
  if (bytes.size() < kHeaderBytes + kCrcBytes) {
    return absl::DataLossError(absl::StrFormat("clip: %d bytes, shorter than the %d-byte header",
                                               bytes.size(), kHeaderBytes + kCrcBytes));
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return absl::InvalidArgumentError("clip: not a clip file (magic is not \"SAMPCLIP\")");
  }
  ByteReader r(bytes);
  r.Bytes(sizeof(kMagic));
  const uint32_t version = r.U32();
  if (version != kVersion) {
    return absl::InvalidArgumentError(
        absl::StrFormat("clip.version: %d is not supported (expected %d)", version, kVersion));
  }
  // The checksum first: a corrupted file is reported as corrupted, not as
  // whatever field the damage happened to land in.
  const std::string_view body = bytes.substr(0, bytes.size() - kCrcBytes);
  ByteReader crc_reader(bytes.substr(bytes.size() - kCrcBytes));
  if (crc_reader.U32() != Crc32(body)) {
    return absl::DataLossError("clip: checksum mismatch (file truncated or corrupted)");
  }
  r = ByteReader(body);
  r.Bytes(sizeof(kMagic) + 4);

  Clip clip;
  clip.frame_rate = r.F32();
  skeleton::Proportions& p = clip.proportions;
  for (float* v : {&p.height, &p.leg_ratio, &p.arm_ratio, &p.torso_ratio, &p.shoulder_width_ratio,
                   &p.hip_width_ratio}) {
    *v = r.F32();
  }
  const uint32_t frame_count = r.U32();
  const uint16_t id_bytes = r.U16();
  if (frame_count > kMaxFrames) {
    return absl::InvalidArgumentError(
        absl::StrFormat("clip.frame_count: at most %d, got %d", kMaxFrames, frame_count));
  }
  if (id_bytes > kMaxIdBytes) {
    return absl::InvalidArgumentError(
        absl::StrFormat("clip.sequence_id: at most %d bytes, got %d", kMaxIdBytes, id_bytes));
  }
  clip.sequence_id = std::string(r.Bytes(id_bytes));
  if (!r.ok() || r.remaining() / kFixedFrameBytes < frame_count) {
    return absl::DataLossError(absl::StrFormat(
        "clip.frames: %d frames need at least %d bytes, %d left", frame_count,
        static_cast<size_t>(frame_count) * kFixedFrameBytes, r.ok() ? r.remaining() : 0));
  }
  clip.frames.resize(frame_count);
  for (uint32_t i = 0; i < frame_count; ++i) {
    Frame& frame = clip.frames[i];
    for (int j = 0; j < kJointCount; ++j) {
      frame.joints.positions[j] = r.Vec();
      frame.joints.rotations[j] = r.Rotation();
    }
    const Vec3 root_position = r.Vec();
    const Quat root_rotation = r.Rotation();
    for (float& a : frame.actions) a = r.F32();
    for (float& c : frame.contacts) c = r.F32();
    frame.goal.position = r.Vec();
    frame.goal.forward = r.Vec();
    for (float& a : frame.goal.action) a = r.F32();
    const uint8_t has_target = r.U8();
    if (!r.ok()) break;
    if (has_target > 1) {
      return absl::InvalidArgumentError(
          absl::StrFormat("clip.frames[%d].has_target: must be 0 or 1, got %d", i, has_target));
    }
    const std::string field = absl::StrCat("clip.frames[", i, "]");
    SAMP_RETURN_IF_ERROR(CheckUnitQuat(field + ".root", root_rotation));
    if (has_target == 1) {
      const uint16_t n = r.U16();
      if (n < 1 || n > kMaxIdBytes) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "clip.frames[%d].target.id: must be 1..%d bytes, got %d", i, kMaxIdBytes, n));
      }
      TargetObject target;
      target.id = std::string(r.Bytes(n));
      const Vec3 position = r.Vec();
      const Quat rotation = r.Rotation();
      if (!r.ok()) break;
      SAMP_RETURN_IF_ERROR(CheckUnitQuat(field + ".target.transform", rotation));
      target.transform = MakeRigid(position, rotation);
      frame.target = std::move(target);
    }
    if (!r.ok()) break;
    frame.root = MakeRigid(root_position, root_rotation);
    for (int j = 0; j < kJointCount; ++j) {
      SAMP_RETURN_IF_ERROR(CheckUnitQuat(
          absl::StrCat(field, ".joints.", std::string(skeleton::JointName(skeleton::JointAt(j))),
                       ".rotation"),
          frame.joints.rotations[j]));
      frame.joints.rotations[j].normalize();
    }
  }
  if (!r.ok()) return absl::DataLossError("clip.frames: truncated");
  if (r.remaining() != 0) {
    return absl::DataLossError(
        absl::StrFormat("clip: %d bytes after the last frame", r.remaining()));
  }
  SAMP_RETURN_IF_ERROR(ValidateClip(clip));
  return clip;
}

absl::Status WriteClipFile(const Clip& clip, const std::string& path) {
  SAMP_ASSIGN_OR_RETURN(const std::string bytes, WriteClip(clip));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    return absl::InternalError(absl::StrCat("clip file ", path, ": cannot open for writing"));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("clip file ", path, ": write failed"));
  return absl::OkStatus();
}

absl::StatusOr<Clip> ReadClipFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("clip file ", path, ": cannot open"));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return absl::InternalError(absl::StrCat("clip file ", path, ": read failed"));
  absl::StatusOr<Clip> clip = ReadClip(bytes);
  if (!clip.ok()) {
    return absl::Status(clip.status().code(),
                        absl::StrCat("clip file ", path, ": ", clip.status().message()));
  }
  return clip;
}

}  // namespace samp::clip
