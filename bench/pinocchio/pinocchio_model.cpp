#include "pinocchio_model.hpp"

#include <pinocchio/multibody/joint.hpp>

namespace pdtrack::pin {
namespace {

Eigen::Vector3d eig(const Vec3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }
Vec3 from_eig(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }

// Pinocchio's quaternion coordinates are (x, y, z, w).
void put_quat(Eigen::VectorXd& q, Eigen::Index at, const Quat& r) {
  q[at] = r.x;
  q[at + 1] = r.y;
  q[at + 2] = r.z;
  q[at + 3] = r.w;
}

}  // namespace

pinocchio::Model to_pinocchio(const Model& model) {
  pinocchio::Model pm;
  pm.gravity.linear(eig(model.gravity_world()));
  pm.gravity.angular().setZero();
  for (int i = 0; i < model.body_count(); ++i) {
    const Body& b = model.body(i);
    // Our body i is joint i + 1; its frame sits at our origin_in_parent with
    // no fixed rotation (the joint quaternion holds the whole parent_from_body).
    const auto parent = static_cast<pinocchio::JointIndex>(b.parent + 1);
    const pinocchio::SE3 placement(Eigen::Matrix3d::Identity(), eig(b.origin_in_parent_m));
    const pinocchio::JointIndex j =
        i == 0 ? pm.addJoint(parent, pinocchio::JointModelFreeFlyer(), placement, b.name)
               : pm.addJoint(parent, pinocchio::JointModelSpherical(), placement, b.name);
    const Eigen::Matrix3d inertia_com = eig(b.inertia_com_kgm2).asDiagonal();
    pm.appendBodyToJoint(j, pinocchio::Inertia(b.mass_kg, eig(b.com_m), inertia_com), pinocchio::SE3::Identity());
  }
  return pm;
}

PinocchioInput to_pinocchio(const Model& model, const State& s, std::span<const double> qddot) {
  const int n = model.body_count();
  PinocchioInput in{Eigen::VectorXd(7 + 4 * (n - 1)), Eigen::VectorXd(model.dof()), Eigen::VectorXd(model.dof())};
  const std::span<const double> qd(s.velocity);

  const Mat3 root_from_world = glm::transpose(glm::mat3_cast(s.rotation[0]));
  const Vec3 omega_root = root_from_world * block3(qd, 0);
  const Vec3 v_root = root_from_world * block3(qd, 3);
  const Vec3 omega_dot_root = root_from_world * block3(qddot, 0);
  const Vec3 a_root = root_from_world * block3(qddot, 3) - glm::cross(omega_root, v_root);
  in.q.head<3>() = eig(s.root_position_world_m);
  put_quat(in.q, 3, s.rotation[0]);
  in.v.segment<3>(0) = eig(v_root);
  in.v.segment<3>(3) = eig(omega_root);
  in.a.segment<3>(0) = eig(a_root);
  in.a.segment<3>(3) = eig(omega_dot_root);
  for (int i = 1; i < n; ++i) {
    put_quat(in.q, 7 + 4 * (i - 1), s.rotation[static_cast<size_t>(i)]);
    const int o = Model::dof_offset(i);
    in.v.segment<3>(o) = eig(block3(qd, o));
    in.a.segment<3>(o) = eig(block3(qddot, o));
  }
  return in;
}

void tau_from_pinocchio(const Model& model, const State& s, const Eigen::VectorXd& tp, std::span<double> tau) {
  const Mat3 world_from_root = glm::mat3_cast(s.rotation[0]);
  set_block3(tau, 0, world_from_root * from_eig(tp.segment<3>(3)));
  set_block3(tau, 3, world_from_root * from_eig(tp.segment<3>(0)));
  for (int k = 6; k < model.dof(); ++k) tau[static_cast<size_t>(k)] = tp[k];
}

}  // namespace pdtrack::pin
