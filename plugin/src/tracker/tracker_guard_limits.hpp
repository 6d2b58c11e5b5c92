#pragma once
// What the tracker's divergence guard calls absurd (docs/reliability.md):
// values past these are no motion but a diverging simulation or a corrupt
// asset (any component, SI units).
namespace pdtrack {

struct TrackerGuardLimits {
  static constexpr double position_m = 1e6;    // |root position| coordinates, measured or desired
  static constexpr double velocity = 1e4;      // rad/s or m/s, generalised and world velocities
  static constexpr double acceleration = 1e6;  // rad/s^2 or m/s^2, the desired (feed-forward) one
  static constexpr double torque = 1e7;        // N m or N, the computed generalised forces
};

}  // namespace pdtrack
