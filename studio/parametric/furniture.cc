#include "studio/parametric/furniture.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/numbers.h"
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
// Loose cushions leave this much between neighbours on each side.
constexpr float kSeam = 0.006f;
// A lie goal's pelvis this far from the head end (the library's search
// uses the same, core/furniture/seats.cc), and a sofa needs this much
// between its ends to lie on (head room, and the lying body's 0.85 m
// behind the pelvis clear of the other arm).
constexpr float kPelvisToHeadEnd = 0.90f;
constexpr float kSofaLieLength = 1.80f;
// Beds.
constexpr float kDuvet = 0.04f;           // quilt thickness
constexpr float kBedMargin = 0.03f;       // the frame and the duvet past the mattress
constexpr float kBoardThickness = 0.06f;  // headboard, footboard, daybed panels
constexpr float kMinBedFrame = 0.03f;     // frame height under the mattress
constexpr float kTwinLanes = 1.2f;        // beds this wide sleep two
constexpr float kPillowDepth = 0.32f, kPillowHeight = 0.11f;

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
float LegInset(const PieceParams& p) { return p.leg_radius + kLegInset; }

absl::Status CheckRange(const char* field, float value, float lo, float hi) {
  if (!(value >= lo && value <= hi)) {
    return absl::InvalidArgumentError(
        absl::StrCat("params.", field, ": ", value, " outside ", lo, " .. ", hi));
  }
  return absl::OkStatus();
}

absl::Status CheckCount(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    return absl::InvalidArgumentError(
        absl::StrCat("params.", field, ": ", value, " outside ", lo, " .. ", hi));
  }
  return absl::OkStatus();
}

// A bed's bedding: the duvet's thickness over the mattress.
float DuvetThickness(const PieceParams& p) { return p.duvet ? kDuvet : 0.0f; }

absl::Status Validate(const PieceParams& p) {
  const bool bed = p.kind == PieceKind::kBed;
  for (const absl::Status& status : {
           bed ? CheckRange("seat_height", p.seat_height, 0.25f, 0.75f)
               : CheckRange("seat_height", p.seat_height, 0.35f, 0.80f),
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
           CheckCount("sofa_seats", p.sofa_seats, 2, 4),
           CheckRange("sofa_seat_width", p.sofa_seat_width, 0.50f, 0.65f),
           CheckRange("sofa_depth", p.sofa_depth, 0.50f, 0.95f),
           CheckRange("back_thickness", p.back_thickness, 0.12f, 0.28f),
           CheckRange("chaise_length", p.chaise_length, 0.45f, 0.80f),
           CheckCount("corner_seats", p.corner_seats, 1, 2),
           CheckRange("mattress_width", p.mattress_width, 0.80f, 2.00f),
           CheckRange("mattress_length", p.mattress_length, 1.90f, 2.10f),
           CheckRange("mattress_thickness", p.mattress_thickness, 0.12f, 0.30f),
           CheckRange("headboard", p.headboard, 0.0f, 0.70f),
           CheckRange("footboard", p.footboard, 0.0f, 0.25f),
           CheckCount("pillows", p.pillows, 0, 1),
       }) {
    if (!status.ok()) return status;
  }
  if (bed) {
    // The mattress and the legs must leave a frame under the mattress.
    const float frame = p.seat_height - DuvetThickness(p) - p.mattress_thickness - p.foot_height;
    if (frame < kMinBedFrame) {
      return absl::InvalidArgumentError(
          absl::StrCat("params.mattress_thickness: ", p.mattress_thickness, " with foot_height ",
                       p.foot_height, " leaves ", frame, " m of frame under a bedding top at ",
                       p.seat_height, " m (at least ", kMinBedFrame, ")"));
    }
    if (p.daybed && p.mattress_width > 1.0f) {
      return absl::InvalidArgumentError(absl::StrCat("params.mattress_width: ", p.mattress_width,
                                                     " outside 0.8 .. 1 (a daybed)"));
    }
    if (p.pillows_at_foot && p.headboard > 0) {
      return absl::InvalidArgumentError(
          "params.pillows_at_foot: pillows at the foot of a bed with a headboard");
    }
  }
  return absl::OkStatus();
}

// Four legs under the corners of a w x d seat whose underside is at
// `under`, and for `rungs` rungs between them: along the sides at a fixed
// height, across the front at the foot rung's (and across the back).
void AddFourLegs(const PieceParams& p, float w, float d, float under, bool rungs,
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

void BuildChair(const PieceParams& p, ParametricPiece* out) {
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

void BuildStool(const PieceParams& p, ParametricPiece* out) {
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

void BuildBench(const PieceParams& p, ParametricPiece* out) {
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
void BuildArmchair(const PieceParams& p, ParametricPiece* out) {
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

// Mirrors the piece through the x = 0 plane: vertices, winding and goals.
void MirrorX(ParametricPiece* piece) {
  for (Vec3& v : piece->mesh.vertices) v.x() = -v.x();
  for (auto& triangle : piece->mesh.triangles) std::swap(triangle[1], triangle[2]);
  for (InteractionGoal& goal : piece->goals) {
    goal.position.x() = -goal.position.x();
    goal.forward.x() = -goal.forward.x();
  }
}

// A cylinder along x from x0 to x1 whose cross-section is an ellipse of
// half height `ry` and half depth `rz` about (y, z): rolls, bolsters,
// pillows.
TriangleMesh RollAlongX(float x0, float x1, float y, float z, float ry, float rz) {
  const Eigen::Affine3f squash =
      Eigen::Translation3f(Vec3(0.0f, y, z)) * Eigen::Scaling(1.0f, ry, rz);
  return scene::Transformed(
      Cylinder(Vec3(x0, 0.0f, 0.0f), Vec3(x1, 0.0f, 0.0f), 1.0f, 2 * kSegments), squash);
}

// One straight run of an upholstered sofa in its own frame: seats along x
// over [0, length], the seat's front edge at z = 0 and the back cushion's
// face at z = -sofa_depth, the back behind that, a body under the cushion,
// arms beyond the ends that have one. `back_from` .. `back_to` is the
// back's extent along x (past the seats where it meets another run), and
// `chaise_from` > 0 marks the seats from there to `length` running forward
// into a chaise. `seats` cushions when loose.
struct SofaRun {
  float length = 1.0f;
  int seats = 2;
  bool left_arm = true, right_arm = true;
  float back_from = 0.0f, back_to = 1.0f;
  float chaise_from = -1.0f;  // < 0: no chaise
  bool front_roll = true;
};

TriangleMesh BuildSofaRun(const PieceParams& p, const SofaRun& run) {
  const float h = p.seat_height, d = p.sofa_depth, b = p.back_thickness;
  const float under = h - p.cushion, foot = p.foot_height, aw = p.arm_width;
  const float rear = -d - b;
  TriangleMesh mesh;
  const float x0 = run.left_arm ? -aw : 0.0f, x1 = run.length + (run.right_arm ? aw : 0.0f);
  mesh.Append(scene::BoxMesh(Vec3(x0, foot, rear), Vec3(x1, under, 0.0f)));
  const bool chaise = run.chaise_from >= 0.0f;
  if (chaise) {
    mesh.Append(scene::BoxMesh(Vec3(run.chaise_from, foot, 0.0f),
                               Vec3(run.length, under, p.chaise_length)));
  }
  // Seat cushions: one per seat with seams, or one across.
  const int cushions = p.loose_cushions ? run.seats : 1;
  const float seam = p.loose_cushions ? kSeam : 0.0f;
  for (int k = 0; k < cushions; ++k) {
    const float c0 = run.length * static_cast<float>(k) / static_cast<float>(cushions);
    const float c1 = run.length * static_cast<float>(k + 1) / static_cast<float>(cushions);
    mesh.Append(scene::BoxMesh(Vec3(c0 + (k > 0 ? seam : 0.0f), under, -d),
                               Vec3(c1 - (k + 1 < cushions ? seam : 0.0f), h, 0.0f)));
  }
  if (chaise) {
    mesh.Append(scene::BoxMesh(Vec3(run.chaise_from + seam, under, seam),
                               Vec3(run.length, h, p.chaise_length)));
  }
  // Arms: a block, rolled on top when it is wide enough to look it.
  const float top = h + p.arm_height;
  for (const bool right : {false, true}) {
    if (right ? !run.right_arm : !run.left_arm) continue;
    const float a0 = right ? run.length : -aw, a1 = right ? run.length + aw : 0.0f;
    const bool rolled = aw >= 0.12f;
    const float block_top = rolled ? top - aw / 2 : top;
    mesh.Append(scene::BoxMesh(Vec3(a0, foot, rear), Vec3(a1, block_top, 0.0f)));
    if (rolled) {
      const TriangleMesh roll =
          Cylinder(Vec3((a0 + a1) / 2, block_top, rear), Vec3((a0 + a1) / 2, block_top, 0.02f),
                   aw / 2, 2 * kSegments);
      mesh.Append(roll);
    }
  }
  // The back, in slabs per seat when the cushions are loose, leaning back
  // about the rear edge.
  const int backs = p.loose_cushions ? run.seats : 1;
  const float span = run.back_to - run.back_from;
  for (int k = 0; k < backs; ++k) {
    const float c0 = run.back_from + span * static_cast<float>(k) / static_cast<float>(backs);
    const float c1 = run.back_from + span * static_cast<float>(k + 1) / static_cast<float>(backs);
    const float g0 = k > 0 ? seam : 0.0f, g1 = k + 1 < backs ? seam : 0.0f;
    mesh.Append(scene::Transformed(
        Back(c1 - c0 - g0 - g1, h, rear, p.cushion, p.back_height, b, p.recline_deg),
        Eigen::Affine3f(Eigen::Translation3f((c0 + g0 + c1 - g1) / 2, 0.0f, 0.0f))));
  }
  if (run.front_roll) {
    const float roll = (under - foot) / 2;
    const float stand_out = p.bulge * roll * 0.4f;
    const float end = chaise ? run.chaise_from : run.length;
    mesh.Append(RollAlongX(0.0f, end, foot + roll, stand_out - roll, roll, roll));
  }
  if (foot > 0.0f) {
    for (const float x : {x0 + 0.05f, x1 - 0.05f}) {
      for (const float z : {rear + 0.05f, -0.05f}) {
        mesh.Append(VerticalCylinder(x, z, 0.0f, foot, 0.02f));
      }
    }
    if (chaise) {
      for (const float x : {run.chaise_from + 0.05f, run.length - 0.05f}) {
        mesh.Append(VerticalCylinder(x, p.chaise_length - 0.05f, 0.0f, foot, 0.02f));
      }
    }
  }
  return mesh;
}

// The sit goal of a sofa run's seat centred at `x` (run frame).
InteractionGoal SofaSeatGoal(const PieceParams& p, float x) {
  InteractionGoal goal;
  goal.action = GoalAction::kSit;
  goal.surface_height = p.seat_height;
  goal.position =
      Vec3(x, p.seat_height + kPelvisAboveSurface,
           -p.sofa_depth - p.back_thickness + PelvisFromBackEdge(p.recline_deg, p.back_thickness));
  goal.forward = Vec3::UnitZ();
  goal.has_back = true;
  return goal;
}

// A lie goal on a surface at `surface` along x between `x0` and `x1`, at
// depth `z`, the head toward +X (`head_right`) or -X.
InteractionGoal LieGoalAlongX(float surface, float x0, float x1, float z, bool head_right) {
  InteractionGoal goal;
  goal.action = GoalAction::kLie;
  goal.surface_height = surface;
  const float x = head_right ? x1 - kPelvisToHeadEnd : x0 + kPelvisToHeadEnd;
  goal.position = Vec3(x, surface + kPelvisAboveSurface, z);
  goal.forward = head_right ? Vec3::UnitX() : Vec3(-1.0f, 0.0f, 0.0f);
  goal.head_room = kPelvisToHeadEnd;
  goal.foot_room = x1 - x0 - kPelvisToHeadEnd;
  return goal;
}

// A sofa; its chaise, and the head of its lie goal, on the right (+X)
// unless mirrored. With a chaise the head goes to the end with an arm.
void BuildSofa(const PieceParams& p, ParametricPiece* out) {
  const float s = p.sofa_seat_width;
  SofaRun run;
  run.seats = p.sofa_seats;
  run.length = s * static_cast<float>(p.sofa_seats);
  run.right_arm = !p.chaise;
  run.back_from = p.loose_cushions ? 0.0f : -p.arm_width;
  run.back_to = p.loose_cushions ? run.length : run.length + (p.chaise ? 0.0f : p.arm_width);
  if (p.chaise) run.chaise_from = run.length - s;
  out->mesh = BuildSofaRun(p, run);
  // The chaise's seat has no sit goal: sitting there, the legs rest along
  // the chaise, which the studio's sitting styles do not do (they hang
  // the shins down through it).
  const int upright_seats = p.chaise ? p.sofa_seats - 1 : p.sofa_seats;
  for (int k = 0; k < upright_seats; ++k) {
    out->goals.push_back(SofaSeatGoal(p, s * (static_cast<float>(k) + 0.5f)));
  }
  if (run.length >= kSofaLieLength) {
    out->goals.push_back(
        LieGoalAlongX(p.seat_height, 0.0f, run.length, -p.sofa_depth / 2, !p.chaise));
  }
  out->category = scene::ObjectCategory::kSofa;
  if (p.mirrored) MirrorX(out);
}

// A corner sofa: a long run along x (its seats, then the corner square)
// with an arm at its free end, and a short run of corner_seats coming
// forward from the corner along +Z, facing -X, with an arm at its end; the
// corner is on the right (+X) unless mirrored.
void BuildCornerSofa(const PieceParams& p, ParametricPiece* out) {
  const float s = p.sofa_seat_width, d = p.sofa_depth, b = p.back_thickness;
  SofaRun long_run;
  long_run.seats = p.sofa_seats;
  long_run.length = s * static_cast<float>(p.sofa_seats) + d;
  long_run.right_arm = false;
  long_run.back_from = p.loose_cushions ? 0.0f : -p.arm_width;
  long_run.back_to = long_run.length + b;
  out->mesh = BuildSofaRun(p, long_run);
  SofaRun short_run;
  short_run.seats = p.corner_seats;
  short_run.length = s * static_cast<float>(p.corner_seats);
  short_run.left_arm = false;
  short_run.back_from = -d;
  short_run.back_to = short_run.length + (p.loose_cushions ? 0.0f : p.arm_width);
  // The short run's frame: its x along +Z, its front (+Z) toward -X, its
  // seats' back face (z = -d) at the long run's end.
  const Eigen::Affine3f place = Eigen::Translation3f(long_run.length - d, 0.0f, 0.0f) *
                                Eigen::AngleAxisf(-kPi / 2, Vec3::UnitY());
  out->mesh.Append(scene::Transformed(BuildSofaRun(p, short_run), place));
  for (int k = 0; k < p.sofa_seats; ++k) {
    out->goals.push_back(SofaSeatGoal(p, s * (static_cast<float>(k) + 0.5f)));
  }
  for (int k = 0; k < p.corner_seats; ++k) {
    InteractionGoal goal = SofaSeatGoal(p, s * (static_cast<float>(k) + 0.5f));
    goal.position = place * goal.position;
    goal.forward = place.linear() * goal.forward;
    out->goals.push_back(goal);
  }
  if (long_run.length >= kSofaLieLength) {
    out->goals.push_back(LieGoalAlongX(p.seat_height, 0.0f, long_run.length, -d / 2, true));
  }
  out->category = scene::ObjectCategory::kLShapedSofa;
  if (p.mirrored) MirrorX(out);
}

// A bed: legs, a frame, the mattress, a duvet over all but the pillows'
// end, pillows, a headboard at -Z and a footboard at +Z. A daybed is the
// same along x, with a back along -Z and an end panel at each end.
void BuildBed(const PieceParams& p, ParametricPiece* out) {
  const float top = p.seat_height, w = p.mattress_width, l = p.mattress_length;
  const float mattress = top - DuvetThickness(p), bottom = mattress - p.mattress_thickness;
  const float foot = p.foot_height, m = kBedMargin;
  // Built along z (head -Z) and turned for a daybed at the end.
  TriangleMesh& mesh = out->mesh;
  mesh.Append(
      scene::BoxMesh(Vec3(-w / 2 - m, foot, -l / 2 - m), Vec3(w / 2 + m, bottom, l / 2 + m)));
  mesh.Append(scene::BoxMesh(Vec3(-w / 2, bottom, -l / 2), Vec3(w / 2, mattress, l / 2)));
  if (foot > 0.0f) {
    for (const float sx : {-1.0f, 1.0f}) {
      for (const float sz : {-1.0f, 1.0f}) {
        mesh.Append(
            VerticalCylinder(sx * (w / 2 - 0.04f), sz * (l / 2 - 0.04f), 0.0f, foot, 0.03f));
      }
    }
  }
  const bool head_at_foot = p.pillows_at_foot;
  const float head_end = head_at_foot ? l / 2 : -l / 2;  // the mattress's end
  const float inward = head_at_foot ? -1.0f : 1.0f;      // from the head end toward the feet
  const bool two = !p.daybed && w >= kTwinLanes;
  const std::vector<float> lanes =
      two ? std::vector<float>{-w / 4, w / 4} : std::vector<float>{0.0f};
  if (p.duvet) {
    // From past the pillows to over the foot end, hanging down the sides.
    const float z0 = head_end + inward * (kPillowDepth + 0.12f), z1 = -head_end - inward * m;
    mesh.Append(
        scene::BoxMesh(Vec3(-w / 2 - m, std::max(bottom, mattress - 0.18f), std::min(z0, z1)),
                       Vec3(w / 2 + m, top, std::max(z0, z1))));
  }
  for (int k = 0; k < p.pillows; ++k) {
    for (const float x : lanes) {
      const float half = (two ? w / 2 : w) / 2 - 0.06f;
      mesh.Append(RollAlongX(x - half, x + half, mattress + kPillowHeight / 2,
                             head_end + inward * (0.03f + kPillowDepth / 2), kPillowHeight / 2,
                             kPillowDepth / 2));
    }
  }
  if (!p.daybed) {
    if (p.headboard > 0.0f) {
      mesh.Append(scene::BoxMesh(Vec3(-w / 2 - m, 0.0f, -l / 2 - m - kBoardThickness),
                                 Vec3(w / 2 + m, top + p.headboard, -l / 2 - m)));
    }
    if (p.footboard > 0.0f) {
      mesh.Append(scene::BoxMesh(Vec3(-w / 2 - m, 0.0f, l / 2 + m),
                                 Vec3(w / 2 + m, top + p.footboard, l / 2 + m + kBoardThickness)));
    }
  } else {
    // End panels at both ends, and a back along the side (+X here, -Z
    // once turned).
    for (const float sz : {-1.0f, 1.0f}) {
      const float z0 = sz * (l / 2 + m), z1 = sz * (l / 2 + m + kBoardThickness);
      mesh.Append(
          scene::BoxMesh(Vec3(-w / 2 - m, 0.0f, std::min(z0, z1)),
                         Vec3(w / 2 + m + kBoardThickness, top + p.arm_height, std::max(z0, z1))));
    }
    mesh.Append(scene::BoxMesh(Vec3(w / 2 + m, 0.0f, -l / 2 - m),
                               Vec3(w / 2 + m + kBoardThickness, top + p.back_height, l / 2 + m)));
  }
  for (const float x : lanes) {
    InteractionGoal goal;
    goal.action = GoalAction::kLie;
    goal.surface_height = top;
    goal.position = Vec3(x, top + kPelvisAboveSurface, head_end + inward * kPelvisToHeadEnd);
    goal.forward = Vec3(0.0f, 0.0f, -inward);
    goal.head_room = kPelvisToHeadEnd;
    goal.foot_room = l - kPelvisToHeadEnd;
    out->goals.push_back(goal);
  }
  if (p.daybed) {
    // Lengthwise along x, the back toward -Z: +X goes to -Z, +Z to +X.
    const Eigen::Affine3f turn(Eigen::AngleAxisf(kPi / 2, Vec3::UnitY()));
    mesh = scene::Transformed(mesh, turn);
    for (InteractionGoal& goal : out->goals) {
      goal.position = turn * goal.position;
      goal.forward = turn.linear() * goal.forward;
    }
    if (p.mirrored) MirrorX(out);
  }
  out->category = scene::ObjectCategory::kBed;
}

// Moves the mesh (and the goals with it) so that it is centred on x and z
// and stands on y = 0, as catalog models do.
void Normalise(ParametricPiece* seat) {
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

const char* PieceKindName(PieceKind kind) {
  switch (kind) {
    case PieceKind::kChair:
      return "chair";
    case PieceKind::kStool:
      return "stool";
    case PieceKind::kBench:
      return "bench";
    case PieceKind::kArmchair:
      return "armchair";
    case PieceKind::kSofa:
      return "sofa";
    case PieceKind::kCornerSofa:
      return "corner_sofa";
    case PieceKind::kBed:
      return "bed";
  }
  return "?";
}

PieceParams DrawParams(PieceKind kind, uint64_t seed) {
  // Mixing the kind into the seed keeps a chair and a stool of one seed
  // unrelated.
  base::SeededRandom random((seed * 0x9e3779b97f4a7c15ull) ^
                            (0x50415241u + static_cast<uint64_t>(kind)));
  PieceParams p;
  p.kind = kind;
  // The order of the draws is part of the format of a seed: append.
  const bool high = random.Uniform() < (kind == PieceKind::kStool   ? 0.5f
                                        : kind == PieceKind::kChair ? 0.25f
                                                                    : 0.0f);
  const bool upholstered =
      kind == PieceKind::kArmchair || kind == PieceKind::kSofa || kind == PieceKind::kCornerSofa;
  p.seat_height = kind == PieceKind::kBench ? random.Uniform(0.38f, 0.50f)
                  : upholstered             ? random.Uniform(0.38f, 0.48f)
                  : kind == PieceKind::kBed ? random.Uniform(0.25f, 0.75f)
                  : high                    ? random.Uniform(0.55f, 0.80f)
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
  // Sofas and corner sofas.
  p.sofa_seats = kind == PieceKind::kCornerSofa
                     ? 2 + static_cast<int>(random.Uniform() < 0.5f)
                     : 2 + static_cast<int>(random.Uniform(0.0f, 2.999f));
  p.sofa_seat_width = random.Uniform(0.50f, 0.65f);
  p.sofa_depth = random.Uniform(0.50f, 0.95f);
  p.back_thickness = random.Uniform(0.12f, 0.28f);
  p.loose_cushions = random.Uniform() < 0.5f;
  p.chaise = kind == PieceKind::kSofa && random.Uniform() < 0.25f;
  p.chaise_length = random.Uniform(0.45f, 0.80f);
  p.mirrored = random.Uniform() < 0.5f;
  p.corner_seats = 1 + static_cast<int>(random.Uniform() < 0.5f);
  // Beds: the draws come in the field order; a daybed is narrow, and the
  // mattress and legs leave room for a frame under a low bed.
  p.daybed = kind == PieceKind::kBed && random.Uniform() < 1.0f / 6.0f;
  p.mattress_width = p.daybed ? random.Uniform(0.80f, 1.00f) : random.Uniform(0.90f, 2.00f);
  p.mattress_length = random.Uniform(1.90f, 2.10f);
  p.mattress_thickness = random.Uniform(0.12f, 0.30f);
  p.headboard = random.Uniform() < 0.25f ? 0.0f : random.Uniform(0.20f, 0.70f);
  p.footboard = random.Uniform() < 0.5f ? 0.0f : random.Uniform(0.05f, 0.25f);
  p.pillows = random.Uniform() < 0.85f ? 1 : 0;
  p.pillows_at_foot = p.headboard == 0.0f && random.Uniform() < 0.5f;
  p.duvet = random.Uniform() < 0.7f;
  if (kind == PieceKind::kBed) {
    const float mattress = p.seat_height - DuvetThickness(p);
    p.mattress_thickness = std::min(p.mattress_thickness, mattress - 2 * kMinBedFrame);
    p.foot_height =
        std::clamp(p.foot_height, 0.0f, mattress - p.mattress_thickness - 2 * kMinBedFrame);
  }
  return p;
}

bool InHeldOutRegion(const PieceParams& p) {
  switch (p.kind) {
    case PieceKind::kChair:
      return p.recline_deg >= 16.0f;
    case PieceKind::kStool:
      return !p.round && p.seat_height >= kHighSeat;
    case PieceKind::kBench:
      return p.bench_length >= 1.62f;
    case PieceKind::kArmchair:
      return p.arm_width >= 0.176f;
    case PieceKind::kSofa:
      return p.sofa_depth >= 0.86f;
    case PieceKind::kCornerSofa:
      return p.corner_seats == 2 && p.mirrored;
    case PieceKind::kBed:
      return p.seat_height >= 0.65f;
  }
  return false;
}

std::string PieceId(PieceKind kind, uint64_t seed) {
  return absl::StrCat("p-", PieceKindName(kind), "-", seed);
}

std::optional<PieceRef> ParsePieceId(std::string_view short_id) {
  if (short_id.substr(0, 2) != "p-") return std::nullopt;
  short_id.remove_prefix(2);
  const size_t dash = short_id.rfind('-');
  if (dash == std::string_view::npos) return std::nullopt;
  const std::string_view name = short_id.substr(0, dash);
  uint64_t seed = 0;
  const std::string_view digits = short_id.substr(dash + 1);
  // Debian's Abseil has its own string_view.
  if (!absl::SimpleAtoi(absl::string_view(digits.data(), digits.size()), &seed) || seed < 1 ||
      seed > 1'000'000'000) {
    return std::nullopt;
  }
  for (int k = 0; k < kPieceKindCount; ++k) {
    const auto kind = static_cast<PieceKind>(k);
    if (name == PieceKindName(kind)) return PieceRef{kind, seed};
  }
  return std::nullopt;
}

absl::StatusOr<ParametricPiece> BuildPiece(const PieceParams& params) {
  if (absl::Status status = Validate(params); !status.ok()) return status;
  ParametricPiece seat;
  seat.params = params;
  switch (params.kind) {
    case PieceKind::kChair:
      BuildChair(params, &seat);
      break;
    case PieceKind::kStool:
      BuildStool(params, &seat);
      break;
    case PieceKind::kBench:
      BuildBench(params, &seat);
      break;
    case PieceKind::kArmchair:
      BuildArmchair(params, &seat);
      break;
    case PieceKind::kSofa:
      BuildSofa(params, &seat);
      break;
    case PieceKind::kCornerSofa:
      BuildCornerSofa(params, &seat);
      break;
    case PieceKind::kBed:
      BuildBed(params, &seat);
      break;
  }
  Normalise(&seat);
  return seat;
}

}  // namespace samp::studio::parametric
