#pragma once
// A smooth synthetic motion of every degree of freedom of the default human,
// for closed-loop tests that need no motion file.
#include "pdtrack/motion.hpp"

namespace pdtrack::test {

// Each joint swings about a fixed random axis around the rest pose,
// angle = amplitude * sin(2 pi f t + phase), f in [0.3, 1.2] Hz; the root
// translates and turns in the same way. Deterministic for a seed.
RetargetedMotion synthetic_motion(double duration_s, double amplitude_rad = 0.5, unsigned seed = 3,
                                  double rate_hz = 100.0);

// The same rest pose held still.
RetargetedMotion still_motion(double duration_s, double rate_hz = 100.0);

}  // namespace pdtrack::test
