#include "control/state_error.hpp"
#include "math/rotation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pdtrack {
namespace {

// Error of orientation `desired` against `measured`, both world_from_body,
// as a rotation vector in the measured body frame: log(R_q^T R_theta).
Vec3 orientation_error_body(const Quat& measured, const Quat& desired) {
  return rotation_vector(glm::conjugate(measured) * desired);
}

struct JointError {
  Vec3 e = Vec3(0.0), edot = Vec3(0.0);
};

// Local Space Error, eq. (3): relative transforms and relative velocities
// (the trajectory's joint-space forms), in the measured child frame.
JointError local_error(int i, const TrajectorySample& d, const Measurement& m) {
  const auto u = static_cast<size_t>(i);
  const Quat& q_theta = d.state->rotation[u];  // parent_from_body, desired
  const Quat& q_meas = m.state.rotation[u];
  const Quat measured_from_desired = glm::conjugate(q_meas) * q_theta;
  const int o = Model::dof_offset(i);
  const Vec3 omega_theta = block3(d.state->velocity, o);  // in the desired child frame
  const Vec3 omega_q = block3(m.state.velocity, o);       // in the measured child frame
  return {rotation_vector(measured_from_desired), measured_from_desired * omega_theta - omega_q};
}

// Accumulated error from the world (l = 0), eq. (4): world transforms and
// world velocities, the rotation error expressed in the measured child frame.
JointError world_error(int i, const TrajectorySample& d, const Measurement& m) {
  const auto u = static_cast<size_t>(i);
  const Quat& R_q = m.poses[u].world_from_body;
  return {orientation_error_body(R_q, d.poses[u].world_from_body),
          glm::conjugate(R_q) * (d.velocities[u].omega_world - m.velocities[u].omega_world)};
}

// Accumulated error from the root's frame (l = 1, egocentric): transforms
// and velocities of body i relative to the root, compared.
JointError root_referenced_error(int i, const TrajectorySample& d, const Measurement& m) {
  const auto u = static_cast<size_t>(i);
  const Quat root_from_body_theta = glm::conjugate(d.poses[0].world_from_body) * d.poses[u].world_from_body;
  const Quat root_from_body_q = glm::conjugate(m.poses[0].world_from_body) * m.poses[u].world_from_body;
  const Vec3 omega_theta_root = glm::conjugate(d.poses[0].world_from_body) *
                                (d.velocities[u].omega_world - d.velocities[0].omega_world);
  const Vec3 omega_q_root = glm::conjugate(m.poses[0].world_from_body) *
                            (m.velocities[u].omega_world - m.velocities[0].omega_world);
  return {orientation_error_body(root_from_body_q, root_from_body_theta),
          glm::conjugate(root_from_body_q) * (omega_theta_root - omega_q_root)};
}

// Linear Compensation Error, eq. (6)-(10), for a non-leaf body: the
// compensated orientation theta' = R'^beta theta, whose +z drawn from the
// measured origin points at z_i, and the rate of the error against it
// (world frame), which gains the rate of theta'.
struct Compensated {
  Quat theta_prime;  // world_from_body; a positive multiple of a unit quaternion (see below)
  Vec3 edot_world;
};
Compensated compensate(int i, const Trajectory& traj, const TrajectorySample& d, const Measurement& m, double beta,
                       CompensationTarget* out) {
  const auto u = static_cast<size_t>(i);
  const BodyPose& theta = d.poses[u];
  const BodyPose& q = m.poses[u];
  const double d_i = traj.length_m(i);
  // theta's +z in the world: z_i is d_i along it from theta's origin, eq. (6).
  const Vec3 axis_theta = rotated_unit_z(theta.world_from_body);
  const Vec3 z = theta.origin_world_m + d_i * axis_theta;
  const Vec3 from_q = z - q.origin_world_m;  // r_q of eq. (7), not normalised
  // eq. (7)-(8): R' takes r_theta onto r_q, axis r_theta x r_q, angle
  // acos(r_theta . r_q). For beta = 1 (the paper's) a positive multiple of
  // it: theta' below is used only through rotation_vector, which does not
  // see the norm, and is normalised for the display target alone; this keeps
  // a square root and a division off each body's chain (docs/performance.md).
  Quat compensation = identity_quat();
  if (d_i > 0 && glm::dot(from_q, from_q) > 1e-18 * d_i * d_i)
    compensation = beta == 1.0 ? half_way_quaternion(axis_theta, from_q) : rotation_between(axis_theta, from_q, beta);
  const Quat theta_prime = compensation * theta.world_from_body;  // eq. (9)
  const Vec3 edot_linear = d.velocities[u].origin_velocity_world - m.velocities[u].origin_velocity_world;
  Vec3 edot = d.velocities[u].omega_world - m.velocities[u].omega_world;  // eq. (10)
  // The rate of theta' relative to theta: the direction z - q_p turns at
  // (z - theta_p) x edot_p / d^2 = r_theta x edot_p / d to first order
  // (docs/methods.md derives it).
  if (d_i > 0) edot += (beta / d_i) * glm::cross(axis_theta, edot_linear);
  if (out) {
    // Field by field: an aggregate assignment here went through a stack
    // temporary whose wide reloads stalled on its narrow stores (perf).
    out->target_world_m = z;
    out->compensated = glm::normalize(theta_prime);
    out->active = true;
  }
  return {theta_prime, edot};
}

}  // namespace

void state_error(const Model& model, const Trajectory& traj, const TrajectorySample& d, const Measurement& m,
                 const ErrorSettings& settings, std::span<double> e, std::span<double> edot,
                 std::span<CompensationTarget> compensation) {
  const bool lincomp = settings.method == ErrorMethod::linear_compensation;
  for (size_t k = 0; k < compensation.size(); ++k) compensation[k] = CompensationTarget{};
  auto target = [&](int i) { return compensation.empty() ? nullptr : &compensation[static_cast<size_t>(i)]; };

  // The root (joint 1 of the paper): rotation in the world frame, and its
  // own linear error (it is actuated in translation), for every method.
  {
    JointError r;
    if (lincomp && !model.is_leaf(0)) {
      const Compensated c = compensate(0, traj, d, m, settings.beta, target(0));
      r = {rotation_vector(c.theta_prime * glm::conjugate(m.poses[0].world_from_body)), c.edot_world};
    } else {
      r = {rotation_vector(d.poses[0].world_from_body * glm::conjugate(m.poses[0].world_from_body)),
           d.velocities[0].omega_world - m.velocities[0].omega_world};
    }
    set_block3(e, 0, r.e);
    set_block3(edot, 0, r.edot);
    set_block3(e, 3, d.poses[0].origin_world_m - m.poses[0].origin_world_m);
    set_block3(edot, 3, d.velocities[0].origin_velocity_world - m.velocities[0].origin_velocity_world);
  }

  for (int i = 1; i < model.body_count(); ++i) {
    JointError j;
    switch (settings.method) {
      case ErrorMethod::local: j = local_error(i, d, m); break;
      case ErrorMethod::world:
      case ErrorMethod::feedforward_compensation:  // the World error; the desired sample is theta*'s
        j = settings.reference == ReferenceFrame::world ? world_error(i, d, m) : root_referenced_error(i, d, m);
        break;
      case ErrorMethod::linear_compensation:
        if (model.is_leaf(i)) {
          j = world_error(i, d, m);  // leaves keep the World Space Error (sec. 3.3)
        } else {
          // The error against theta' in the measured child frame, as the
          // World error against theta: beta = 0 gives World bit for bit.
          const Compensated c = compensate(i, traj, d, m, settings.beta, target(i));
          const Quat& R_q = m.poses[static_cast<size_t>(i)].world_from_body;
          j = {orientation_error_body(R_q, c.theta_prime), glm::conjugate(R_q) * c.edot_world};
        }
        break;
    }
    set_block3(e, Model::dof_offset(i), j.e);
    set_block3(edot, Model::dof_offset(i), j.edot);
  }
}

}  // namespace pdtrack
