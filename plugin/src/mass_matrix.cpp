#include "pdtrack/mass_matrix.hpp"

#include <algorithm>

namespace pdtrack {

MassMatrixWorkspace::MassMatrixWorkspace(const Model& model) {
  const auto n = static_cast<size_t>(model.body_count());
  parent_from_body_.resize(n);
  mass_.resize(n);
  first_moment_.resize(n);
  inertia_origin_.resize(n);
}

void mass_matrix(const Model& model, const State& state, MassMatrixWorkspace& w, std::span<double> H) {
  const int n = model.body_count();
  const int dof = model.dof();
  const auto stride = static_cast<size_t>(dof);
  std::fill(H.begin(), H.end(), 0.0);

  // Each body's own inertia about its origin: I_origin = I_com - m [c]x^2.
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<size_t>(i);
    const Body& b = model.body(i);
    w.parent_from_body_[u] = glm::mat3_cast(state.rotation[u]);
    w.mass_[u] = b.mass_kg;
    w.first_moment_[u] = b.mass_kg * b.com_m;
    const Mat3 c = skew(b.com_m);
    Mat3 I(0.0);
    I[0][0] = b.inertia_com_kgm2.x;
    I[1][1] = b.inertia_com_kgm2.y;
    I[2][2] = b.inertia_com_kgm2.z;
    w.inertia_origin_[u] = I - b.mass_kg * (c * c);
  }
  // Composite inertias, leaves first: shift a child's to its parent's origin.
  for (int i = n - 1; i > 0; --i) {
    const auto u = static_cast<size_t>(i);
    const auto p = static_cast<size_t>(model.parent(i));
    const Mat3& R = w.parent_from_body_[u];
    const Vec3 r = model.body(i).origin_in_parent_m;
    const Vec3 h = R * w.first_moment_[u];
    const double m = w.mass_[u];
    const Mat3 rx = skew(r), hx = skew(h);
    w.inertia_origin_[p] += R * w.inertia_origin_[u] * glm::transpose(R) - m * (rx * rx) - hx * rx - rx * hx;
    w.first_moment_[p] += h + m * r;
    w.mass_[p] += m;
  }

  auto put = [&](int row0, int col0, const Mat3& block) {  // H[row0.., col0..] = block and its transpose
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const double v = block[c][r];  // glm: [column][row]
        H[static_cast<size_t>(row0 + r) * stride + static_cast<size_t>(col0 + c)] = v;
        H[static_cast<size_t>(col0 + c) * stride + static_cast<size_t>(row0 + r)] = v;
      }
  };

  // Joint columns: the spatial force of a unit joint rate, F = IC_i S_i with
  // S_i = [I; 0] (angular), carried up the tree and projected on each
  // ancestor's motion subspace.
  const Mat3& world_from_root = w.parent_from_body_[0];
  for (int i = 1; i < n; ++i) {
    const auto u = static_cast<size_t>(i);
    Mat3 Fn = w.inertia_origin_[u];      // moment part (about the origin of the current frame)
    Mat3 Ff = -skew(w.first_moment_[u]);  // force part: f = -h x omega
    const int col = Model::dof_offset(i);
    put(col, col, Fn);
    int j = i;
    while (j > 0) {
      const auto uj = static_cast<size_t>(j);
      const Mat3& R = w.parent_from_body_[uj];
      const Vec3 r = model.body(j).origin_in_parent_m;
      Ff = R * Ff;
      Fn = R * Fn + skew(r) * Ff;
      j = model.parent(j);
      if (j > 0) put(Model::dof_offset(j), col, Fn);
    }
    put(0, col, world_from_root * Fn);
    put(3, col, world_from_root * Ff);
  }
  // Root block: [[I_w, [h_w]x], [-[h_w]x, m 1]] with world-frame composite inertia.
  const Mat3 Iw = world_from_root * w.inertia_origin_[0] * glm::transpose(world_from_root);
  const Mat3 hw = skew(world_from_root * w.first_moment_[0]);
  put(0, 0, Iw);
  put(0, 3, hw);
  put(3, 3, Mat3(w.mass_[0]));
}

}  // namespace pdtrack
