#include "dynamics/contact_inertia.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include "math/rotation.hpp"

namespace pdtrack {
namespace {

// J^T's rows along a point's chain, at most: the root's six and three per joint.
constexpr int max_chain_dof = 6 + 3 * 16;

// The rows of J^T at a point, for a coordinate block turning the point
// about `arm_m` (the point minus the joint, world) in the frame `frame`:
// J^T e = rows * e for a world force direction e. The root's angular
// coordinates (world, state.hpp) move the point by omega x arm (`frame`
// the identity), joint j's by (R_j qd_j) x arm, so their rows are
// R_j^T [arm]x; the root's linear coordinates' rows are the identity.
Mat3 transposed_jacobian_rows(const Quat& frame, const Vec3& arm_m) {
  return glm::transpose(glm::mat3_cast(frame)) * skew(arm_m);
}

}  // namespace

ContactInertiaWorkspace::ContactInertiaWorkspace(const Model& model)
    : mass_(model),
      H_(static_cast<size_t>(model.dof() * model.dof())),
      row_(static_cast<size_t>(model.dof())),
      depth_(static_cast<size_t>(model.dof())) {
  // The root's six coordinates are a chain of their own; each joint's three
  // hang below its parent body's last one. LTL needs a parent's coordinates
  // before its children's.
  const int n = model.dof();
  std::vector<int> lambda(static_cast<size_t>(n));
  for (int d = 0; d < 6; ++d) lambda[static_cast<size_t>(d)] = d - 1;
  for (int i = 1; i < model.body_count(); ++i) {
    const int p = model.parent(i);
    if (p < 0 || p >= i) throw std::invalid_argument("contact inertia: a body's parent must come before it");
    const int o = Model::dof_offset(i);
    lambda[static_cast<size_t>(o)] = p == 0 ? 5 : Model::dof_offset(p) + 2;
    lambda[static_cast<size_t>(o + 1)] = o;
    lambda[static_cast<size_t>(o + 2)] = o + 1;
  }
  for (int i = 1; i < model.body_count(); ++i) {
    int depth = 0;
    for (int j = i; j > 0; j = model.parent(j)) ++depth;
    if (6 + 3 * depth > max_chain_dof) throw std::invalid_argument("contact inertia: a chain deeper than 16 joints");
  }
  int offset = 0;
  for (int k = 0; k < n; ++k) {
    row_[static_cast<size_t>(k)] = offset;
    int d = 0;
    for (int i = lambda[static_cast<size_t>(k)]; i >= 0; i = lambda[static_cast<size_t>(i)]) ancestors_.push_back(i), ++d;
    ancestors_.push_back(-1);  // pads the row to L_'s length
    depth_[static_cast<size_t>(k)] = d;
    offset += d + 1;
  }
  L_.resize(static_cast<size_t>(offset));
}

bool factor_contact_inertia(const Model& model, const State& state, ContactInertiaWorkspace& w) {
  mass_matrix(model, state, w.mass_, w.H_);
  const int n = model.dof();
  for (int k = 0; k < n; ++k) {
    double* r = &w.L_[static_cast<size_t>(w.row_[static_cast<size_t>(k)])];
    const int* up = &w.ancestors_[static_cast<size_t>(w.row_[static_cast<size_t>(k)])];
    r[0] = w.H_[static_cast<size_t>(k * n + k)];
    for (int a = 0; a < w.depth_[static_cast<size_t>(k)]; ++a) r[1 + a] = w.H_[static_cast<size_t>(k * n + up[a])];
  }
  // RBDA Table 6.3, from the leaves up; only ancestors' entries are touched.
  // Row k's ancestors from its a-th on are ancestor i = up[a]'s row: so
  // H_ij -= L_ki L_kj is a contiguous update of row i.
  for (int k = n - 1; k >= 0; --k) {
    double* r = &w.L_[static_cast<size_t>(w.row_[static_cast<size_t>(k)])];
    const int* up = &w.ancestors_[static_cast<size_t>(w.row_[static_cast<size_t>(k)])];
    const int d = w.depth_[static_cast<size_t>(k)];
    if (!(r[0] > 0.0) || !std::isfinite(r[0])) return false;
    r[0] = std::sqrt(r[0]);
    for (int a = 1; a <= d; ++a) r[a] /= r[0];
    for (int a = 0; a < d; ++a) {
      double* ri = &w.L_[static_cast<size_t>(w.row_[static_cast<size_t>(up[a])])];
      const double f = r[1 + a];
      for (int b = a; b < d; ++b) ri[b - a] -= f * r[1 + b];
    }
  }
  return true;
}

Mat3 point_inverse_inertia(const Model& model, std::span<const BodyPose> poses, const ContactInertiaWorkspace& w,
                           int body, const Vec3& point_world_m) {
  // The chain's coordinates, leaf first: J^T's non-zero rows, in the order
  // of the leaf coordinate's ancestors (no deeper than max_chain_dof: the
  // workspace's constructor checked the model).
  std::array<Vec3, max_chain_dof> z{};  // row a of Z (as J^T's row, then solved in place)
  int count = 0;
  for (int i = body; i > 0; i = model.parent(i)) {
    const Mat3 rows = transposed_jacobian_rows(poses[static_cast<size_t>(i)].world_from_body,
                                               point_world_m - poses[static_cast<size_t>(i)].origin_world_m);
    for (int c = 2; c >= 0; --c) z[static_cast<size_t>(count++)] = Vec3(rows[0][c], rows[1][c], rows[2][c]);
  }
  const Mat3 root_rows = transposed_jacobian_rows(Quat(1, 0, 0, 0), point_world_m - poses[0].origin_world_m);
  for (int c = 2; c >= 0; --c) z[static_cast<size_t>(count++)] = Vec3(c == 0, c == 1, c == 2);  // linear
  for (int c = 2; c >= 0; --c) z[static_cast<size_t>(count++)] = Vec3(root_rows[0][c], root_rows[1][c], root_rows[2][c]);
  // L^T Z = J^T on the chain, leaf to root: z_k = b_k / L_kk, then each
  // ancestor (the chain's later entries, in the row's order) loses L_ki z_k.
  const int leaf = body > 0 ? Model::dof_offset(body) + 2 : 5;
  for (int a = 0, k = leaf; a < count; ++a) {
    const double* r = &w.L_[static_cast<size_t>(w.row_[static_cast<size_t>(k)])];
    const int d = w.depth_[static_cast<size_t>(k)];
    z[static_cast<size_t>(a)] /= r[0];
    for (int b = 0; b < d; ++b) z[static_cast<size_t>(a + 1 + b)] -= r[1 + b] * z[static_cast<size_t>(a)];
    k = d > 0 ? w.ancestors_[static_cast<size_t>(w.row_[static_cast<size_t>(k)])] : -1;
  }
  Mat3 A(0.0);
  for (int a = 0; a < count; ++a) A += glm::outerProduct(z[static_cast<size_t>(a)], z[static_cast<size_t>(a)]);
  return A;
}

}  // namespace pdtrack
