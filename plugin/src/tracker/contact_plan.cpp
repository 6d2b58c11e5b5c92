#include "tracker/contact_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamics/kinematics.hpp"

namespace pdtrack {
namespace {

// [begin, end) of the body's run starting at `begin` (points grouped by body).
int run_end(const ContactPlan& plan, int begin) {
  int end = begin;
  const int body = plan.planned[static_cast<size_t>(begin)].body;
  while (end < plan.planned_count && plan.planned[static_cast<size_t>(end)].body == body) ++end;
  return end;
}

// A point of `body` on a static surface that touches it now (the points
// are read at the bodies' current poses: ContactPointPose::current).
bool touches_now(const ContactPoint& p, int body, const ContactControl& control) {
  return p.body == body && p.kind == ContactKind::static_world && p.distance_m <= control.touching_m;
}

}  // namespace

void select_standing_soles(const Measurement& measured, std::span<const BodyPose> desired_poses,
                           std::span<const CollisionGeometry> shapes, std::span<const CollisionGeometry> desired_shapes,
                           const ContactControl& control, ContactPlan& plan) {
  plan.planned_count = 0;
  const double min_cos_tilt = std::cos(glm::radians(control.max_sole_tilt_deg));
  for (int body = 0; body < static_cast<int>(shapes.size()); ++body) {
    const CollisionGeometry& shape = shapes[static_cast<size_t>(body)];
    if (!shape.has_sole || plan.planned_count + max_points_per_body > ContactPlan::plan_capacity) continue;
    // The static surface it touches now: the touching points' mean normal.
    Vec3 normal(0.0), on_surface(0.0);
    double friction = 0.0;
    int touching = 0;
    for (int k = 0; k < plan.found; ++k) {
      const ContactPoint& p = plan.points[static_cast<size_t>(k)];
      if (!touches_now(p, body, control)) continue;
      normal += p.normal_world;
      on_surface = p.point_world_m;
      friction = touching == 0 ? p.friction : std::min(friction, p.friction);
      ++touching;
    }
    if (touching == 0) continue;
    normal = glm::normalize(normal);
    // Flat on it: the sole within max_sole_tilt_deg of the surface.
    const BodyPose& pose = measured.poses[static_cast<size_t>(body)];
    if (glm::dot(pose.world_from_body * shape.sole_down, -normal) < min_cos_tilt) continue;
    // The desired sole is planted there too (its lowest corner near the surface).
    const BodyPose& wanted = desired_poses[static_cast<size_t>(body)];
    double desired_lowest_m = std::numeric_limits<double>::infinity();
    for (const Vec3& corner : desired_shapes[static_cast<size_t>(body)].sole_m)
      desired_lowest_m = std::min(desired_lowest_m, glm::dot(normal, world_point(wanted, corner) - on_surface));
    if (desired_lowest_m > control.desired_contact_m) continue;
    // And still: a sole that slides or spins is not standing.
    const BodyVelocity& v = measured.velocities[static_cast<size_t>(body)];
    Vec3 centre(0.0);
    for (const Vec3& corner : shape.sole_m) centre += 0.25 * world_point(pose, corner);
    if (glm::length(point_velocity(pose, v, centre)) > control.still_m_s) continue;
    // Where the ground can push now: a plan elsewhere (the sole's corners,
    // the ankle) asks for a centre of pressure the contact cannot deliver.
    for (int k = 0, taken = 0; k < plan.found && taken < max_points_per_body; ++k) {
      const ContactPoint& p = plan.points[static_cast<size_t>(k)];
      if (!touches_now(p, body, control)) continue;
      plan.planned[static_cast<size_t>(plan.planned_count++)] = PlannedContact{body, p.point_world_m, normal, friction, Vec3(0.0)};
      ++taken;
    }
  }
}

ConeCut unrefusable_cones(const Model& model, const ContactControl& control, ContactPlan& plan) {
  if (control.min_sink_fraction < 0.0 || plan.planned_count == 0) return ConeCut{};
  const std::span<Vec3> out(plan.response_to_normal.data(), static_cast<size_t>(plan.planned_count));
  if (!factor_contact_inertia(model, plan.physical.state, plan.inertia)) {
    // Never expected (H is positive definite); no friction then, only normal pushes.
    std::fill(out.begin(), out.end(), Vec3(0.0));
  } else {
    for (size_t k = 0; k < out.size(); ++k) {
      const PlannedContact& c = plan.planned[k];
      out[k] = point_inverse_inertia(model, plan.physical.poses, plan.inertia, c.body, c.point_world_m) * c.normal_world;
    }
  }
  return ConeCut{out, control.min_sink_fraction};
}

// A landing foot is loaded over a few ticks rather than at once, and a plan
// the ground is not delivering is not raised further.
void limit_to_delivered_load(const ContactControl& control, double weight_n, double step_s, ContactPlan& plan) {
  for (int begin = 0; begin < plan.planned_count;) {
    const int end = run_end(plan, begin);
    const int body = plan.planned[static_cast<size_t>(begin)].body;
    double delivered_n = 0.0, wanted_n = 0.0;
    for (int k = 0; k < plan.found; ++k) {
      const ContactPoint& p = plan.points[static_cast<size_t>(k)];
      if (p.body == body && p.kind == ContactKind::static_world) delivered_n += p.normal_impulse_ns / step_s;
    }
    for (int k = begin; k < end; ++k) {
      const PlannedContact& c = plan.planned[static_cast<size_t>(k)];
      wanted_n += glm::dot(c.force_world_n, c.normal_world);
    }
    const double allowed_n = delivered_n + control.load_ramp * weight_n;
    if (wanted_n > allowed_n)
      for (int k = begin; k < end; ++k) plan.planned[static_cast<size_t>(k)].force_world_n *= allowed_n / wanted_n;
    begin = end;
  }
  plan.last.total_force_n = Vec3(0.0);
  for (const PlannedContact& c : plan.active()) plan.last.total_force_n += c.force_world_n;
}

void planned_body_wrenches(const Measurement& measured, ContactPlan& plan) {
  std::fill(plan.wrenches.begin(), plan.wrenches.end(), BodyWrench{});
  for (const PlannedContact& c : plan.active()) {
    const BodyPose& pose = measured.poses[static_cast<size_t>(c.body)];
    const BodyWrench b = body_wrench(pose.world_from_body, pose.origin_world_m, c.force_world_n, c.point_world_m);
    BodyWrench& sum = plan.wrenches[static_cast<size_t>(c.body)];
    sum.force_body_n += b.force_body_n;
    sum.moment_about_origin_body_nm += b.moment_about_origin_body_nm;
  }
}

}  // namespace pdtrack
