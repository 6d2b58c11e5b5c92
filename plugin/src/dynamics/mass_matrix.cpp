#include "dynamics/mass_matrix.hpp"
#include "math/rotation.hpp"

#include <algorithm>
#include <cstddef>

namespace pdtrack {
namespace {

// -[a]x [b]x = (a . b) 1 - b a^T: the parallel-axis terms without forming
// skew matrices (docs/performance.md: the 3x3 products were most of the time).
Mat3 minus_skew_product(const Vec3& a, const Vec3& b) {
  const double d = glm::dot(a, b);
  // glm is column-major: m[col][row].
  return Mat3(Vec3(d - b.x * a.x, -b.y * a.x, -b.z * a.x),  //
              Vec3(-b.x * a.y, d - b.y * a.y, -b.z * a.y),  //
              Vec3(-b.x * a.z, -b.y * a.z, d - b.z * a.z));
}

// The columns of M crossed with v from the left: [v]x M, in 18 products
// instead of the 27 of a full 3x3 product.
Mat3 cross_columns(const Vec3& v, const Mat3& M) {
  return Mat3(glm::cross(v, M[0]), glm::cross(v, M[1]), glm::cross(v, M[2]));
}

}  // namespace

MassMatrixWorkspace::MassMatrixWorkspace(const Model& model) {
  const auto n = static_cast<size_t>(model.body_count());
  parent_from_body_.resize(n);
  mass_.resize(n);
  first_moment_.resize(n);
  inertia_origin_.resize(n);
}

void mass_matrix(const Model& model, const State& state, MassMatrixWorkspace& w, std::span<double> H) {
  const int n = model.body_count();
  const auto stride = static_cast<size_t>(model.dof());

  // H[row0.., col0..] = block and H[col0.., row0..] = its transpose.
  auto put = [&](int row0, int col0, const Mat3& block) {
    double* upper = &H[static_cast<size_t>(row0) * stride + static_cast<size_t>(col0)];
    double* lower = &H[static_cast<size_t>(col0) * stride + static_cast<size_t>(row0)];
    for (size_t r = 0; r < 3; ++r)
      for (size_t c = 0; c < 3; ++c) {
        const double v = block[static_cast<glm::length_t>(c)][static_cast<glm::length_t>(r)];  // glm: [column][row]
        upper[r * stride + c] = v;
        lower[c * stride + r] = v;
      }
  };

  // Zero the joint-joint region only: the root's six rows and columns are
  // all written below. Contiguous row runs, so the stores are wide (writing
  // zero 3x3 blocks for unrelated joint pairs instead was slower: 1800
  // scattered scalar stores; docs/performance.md).
  for (size_t r = 6; r < stride; ++r) std::fill_n(H.begin() + static_cast<std::ptrdiff_t>(r * stride + 6), stride - 6, 0.0);

  // Each body's own inertia about its origin: I_origin = I_com - m [c]x^2.
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<size_t>(i);
    const Body& b = model.body(i);
    w.parent_from_body_[u] = glm::mat3_cast(state.rotation[u]);
    w.mass_[u] = b.mass_kg;
    w.first_moment_[u] = b.mass_kg * b.com_m;
    Mat3 I = b.mass_kg * minus_skew_product(b.com_m, b.com_m);
    I[0][0] += b.inertia_com_kgm2.x;
    I[1][1] += b.inertia_com_kgm2.y;
    I[2][2] += b.inertia_com_kgm2.z;
    w.inertia_origin_[u] = I;
  }
  // Composite inertias, leaves first: rotate a child's into its parent's
  // axes, then shift it from the child's origin r to the parent's:
  //   I_p += R I R^T - m [r]x^2 - [r]x [h]x - [h]x [r]x   (h = R h_child)
  for (int i = n - 1; i > 0; --i) {
    const auto u = static_cast<size_t>(i);
    const auto p = static_cast<size_t>(model.parent(i));
    const Mat3& R = w.parent_from_body_[u];
    const Vec3& r = model.body(i).origin_in_parent_m;
    const Vec3 h = R * w.first_moment_[u];
    const double m = w.mass_[u];
    w.inertia_origin_[p] += R * w.inertia_origin_[u] * glm::transpose(R) + m * minus_skew_product(r, r) +
                            minus_skew_product(r, h) + minus_skew_product(h, r);
    w.first_moment_[p] += h + m * r;
    w.mass_[p] += m;
  }

  // Joint columns: the spatial force of a unit joint rate, F = IC_i S_i with
  // S_i = [1; 0] (angular), carried up the tree and projected on each
  // ancestor's motion subspace (Featherstone 2008, table 6.2).
  const Mat3& world_from_root = w.parent_from_body_[0];
  for (int i = 1; i < n; ++i) {
    const auto u = static_cast<size_t>(i);
    Mat3 Fn = w.inertia_origin_[u];                  // moment about the current frame's origin
    Mat3 Ff = cross_columns(w.first_moment_[u], Mat3(-1.0));  // force: f = omega x h = -[h]x omega
    const int col = Model::dof_offset(i);
    put(col, col, Fn);
    int j = i;
    while (j > 0) {
      const auto uj = static_cast<size_t>(j);
      const Mat3& R = w.parent_from_body_[uj];
      Ff = R * Ff;
      Fn = R * Fn + cross_columns(model.body(j).origin_in_parent_m, Ff);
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
