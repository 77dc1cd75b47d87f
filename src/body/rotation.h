// Rotation helpers for the body model: elementary rotations, the joint and
// root angle sequences, their inverse (Euler/Cardan decomposition) and the
// best-fit rotation between point sets. All angles here are in RADIANS.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "body/model.h"

namespace ellitrack::body {

// Right-handed rotation by `radians` about the unit vector `axis`.
glm::dmat3 AxisRotation(const glm::dvec3& axis, double radians);

// parent_from_child rotation of `joint` for angles q (flexion, abduction,
// rotation; radians): R(axis[order[0]]) * R(axis[order[1]]) * R(axis[order[2]]).
glm::dmat3 JointRotation(const Joint& joint, const std::array<double, 3>& q);

// world_from_pelvis rotation, Yeadon 1990: Ry(somersault) Rx(tilt) Rz(twist).
glm::dmat3 RootRotation(double somersault, double tilt, double twist);

// The root's rotation expressed as a Joint (axes +y, +x, +z applied in the
// order somersault, tilt, twist), so that both share the decomposition code.
// Angle slots: 0 somersault, 1 tilt, 2 twist.
const Joint& RootRotationJoint();

// Inverse of JointRotation: angles q (radians, each in (-pi, pi], the middle
// one of the sequence in [-pi/2, pi/2]) with JointRotation(joint, q) == r.
// At gimbal lock the last angle of the sequence is set to 0.
std::array<double, 3> DecomposeJointRotation(const Joint& joint, const glm::dmat3& r);

// Geodesic distance between two rotations: the angle (radians, [0, pi]) of
// a^T b.
double RotationDistance(const glm::dmat3& a, const glm::dmat3& b);

// The angle triple (radians) that represents rotation r for `joint` and is
// nearest `near` (radians), choosing between r's two Tait-Bryan branches,
// q = DecomposeJointRotation(joint, r) and q' = (q_first + pi, pi - q_middle,
// q_last + pi) in the sequence's order, each angle moved by whole turns to
// the value nearest `near`'s (so the result is never wrapped away from it).
// `limits` are DEGREES (Joint::limits, or the root's angle limits). A triple
// inside the limits is preferred; of two, the one nearer `near` (sum of
// squared differences); where neither lies inside, each is moved into the
// limits to the triple whose rotation is nearest r (coordinate descent on
// the rotation distance, from the clamped triple: near a gimbal lock the
// other two angles take up what a limit cuts off) and the nearer to r is
// returned. The same descent from `near` itself is a third option: at an
// exact gimbal lock (middle angle +-90, e.g. a hip at its 90 degree
// abduction limit) r has a whole family of triples, `near`'s among them. Used to predict and interpolate
// poses in rotation space (track/prediction.h) without the angle sequence's
// gimbal lock sending a joint to the other branch.
std::array<double, 3> NearestJointAngles(const Joint& joint, const glm::dmat3& r, const std::array<double, 3>& near,
                                         const std::array<Limits, 3>& limits);

// Rotation r minimising sum_i w_i |r * a_i - b_i|^2 (Kabsch/Umeyama, proper
// rotation, det = +1). a and b are already centred by the caller if wanted.
// Empty when the points do not determine a rotation (the cross-covariance
// has rank < 2, e.g. a single pair or collinear points).
std::optional<glm::dmat3> BestFitRotation(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b,
                                          const std::vector<double>& w);

// Angles in degrees <-> radians.
double Radians(double degrees);
double Degrees(double radians);

}  // namespace ellitrack::body
