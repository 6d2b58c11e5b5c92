#include "dynamics/contact_inertia.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace pdtrack {
namespace {

// The rows of J^T at a point: J^T e = rows * e for a world force direction e.
// The root's angular coordinates (world, state.hpp) move the point by
// omega x (p - o_root), its linear ones by v; joint j's by (R_j qd_j) x (p - o_j).
Mat3 transposed_jacobian_rows(const Quat& world_from_joint, const Vec3& arm_m, bool world_frame) {
  // Row r of [arm]x e is (e_r x arm) . e ... written out: (arm x e)_r.
  Mat3 cross_rows(0.0);  // glm is column-major: cross_rows[c][r]
  cross_rows[0][1] = arm_m.z, cross_rows[0][2] = -arm_m.y;
  cross_rows[1][0] = -arm_m.z, cross_rows[1][2] = arm_m.x;
  cross_rows[2][0] = arm_m.y, cross_rows[2][1] = -arm_m.x;
  if (world_frame) return cross_rows;
  return glm::transpose(glm::mat3_cast(world_from_joint)) * cross_rows;
}

}  // namespace

ContactInertiaWorkspace::ContactInertiaWorkspace(const Model& model)
    : mass_(model), L_(static_cast<size_t>(model.dof() * model.dof())), lambda_(static_cast<size_t>(model.dof())) {
  // The root's six coordinates are a chain of their own; each joint's three
  // hang below its parent body's last one. LTL needs a parent's coordinates
  // before its children's.
  for (int d = 0; d < 6; ++d) lambda_[static_cast<size_t>(d)] = d - 1;
  for (int i = 1; i < model.body_count(); ++i) {
    const int p = model.parent(i);
    if (p < 0 || p >= i) throw std::invalid_argument("contact inertia: a body's parent must come before it");
    const int o = Model::dof_offset(i);
    lambda_[static_cast<size_t>(o)] = p == 0 ? 5 : Model::dof_offset(p) + 2;
    lambda_[static_cast<size_t>(o + 1)] = o;
    lambda_[static_cast<size_t>(o + 2)] = o + 1;
  }
}

bool factor_contact_inertia(const Model& model, const State& state, ContactInertiaWorkspace& w) {
  mass_matrix(model, state, w.mass_, w.L_);
  const int n = model.dof();
  auto at = [&](int r, int c) -> double& { return w.L_[static_cast<size_t>(r * n + c)]; };
  auto parent = [&](int d) { return w.lambda_[static_cast<size_t>(d)]; };
  // RBDA Table 6.3: from the leaves up; only ancestors' entries are touched.
  for (int k = n - 1; k >= 0; --k) {
    const double pivot = at(k, k);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    const double d = std::sqrt(pivot);
    at(k, k) = d;
    for (int i = parent(k); i >= 0; i = parent(i)) at(k, i) /= d;
    for (int i = parent(k); i >= 0; i = parent(i))
      for (int j = i; j >= 0; j = parent(j)) at(i, j) -= at(k, i) * at(k, j);
  }
  return true;
}

Mat3 point_inverse_inertia(const Model& model, std::span<const BodyPose> poses, const ContactInertiaWorkspace& w,
                           int body, const Vec3& point_world_m) {
  const int n = model.dof();
  auto at = [&](int r, int c) { return w.L_[static_cast<size_t>(r * n + c)]; };
  // The chain's coordinates, leaf first: J^T's non-zero rows.
  constexpr int max_chain_dof = 6 + 3 * 16;
  std::array<int, max_chain_dof> dofs{};
  std::array<Vec3, max_chain_dof> z{};  // row d of Z (as J^T's row, then solved in place)
  int count = 0;
  for (int i = body; i > 0 && count + 3 <= max_chain_dof; i = model.parent(i)) {
    const Mat3 rows = transposed_jacobian_rows(poses[static_cast<size_t>(i)].world_from_body,
                                               point_world_m - poses[static_cast<size_t>(i)].origin_world_m, false);
    for (int c = 2; c >= 0; --c) {
      dofs[static_cast<size_t>(count)] = Model::dof_offset(i) + c;
      z[static_cast<size_t>(count++)] = Vec3(rows[0][c], rows[1][c], rows[2][c]);
    }
  }
  if (count + 6 > max_chain_dof) throw std::invalid_argument("contact inertia: the chain is too deep");
  const Mat3 root_rows = transposed_jacobian_rows(Quat(1, 0, 0, 0), point_world_m - poses[0].origin_world_m, true);
  for (int c = 2; c >= 0; --c) {  // linear, then angular, leaf-first order
    dofs[static_cast<size_t>(count)] = 3 + c;
    z[static_cast<size_t>(count++)] = Vec3(c == 0, c == 1, c == 2);
  }
  for (int c = 2; c >= 0; --c) {
    dofs[static_cast<size_t>(count)] = c;
    z[static_cast<size_t>(count++)] = Vec3(root_rows[0][c], root_rows[1][c], root_rows[2][c]);
  }
  // L^T Z = J^T on the chain, leaf to root: z_k = b_k / L_kk, then each
  // ancestor i loses L_ki z_k. The chain is closed under parents, so its
  // entries are all the k-th coordinate's ancestors.
  for (int a = 0; a < count; ++a) {
    const int k = dofs[static_cast<size_t>(a)];
    z[static_cast<size_t>(a)] /= at(k, k);
    for (int b = a + 1; b < count; ++b) z[static_cast<size_t>(b)] -= at(k, dofs[static_cast<size_t>(b)]) * z[static_cast<size_t>(a)];
  }
  Mat3 A(0.0);
  for (int a = 0; a < count; ++a) A += glm::outerProduct(z[static_cast<size_t>(a)], z[static_cast<size_t>(a)]);
  return A;
}

}  // namespace pdtrack
