#pragma once
// What the desired motion itself asks of the hand at its root
// (docs/contact-control.md, "What the capture asks for"): at every frame the
// root's required wrench of theta's inverse dynamics (eq. 11 with no error:
// theta, its velocities and accelerations, on the trajectory model),
// distributed as the contact-aware controller distributes its own
// (control/contact_distribution.hpp) over forces at the desired soles'
// corners that lie within `within_m` of the fitted floor. What those forces
// cannot supply is the capture's own residual: what any controller that
// tracked the capture exactly, its feet where the capture's are, would
// still leave to the root, whichever feet it planned.
#include <vector>

#include "pdtrack/tracked_motion.hpp"

namespace pdtrack {

struct CaptureResidual {
  std::vector<float> force_fraction_bw;  // per frame: |residual force| / body weight
  double moment_sum_nm = 0.0;            // of |residual moment| about the root's origin
  int frames_without_contact = 0;        // no sole corner within within_m of the floor

  int frames() const { return static_cast<int>(force_fraction_bw.size()); }
  double force_mean() const;
  double force_percentile(double q) const;  // q in [0, 1]
  double force_max() const;
  double moment_mean_nm() const { return frames() > 0 ? moment_sum_nm / frames() : 0.0; }
  void add(const CaptureResidual& other);  // the frames of both clips
};

// `motion` in contact mode (throws std::invalid_argument otherwise). The
// corners' friction is the ground's (Ground::material) times the soles'
// (ContactSettings::sole); the distribution's regularisation the
// controller's default (ContactControl::regularization).
CaptureResidual capture_residual(const TrackedMotion& motion, double within_m);

}  // namespace pdtrack
