#include "studio/parametric/furniture.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/base/seeded_random.h"

namespace samp::studio::parametric {
namespace {

using furniture::GoalAction;
using furniture::InteractionGoal;
using furniture::kPelvisAboveSurface;
using geometry::Vec3;
using scene::TriangleMesh;

constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = kPi / 180.0f;
// Where the legs stand: this far in from the seat's edge, past their radius.
constexpr float kLegInset = 0.01f;
constexpr float kBackThickness = 0.03f;
// The pelvis this far in front of the back's face at its own height (a
// seated person's hip joint is about this far from the backrest; the
// library's search finds 0.12-0.20 m, core/furniture/seats.cc).
constexpr float kPelvisFromBack = 0.12f;
constexpr float kArmWidth = 0.05f, kArmThickness = 0.04f, kArmGap = 0.005f;
constexpr float kRungRadius = 0.012f;
constexpr float kSideRung = 0.18f;  // [Units: m] rungs that are not for the feet
// Seats this high get a rung or ring for the feet, about where hanging
// feet are (0.45 m below the seat), and no higher than 0.30 m below it.
constexpr float kHighSeat = 0.55f;
constexpr float kFeetBelowSeat = 0.45f;
// A bench seats one person per this much of its length (the library's
// least seat width per person).
constexpr float kBenchPitch = 0.50f;
constexpr int kSegments = 16;  // around a leg, a round seat or a ring

// A closed cylinder from `a` to `b`.
TriangleMesh Cylinder(const Vec3& a, const Vec3& b, float radius, int segments = kSegments) {
  const Vec3 axis = (b - a).normalized();
  const Vec3 u = axis.unitOrthogonal();
  const Vec3 v = axis.cross(u);
  TriangleMesh mesh;
  for (int end = 0; end < 2; ++end) {
    const Vec3& centre = end == 0 ? a : b;
    for (int k = 0; k < segments; ++k) {
      const float angle = 2.0f * kPi * static_cast<float>(k) / static_cast<float>(segments);
      mesh.vertices.push_back(centre + radius * (std::cos(angle) * u + std::sin(angle) * v));
    }
  }
  const auto n = static_cast<uint32_t>(segments);
  mesh.vertices.push_back(a);  // 2n: the caps' centres
  mesh.vertices.push_back(b);  // 2n + 1
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t next = (k + 1) % n;
    mesh.triangles.push_back({k, next, n + next});
    mesh.triangles.push_back({k, n + next, n + k});
    mesh.triangles.push_back({2 * n, next, k});
    mesh.triangles.push_back({2 * n + 1, n + k, n + next});
  }
  return mesh;
}

TriangleMesh VerticalCylinder(float x, float z, float y0, float y1, float radius) {
  return Cylinder(Vec3(x, y0, z), Vec3(x, y1, z), radius);
}

// The foot rung's height under a seat of `seat_height`.
float FootRungHeight(float seat_height) {
  return std::clamp(seat_height - kFeetBelowSeat, 0.15f, seat_height - 0.30f);
}

// How far in from the seat's edge a leg's axis stands.
float LegInset(const SeatParams& p) { return p.leg_radius + kLegInset; }

absl::Status CheckRange(const char* field, float value, float lo, float hi) {
  if (!(value >= lo && value <= hi)) {
    return absl::InvalidArgumentError(
        absl::StrCat("params.", field, ": ", value, " outside ", lo, " .. ", hi));
  }
  return absl::OkStatus();
}

absl::Status Validate(const SeatParams& p) {
  for (const absl::Status& status : {
           CheckRange("seat_height", p.seat_height, 0.35f, 0.80f),
           CheckRange("seat_depth", p.seat_depth, 0.35f, 0.60f),
           CheckRange("seat_width", p.seat_width, 0.40f, 0.55f),
           CheckRange("seat_thickness", p.seat_thickness, 0.03f, 0.08f),
           CheckRange("leg_radius", p.leg_radius, 0.012f, 0.03f),
           CheckRange("back_height", p.back_height, 0.30f, 0.55f),
           CheckRange("recline_deg", p.recline_deg, 0.0f, 20.0f),
           CheckRange("arm_height", p.arm_height, 0.18f, 0.28f),
           CheckRange("stool_radius", p.stool_radius, 0.15f, 0.22f),
           CheckRange("bench_length", p.bench_length, 0.9f, 1.8f),
           CheckRange("armchair_depth", p.armchair_depth, 0.50f, 0.65f),
           CheckRange("arm_width", p.arm_width, 0.08f, 0.20f),
           CheckRange("cushion", p.cushion, 0.08f, 0.16f),
           CheckRange("foot_height", p.foot_height, 0.0f, 0.12f),
           CheckRange("bulge", p.bulge, 0.5f, 1.0f),
       }) {
    if (!status.ok()) return status;
  }
  return absl::OkStatus();
}

// Four legs under the corners of a w x d seat whose underside is at
// `under`, and for `rungs` rungs between them: along the sides at a fixed
// height, across the front at the foot rung's (and across the back).
void AddFourLegs(const SeatParams& p, float w, float d, float under, bool rungs,
                 bool all_at_foot_height, TriangleMesh* mesh) {
  const float inset = LegInset(p);
  const float x = w / 2 - inset, z = d / 2 - inset;
  for (const float sx : {-1.0f, 1.0f}) {
    for (const float sz : {-1.0f, 1.0f}) {
      mesh->Append(VerticalCylinder(sx * x, sz * z, 0.0f, under, p.leg_radius));
    }
  }
  if (!rungs) return;
  const float foot = p.seat_height >= kHighSeat ? FootRungHeight(p.seat_height) : kSideRung;
  const float side = all_at_foot_height ? foot : kSideRung;
  for (const float sx : {-1.0f, 1.0f}) {
    mesh->Append(Cylinder(Vec3(sx * x, side, -z), Vec3(sx * x, side, z), kRungRadius));
  }
  mesh->Append(Cylinder(Vec3(-x, foot, z), Vec3(x, foot, z), kRungRadius));
  mesh->Append(Cylinder(Vec3(-x, side, -z), Vec3(x, side, -z), kRungRadius));
}

// A back slab `thickness` thick standing on the seat's rear edge (at z =
// 0 here) and leaning back `recline_deg` about it: how far in front of that
// edge the pelvis sits, kPelvisFromBack in front of the slab's face at the
// pelvis's height (kPelvisAboveSurface over the seat).
float PelvisFromBackEdge(float recline_deg, float thickness) {
  const float recline = recline_deg * kDeg;
  const float up_the_back =
      (kPelvisAboveSurface - thickness * std::sin(recline)) / std::cos(recline);
  const float face_z = -up_the_back * std::sin(recline) + thickness * std::cos(recline);
  return face_z + kPelvisFromBack;
}

// The back slab of a seat whose top is at `seat_top` and whose rear edge
// is at z = `rear`: width x [from `bottom` below the seat top, height
// above it] x thickness, leant back recline_deg about that edge.
TriangleMesh Back(float width, float seat_top, float rear, float bottom, float height,
                  float thickness, float recline_deg) {
  const Eigen::Affine3f lean = Eigen::Translation3f(Vec3(0.0f, seat_top, rear)) *
                               Eigen::AngleAxisf(-recline_deg * kDeg, Vec3::UnitX());
  return scene::Transformed(
      scene::BoxMesh(Vec3(-width / 2, -bottom, 0.0f), Vec3(width / 2, height, thickness)), lean);
}

void BuildChair(const SeatParams& p, ParametricSeat* out) {
  const float h = p.seat_height, w = p.seat_width, d = p.seat_depth, t = p.seat_thickness;
  TriangleMesh& mesh = out->mesh;
  mesh.Append(scene::BoxMesh(Vec3(-w / 2, h - t, -d / 2), Vec3(w / 2, h, d / 2)));
  // Legs or a sled: two tubes on the floor along the sides, rising at the
  // front and the back.
  const bool high = h >= kHighSeat;
  if (p.base == ChairBase::kFourLegs) {
    AddFourLegs(p, w, d, h - t, p.rungs || high, /*all_at_foot_height=*/false, &mesh);
  } else {
    const float x = w / 2 - LegInset(p), z = d / 2 - LegInset(p);
    const float r = p.leg_radius;
    for (const float sx : {-1.0f, 1.0f}) {
      mesh.Append(Cylinder(Vec3(sx * x, r, -z), Vec3(sx * x, r, z), r));
      mesh.Append(VerticalCylinder(sx * x, z, r, h - t, r));
      mesh.Append(VerticalCylinder(sx * x, -z, r, h - t, r));
    }
    if (high) {
      const float y = FootRungHeight(h);
      mesh.Append(Cylinder(Vec3(-x, y, z), Vec3(x, y, z), kRungRadius));
    }
  }
  // The back: a slab standing on the seat's rear edge, leaning back
  // recline_deg about that edge.
  mesh.Append(Back(w, h, -d / 2, t, p.back_height, kBackThickness, p.recline_deg));

  InteractionGoal goal;
  goal.action = GoalAction::kSit;
  goal.surface_height = h;
  const float pelvis_z = -d / 2 + PelvisFromBackEdge(p.recline_deg, kBackThickness);
  goal.position = Vec3(0.0f, h + kPelvisAboveSurface, pelvis_z);
  goal.forward = Vec3::UnitZ();
  goal.has_back = true;
  if (p.arms) {
    // Bars beside the seat from the back to past the front edge, on a post
    // at the front.
    const float top = h + p.arm_height;
    const float centre = w / 2 + kArmGap + kArmWidth / 2;
    for (const float sx : {-1.0f, 1.0f}) {
      mesh.Append(scene::BoxMesh(Vec3(sx * centre - kArmWidth / 2, top - kArmThickness, -d / 2),
                                 Vec3(sx * centre + kArmWidth / 2, top, d / 2 + 0.02f)));
      mesh.Append(VerticalCylinder(sx * centre, d / 2 - 0.02f, h - t, top - kArmThickness, 0.015f));
    }
    goal.armrest_height = top;
    goal.armrest_half_width = centre;
  }
  if (high) {
    const float z = d / 2 - LegInset(p);
    goal.rung_height = FootRungHeight(h) + kRungRadius;
    goal.rung_distance = z + kRungRadius - pelvis_z;
  }
  out->category = scene::ObjectCategory::kChair;
  out->goals = {goal};
}

void BuildStool(const SeatParams& p, ParametricSeat* out) {
  const float h = p.seat_height, t = p.seat_thickness;
  TriangleMesh& mesh = out->mesh;
  const bool high = h >= kHighSeat;
  InteractionGoal goal;
  goal.action = GoalAction::kSit;
  goal.surface_height = h;
  goal.position = Vec3(0.0f, h + kPelvisAboveSurface, 0.0f);
  goal.forward = Vec3::UnitZ();
  goal.any_direction = true;
  if (p.round) {
    const float radius = p.stool_radius;
    mesh.Append(Cylinder(Vec3(0.0f, h - t, 0.0f), Vec3(0.0f, h, 0.0f), radius, 2 * kSegments));
    // Four legs on a circle, joined by a ring of straight bars on high
    // stools.
    const float leg_circle = radius - LegInset(p);
    for (int k = 0; k < 4; ++k) {
      const float angle = kPi / 4 + k * kPi / 2;
      mesh.Append(VerticalCylinder(leg_circle * std::sin(angle), leg_circle * std::cos(angle), 0.0f,
                                   h - t, p.leg_radius));
    }
    if (high) {
      const float y = FootRungHeight(h);
      constexpr int kRingBars = 12;
      for (int k = 0; k < kRingBars; ++k) {
        const float a0 = 2 * kPi * k / kRingBars, a1 = 2 * kPi * (k + 1) / kRingBars;
        mesh.Append(Cylinder(Vec3(leg_circle * std::sin(a0), y, leg_circle * std::cos(a0)),
                             Vec3(leg_circle * std::sin(a1), y, leg_circle * std::cos(a1)),
                             kRungRadius, 8));
      }
      goal.rung_height = y + kRungRadius;
      // The ring's front, straight ahead: a bar's middle is a little inside
      // the circle.
      goal.rung_distance = leg_circle * std::cos(kPi / kRingBars) + kRungRadius;
    }
  } else {
    const float w = p.seat_width;
    mesh.Append(scene::BoxMesh(Vec3(-w / 2, h - t, -w / 2), Vec3(w / 2, h, w / 2)));
    AddFourLegs(p, w, w, h - t, high, /*all_at_foot_height=*/true, &mesh);
    if (high) {
      goal.rung_height = FootRungHeight(h) + kRungRadius;
      goal.rung_distance = w / 2 - LegInset(p) + kRungRadius;
    }
  }
  out->category = scene::ObjectCategory::kStool;
  out->goals = {goal};
}

void BuildBench(const SeatParams& p, ParametricSeat* out) {
  const float h = p.seat_height, d = p.seat_depth, t = p.seat_thickness, length = p.bench_length;
  TriangleMesh& mesh = out->mesh;
  mesh.Append(scene::BoxMesh(Vec3(-length / 2, h - t, -d / 2), Vec3(length / 2, h, d / 2)));
  // A slab leg at each end, a little in.
  constexpr float kSlab = 0.04f, kSlabInset = 0.08f;
  for (const float sx : {-1.0f, 1.0f}) {
    const float outer = sx * (length / 2 - kSlabInset);
    mesh.Append(scene::BoxMesh(Vec3(std::min(outer, outer - sx * kSlab), 0.0f, -d / 2 + 0.02f),
                               Vec3(std::max(outer, outer - sx * kSlab), h - t, d / 2 - 0.02f)));
  }
  const int people = std::max(1, static_cast<int>(std::floor(length / kBenchPitch)));
  for (int k = 0; k < people; ++k) {
    InteractionGoal goal;
    goal.action = GoalAction::kSit;
    goal.surface_height = h;
    const float x =
        (static_cast<float>(k) + 0.5f) * length / static_cast<float>(people) - length / 2;
    goal.position = Vec3(x, h + kPelvisAboveSurface, 0.0f);
    goal.forward = Vec3::UnitZ();
    out->goals.push_back(goal);
  }
  out->category = scene::ObjectCategory::kBench;
}

// An upholstered armchair: a body from the short legs to under the
// cushion, the cushion, arms as wide blocks down to the body, a thick
// back, and the front rounding out below the cushion.
void BuildArmchair(const SeatParams& p, ParametricSeat* out) {
  const float h = p.seat_height, w = p.seat_width, d = p.armchair_depth;
  const float arm = p.arm_width, under = h - p.cushion, foot = p.foot_height;
  constexpr float kThickBack = 0.15f;
  const float outer = w / 2 + arm;
  const float rear = -d / 2 - kThickBack;  // the back's rear edge; the cushion starts after it
  TriangleMesh& mesh = out->mesh;
  mesh.Append(scene::BoxMesh(Vec3(-outer, foot, rear), Vec3(outer, under, d / 2)));
  mesh.Append(scene::BoxMesh(Vec3(-w / 2, under, -d / 2), Vec3(w / 2, h, d / 2)));
  const float top = h + p.arm_height;
  for (const float sx : {-1.0f, 1.0f}) {
    mesh.Append(scene::BoxMesh(Vec3(std::min(sx * w / 2, sx * outer), foot, rear),
                               Vec3(std::max(sx * w / 2, sx * outer), top, d / 2)));
  }
  mesh.Append(Back(2 * outer, h, rear, p.cushion, p.back_height, kThickBack, p.recline_deg));
  // The bulge: a roll across the front between the arms, below the
  // cushion, standing out up to 0.6 of its radius.
  const float roll = (under - foot) / 2;
  const float stand_out = p.bulge * roll * 0.6f;
  mesh.Append(Cylinder(Vec3(-w / 2, foot + roll, d / 2 + stand_out - roll),
                       Vec3(w / 2, foot + roll, d / 2 + stand_out - roll), roll, 2 * kSegments));
  if (foot > 0.0f) {
    for (const float sx : {-1.0f, 1.0f}) {
      for (const float z : {rear + 0.05f, d / 2 - 0.05f}) {
        mesh.Append(VerticalCylinder(sx * (outer - 0.05f), z, 0.0f, foot, 0.02f));
      }
    }
  }
  InteractionGoal goal;
  goal.action = GoalAction::kSit;
  goal.surface_height = h;
  goal.position =
      Vec3(0.0f, h + kPelvisAboveSurface, rear + PelvisFromBackEdge(p.recline_deg, kThickBack));
  goal.forward = Vec3::UnitZ();
  goal.has_back = true;
  goal.armrest_height = top;
  goal.armrest_half_width = w / 2 + arm / 2;
  out->category = scene::ObjectCategory::kArmchair;
  out->goals = {goal};
}

// Moves the mesh (and the goals with it) so that it is centred on x and z
// and stands on y = 0, as catalog models do.
void Normalise(ParametricSeat* seat) {
  const geometry::Aabb bounds = seat->mesh.Bounds();
  const Vec3 shift(-(bounds.min.x() + bounds.max.x()) / 2, -bounds.min.y(),
                   -(bounds.min.z() + bounds.max.z()) / 2);
  for (Vec3& v : seat->mesh.vertices) v += shift;
  for (InteractionGoal& goal : seat->goals) {
    goal.position += shift;
    goal.surface_height += shift.y();
    if (goal.armrest_height > 0) goal.armrest_height += shift.y();
    if (goal.rung_height > 0) goal.rung_height += shift.y();
  }
}

}  // namespace

const char* SeatKindName(SeatKind kind) {
  switch (kind) {
    case SeatKind::kChair:
      return "chair";
    case SeatKind::kStool:
      return "stool";
    case SeatKind::kBench:
      return "bench";
    case SeatKind::kArmchair:
      return "armchair";
  }
  return "?";
}

SeatParams DrawSeatParams(SeatKind kind, uint64_t seed) {
  // Mixing the kind into the seed keeps a chair and a stool of one seed
  // unrelated.
  base::SeededRandom random((seed * 0x9e3779b97f4a7c15ull) ^
                            (0x50415241u + static_cast<uint64_t>(kind)));
  SeatParams p;
  p.kind = kind;
  // The order of the draws is part of the format of a seed: append.
  const bool high = random.Uniform() < (kind == SeatKind::kStool   ? 0.5f
                                        : kind == SeatKind::kChair ? 0.25f
                                                                   : 0.0f);
  p.seat_height = kind == SeatKind::kBench      ? random.Uniform(0.38f, 0.50f)
                  : kind == SeatKind::kArmchair ? random.Uniform(0.38f, 0.48f)
                  : high                        ? random.Uniform(0.55f, 0.80f)
                                                : random.Uniform(0.40f, 0.52f);
  p.seat_depth = random.Uniform(0.35f, 0.60f);
  p.seat_width = random.Uniform(0.40f, 0.55f);
  p.seat_thickness = random.Uniform(0.03f, 0.08f);
  p.leg_radius = random.Uniform(0.012f, 0.03f);
  p.back_height = random.Uniform(0.30f, 0.55f);
  p.recline_deg = random.Uniform(0.0f, 20.0f);
  p.arms = random.Uniform() < 0.5f;
  p.arm_height = random.Uniform(0.18f, 0.28f);
  p.base = random.Uniform() < 0.5f ? ChairBase::kFourLegs : ChairBase::kSled;
  p.rungs = random.Uniform() < 0.5f;
  p.round = random.Uniform() < 0.5f;
  p.stool_radius = random.Uniform(0.15f, 0.22f);
  p.bench_length = random.Uniform(0.9f, 1.8f);
  p.armchair_depth = random.Uniform(0.50f, 0.65f);
  p.arm_width = random.Uniform(0.08f, 0.20f);
  p.cushion = random.Uniform(0.08f, 0.16f);
  p.foot_height = random.Uniform(0.0f, 0.12f);
  p.bulge = random.Uniform(0.5f, 1.0f);
  return p;
}

absl::StatusOr<ParametricSeat> BuildSeat(const SeatParams& params) {
  if (absl::Status status = Validate(params); !status.ok()) return status;
  ParametricSeat seat;
  seat.params = params;
  switch (params.kind) {
    case SeatKind::kChair:
      BuildChair(params, &seat);
      break;
    case SeatKind::kStool:
      BuildStool(params, &seat);
      break;
    case SeatKind::kBench:
      BuildBench(params, &seat);
      break;
    case SeatKind::kArmchair:
      BuildArmchair(params, &seat);
      break;
  }
  Normalise(&seat);
  return seat;
}

}  // namespace samp::studio::parametric
