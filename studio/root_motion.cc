// Stage 1 of the locomotion pipeline: the script becomes per-frame root
// samples (studio/locomotion.h).
#include <algorithm>
#include <cmath>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "studio/locomotion.h"
#include "studio/locomotion_internal.h"

namespace samp::studio {
namespace {

using internal::Blur;
using internal::kDeg;
using internal::kPi;
using internal::Lerp;
using internal::SmoothStep;
using internal::WrapAngle;
using internal::YawOf;

constexpr float kMaxCoordinate = 1e4f;  // metres; keeps float precision sane
constexpr float kMaxIdleSeconds = 600.0f;
constexpr float kMinWalkSpeed = 0.5f, kMaxWalkSpeed = 1.8f;
constexpr float kMinRunSpeed = 2.0f, kMaxRunSpeed = 4.0f;
// Corner rounding: the rounded route stays within this distance of each
// corner, and within 45 % of each leg (so consecutive roundings never meet).
constexpr float kMaxCornerDeviation = 0.25f;
constexpr float kDenseSpacing = 0.02f;  // metres between route samples
constexpr float kTurnInPlaceAbove = 60.0f * kDeg;
constexpr float kStopAndTurnAbove = 110.0f * kDeg;
// A smaller start-up heading error is absorbed over this much route.
constexpr float kHeadingBlendDistance = 0.8f;
constexpr float kMaxYawRate = 2.5f;      // rad/s while moving
constexpr float kTurnOnSpotRate = 1.6f;  // rad/s peak, times style.turn_rate
constexpr float kMinTurnSeconds = 0.8f;
constexpr float kRouteSmoothingSeconds = 0.12f;  // sigma of the arc-length blur
constexpr float kYawSmoothingSeconds = 0.1f;
constexpr float kRunWeightSmoothingSeconds = 0.15f;

absl::Status FieldError(const std::string& field, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat("script.", field, ": ", what));
}

bool FiniteWithin(float v, float limit) { return std::isfinite(v) && std::fabs(v) <= limit; }
bool FiniteWithin(const Vec2& p, float limit) {
  return FiniteWithin(p.x(), limit) && FiniteWithin(p.y(), limit);
}

// One point of a continuous route: the leg ending here is travelled at
// `cruise` with `gait`.
struct RoutePoint {
  Vec2 position;
  float cruise;
  bool run;
};

// A route sampled every kDenseSpacing along its rounded shape.
struct DenseRoute {
  std::vector<Vec2> points;
  std::vector<float> arc;  // cumulative length
  std::vector<float> cruise;
  std::vector<bool> run;

  float Length() const { return arc.back(); }
  // Index k with arc[k] <= s < arc[k + 1] and the fraction between them.
  std::pair<size_t, float> Locate(float s) const {
    s = std::clamp(s, 0.0f, Length());
    size_t k = static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    k = std::clamp<size_t>(k, 1, arc.size() - 1) - 1;
    const float span = arc[k + 1] - arc[k];
    return {k, span > 0.0f ? (s - arc[k]) / span : 0.0f};
  }
  Vec2 PointAt(float s) const {
    const auto [k, f] = Locate(s);
    return points[k] + f * (points[k + 1] - points[k]);
  }
  Vec2 TangentAt(float s) const {
    const auto [k, f] = Locate(s);
    return (points[k + 1] - points[k]).normalized();
  }
};

void AddDensePoint(const Vec2& p, float cruise, bool run, DenseRoute* route) {
  if (!route->points.empty()) {
    const float step = (p - route->points.back()).norm();
    if (step < 1e-5f) return;
    route->arc.push_back(route->arc.back() + step);
  } else {
    route->arc.push_back(0.0f);
  }
  route->points.push_back(p);
  route->cruise.push_back(cruise);
  route->run.push_back(run);
}

// `a` by value: callers pass route->points.back(), which the appends move.
void AddSegment(Vec2 a, Vec2 b, float cruise, bool run, DenseRoute* route) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kDenseSpacing)));
  for (int i = 1; i <= n; ++i) {
    AddDensePoint(a + (b - a) * (static_cast<float>(i) / n), cruise, run, route);
  }
}

// Rounds each interior corner with a quadratic Bezier from `cut` before the
// corner to `cut` after it; its farthest point from the corner is
// 0.5 * cut * sin(turn / 2) away.
DenseRoute RoundRoute(const std::vector<RoutePoint>& pts) {
  const size_t n = pts.size();
  std::vector<float> cut(n, 0.0f);
  for (size_t i = 1; i + 1 < n; ++i) {
    const Vec2 in = pts[i].position - pts[i - 1].position;
    const Vec2 out = pts[i + 1].position - pts[i].position;
    const float turn = std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0f, 1.0f));
    const float half_sin = std::max(1e-3f, std::sin(0.5f * turn));
    cut[i] = std::min(
        {0.45f * in.norm(), 0.45f * out.norm(), kMaxCornerDeviation / (0.5f * half_sin), 1.5f});
  }
  DenseRoute route;
  AddDensePoint(pts[0].position, pts[1].cruise, pts[1].run, &route);
  for (size_t i = 1; i < n; ++i) {
    const Vec2 a = pts[i - 1].position;
    const Vec2 b = pts[i].position;
    const Vec2 d = (b - a).normalized();
    AddSegment(route.points.back(), b - cut[i] * d, pts[i].cruise, pts[i].run, &route);
    if (cut[i] > 0.0f) {
      const Vec2 d_out = (pts[i + 1].position - b).normalized();
      const Vec2 p0 = b - cut[i] * d;
      const Vec2 p2 = b + cut[i] * d_out;
      const float cruise = std::min(pts[i].cruise, pts[i + 1].cruise);
      const bool run = pts[i].run && pts[i + 1].run;
      const int steps = std::max(4, static_cast<int>(std::ceil(2.0f * cut[i] / kDenseSpacing)));
      for (int k = 1; k <= steps; ++k) {
        const float t = static_cast<float>(k) / steps;
        AddDensePoint((1 - t) * (1 - t) * p0 + 2 * (1 - t) * t * b + t * t * p2, cruise, run,
                      &route);
      }
    }
  }
  return route;
}

class RootBuilder {
 public:
  RootBuilder(const LocomotionScript& script, const LocomotionStyle& style)
      : style_(style),
        dt_(1.0f / clip::kDefaultFrameRate),
        max_frames_(static_cast<size_t>(kMaxScriptSeconds * clip::kDefaultFrameRate)) {
    position_ = script.start;
    yaw_ = script.start_yaw;
    floor_height_ = script.floor_height;
    Push(position_, yaw_, 0.0f, 0.0f);
  }

  absl::Status Idle(float seconds) {
    const int n = static_cast<int>(std::lround(seconds / dt_));
    for (int i = 0; i < n; ++i) Push(position_, yaw_, 0.0f, 0.0f);
    return CheckLength();
  }

  absl::Status TurnTo(float target_yaw) {
    const float delta = WrapAngle(target_yaw - yaw_);
    if (std::fabs(delta) < 1e-3f) return absl::OkStatus();
    // A cosine ease: the peak rate pi * |delta| / (2 T) stays under the
    // style's turning rate.
    const float rate = kTurnOnSpotRate * style_.turn_rate;
    const float seconds = std::max(kMinTurnSeconds, kPi * std::fabs(delta) / (2.0f * rate));
    const int n = std::max(1, static_cast<int>(std::ceil(seconds / dt_)));
    const float start = yaw_;
    for (int i = 1; i <= n; ++i) {
      const float e = 0.5f - 0.5f * std::cos(kPi * static_cast<float>(i) / n);
      Push(position_, start + delta * e, 0.0f, 0.0f);
    }
    yaw_ = start + delta;
    return CheckLength();
  }

  absl::Status Follow(std::vector<RoutePoint> pts) {
    pts.insert(pts.begin(), RoutePoint{position_, 0.0f, false});
    // Drop points that repeat their predecessor (nothing to travel).
    std::vector<RoutePoint> kept = {pts[0]};
    for (size_t i = 1; i < pts.size(); ++i) {
      if ((pts[i].position - kept.back().position).norm() >= 0.01f) kept.push_back(pts[i]);
    }
    if (kept.size() < 2) return absl::OkStatus();
    // A corner sharper than kStopAndTurnAbove is not taken on the move: the
    // character walks to it, stops and turns on the spot (as people do to
    // double back), so no foot is planted far across the body.
    for (size_t i = 1; i + 1 < kept.size(); ++i) {
      const Vec2 in = (kept[i].position - kept[i - 1].position).normalized();
      const Vec2 out = (kept[i + 1].position - kept[i].position).normalized();
      if (std::acos(std::clamp(in.dot(out), -1.0f, 1.0f)) > kStopAndTurnAbove) {
        std::vector<RoutePoint> first(kept.begin() + 1, kept.begin() + static_cast<long>(i) + 1);
        std::vector<RoutePoint> rest(kept.begin() + static_cast<long>(i) + 1, kept.end());
        if (absl::Status s = Follow(std::move(first)); !s.ok()) return s;
        return Follow(std::move(rest));
      }
    }

    const float first_leg_yaw = YawOf(kept[1].position - kept[0].position);
    if (std::fabs(WrapAngle(first_leg_yaw - yaw_)) > kTurnInPlaceAbove) {
      if (absl::Status s = TurnTo(first_leg_yaw); !s.ok()) return s;
    }
    const DenseRoute route = RoundRoute(kept);
    const std::vector<float> limit = SpeedLimits(route);
    std::vector<float> arc = TravelOverTime(route, limit);
    if (arc.size() > max_frames_) return CheckLength(arc.size());

    // Blur the arc length over time, with still frames added at both ends
    // so the blur has room: starts and stops ease in instead of jumping to
    // the acceleration limit.
    const float sigma = kRouteSmoothingSeconds / dt_;
    const size_t pad = static_cast<size_t>(std::ceil(3.0f * sigma));
    arc.insert(arc.begin(), pad, 0.0f);
    arc.insert(arc.end(), pad, route.Length());
    arc = Blur(arc, sigma);

    // Heading: the direction of travel, plus the start-up error decaying
    // over the first kHeadingBlendDistance metres; unwrapped from the
    // current heading so it stays continuous.
    const float residual = WrapAngle(yaw_ - YawOf(route.TangentAt(0.0f)));
    std::vector<float> yaw(arc.size());
    float previous = yaw_;
    for (size_t i = 0; i < arc.size(); ++i) {
      const float travel = YawOf(route.TangentAt(arc[i]));
      const float wanted = travel + residual * (1.0f - SmoothStep(arc[i] / kHeadingBlendDistance));
      previous = previous + WrapAngle(wanted - previous);
      yaw[i] = previous;
    }
    yaw = Blur(yaw, kYawSmoothingSeconds / dt_);

    for (size_t i = 0; i < arc.size(); ++i) {
      const size_t a = i == 0 ? 0 : i - 1;
      const size_t b = std::min(i + 1, arc.size() - 1);
      const float speed = b > a ? (arc[b] - arc[a]) / (static_cast<float>(b - a) * dt_) : 0.0f;
      const auto [k, f] = route.Locate(arc[i]);
      const bool run = route.run[k];
      // Running gait only once fast enough: a run from standing walks its
      // first steps, and runs from 2 m/s (where people switch gait).
      const float run_weight = run ? SmoothStep((speed - 1.3f) / 0.7f) : 0.0f;
      Push(route.PointAt(arc[i]), yaw[i], std::max(0.0f, speed), run_weight);
    }
    position_ = route.PointAt(route.Length());
    yaw_ = samples_.back().yaw;
    return CheckLength();
  }

  // kSit / kLie: walk to the stand point in front of the seat, turn to
  // face away from it, then hold the root still while the body sits (and
  // lies) and stands up again; the span records which frames do what.
  absl::Status Interact(const Move& m) {
    InteractionSpan span;
    span.kind = m.kind;
    span.target = m.target;
    span.sit_style = m.sit_style;
    span.lie_side = m.lie_side;
    const bool lie = m.kind == Move::Kind::kLie;
    const geometry::Vec3 facing = lie ? m.target.edge_forward : m.target.goal_forward;
    const Vec2 forward = Vec2(facing.x(), facing.z()).normalized();
    const skeleton::Proportions& p = style_.proportions;
    const float scale = p.height / 1.75f;
    // The pelvis rests where this body's thighs (or back, lying) lie on the
    // surface, not in it: the goal's height is raised to that if lower, and
    // it moves off a backrest closer than the back's thickness. The span's
    // target is what the labels report as the goal.
    const float sit_clearance = 0.13f * scale;
    // On a side the shoulder, about 0.2 m out from the spine, carries the body.
    const float lie_clearance = (m.lie_side == LieSide::kBack ? 0.12f : 0.2f) * scale;
    InteractionTarget& t = span.target;
    if (lie) {
      t.goal_position.y() = std::max(t.goal_position.y(), t.surface_height + lie_clearance);
      t.edge_position.y() = std::max(t.edge_position.y(), t.surface_height + sit_clearance);
    } else {
      t.goal_position.y() = std::max(t.goal_position.y(), t.surface_height + sit_clearance);
      // Moves the seated pelvis `push` metres forward on the seat: the seat's
      // front and base come nearer, the backrest recedes.
      auto slide_forward = [&](float push) {
        t.goal_position += push * geometry::Vec3(forward.x(), 0.0f, forward.y());
        t.seat_front = std::max(0.0f, t.seat_front - push);
        t.base_front = std::max(0.0f, t.base_front - push);
        if (t.back_distance > 0.0f) t.back_distance += push;
      };
      const float back_clearance = 0.13f * scale;
      if (t.back_distance > 0.0f && t.back_distance < back_clearance) {
        slide_forward(back_clearance - t.back_distance);
      }
      // On a deep seat the knees must clear the front edge, or the shins
      // would pass through the seat: sit nearer the front.
      const float knee_room = 0.7f * 0.40f * scale * p.leg_ratio;
      if (t.seat_front > knee_room) slide_forward(t.seat_front - knee_room);
      // A seat above this body's knees (feet on the floor): the thighs
      // slope down from the hips and would cut through the seat's front
      // edge, so the body perches near it, where the thigh leaves the seat
      // before it has dropped by more than the cushion gives.
      const float thigh_length = 0.40f * scale * p.leg_ratio;
      const float knee_top = floor_height_ + (0.07f + 0.43f * p.leg_ratio) * scale;
      const float hip_y = t.goal_position.y() - 0.05f * scale;
      const float slope = (hip_y - knee_top) / thigh_length;
      if (slope > 0.05f && t.seat_front > 0.0f) {
        const float give = std::max(0.0f, hip_y - t.surface_height - 0.07f * scale + 0.03f);
        const float perch = std::clamp(give / slope, 0.05f * scale, knee_room);
        if (t.seat_front > perch) slide_forward(t.seat_front - perch);
      }
      if (t.back_distance > 0.0f && t.back_distance < 0.25f * scale &&
          span.sit_style.posture == SitPosture::kLeanBack) {
        span.sit_style.posture = SitPosture::kUpright;  // no room to lean back
      }
    }
    // Where the feet stand before sitting (see StandDistance).
    const geometry::Vec3& seat = lie ? t.edge_position : t.goal_position;
    const float thigh = 0.40f * scale * p.leg_ratio;
    span.stand_point =
        Vec2(seat.x(), seat.z()) +
        StandDistance(thigh, t.surface_height - floor_height_, t.seat_front, scale, t.base_front) *
            forward;
    span.approach_begin = samples_.size();
    std::vector<RoutePoint> route;
    for (const Vec2& q : m.route) route.push_back(RoutePoint{q, style_.walk_speed, false});
    route.push_back(RoutePoint{span.stand_point, style_.walk_speed, false});
    if (absl::Status s = Follow(std::move(route)); !s.ok()) return s;
    if (absl::Status s = TurnTo(YawOf(forward)); !s.ok()) return s;
    if (absl::Status s = Idle(0.2f); !s.ok()) return s;
    // Durations scale with the style's briskness.
    const float brisk = style_.acceleration;
    auto hold = [&](float seconds) { return Idle(seconds); };
    span.sit_begin = samples_.size();
    if (absl::Status s = hold(1.5f / brisk); !s.ok()) return s;
    span.seated_begin = samples_.size();
    if (lie) {
      if (absl::Status s = hold(0.5f); !s.ok()) return s;
      span.lie_begin = samples_.size();
      if (absl::Status s = hold(2.4f / brisk); !s.ok()) return s;
      span.lying_begin = samples_.size();
      if (absl::Status s = hold(m.duration_s); !s.ok()) return s;
      span.getup_begin = samples_.size();
      if (absl::Status s = hold(2.4f / brisk); !s.ok()) return s;
      span.getup_end = samples_.size();
      if (absl::Status s = hold(0.4f); !s.ok()) return s;
    } else {
      if (absl::Status s = hold(m.duration_s); !s.ok()) return s;
      span.lie_begin = span.lying_begin = span.getup_begin = span.getup_end = samples_.size();
    }
    span.rise_begin = samples_.size();
    if (absl::Status s = hold(1.4f / brisk); !s.ok()) return s;
    span.end = samples_.size();
    const int index = static_cast<int>(interactions_.size());
    for (size_t f = span.approach_begin; f < span.end; ++f) samples_[f].interaction = index;
    interactions_.push_back(std::move(span));
    return absl::OkStatus();
  }

  absl::StatusOr<RootMotion> Finish() {
    RootMotion motion;
    motion.interactions = std::move(interactions_);
    motion.frame_rate = clip::kDefaultFrameRate;
    const size_t n = samples_.size();
    std::vector<float> run(n);
    for (size_t i = 0; i < n; ++i) run[i] = samples_[i].run_weight;
    run = Blur(run, kRunWeightSmoothingSeconds / dt_);
    for (size_t i = 0; i < n; ++i) {
      const size_t a = i == 0 ? 0 : i - 1;
      const size_t b = std::min(i + 1, n - 1);
      const float span = b > a ? static_cast<float>(b - a) * dt_ : 1.0f;
      samples_[i].acceleration = (samples_[b].speed - samples_[a].speed) / span;
      samples_[i].yaw_rate = (samples_[b].yaw - samples_[a].yaw) / span;
      samples_[i].run_weight = std::clamp(run[i], 0.0f, 1.0f);
    }
    motion.samples = std::move(samples_);
    return motion;
  }

 private:
  void Push(const Vec2& p, float yaw, float speed, float run_weight) {
    RootSample s;
    s.position = p;
    s.yaw = yaw;
    s.speed = speed;
    s.run_weight = run_weight;
    samples_.push_back(s);
  }

  absl::Status CheckLength(size_t extra = 0) const {
    if (samples_.size() + extra > max_frames_) {
      return absl::InvalidArgumentError(
          absl::StrFormat("script: longer than %g s", kMaxScriptSeconds));
    }
    return absl::OkStatus();
  }

  // The fastest speed at each route sample: its cruise, curves taken under
  // a lateral acceleration and a turning rate, and the deceleration needed
  // to stop at the end or slow for what comes next.
  std::vector<float> SpeedLimits(const DenseRoute& route) const {
    const size_t n = route.points.size();
    std::vector<float> limit(n);
    for (size_t k = 0; k < n; ++k) {
      float v = route.cruise[k];
      if (k > 0 && k + 1 < n) {
        const Vec2 a = route.points[k] - route.points[k - 1];
        const Vec2 b = route.points[k + 1] - route.points[k];
        const float turn = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f));
        const float curvature = turn / (0.5f * (a.norm() + b.norm()));
        if (curvature > 1e-4f) {
          const float lateral = 0.8f + 0.5f * route.cruise[k];
          v = std::min({v, std::sqrt(lateral / curvature), kMaxYawRate / curvature});
        }
      }
      limit[k] = v;
    }
    limit[n - 1] = 0.0f;
    for (size_t k = n - 1; k-- > 0;) {
      const float decel = 1.2f * Acceleration(route.cruise[k]);
      const float ds = route.arc[k + 1] - route.arc[k];
      limit[k] = std::min(limit[k], std::sqrt(limit[k + 1] * limit[k + 1] + 2.0f * decel * ds));
    }
    return limit;
  }

  float Acceleration(float cruise) const { return (0.8f + 0.4f * cruise) * style_.acceleration; }

  // Arc length per frame from standing to standing, accelerating as the
  // style allows and never faster than `limit` ahead.
  std::vector<float> TravelOverTime(const DenseRoute& route,
                                    const std::vector<float>& limit) const {
    auto limit_at = [&](float s) {
      const auto [k, f] = route.Locate(s);
      return Lerp(limit[k], limit[k + 1], f);
    };
    std::vector<float> arc = {0.0f};
    float s = 0.0f;
    float v = 0.0f;
    const float length = route.Length();
    while (s < length && arc.size() <= max_frames_) {
      const auto [k, f] = route.Locate(s);
      float next = std::min(v + Acceleration(route.cruise[k]) * dt_, limit_at(s + v * dt_));
      // The braking limit is 0 only at the end; keep creeping there.
      next = std::max(next, 0.02f);
      s = std::min(length, s + 0.5f * (v + next) * dt_);
      v = next;
      if (length - s < 2e-3f) s = length;
      arc.push_back(s);
    }
    return arc;
  }

  const LocomotionStyle& style_;
  const float dt_;
  const size_t max_frames_;
  Vec2 position_;
  float yaw_;
  float floor_height_ = 0.0f;
  std::vector<RootSample> samples_;
  std::vector<InteractionSpan> interactions_;
};

}  // namespace

namespace internal {

RootSample SampleAt(const RootMotion& root, float frame) {
  const auto& s = root.samples;
  const float clamped = std::clamp(frame, 0.0f, static_cast<float>(s.size() - 1));
  const size_t i = std::min(static_cast<size_t>(clamped), s.size() - 1);
  const size_t j = std::min(i + 1, s.size() - 1);
  const float f = clamped - static_cast<float>(i);
  RootSample out = s[i];
  out.position = s[i].position + f * (s[j].position - s[i].position);
  out.yaw = Lerp(s[i].yaw, s[j].yaw, f);
  out.speed = Lerp(s[i].speed, s[j].speed, f);
  out.acceleration = Lerp(s[i].acceleration, s[j].acceleration, f);
  out.yaw_rate = Lerp(s[i].yaw_rate, s[j].yaw_rate, f);
  out.run_weight = Lerp(s[i].run_weight, s[j].run_weight, f);
  return out;
}

std::vector<float> Blur(const std::vector<float>& values, float sigma) {
  if (values.empty() || sigma < 1e-3f) return values;
  const int radius = static_cast<int>(std::ceil(3.0f * sigma));
  std::vector<float> kernel(2 * radius + 1);
  float total = 0.0f;
  for (int k = -radius; k <= radius; ++k) {
    kernel[k + radius] = std::exp(-0.5f * static_cast<float>(k * k) / (sigma * sigma));
    total += kernel[k + radius];
  }
  const int n = static_cast<int>(values.size());
  std::vector<float> out(values.size());
  for (int i = 0; i < n; ++i) {
    float sum = 0.0f;
    for (int k = -radius; k <= radius; ++k) {
      sum += kernel[k + radius] * values[std::clamp(i + k, 0, n - 1)];
    }
    out[i] = sum / total;
  }
  return out;
}

}  // namespace internal

float StandDistance(float thigh, float seat_height, float seat_front, float body_scale,
                    float base_front) {
  const float reach = std::clamp(0.8f + 1.3f * (0.45f - seat_height), 0.7f, 1.1f);
  return std::max({reach * thigh, seat_front + 0.15f * body_scale,
                   base_front > 0.0f ? base_front + 0.1f * body_scale : 0.0f});
}

Move IdleMove(float seconds) {
  Move m;
  m.kind = Move::Kind::kIdle;
  m.duration_s = seconds;
  return m;
}

Move TurnMove(float yaw) {
  Move m;
  m.kind = Move::Kind::kTurn;
  m.yaw = yaw;
  return m;
}

Move FollowMove(std::vector<Vec2> route, Gait gait, float speed) {
  Move m;
  m.kind = Move::Kind::kFollow;
  m.route = std::move(route);
  m.gait = gait;
  m.speed = speed;
  return m;
}

absl::Status ValidateScript(const LocomotionScript& script) {
  if (!FiniteWithin(script.start, kMaxCoordinate)) {
    return FieldError("start", absl::StrFormat("must be finite, within %g m", kMaxCoordinate));
  }
  if (!FiniteWithin(script.start_yaw, kMaxCoordinate)) {
    return FieldError("start_yaw", "must be finite");
  }
  if (!FiniteWithin(script.floor_height, kMaxCoordinate)) {
    return FieldError("floor_height", "must be finite");
  }
  if (script.sequence_id.size() > clip::kMaxIdBytes) {
    return FieldError("sequence_id", absl::StrFormat("must be at most %d bytes, got %d",
                                                     clip::kMaxIdBytes, script.sequence_id.size()));
  }
  if (script.moves.empty() || script.moves.size() > kMaxMoves) {
    return FieldError("moves", absl::StrFormat("must hold 1 to %d moves, got %d", kMaxMoves,
                                               script.moves.size()));
  }
  for (size_t i = 0; i < script.moves.size(); ++i) {
    const Move& m = script.moves[i];
    const std::string name = absl::StrFormat("moves[%d]", i);
    switch (m.kind) {
      case Move::Kind::kIdle:
        if (!(m.duration_s >= 0.0f && m.duration_s <= kMaxIdleSeconds)) {
          return FieldError(name + ".duration_s", absl::StrFormat("must be in [0, %g], got %g",
                                                                  kMaxIdleSeconds, m.duration_s));
        }
        break;
      case Move::Kind::kTurn:
        if (!FiniteWithin(m.yaw, kMaxCoordinate))
          return FieldError(name + ".yaw", "must be finite");
        break;
      case Move::Kind::kFollow: {
        if (m.route.empty() || m.route.size() > kMaxRoutePoints) {
          return FieldError(name + ".route", absl::StrFormat("must hold 1 to %d points, got %d",
                                                             kMaxRoutePoints, m.route.size()));
        }
        for (size_t k = 0; k < m.route.size(); ++k) {
          if (!FiniteWithin(m.route[k], kMaxCoordinate)) {
            return FieldError(absl::StrFormat("%s.route[%d]", name, k),
                              absl::StrFormat("must be finite, within %g m", kMaxCoordinate));
          }
        }
        const bool run = m.gait == Gait::kRun;
        const float lo = run ? kMinRunSpeed : kMinWalkSpeed;
        const float hi = run ? kMaxRunSpeed : kMaxWalkSpeed;
        if (!(m.speed == 0.0f || (m.speed >= lo && m.speed <= hi))) {
          return FieldError(name + ".speed",
                            absl::StrFormat("must be 0 or in [%g, %g] for %s, got %g", lo, hi,
                                            run ? "running" : "walking", m.speed));
        }
        break;
      }
      case Move::Kind::kSit:
      case Move::Kind::kLie: {
        if (!(m.duration_s >= 0.0f && m.duration_s <= kMaxIdleSeconds)) {
          return FieldError(name + ".duration_s", absl::StrFormat("must be in [0, %g], got %g",
                                                                  kMaxIdleSeconds, m.duration_s));
        }
        if (m.route.size() > kMaxRoutePoints) {
          return FieldError(name + ".route", absl::StrFormat("must hold at most %d points, got %d",
                                                             kMaxRoutePoints, m.route.size()));
        }
        for (size_t k = 0; k < m.route.size(); ++k) {
          if (!FiniteWithin(m.route[k], kMaxCoordinate)) {
            return FieldError(absl::StrFormat("%s.route[%d]", name, k),
                              absl::StrFormat("must be finite, within %g m", kMaxCoordinate));
          }
        }
        const InteractionTarget& t = m.target;
        if (t.object_id.empty() || t.object_id.size() > clip::kMaxIdBytes) {
          return FieldError(name + ".target.object_id",
                            absl::StrFormat("must be 1 to %d bytes", clip::kMaxIdBytes));
        }
        if (!t.object_transform.matrix().allFinite()) {
          return FieldError(name + ".target.object_transform", "must be finite");
        }
        const bool lie = m.kind == Move::Kind::kLie;
        struct Checked {
          const char* field;
          const geometry::Vec3& value;
          bool direction;
        };
        for (const Checked& c : {Checked{"goal_position", t.goal_position, false},
                                 Checked{"goal_forward", t.goal_forward, true},
                                 Checked{"edge_position", t.edge_position, false},
                                 Checked{"edge_forward", t.edge_forward, true}}) {
          if (!lie && (c.field[0] == 'e')) continue;
          const std::string field = absl::StrCat(name, ".target.", c.field);
          if (!c.value.allFinite() || c.value.cwiseAbs().maxCoeff() > kMaxCoordinate) {
            return FieldError(field, "must be finite, within 1e4 m");
          }
          if (c.direction && std::hypot(c.value.x(), c.value.z()) < 0.5f) {
            return FieldError(field, "must be a horizontal direction");
          }
        }
        if (!FiniteWithin(t.surface_height, kMaxCoordinate)) {
          return FieldError(name + ".target.surface_height", "must be finite");
        }
        if (t.head_rest_height != 0.0f &&
            !(t.head_rest_height >= t.surface_height &&
              t.head_rest_height <= t.surface_height + kMaxHeadRestRise)) {
          return FieldError(name + ".target.head_rest_height",
                            absl::StrFormat("must be 0 or within %g m above surface_height, got %g",
                                            kMaxHeadRestRise, t.head_rest_height));
        }
        break;
      }
      default:
        return FieldError(name + ".kind", "unknown move kind");
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<RootMotion> PlanRootMotion(const LocomotionScript& script,
                                          const LocomotionStyle& style) {
  if (absl::Status s = ValidateScript(script); !s.ok()) return s;
  RootBuilder builder(script, style);
  const auto& moves = script.moves;
  for (size_t i = 0; i < moves.size();) {
    const Move& m = moves[i];
    absl::Status status;
    if (m.kind == Move::Kind::kIdle) {
      status = builder.Idle(m.duration_s);
      ++i;
    } else if (m.kind == Move::Kind::kTurn) {
      status = builder.TurnTo(m.yaw);
      ++i;
    } else if (m.kind == Move::Kind::kSit || m.kind == Move::Kind::kLie) {
      status = builder.Interact(m);
      ++i;
    } else {
      // Consecutive follows are one continuous route.
      std::vector<RoutePoint> pts;
      for (; i < moves.size() && moves[i].kind == Move::Kind::kFollow; ++i) {
        const Move& f = moves[i];
        const bool run = f.gait == Gait::kRun;
        const float cruise = f.speed > 0.0f ? f.speed : (run ? style.run_speed : style.walk_speed);
        for (const Vec2& p : f.route) pts.push_back(RoutePoint{p, cruise, run});
      }
      status = builder.Follow(std::move(pts));
    }
    if (!status.ok()) return status;
  }
  return builder.Finish();
}

}  // namespace samp::studio
