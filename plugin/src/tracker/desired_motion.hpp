#pragma once
// A desired motion a tracker follows -- theta, or the feed-forward
// compensation's theta* (control/feedforward_compensation.hpp) -- with the
// divergence guard's verdict on each of its frames, made once so that no
// tick checks a desired sample again (docs/reliability.md).
#include <memory>
#include <string>
#include <vector>

#include "control/trajectory.hpp"

namespace pdtrack {

class DesiredMotion {
 public:
  // theta: every frame checked. Throws std::invalid_argument when no frame
  // has finite, sensible values.
  explicit DesiredMotion(Trajectory trajectory);
  // A motion derived from `source` frame by frame (theta*): a frame is valid
  // when the source's is and its own sample passes the guard.
  DesiredMotion(Trajectory trajectory, std::shared_ptr<const DesiredMotion> source);

  const Trajectory& trajectory() const { return trajectory_; }
  bool frame_valid(int n) const { return valid_[static_cast<size_t>(n)] != 0; }
  // What is wrong with frame n ("" when it is valid).
  std::string frame_problem(int n) const;
  // The valid frame nearest to n (the later one on a tie), or -1 if none.
  int nearest_valid_frame(int n) const;

 private:
  Trajectory trajectory_;
  std::shared_ptr<const DesiredMotion> source_;
  std::vector<char> valid_;  // per frame
};

}  // namespace pdtrack
