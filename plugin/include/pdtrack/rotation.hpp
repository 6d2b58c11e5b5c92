#pragma once
// Rotation helpers shared by kinematics, error methods and importers.
//
// Conventions (docs/conventions.md): right-handed frames, active rotations,
// quaternions as glm::dquat (constructor order w, x, y, z). A rotation named
// `a_from_b` maps coordinates in frame b to coordinates in frame a.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace pdtrack {

using Vec3 = glm::dvec3;
using Mat3 = glm::dmat3;
using Quat = glm::dquat;

inline Quat identity_quat() { return Quat(1.0, 0.0, 0.0, 0.0); }

// Skew-symmetric matrix [v]x such that skew(v) * w == cross(v, w).
inline Mat3 skew(const Vec3& v) {
  // glm is column-major: Mat3(col0, col1, col2).
  return Mat3(Vec3(0.0, v.z, -v.y), Vec3(-v.z, 0.0, v.x), Vec3(v.y, -v.x, 0.0));
}

// Rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion: the
// logarithm map. Picks the short way round (q and -q are the same rotation).
Vec3 rotation_vector(const Quat& q);

// Unit quaternion of a rotation vector (axis * angle in radians): the exponential map.
Quat quat_from_rotation_vector(const Vec3& rotation_vector_rad);

// Rotation angle in [0, pi] between two orientations (the paper's angular error).
double angle_between_rad(const Quat& a, const Quat& b);

// The shortest rotation taking unit vector `from` onto unit vector `to`,
// scaled in angle by `fraction` (used by Linear Compensation, eq. 9).
// Parallel vectors give the identity; antiparallel ones have no unique axis
// and also give the identity (no information which way to turn).
Quat rotation_between_unit_vectors(const Vec3& from, const Vec3& to, double fraction = 1.0);

// Unit quaternion with non-negative w (a canonical sign for output and comparison).
Quat canonical(const Quat& q);

// Spherical linear interpolation along the shorter arc.
Quat slerp_short(const Quat& a, const Quat& b, double t);

}  // namespace pdtrack
