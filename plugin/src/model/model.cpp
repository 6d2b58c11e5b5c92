#include "pdtrack/model.hpp"

#include <cmath>
#include <stdexcept>

namespace pdtrack {
namespace {

std::invalid_argument body_error(const Body& b, int i, const std::string& what) {
  return std::invalid_argument("model: body " + std::to_string(i) + " ('" + b.name + "'): " + what);
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

Model::Model(std::vector<Body> bodies, Vec3 gravity_world_m_s2)
    : bodies_(std::move(bodies)), gravity_world_(gravity_world_m_s2) {
  const int n = body_count();
  if (n < 1) throw std::invalid_argument("model: needs at least one body");
  if (!finite(gravity_world_)) throw std::invalid_argument("model: gravity is not finite");
  for (int i = 0; i < n; ++i) {
    const Body& b = bodies_[static_cast<size_t>(i)];
    if (i == 0 && b.parent != -1) throw body_error(b, i, "the root must have parent -1");
    if (i > 0 && (b.parent < 0 || b.parent >= i))
      throw body_error(b, i, "parent " + std::to_string(b.parent) + " breaks regular numbering (need 0 <= parent < index)");
    if (!(b.mass_kg > 0.0) || !std::isfinite(b.mass_kg)) throw body_error(b, i, "mass must be positive and finite");
    if (!finite(b.com_m) || !finite(b.origin_in_parent_m) || !std::isfinite(b.length_m) || b.length_m < 0.0)
      throw body_error(b, i, "geometry must be finite (and length non-negative)");
    const Vec3 I = b.inertia_com_kgm2;
    const double tol = 1e-12 * (I.x + I.y + I.z);
    if (!(I.x > 0 && I.y > 0 && I.z > 0) || !finite(I) || I.x + I.y < I.z - tol || I.y + I.z < I.x - tol ||
        I.z + I.x < I.y - tol)
      throw body_error(b, i, "principal inertia must be positive and satisfy the triangle inequality");
    for (int j = 0; j < i; ++j)
      if (bodies_[static_cast<size_t>(j)].name == b.name) throw body_error(b, i, "duplicate body name");
    total_mass_kg_ += b.mass_kg;
  }

  // mu: children, in index order.
  std::vector<std::vector<int>> children(static_cast<size_t>(n));
  for (int i = 1; i < n; ++i) children[static_cast<size_t>(parent(i))].push_back(i);
  // kappa: path from the root to i (inclusive, root joint 0 first).
  std::vector<std::vector<int>> kappa(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (i > 0) kappa[static_cast<size_t>(i)] = kappa[static_cast<size_t>(parent(i))];
    kappa[static_cast<size_t>(i)].push_back(i);
  }
  // nu: the subtree below i. With regular numbering it is a set of indices > i.
  std::vector<std::vector<int>> nu(static_cast<size_t>(n));
  for (int j = 1; j < n; ++j)
    for (int a : kappa[static_cast<size_t>(j)])
      if (a != j) nu[static_cast<size_t>(a)].push_back(j);

  auto pack = [n](const std::vector<std::vector<int>>& lists, Slices& out) {
    out.begin.assign(1, 0);
    for (int i = 0; i < n; ++i) {
      const auto& l = lists[static_cast<size_t>(i)];
      out.items.insert(out.items.end(), l.begin(), l.end());
      out.begin.push_back(static_cast<int>(out.items.size()));
    }
  };
  pack(kappa, kappa_);
  pack(nu, nu_);
  pack(children, mu_);

  primary_child_.assign(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const auto& c = children[static_cast<size_t>(i)];
    if (c.empty()) {
      leaves_.push_back(i);
      continue;
    }
    primary_child_[static_cast<size_t>(i)] = c.front();
    const double d = bodies_[static_cast<size_t>(i)].length_m;
    for (int child : c) {
      const Vec3 o = bodies_[static_cast<size_t>(child)].origin_in_parent_m;
      if (std::abs(o.x) <= 1e-9 && std::abs(o.y) <= 1e-9 && std::abs(o.z - d) <= 1e-9 * std::max(1.0, d)) {
        primary_child_[static_cast<size_t>(i)] = child;
        break;
      }
    }
  }
}

int Model::find(std::string_view name) const {
  for (int i = 0; i < body_count(); ++i)
    if (bodies_[static_cast<size_t>(i)].name == name) return i;
  return -1;
}

}  // namespace pdtrack
