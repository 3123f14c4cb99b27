#include "studio/realism/gait.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace samp::studio::realism {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / M_PI;
const Vec3d kUp(0, 1, 0);

Vec3d Horizontal(const Vec3d& v) { return Vec3d(v.x(), 0, v.z()); }

double Median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

// Frames [a, b] (inclusive) as the share [lo, hi] of them.
int At(int a, int b, double share) { return a + static_cast<int>(std::lround(share * (b - a))); }

// Indices t where value[t] is the largest of [t - w, t + w] (ties: the first),
// on frames that `keep` allows.
template <typename Value, typename Keep>
std::vector<int> LocalMaxima(int n, int w, Value value, Keep keep) {
  std::vector<int> out;
  for (int t = 0; t < n; ++t) {
    if (!keep(t)) continue;
    const double v = value(t);
    bool best = true;
    for (int u = std::max(0, t - w); u <= std::min(n - 1, t + w) && best; ++u) {
      if (u == t) continue;
      const double other = value(u);
      if (other > v || (other == v && u < t)) best = false;
    }
    // An extremum on the clip's first or last two frames may be cut off (the
    // motion goes on beyond); further in, a window that the clip cuts short
    // still holds it, which short takes (a few running steps) need.
    if (best && t >= 2 && t + 2 < n) out.push_back(t);
  }
  return out;
}

double FlightShare(const GaitEvents& events, int from, int to) {
  int flight = 0;
  for (int t = from; t < to; ++t) flight += !events.contact[0][t] && !events.contact[1][t];
  return to > from ? static_cast<double>(flight) / (to - from) : 0;
}

// Range of the lateral offset of `point(t)` from the chord p(a) -> p(b).
template <typename Point>
double LateralRange(int a, int b, Point point, const Vec3d& chord_from, const Vec3d& chord_to) {
  Vec3d dir = Horizontal(chord_to - chord_from);
  if (dir.norm() <= 0) return kNaN;
  dir.normalize();
  const Vec3d lateral = kUp.cross(dir);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int t = a; t <= b; ++t) {
    const double d = (point(t) - chord_from).dot(lateral);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return hi - lo;
}

}  // namespace

double KneeFlexion(const KeypointFrame& f, Side side) {
  const Vec3d a = f[Index(Hip(side))] - f[Index(Knee(side))];
  const Vec3d b = f[Index(Ankle(side))] - f[Index(Knee(side))];
  const double c = a.dot(b) / std::max(1e-12, a.norm() * b.norm());
  return 180.0 - std::acos(std::clamp(c, -1.0, 1.0)) * kDeg;
}

double ThighAngle(const KeypointFrame& f, Side side, const Vec3d& forward) {
  const Vec3d v = f[Index(Knee(side))] - f[Index(Hip(side))];
  return std::atan2(v.dot(forward), -v.dot(kUp)) * kDeg;
}

double FootAngle(const KeypointFrame& f, Side side, const Vec3d& forward) {
  const Vec3d v = f[Index(Ball(side))] - f[Index(Ankle(side))];
  return std::atan2(v.dot(kUp), v.dot(forward)) * kDeg;
}

GaitEvents FindGait(const KeypointTrack& track, const GaitOptions& options) {
  GaitEvents events;
  const int n = static_cast<int>(track.frames.size());
  const double fps = track.frame_rate;
  const double leg = track.LegLength();
  const double min_speed = options.min_froude * std::sqrt(kGravity * leg);
  const int hw = std::max(1, static_cast<int>(std::lround(options.heading_window_s * fps)));
  events.forward.assign(n, Vec3d::Zero());
  events.speed.assign(n, 0.0);
  for (int t = 0; t < n; ++t) {
    const int a = std::max(0, t - hw), b = std::min(n - 1, t + hw);
    if (b <= a) continue;
    const Vec3d d = Horizontal(track.Pelvis(b) - track.Pelvis(a));
    events.speed[t] = d.norm() * fps / (b - a);
    if (d.norm() > 0) events.forward[t] = d.normalized();
  }
  auto moving = [&](int t) { return events.speed[t] >= min_speed; };
  const int ew = std::max(1, static_cast<int>(std::lround(options.extremum_window_s * fps)));
  for (Side side : {Side::kLeft, Side::kRight}) {
    const int s = static_cast<int>(side);
    events.heel_strikes[s] = LocalMaxima(
        n, ew,
        [&](int t) {
          return (track.frames[t][Index(Ankle(side))] - track.Pelvis(t)).dot(events.forward[t]);
        },
        moving);
    events.toe_offs[s] = LocalMaxima(
        n, ew,
        [&](int t) {
          return -(track.frames[t][Index(Ball(side))] - track.Pelvis(t)).dot(events.forward[t]);
        },
        moving);
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    const int s = static_cast<int>(side);
    events.contact[s].assign(n, false);
  }
  // The floor under a keypoint kind (ankle, ball) is the lowest either foot's
  // reaches within +-1 s (every stride sets a foot down): a floor that
  // slopes, or a tilted capture volume, is followed.
  const int floor_window = std::max(1, static_cast<int>(std::lround(fps)));
  for (Keypoint left : {Keypoint::kLeftAnkle, Keypoint::kLeftBall}) {
    const int l = Index(left), r = l + 1;  // right follows left in Keypoint
    for (int t = 0; t < n; ++t) {
      double floor = std::numeric_limits<double>::infinity();
      for (int u = std::max(0, t - floor_window); u <= std::min(n - 1, t + floor_window); ++u) {
        floor = std::min({floor, track.frames[u][l].y(), track.frames[u][r].y()});
      }
      const int u = t > 0 ? t - 1 : std::min(1, n - 1);
      for (int s : {0, 1}) {
        const int k = s == 0 ? l : r;
        const double v = Horizontal(track.frames[t][k] - track.frames[u][k]).norm() * fps;
        if (track.frames[t][k].y() - floor <= options.contact_height &&
            v <= options.contact_speed) {
          events.contact[s][t] = true;
        }
      }
    }
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    const int s = static_cast<int>(side);
    const std::vector<int>& hs = events.heel_strikes[s];
    const std::vector<int>& to = events.toe_offs[s];
    for (size_t i = 0; i + 1 < hs.size(); ++i) {
      Stride stride;
      stride.side = side;
      stride.heel_strike = hs[i];
      stride.next_heel_strike = hs[i + 1];
      const double seconds = (hs[i + 1] - hs[i]) / fps;
      if (seconds < options.min_stride_s || seconds > options.max_stride_s) continue;
      int toe_offs = 0;
      for (int o : to) {
        if (o > hs[i] && o < hs[i + 1]) {
          stride.toe_off = o;
          ++toe_offs;
        }
      }
      if (toe_offs != 1) continue;
      bool all_moving = true;
      for (int t = hs[i]; t <= hs[i + 1]; ++t) all_moving = all_moving && moving(t);
      if (!all_moving) continue;
      const Vec3d f0 = events.forward[hs[i]], f1 = events.forward[hs[i + 1]];
      const double turn = std::acos(std::clamp(f0.dot(f1), -1.0, 1.0)) * kDeg;
      if (turn > options.max_turn_deg) continue;
      const int mid = (hs[i] + hs[i + 1]) / 2;
      const double first =
          Horizontal(track.Pelvis(mid) - track.Pelvis(hs[i])).norm() / std::max(1, mid - hs[i]);
      const double second = Horizontal(track.Pelvis(hs[i + 1]) - track.Pelvis(mid)).norm() /
                            std::max(1, hs[i + 1] - mid);
      if (std::abs(first - second) > options.max_speed_change * std::max(first, second)) continue;
      stride.running = (stride.toe_off - stride.heel_strike) <
                           0.5 * (stride.next_heel_strike - stride.heel_strike) ||
                       FlightShare(events, hs[i], hs[i + 1]) >= options.min_run_flight;
      events.strides.push_back(stride);
    }
  }
  std::sort(events.strides.begin(), events.strides.end(),
            [](const Stride& a, const Stride& b) { return a.heel_strike < b.heel_strike; });
  return events;
}

std::array<FootReference, 2> FootReferences(const KeypointTrack& track, const GaitEvents& events) {
  std::array<FootReference, 2> feet;
  for (Side side : {Side::kLeft, Side::kRight}) {
    std::vector<double> angles, heights;
    for (const Stride& stride : events.strides) {
      if (stride.side != side) continue;
      for (int t = At(stride.heel_strike, stride.toe_off, 0.4);
           t <= At(stride.heel_strike, stride.toe_off, 0.6); ++t) {
        angles.push_back(FootAngle(track.frames[t], side, events.forward[t]));
        heights.push_back(track.frames[t][Index(Ball(side))].y());
      }
    }
    FootReference& ref = feet[static_cast<int>(side)];
    ref.angle = angles.empty() ? 0 : Median(angles);
    ref.ball_height = heights.empty() ? 0 : Median(heights);
  }
  return feet;
}

StrideStats MeasureStride(const KeypointTrack& track, const GaitEvents& events,
                          const Stride& stride, const std::array<FootReference, 2>& feet,
                          double leg_length) {
  StrideStats st;
  const double fps = track.frame_rate;
  const int h0 = stride.heel_strike, o = stride.toe_off, h1 = stride.next_heel_strike;
  const Side side = stride.side;
  const FootReference& foot = feet[static_cast<int>(side)];
  const double seconds = (h1 - h0) / fps;
  const double travel = Horizontal(track.Pelvis(h1) - track.Pelvis(h0)).norm();
  st.speed = travel / seconds;
  st.froude = st.speed / std::sqrt(kGravity * leg_length);
  st.cadence = 120.0 / seconds;
  st.step_length = travel / 2 / leg_length;
  auto knee = [&](int t) { return KneeFlexion(track.frames[t], side); };
  st.knee_heel_strike = knee(h0);
  int loading_at = h0;
  st.knee_loading = -1e9;
  for (int t = h0; t <= At(h0, o, 0.5); ++t) {
    if (knee(t) > st.knee_loading) {
      st.knee_loading = knee(t);
      loading_at = t;
    }
  }
  st.knee_mid_stance = 1e9;
  for (int t = loading_at; t <= o; ++t) st.knee_mid_stance = std::min(st.knee_mid_stance, knee(t));
  st.knee_swing = -1e9;
  for (int t = o; t <= h1; ++t) st.knee_swing = std::max(st.knee_swing, knee(t));
  st.hip_extension = -1e9;
  st.hip_flexion = -1e9;
  for (int t = h0; t <= h1; ++t) {
    const double a = ThighAngle(track.frames[t], side, events.forward[t]);
    st.hip_flexion = std::max(st.hip_flexion, a);
    st.hip_extension = std::max(st.hip_extension, -a);
  }
  if (track.has_ball) {
    st.pitch_heel_strike = FootAngle(track.frames[h0], side, events.forward[h0]) - foot.angle;
    st.pitch_toe_off = FootAngle(track.frames[o], side, events.forward[o]) - foot.angle;
    st.toe_clearance = std::numeric_limits<double>::infinity();
    for (int t = At(o, h1, 0.25); t <= At(o, h1, 0.75); ++t) {
      st.toe_clearance =
          std::min(st.toe_clearance, track.frames[t][Index(Ball(side))].y() - foot.ball_height);
    }
  } else {
    st.pitch_heel_strike = st.pitch_toe_off = st.toe_clearance = kNaN;
  }
  // About the line between the stride's ends: a floor that slopes (or a
  // capture volume's tilt) is no bob.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const double y0 = track.Pelvis(h0).y(), y1 = track.Pelvis(h1).y();
  for (int t = h0; t <= h1; ++t) {
    const double y = track.Pelvis(t).y() - (y0 + (y1 - y0) * (t - h0) / (h1 - h0));
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  st.bob = (hi - lo) / leg_length;
  const Vec3d from = track.Pelvis(h0), to = track.Pelvis(h1);
  st.sway = LateralRange(
      h0, h1, [&](int t) { return track.Pelvis(t); }, from, to);
  st.head_lateral = LateralRange(
      h0, h1, [&](int t) { return track.frames[t][Index(Keypoint::kHead)]; },
      track.frames[h0][Index(Keypoint::kHead)], track.frames[h1][Index(Keypoint::kHead)]);
  double swing = 0;
  for (Side w : {Side::kLeft, Side::kRight}) {
    double wlo = std::numeric_limits<double>::infinity(), whi = -wlo;
    for (int t = h0; t <= h1; ++t) {
      const double d = (track.frames[t][Index(Wrist(w))] - track.Pelvis(t)).dot(events.forward[t]);
      wlo = std::min(wlo, d);
      whi = std::max(whi, d);
    }
    swing += (whi - wlo) / 2;
  }
  st.wrist_swing = swing / leg_length;
  double speed_sum = 0;
  int speed_n = 0;
  for (int t = std::max(h0 + 1, At(h0, o, 0.4)); t <= At(h0, o, 0.6); ++t) {
    speed_sum +=
        Horizontal(track.frames[t][Index(Ball(side))] - track.frames[t - 1][Index(Ball(side))])
            .norm() *
        fps;
    ++speed_n;
  }
  st.ball_speed = speed_n > 0 ? speed_sum / speed_n : kNaN;
  st.stance_share = static_cast<double>(o - h0) / (h1 - h0);
  st.flight_share = FlightShare(events, h0, h1);
  return st;
}

CycleCurves StrideCurves(const KeypointTrack& track, const GaitEvents& events, const Stride& stride,
                         const std::array<FootReference, 2>& feet) {
  CycleCurves curves;
  const int h0 = stride.heel_strike, h1 = stride.next_heel_strike;
  const Side side = stride.side;
  const double ref = feet[static_cast<int>(side)].angle;
  for (int i = 0; i < kCycleSamples; ++i) {
    const double x = h0 + (h1 - h0) * i / (kCycleSamples - 1.0);
    const int a = std::min(static_cast<int>(std::floor(x)), h1 - 1);
    const double w = x - a;
    auto mix = [&](auto f) { return (1 - w) * f(a) + w * f(a + 1); };
    curves.knee[i] = mix([&](int t) { return KneeFlexion(track.frames[t], side); });
    curves.hip[i] =
        mix([&](int t) { return ThighAngle(track.frames[t], side, events.forward[t]); });
    curves.pitch[i] =
        track.has_ball
            ? mix([&](int t) { return FootAngle(track.frames[t], side, events.forward[t]) - ref; })
            : kNaN;
  }
  curves.toe_off_percent = 100.0 * (stride.toe_off - h0) / (h1 - h0);
  return curves;
}

}  // namespace samp::studio::realism
