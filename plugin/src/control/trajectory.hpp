#pragma once
// The desired motion theta (paper sec. 4.1): body configurations at a fixed
// rate (100 Hz), with velocities and accelerations by finite differences of
// eq. (13), in both the joint-space (local) and world forms the error
// methods need.
//
// A trajectory is built on the model the motion was captured for (original
// dimensions): its world poses are that model's forward kinematics, and they
// stay the target when a scaled model tracks it (the paper's Table 2).
#include <span>
#include <vector>

#include "dynamics/kinematics.hpp"
#include "pdtrack/settings.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

// Everything the controller reads about the desired motion at one tick.
struct TrajectorySample {
  const State* state;                       // configuration + joint-space velocity (state.hpp layout)
  std::span<const double> acceleration;     // joint-space thetaddot, Model::dof() entries
  std::span<const BodyPose> poses;          // world transforms 0theta_i
  std::span<const BodyVelocity> velocities;  // world velocities 0thetadot_i
};

class Trajectory {
 public:
  // `configurations`: one State per frame at `rate_hz` (velocities ignored),
  // for `model`. At least 3 frames. At the ends, where a difference needs a
  // frame that does not exist, velocities repeat the nearest difference and
  // accelerations are zero.
  Trajectory(const Model& model, std::vector<State> configurations, double rate_hz,
             Differences differences = Differences::paper);

  int frame_count() const { return static_cast<int>(states_.size()); }
  double rate_hz() const { return rate_hz_; }
  double step_s() const { return 1.0 / rate_hz_; }
  double duration_s() const { return (frame_count() - 1) * step_s(); }
  int body_count() const { return body_count_; }
  int dof() const { return dof_; }
  Differences differences() const { return differences_; }

  // Frame n in [0, frame_count()).
  TrajectorySample sample(int n) const;
  // d_i of the model the trajectory was built on (eq. 6 uses it to place z_i).
  double length_m(int body) const { return length_m_[static_cast<size_t>(body)]; }
  const State& state(int n) const { return states_[static_cast<size_t>(n)]; }

 private:
  int body_count_, dof_;
  double rate_hz_;
  Differences differences_;
  std::vector<State> states_;
  std::vector<double> length_m_;
  std::vector<double> acceleration_;  // frame-major, dof per frame
  std::vector<BodyPose> poses_;       // frame-major, body_count per frame
  std::vector<BodyVelocity> velocities_;
};

}  // namespace pdtrack
