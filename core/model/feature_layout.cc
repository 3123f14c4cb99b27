#include "core/model/feature_layout.h"

#include <cstdlib>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace samp::model {
namespace {

using L = FeatureLayout;

// Debian's Abseil has its own string_view type.
absl::string_view A(std::string_view s) { return absl::string_view(s.data(), s.size()); }

static_assert(L::kJoints == skeleton::kJointCount);
static_assert(L::kActions == clip::kActionCount);
static_assert(L::kContacts == clip::kContactCount);

// One field of a group: its name and the names of its components (one
// float each), comma-separated; an empty component list is a single float.
struct Field {
  absl::string_view name;
  absl::string_view components;
};

constexpr absl::string_view kXyz = "x,y,z";
constexpr absl::string_view kXz = "x,z";
constexpr absl::string_view kActionNames = "idle,walk,run,sit,lie_down";
constexpr absl::string_view kContactNames = "pelvis,right_wrist,left_wrist,right_ankle,left_ankle";

enum class Groups { kJoints, kSamples, kContacts, kCells, kSingle };

struct SliceSchema {
  Slice slice;
  Groups groups;
  std::vector<Field> fields;
};

std::vector<absl::string_view> Components(const Field& field) {
  if (field.components.empty()) return {""};
  return absl::StrSplit(field.components, ',');
}

int FieldSize(const Field& field) { return static_cast<int>(Components(field).size()); }

// The schema tables are the single source of the identity and the feature
// names; Check() proves they agree with the constexpr slices above.
const std::vector<SliceSchema>& MotionSchema() {
  static const std::vector<SliceSchema>* schema = new std::vector<SliceSchema>{
      {L::kPose,
       Groups::kJoints,
       {{"position", kXyz}, {"forward", kXyz}, {"up", kXyz}, {"velocity", kXyz}}},
      {L::kFuturePose, Groups::kJoints, {{"position", kXyz}}},
      {L::kTrajectory,
       Groups::kSamples,
       {{"position", kXz}, {"direction", kXz}, {"actions", kActionNames}}},
      {L::kContactBlock, Groups::kContacts, {{"value", ""}}},
      {L::kGoalTrajectory, Groups::kSamples, {{"position", kXz}, {"direction", kXz}}},
      {L::kGoal,
       Groups::kSamples,
       {{"position", kXyz}, {"forward", kXyz}, {"actions", kActionNames}}},
  };
  return *schema;
}

const SliceSchema& InteractionSchema() {
  static const SliceSchema* schema =
      new SliceSchema{L::kInteraction, Groups::kCells, {{"centre", kXyz}, {"occupancy", ""}}};
  return *schema;
}

const SliceSchema& GoalNetSchema() {
  static const SliceSchema* schema =
      new SliceSchema{L::kGoalNetGoal, Groups::kSingle, {{"position", kXyz}, {"forward", kXyz}}};
  return *schema;
}

// Field offsets implied by the tables, checked against the named constants
// that code indexes with; a mismatch is a build defect, so it aborts.
void CheckSchema(const SliceSchema& s, const std::vector<int>& expected_field_offsets) {
  int offset = 0;
  if (s.fields.size() != expected_field_offsets.size()) std::abort();
  for (size_t f = 0; f < s.fields.size(); ++f) {
    if (offset != expected_field_offsets[f]) std::abort();
    offset += FieldSize(s.fields[f]);
  }
  if (offset != s.slice.stride) std::abort();
}

std::string DescribeSlice(const SliceSchema& s) {
  std::vector<std::string> fields;
  for (const Field& f : s.fields) {
    fields.push_back(
        absl::StrCat(f.name, FieldSize(f) == 1 ? "" : absl::StrCat("(", f.components, ")")));
  }
  return absl::StrCat(A(s.slice.name), "@", s.slice.offset, "=", s.slice.elements, "x",
                      s.slice.stride, "[", absl::StrJoin(fields, ","), "]");
}

std::string BuildIdentity() {
  CheckSchema(MotionSchema()[0], {L::kPosePosition, L::kPoseForward, L::kPoseUp, L::kPoseVelocity});
  CheckSchema(MotionSchema()[1], {0});
  CheckSchema(MotionSchema()[2],
              {L::kTrajectoryPosition, L::kTrajectoryDirection, L::kTrajectoryActions});
  CheckSchema(MotionSchema()[3], {0});
  CheckSchema(MotionSchema()[4], {L::kGoalTrajectoryPosition, L::kGoalTrajectoryDirection});
  CheckSchema(MotionSchema()[5], {L::kGoalPosition, L::kGoalForward, L::kGoalActions});
  CheckSchema(InteractionSchema(), {L::kCellCentre, L::kCellOccupancy});
  CheckSchema(GoalNetSchema(), {L::kGoalNetPosition, L::kGoalNetForward});

  std::vector<std::string> motion;
  for (const SliceSchema& s : MotionSchema()) motion.push_back(DescribeSlice(s));
  std::vector<absl::string_view> joints;
  for (skeleton::Joint j : skeleton::AllJoints()) joints.push_back(A(skeleton::JointName(j)));
  return absl::StrCat("samp-feature-layout/", L::kVersion,  //
                      ";window=", L::kWindowSamples, "x", L::kFramesPerSample, "frames@",
                      L::kFrameRate, "fps,now=", L::kCurrentSample,
                      ",future=", L::kFutureSample,                                           //
                      ";X=Y=", L::kMotionSize, ":", absl::StrJoin(motion, ","),               //
                      ";I=", L::kInteractionSize, ":", DescribeSlice(InteractionSchema()),    //
                      ",cells=", L::kGridCellsPerAxis, "^3(i,j,k;k fastest)",                 //
                      ";goalnet=", L::kGoalNetGoalSize, ":", DescribeSlice(GoalNetSchema()),  //
                      ";joints=", absl::StrJoin(joints, ","),                                 //
                      ";actions=", kActionNames, ";contacts=", kContactNames,                 //
                      ";frame=right-handed,+y-up,faces+z,metres");
}

absl::string_view Head(std::string_view s) { return A(s.substr(0, 48)); }

// Group label: a joint name, a sample index, a contact name or a cell.
std::string GroupName(Groups groups, int element) {
  switch (groups) {
    case Groups::kJoints:
      return std::string(skeleton::JointName(skeleton::JointAt(element)));
    case Groups::kContacts: {
      std::vector<absl::string_view> names = absl::StrSplit(kContactNames, ',');
      return std::string(names[element]);
    }
    case Groups::kCells: {
      const int n = L::kGridCellsPerAxis;
      return absl::StrCat(element / (n * n), ",", (element / n) % n, ",", element % n);
    }
    case Groups::kSamples:
    case Groups::kSingle:
      break;
  }
  return absl::StrCat(element);
}

std::string FeatureName(const SliceSchema& s, int index) {
  const int local = index - s.slice.offset;
  const int element = local / s.slice.stride;
  int field_offset = local % s.slice.stride;
  std::string name(s.slice.name);
  if (s.groups != Groups::kSingle) absl::StrAppend(&name, "[", GroupName(s.groups, element), "]");
  for (const Field& f : s.fields) {
    const std::vector<absl::string_view> comps = Components(f);
    if (field_offset < static_cast<int>(comps.size())) {
      // A contact is a single float: its group name says everything.
      if (s.groups == Groups::kContacts) return name;
      absl::StrAppend(&name, ".", f.name);
      if (!comps[field_offset].empty()) absl::StrAppend(&name, ".", comps[field_offset]);
      return name;
    }
    field_offset -= static_cast<int>(comps.size());
  }
  return name;
}

}  // namespace

const std::string& LayoutIdentity() {
  static const std::string* identity = new std::string(BuildIdentity());
  return *identity;
}

uint64_t LayoutHash() {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : LayoutIdentity()) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

absl::Status CheckLayoutIdentity(std::string_view identity, std::string_view what) {
  if (identity == LayoutIdentity()) return absl::OkStatus();
  return absl::FailedPreconditionError(
      absl::StrCat(A(what), ": feature layout mismatch: it was built for \"", Head(identity),
                   identity.size() > 48 ? "...\"" : "\"", ", this build uses \"",
                   Head(LayoutIdentity()), "...\" (see core/model/feature_layout.h)"));
}

absl::Status CheckLayoutHash(uint64_t hash, std::string_view what) {
  if (hash == LayoutHash()) return absl::OkStatus();
  return absl::FailedPreconditionError(
      absl::StrFormat("%s: feature layout mismatch: it was built for layout hash %016x, this "
                      "build uses %016x (%s...)",
                      A(what), hash, LayoutHash(), Head(LayoutIdentity())));
}

absl::StatusOr<Slice> FindMotionSlice(std::string_view name) {
  for (const Slice& s : L::kMotionSlices) {
    if (s.name == name) return s;
  }
  return absl::InvalidArgumentError(absl::StrCat("feature slice: unknown \"", A(name), "\""));
}

std::string MotionFeatureName(int index) {
  for (const SliceSchema& s : MotionSchema()) {
    if (index >= s.slice.offset && index < s.slice.end()) return FeatureName(s, index);
  }
  return absl::StrCat("x[", index, "]?");
}

std::string InteractionFeatureName(int index) {
  if (index < 0 || index >= L::kInteractionSize) return absl::StrCat("interaction[", index, "]?");
  return FeatureName(InteractionSchema(), index);
}

}  // namespace samp::model
