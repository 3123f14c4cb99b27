#include "studio/realism/transitions.h"

#include <algorithm>
#include <cmath>

namespace samp::studio::realism {
namespace {

constexpr double kDeg = 180.0 / M_PI;

double Height(const KeypointTrack& track, int t) { return track.Pelvis(t).y(); }

double PelvisSpeed(const KeypointTrack& track, int t) {
  if (t <= 0) return 0;
  return (track.Pelvis(t) - track.Pelvis(t - 1)).norm() * track.frame_rate;
}

// Going back from `from`, the first frame of the movement that reaches it.
int MovementStart(const KeypointTrack& track, int from, const TransitionOptions& options) {
  const int lead = static_cast<int>(std::lround(options.lead_s * track.frame_rate));
  int t = from;
  while (t > 0 && from - t < lead && PelvisSpeed(track, t) >= options.settle_speed) --t;
  return t;
}

void Measure(const KeypointTrack& track, Transition* tr) {
  const double leg = track.LegLength();
  Vec3d facing = Vec3d::Zero();
  for (int t = tr->start; t <= tr->end; ++t) facing += BodyFacing(track.frames[t]);
  if (facing.norm() > 0) facing.normalize();
  tr->trunk_lean_deg = -90;
  for (int t = tr->start; t <= tr->end; ++t) {
    const Vec3d trunk = track.frames[t][Index(Keypoint::kNeck)] - track.Pelvis(t);
    tr->trunk_lean_deg =
        std::max(tr->trunk_lean_deg, std::atan2(trunk.dot(facing), trunk.y()) * kDeg);
  }
  const Vec3d d = track.Pelvis(tr->end) - track.Pelvis(tr->start);
  tr->forward_travel = d.dot(facing) / leg;
  tr->height_change = d.y() / leg;
}

}  // namespace

Vec3d BodyFacing(const KeypointFrame& f) {
  const Vec3d across = f[Index(Keypoint::kLeftHip)] - f[Index(Keypoint::kRightHip)];
  Vec3d facing = across.cross(Vec3d(0, 1, 0));
  facing.y() = 0;
  return facing.norm() > 0 ? facing.normalized() : Vec3d::Zero();
}

std::vector<Transition> FindTransitions(const KeypointTrack& track,
                                        const TransitionOptions& options) {
  std::vector<Transition> out;
  const int n = static_cast<int>(track.frames.size());
  if (n < 3) return out;
  const double leg = track.LegLength();
  const double drop = options.seated_drop * leg;
  const int window = static_cast<int>(std::lround(options.window_s * track.frame_rate));
  // Seated: low against the standing height nearby (so that a floor that
  // slopes, or a crouched gait, is not a seat) and not travelling.
  const int travel_window = std::max(1, static_cast<int>(std::lround(0.5 * track.frame_rate)));
  auto travel_speed = [&](int t) {
    const int a = std::max(0, t - travel_window), b = std::min(n - 1, t + travel_window);
    const Vec3d d = track.Pelvis(b) - track.Pelvis(a);
    return std::hypot(d.x(), d.z()) * track.frame_rate / std::max(1, b - a);
  };
  auto travelling = [&](int t) { return travel_speed(t) > options.max_seated_travel; };
  // Thighs far from the vertical: a seat, where a walker who has just
  // stopped in a crouch has them nearer upright.
  auto thighs_raised = [&](int t) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      const Vec3d thigh = track.frames[t][Index(Knee(side))] - track.frames[t][Index(Hip(side))];
      if (std::acos(std::clamp(-thigh.y() / std::max(1e-12, thigh.norm()), -1.0, 1.0)) * kDeg <
          options.min_seated_thigh_deg) {
        return false;
      }
    }
    return true;
  };
  // Upright: the trunk (pelvis to neck) near the vertical, so that lying on
  // a bed is neither a seat nor the standing height beside one.
  auto upright = [&](int t) {
    const Vec3d trunk = track.frames[t][Index(Keypoint::kNeck)] - track.Pelvis(t);
    return std::acos(std::clamp(trunk.y() / std::max(1e-12, trunk.norm()), -1.0, 1.0)) * kDeg <
           options.max_upright_trunk_deg;
  };
  auto lower_ankle = [&](int t) {
    return std::min(track.frames[t][Index(Ankle(Side::kLeft))].y(),
                    track.frames[t][Index(Ankle(Side::kRight))].y());
  };
  // Standing (or walking): upright with a thigh near the vertical, a foot
  // on the floor and slower than a run; the height a seat is measured
  // against.
  auto top_of = [&](int from, int to) {  // highest standing pelvis in [from, to], clamped
    from = std::max(0, from);
    to = std::min(n - 1, to);
    double floor = 1e300;
    for (int t = from; t <= to; ++t) floor = std::min(floor, lower_ankle(t));
    double top = -1e300;
    for (int t = from; t <= to; ++t) {
      if (upright(t) && !thighs_raised(t) &&
          lower_ankle(t) <= floor + options.max_support_height * leg &&
          travel_speed(t) < options.max_standing_speed) {
        top = std::max(top, Height(track, t));
      }
    }
    return top;
  };
  auto seated = [&](int t) {
    return upright(t) && Height(track, t) < top_of(t - window, t + window) - drop &&
           !travelling(t) && thighs_raised(t);
  };
  for (int a = 0; a < n;) {
    if (!seated(a)) {
      ++a;
      continue;
    }
    int b = a;
    while (b + 1 < n && seated(b + 1)) ++b;
    double seat = Height(track, a);
    for (int t = a; t <= b; ++t) seat = std::min(seat, Height(track, t));
    const double before = top_of(a - window, a - 1), after = top_of(b + 1, b + window);
    if (a > 0 && before - seat >= drop) {  // standing before: a sit-down
      const double change = before - seat;
      Transition tr;
      tr.kind = TransitionKind::kSitDown;
      int begun = a;  // the last frame before the seat at most seat_share down
      while (begun > 0 && Height(track, begun) < seat + (1 - options.seat_share) * change) --begun;
      tr.start = MovementStart(track, begun, options);
      tr.end = a;
      while (tr.end < b && Height(track, tr.end) > seat + (1 - options.stand_share) * change) {
        ++tr.end;
      }
      Measure(track, &tr);
      out.push_back(tr);
    }
    if (b + 1 < n && after - seat >= drop) {  // standing after: a stand-up
      const double change = after - seat;
      Transition tr;
      tr.kind = TransitionKind::kStandUp;
      int begun = b;  // the last seated frame at most seat_share up
      while (begun > a && Height(track, begun) > seat + options.seat_share * change) --begun;
      tr.start = MovementStart(track, begun, options);
      tr.end = b;
      while (tr.end + 1 < n && Height(track, tr.end) < seat + options.stand_share * change) {
        ++tr.end;
      }
      Measure(track, &tr);
      out.push_back(tr);
    }
    a = b + 1;
  }
  std::sort(out.begin(), out.end(),
            [](const Transition& x, const Transition& y) { return x.start < y.start; });
  return out;
}

}  // namespace samp::studio::realism
