#include "pdtrack/tracked_motion.hpp"

#include <stdexcept>

#include <algorithm>

#include "control/trajectory.hpp"
#include "model/model_perturbation.hpp"
#include "pdtrack/human.hpp"
#include "tracker/tracker_guard.hpp"

namespace pdtrack {
namespace {

Model controller_model_for(const Model& simulated, const TrackedMotionOptions& o) {
  return o.model_error_fraction > 0 ? perturbed_model(simulated, o.model_error_fraction, o.model_error_seed)
                                    : simulated;
}

}  // namespace

TrackedMotion::TrackedMotion(const RetargetedMotion& motion, const TrackedMotionOptions& options)
    : options_(options),
      original_(build_human_model(motion.subject, motion.skeleton, 1.0, options.gravity_world_m_s2)),
      simulated_(build_human_model(motion.subject, motion.skeleton, options.scale, options.gravity_world_m_s2)),
      controller_(controller_model_for(simulated_, options)),
      trajectory_(std::make_unique<const Trajectory>(original_, motion.frames, motion.rate_hz, options.differences)) {
  valid_.resize(static_cast<size_t>(trajectory_->frame_count()));
  bool any = false;
  for (int n = 0; n < trajectory_->frame_count(); ++n) {
    const bool ok = guard::check_sample(trajectory_->sample(n)).empty();
    valid_[static_cast<size_t>(n)] = ok ? 1 : 0;
    any |= ok;
  }
  if (!any) throw std::invalid_argument("tracker: the motion has no frame with finite, sensible values to track");
}

TrackedMotion::~TrackedMotion() = default;

double TrackedMotion::rate_hz() const { return trajectory_->rate_hz(); }
int TrackedMotion::frame_count() const { return trajectory_->frame_count(); }
double TrackedMotion::duration_s() const { return trajectory_->duration_s(); }

void TrackedMotion::desired_poses(int n, std::span<BodyPose> poses) const {
  const auto from = trajectory_->sample(n).poses;
  std::copy(from.begin(), from.end(), poses.begin());
}

std::string TrackedMotion::frame_problem(int n) const { return guard::check_sample(trajectory_->sample(n)); }

int TrackedMotion::nearest_valid_frame(int frame) const {
  const int n = trajectory_->frame_count();
  for (int d = 0; d < n; ++d) {
    if (frame + d < n && frame_valid(frame + d)) return frame + d;
    if (frame - d >= 0 && d > 0 && frame_valid(frame - d)) return frame - d;
  }
  return -1;
}

std::shared_ptr<const TrackedMotion> prepare_motion(const RetargetedMotion& motion,
                                                    const TrackedMotionOptions& options) {
  return std::make_shared<const TrackedMotion>(motion, options);
}

}  // namespace pdtrack
