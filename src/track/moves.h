// Single-DoF moves of the searches' candidate patterns (metres / degrees,
// body/model.h layout).
//
// A plain move changes one DoF: the segment it belongs to and every segment
// below it in the chain move (a root twist turns the whole body). An
// isolated move turns one segment alone: the DoF changes and the joints of
// the segment's children are re-solved so that each child keeps its world
// orientation (the children's joint centres follow the segment, their
// orientations do not). Near a solution the two are the coupled directions
// a plain single-DoF search cannot follow: e.g. the pelvis twisted by 2 deg
// with the thorax right needs root_twist +2 and lumbar_rotation -2 at once,
// which is one isolated move of root_twist.
#pragma once

#include <optional>
#include <vector>

#include "body/model.h"

namespace ellitrack::track {

class IsolatedMoves {
 public:
  // Borrows the model.
  explicit IsolatedMoves(const body::BodyModel& model);

  // Whether DoF `dof` has an isolated move that changes only DoF in `allowed`
  // (per DoF, true = may change): a rotational DoF (not root_x/y/z) of a
  // segment with children whose joint DoF are all allowed.
  bool Applicable(int dof, const std::vector<bool>& allowed) const;

  // `pose` with DoF `dof` changed by `delta` (degrees) and the children's
  // joints re-solved (the solution nearest their current angles). nullopt
  // when not applicable, or when the changed DoF or a re-solved child angle
  // would leave its limits.
  std::optional<body::Pose> Move(const body::Pose& pose, int dof, double delta) const;

 private:
  const body::BodyModel& model_;
  std::vector<std::vector<int>> children_;
  std::vector<body::Limits> limits_;
};

// An aimed move changes one DoF of a segment and re-aims every segment below
// it so that their distal points stay where they were: each descendant keeps
// its world orientation except for the smallest turn (a swing, no rotation
// about the new direction) that points it from its moved joint centre back
// at its distal point's old position. The distal point of a segment is its
// child's joint centre when it has exactly one child, else its tip (hands,
// feet, head); a segment with several children (pelvis, thorax) or with
// neither keeps its world orientation. So a root twist turns the pelvis
// alone while the thighs swing to keep the knees and the shanks the ankles
// (an isolated move would carry the legs sideways with the hip centres), and
// a root translation shifts the pelvis with the legs re-aimed at the feet.
// This is the coupled direction of "the root's error compensated in every
// joint" that no single-DoF or isolated move follows (docs/track.md).
class AimedMoves {
 public:
  // Borrows the model.
  explicit AimedMoves(const body::BodyModel& model);

  // Whether DoF `dof` has an aimed move that changes only DoF in `allowed`
  // (per DoF, true = may change): the DoF's segment has descendants and all
  // their joint DoF are allowed. Root translations included.
  bool Applicable(int dof, const std::vector<bool>& allowed) const;

  // `pose` with DoF `dof` changed by `delta` (metres for root_x/y/z, else
  // degrees) and the descendants' joints re-solved (the solution nearest
  // their current angles; a joint that would pass its limits takes the
  // nearest rotation inside them, body::NearestJointAngles, so that segment
  // points near, not at, its distal point). nullopt when not applicable, or
  // when the moved DoF would leave its limits.
  std::optional<body::Pose> Move(const body::Pose& pose, int dof, double delta) const;

 private:
  const body::BodyModel& model_;
  std::vector<std::vector<int>> children_;
  std::vector<std::vector<int>> descendants_;  // per segment, topological order, itself excluded
  std::vector<body::Limits> limits_;
};

// The first-round joint scan (Stage::scan): `pose` with the first two
// angles (flexion, abduction) of `segment`'s joint moved to every point of a
// grid `step_deg` apart around their current values, up to
// `half_range_deg` away (degrees), within the limits (the current pose is
// the grid's centre and included); the joint's third angle and every other
// DoF as in `pose`. Empty for the root, step <= 0 or a negative range.
std::vector<body::Pose> JointGrid(const body::BodyModel& model, const body::Pose& pose, int segment, double step_deg,
                                  double half_range_deg);

// The joint scan's second batch (Stage::scan_rotation): the other
// representation of the long-axis direction of `segment`'s joint, its first
// two angles (first + 180, 180 - middle) moved by whole turns into the
// limits, with the last angle of the sequence (the template's rotation
// about the segment's long axis) at every value `step_deg` apart from the
// current one across its limits. Both representations point the segment the
// same way: an arm overhead is flexion 170 or abduction 170, an arm
// sideways and up flexion 0 / abduction 130 or flexion 180 / abduction 50,
// told apart only by the rotation about the arm's own axis, which the
// images determine weakly and a search on the wrong side does not cross
// (the exact equivalent needs rotation + 180, outside the +-90 limits).
// Every other DoF as in `pose`. Empty where the other representation lies
// outside the limits (elbows, knees, hips, ... of the template: only the
// shoulders have one), for the root or step <= 0.
std::vector<body::Pose> RotationScan(const body::BodyModel& model, const body::Pose& pose, int segment,
                                     double step_deg);

}  // namespace ellitrack::track
