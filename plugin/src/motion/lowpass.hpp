#pragma once
// The paper's low-pass of the raw capture (sec. 4: "a 6Hz low pass filter"):
// a second-order Butterworth run forwards and backwards (zero phase, so the
// magnitude response is squared: -6 dB at the cutoff, 4th-order roll-off).
#include <span>
#include <vector>

#include "pdtrack/state.hpp"

namespace pdtrack {

// Filters a uniformly sampled series in place. The ends are padded by odd
// reflection (about 3 cutoff periods) so that a ramp passes unchanged.
// Throws std::invalid_argument unless 0 < cutoff < 0.45 * sample rate.
void lowpass_filtfilt(std::span<double> x, double sample_rate_hz, double cutoff_hz);

// Every root-position and quaternion component of uniformly sampled states
// (quaternions made sign-continuous first, renormalised after).
std::vector<State> lowpass_states(std::span<const State> states, double sample_rate_hz, double cutoff_hz);

}  // namespace pdtrack
