#include "tracker/desired_motion.hpp"

#include <stdexcept>

#include "tracker/tracker_guard.hpp"

namespace pdtrack {

DesiredMotion::DesiredMotion(Trajectory trajectory) : DesiredMotion(std::move(trajectory), nullptr) {}

DesiredMotion::DesiredMotion(Trajectory trajectory, std::shared_ptr<const DesiredMotion> source)
    : trajectory_(std::move(trajectory)), source_(std::move(source)) {
  if (source_ && source_->trajectory().frame_count() != trajectory_.frame_count())
    throw std::invalid_argument("desired motion: " + std::to_string(trajectory_.frame_count()) +
                                " frames derived from a motion of " +
                                std::to_string(source_->trajectory().frame_count()));
  valid_.resize(static_cast<size_t>(trajectory_.frame_count()));
  bool any = false;
  for (int n = 0; n < trajectory_.frame_count(); ++n) {
    const bool ok = (!source_ || source_->frame_valid(n)) && guard::check_sample(trajectory_.sample(n)).empty();
    valid_[static_cast<size_t>(n)] = ok ? 1 : 0;
    any |= ok;
  }
  if (!any) throw std::invalid_argument("tracker: the motion has no frame with finite, sensible values to track");
}

std::string DesiredMotion::frame_problem(int n) const {
  std::string own = guard::check_sample(trajectory_.sample(n));
  if (own.empty() && source_ && !source_->frame_valid(n)) return source_->frame_problem(n);
  return own;
}

int DesiredMotion::nearest_valid_frame(int frame) const {
  const int n = trajectory_.frame_count();
  for (int d = 0; d < n; ++d) {
    if (frame + d < n && frame_valid(frame + d)) return frame + d;
    if (frame - d >= 0 && d > 0 && frame_valid(frame - d)) return frame - d;
  }
  return -1;
}

}  // namespace pdtrack
