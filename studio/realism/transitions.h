// Sitting down and standing up (issue 17): where the pelvis goes from
// standing height to a seat and back, and how the trunk and hips move then.
//
// Thread safety: pure functions over const inputs.
#ifndef SAMP_STUDIO_REALISM_TRANSITIONS_H_
#define SAMP_STUDIO_REALISM_TRANSITIONS_H_

#include <vector>

#include "studio/realism/keypoints.h"

namespace samp::studio::realism {

// A frame is seated while the trunk is upright and the pelvis is more than
// seated_drop L below the highest upright pelvis within window_s of it and travels slower than
// max_seated_travel (over +-0.5 s) with both thighs at least
// min_seated_thigh_deg from the vertical, so that walking on a sloping floor
// or stopping in a crouch is no seat. A seated run of frames with the pelvis at least
// seated_drop L higher within window_s before it is a sit-down, after it a
// stand-up.
struct TransitionOptions {
  double seated_drop = 0.1;        // / L (a high stool drops the real pelvis 0.17 L)
  double window_s = 3;             // [Units: s]
  double max_seated_travel = 0.3;  // [Units: m/s]
  // A high stool (0.17 L below standing) puts the real thighs about 50 deg
  // from the vertical.
  double min_seated_thigh_deg = 40;  // [Units: deg]
  // Lying is no seat: a seated or standing frame has the trunk (pelvis to
  // neck) within this of the vertical.
  double max_upright_trunk_deg = 60;  // [Units: deg]
  // A runner is no standing height: a standing (or walking) frame has an
  // ankle within this of the lowest ankle nearby (a foot on the floor, not
  // a flight) and a pelvis slower than max_standing_speed over +-0.5 s
  // (people switch from walking to running at about 2 m/s).
  double max_support_height = 0.1;  // / L
  double max_standing_speed = 2.0;  // [Units: m/s]
  double stand_share = 0.9;         // the move ends (or starts) at this share of the height change
  double seat_share = 0.1;          // and starts (or ends) at this share
  double settle_speed = 0.1;        // [Units: m/s] pelvis speed below which the body is still
  double lead_s = 1.5;              // [Units: s] at most this long before the rise is preparation
};

enum class TransitionKind { kSitDown, kStandUp };

// Frames are indices into the track. `end` is where the pelvis has covered
// stand_share of its height change between standing and the seat (rising for
// a stand-up, coming down for a sit-down: then the seat takes the weight).
// `start` is where the body starts to move: going back from where the pelvis
// has covered seat_share of the change, the first frame before which the
// pelvis is slower than settle_speed, at most lead_s earlier, so that the
// lean and the hips' travel before the rise (or the descent) count.
struct Transition {
  TransitionKind kind = TransitionKind::kStandUp;
  int start = 0;
  int end = 0;
  // Measures.
  double trunk_lean_deg = 0;  // largest forward lean of pelvis->neck from the vertical
  double forward_travel = 0;  // / L: pelvis along the body's facing, start to end (+ forward)
  double height_change = 0;   // / L: pelvis height at end minus at start (+ up)
};

// Facing of the body at frame t: horizontal, perpendicular to the hip line.
Vec3d BodyFacing(const KeypointFrame& f);

std::vector<Transition> FindTransitions(const KeypointTrack& track,
                                        const TransitionOptions& options = {});

}  // namespace samp::studio::realism

#endif  // SAMP_STUDIO_REALISM_TRANSITIONS_H_
