#pragma once
// Resampling a motion to the simulation rate by interpolating its frames:
// slerp of every rotation (root and joints, joint space), linear root position.
#include <span>
#include <vector>

#include "pdtrack/state.hpp"

namespace pdtrack {

// The frame times of a resampling: t0, t0 + 1/rate, ... up to t1 (inclusive
// within 1e-9 s).
std::vector<double> resample_times(double t0_s, double t1_s, double rate_hz);

// States at `times_out` (inside [times.front(), times.back()], increasing)
// interpolated from `states` at `times` (increasing). Linear in the number of
// frames. Velocities are left zero.
std::vector<State> resample_states(std::span<const double> times_s, std::span<const State> states,
                                   std::span<const double> times_out_s);

}  // namespace pdtrack
