#pragma once
// The paper's tracking measures (sec. 4.1, Tables 1-2), taken every tick:
// linear error = distance between the desired and actual body origins (cm),
// angular error = the rotation angle between the desired and actual world
// orientations (degrees), for all bodies and for the leaves separately;
// running mean and max over every (body, tick) sample, and a short history
// of the per-tick means for the live plots.
#include <span>
#include <vector>

#include "dynamics/kinematics.hpp"
#include "pdtrack/model.hpp"

namespace sandbox {

struct RunningStat {
  long long n = 0;
  double sum = 0, max = 0;
  void add(double x) {
    ++n;
    sum += x;
    if (x > max) max = x;
  }
  double mean() const { return n ? sum / double(n) : 0.0; }
};

// Fixed-length ring of the latest values.
class History {
 public:
  explicit History(size_t length) : values_(length, 0.0f) {}
  void push(float v);
  // Oldest first (copies into `out`, which the plot reads).
  void read(std::vector<float>& out) const;
  size_t size() const { return values_.size(); }

 private:
  std::vector<float> values_;
  size_t next_ = 0;
};

class ErrorMonitor {
 public:
  enum Series { linear_all, linear_leaf, angular_all, angular_leaf, series_count };

  explicit ErrorMonitor(size_t history_ticks = 500);
  // One tick: actual and desired world poses of the same bodies.
  void add_tick(const pdtrack::Model& model, std::span<const pdtrack::BodyPose> actual,
                std::span<const pdtrack::BodyPose> desired);
  void reset();

  const RunningStat& stat(Series s) const { return stats_[s]; }
  const History& history(Series s) const { return histories_[s]; }  // per-tick mean over the bodies
  long long ticks() const { return ticks_; }
  // The last tick's mean over the bodies; reset() leaves it (a status line
  // printed right after a settings change still shows the state).
  double latest(Series s) const { return latest_[s]; }

 private:
  size_t history_ticks_;
  RunningStat stats_[series_count];
  std::vector<History> histories_;
  long long ticks_ = 0;
  double latest_[series_count] = {};
};

}  // namespace sandbox
