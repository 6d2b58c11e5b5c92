#include "pdtrack/tracked_motion.hpp"

#include <stdexcept>

#include <algorithm>

#include "control/feedforward_compensation.hpp"
#include "control/trajectory.hpp"
#include "tracker/contact_model.hpp"
#include "model/model_perturbation.hpp"
#include "pdtrack/human.hpp"
#include "tracker/desired_motion.hpp"

namespace pdtrack {
namespace {

Model controller_model_for(const Model& simulated, const TrackedMotionOptions& o) {
  if (!(o.model_error_fraction >= 0.0 && o.model_error_fraction < 1.0))  // NaN too: not a silent 0
    throw std::invalid_argument("tracked motion: model_error_fraction must be in [0, 1)");
  return o.model_error_fraction > 0 ? perturbed_model(simulated, o.model_error_fraction, o.model_error_seed)
                                    : simulated;
}

// theta* = theta when every joint sits where the trajectory's model has it:
// the walk then reproduces the desired origins and no body turns.
bool same_offsets(const Model& a, const Model& b) {
  if (a.body_count() != b.body_count()) return false;
  for (int i = 0; i < a.body_count(); ++i)
    if (a.body(i).parent != b.body(i).parent || a.body(i).origin_in_parent_m != b.body(i).origin_in_parent_m)
      return false;
  return true;
}

}  // namespace

TrackedMotion::TrackedMotion(const RetargetedMotion& motion, const TrackedMotionOptions& options)
    : options_(options),
      original_(build_human_model(motion.subject, motion.skeleton, 1.0, options.gravity_world_m_s2)),
      simulated_(build_human_model(motion.subject, motion.skeleton, options.scale, options.gravity_world_m_s2)),
      controller_(controller_model_for(simulated_, options)),
      desired_(std::make_shared<const DesiredMotion>(
          Trajectory(original_, motion.frames, motion.rate_hz, options.differences))),
      same_dimensions_(same_offsets(original_, simulated_)) {
  if (!options.contact.enabled) return;
  std::vector<State> planted;
  contact_ = std::make_unique<const ContactModel>(make_contact_model(
      original_, simulated_, trajectory(), motion.skeleton, options.scale, options.contact, planted));
  if (!planted.empty())  // the motion tracked is the cleaned one; the floor was fitted to the capture
    desired_ = std::make_shared<const DesiredMotion>(
        Trajectory(original_, std::move(planted), motion.rate_hz, options.differences));
}

FloorFit TrackedMotion::floor() const { return contact_ ? contact_->floor : FloorFit{}; }

std::span<const PairVerdict> TrackedMotion::self_collision_pairs() const {
  return contact_ ? contact_->self_collision.pairs() : std::span<const PairVerdict>{};
}

TrackedMotion::~TrackedMotion() = default;

const Trajectory& TrackedMotion::trajectory() const { return desired_->trajectory(); }
double TrackedMotion::rate_hz() const { return trajectory().rate_hz(); }
int TrackedMotion::frame_count() const { return trajectory().frame_count(); }
double TrackedMotion::duration_s() const { return trajectory().duration_s(); }

void TrackedMotion::desired_poses(int n, std::span<BodyPose> poses) const {
  const auto from = trajectory().sample(n).poses;
  std::copy(from.begin(), from.end(), poses.begin());
}

bool TrackedMotion::frame_valid(int n) const { return desired_->frame_valid(n); }
std::string TrackedMotion::frame_problem(int n) const { return desired_->frame_problem(n); }
int TrackedMotion::nearest_valid_frame(int frame) const { return desired_->nearest_valid_frame(frame); }

std::shared_ptr<const DesiredMotion> TrackedMotion::feedforward_compensated(double beta) const {
  if (!(beta >= 0.0 && beta <= 1.0))
    throw std::invalid_argument("feed-forward compensation: beta must be in [0, 1]");
  // At equal dimensions (or beta = 0) theta* is theta: the method is the World method exactly.
  if (same_dimensions_ || beta == 0.0) return desired_;
  const std::lock_guard lock(compensated_mutex_);
  std::erase_if(compensated_, [](const auto& entry) { return entry.second.expired(); });
  for (const auto& [b, held] : compensated_)
    if (b == beta)
      if (auto motion = held.lock()) return motion;
  // Computed under the lock: trackers asking for the same beta at once share one.
  auto motion = std::make_shared<const DesiredMotion>(
      feedforward_compensated_trajectory(simulated_, trajectory(), beta), desired_);
  compensated_.emplace_back(beta, motion);
  return motion;
}

std::shared_ptr<const TrackedMotion> prepare_motion(const RetargetedMotion& motion,
                                                    const TrackedMotionOptions& options) {
  return std::make_shared<const TrackedMotion>(motion, options);
}

}  // namespace pdtrack
