#pragma once
// The divergence guard's checks (private to the library): each returns an
// empty string when every value is finite and within TrackerGuardLimits,
// else a description of the first bad one for the log. The checks run on
// every tick, so the common (good) case is a branch-free pass over the
// numbers; only a failure walks them again to describe it.
#include <span>
#include <string>

#include "dynamics/kinematics.hpp"
#include "pdtrack/state.hpp"
#include "control/trajectory.hpp"

namespace pdtrack::guard {

// A state's root position, rotations (any non-zero finite quaternion) and velocity.
std::string check_state(const char* what, const State& s);
// World poses and velocities.
std::string check_world(const char* what, std::span<const BodyPose> poses, std::span<const BodyVelocity> velocities);
// A desired sample: its state, acceleration, world poses and velocities.
std::string check_sample(const TrajectorySample& d);
// The first value of `values` that is non-finite or past `limit` in magnitude, or -1.
long long first_bad_value(std::span<const double> values, double limit);
// "what[k] = v".
std::string describe(const char* what, long long k, double v);

}  // namespace pdtrack::guard
