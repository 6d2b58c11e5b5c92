#pragma once
// The contact-aware controller's plan for one tick (docs/contacts.md), in
// the order the tracker runs it:
//   1. standing soles: feet flat on a static surface they touch now, whose
//      desired sole is there too, that do not slide or spin: planned at the
//      points where Bullet touches them now (why: docs/contact-control.md);
//   2. nothing for other bodies (hands, knees: the root carries them);
//   3. (the tracker) the stance constraint and the root's required wrench,
//      each point's cone cut to forces the ground cannot refuse, then
//      distribute_root_wrench (control/contact_distribution.hpp);
//   4. each body's load held near what the ground delivered last step;
//   5. the planned forces as body wrenches for the RNEA with external forces.
// Buffers are sized once (no allocation per tick).
#include <span>
#include <vector>

#include "control/contact_distribution.hpp"
#include "control/measurement.hpp"
#include "dynamics/contact_inertia.hpp"
#include "dynamics/rnea.hpp"
#include "model/collision_geometry.hpp"
#include "pdtrack/settings.hpp"

namespace pdtrack {

struct ContactPlan {
  static constexpr int point_capacity = 64, plan_capacity = 16;
  std::vector<ContactPoint> points = std::vector<ContactPoint>(point_capacity);  // read from Bullet
  int found = 0;
  std::vector<PlannedContact> planned = std::vector<PlannedContact>(plan_capacity);
  int planned_count = 0;
  ContactDistributionWorkspace distribution{plan_capacity};
  RneaWorkspace rnea;
  std::vector<BodyWrench> wrenches;  // per body, body frame
  DistributionResult last;
  std::vector<double> qdd;  // the commanded accelerations, the standing points held
  Measurement physical;     // the measured state with Bullet's velocities
  ContactInertiaWorkspace inertia;
  std::vector<Vec3> response_to_normal = std::vector<Vec3>(plan_capacity);  // per planned point: A n

  explicit ContactPlan(const Model& m)
      : rnea(m),
        wrenches(static_cast<size_t>(m.body_count())),
        qdd(static_cast<size_t>(m.dof())),
        physical(m),
        inertia(m) {}
  std::span<PlannedContact> active() { return {planned.data(), static_cast<size_t>(planned_count)}; }
  void clear() {
    planned_count = 0;
    last = DistributionResult{};
  }
};

// Step 1 over plan.points[0, found): a body with a sole stands when it
// touches a static surface, lies flat on it (its sole within
// ContactControl::max_sole_tilt_deg of the surface), the desired motion has
// its sole there too (ContactControl::desired_contact_m) and it is still
// (ContactControl::still_m_s). It is planned at the points where it touches
// (at most max_points_per_body of them), on their mean normal
// (shapes: the simulated bodies'; desired_shapes: the desired motion's).
inline constexpr int max_points_per_body = 6;
void select_standing_soles(const Measurement& measured, std::span<const BodyPose> desired_poses,
                           std::span<const CollisionGeometry> shapes, std::span<const CollisionGeometry> desired_shapes,
                           const ContactControl& control, ContactPlan& plan);

// Step 3's cut: each planned point's A n at the measured state (the
// point's acceleration per newton along its normal), so that the
// distribution plans only forces the ground cannot refuse. Empty when
// control.min_sink_fraction < 0 (off) or nothing is planned.
ConeCut unrefusable_cones(const Model& model, const ContactControl& control, ContactPlan& plan);

// Step 4: a body's planned normal load is at most what its contacts' impulses
// delivered in the last step plus `control.load_ramp` body weights.
void limit_to_delivered_load(const ContactControl& control, double weight_n, double step_s, ContactPlan& plan);

// Step 5: plan.wrenches from the planned forces (zero elsewhere).
void planned_body_wrenches(const Measurement& measured, ContactPlan& plan);

}  // namespace pdtrack
