#include "control/contact_distribution.hpp"

#include <algorithm>
#include <cmath>

namespace pdtrack {
namespace {

constexpr int edges = 4;

// Two unit tangents of the unit normal n.
void tangents(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  t1 = glm::normalize(glm::cross(n, helper));
  t2 = glm::cross(n, t1);
}

// Edge u's friction coefficient: mu, or less where pushing along
// n + mu u would no longer sink the point (n . A (n + mu u) below
// min_sink_fraction n . A n; A symmetric, so n . A d = (A n) . d).
double edge_friction(const PlannedContact& c, double mu, const Vec3& u, int k, const ConeCut& cut) {
  if (static_cast<size_t>(k) >= cut.response_to_normal.size()) return mu;
  const Vec3& s = cut.response_to_normal[static_cast<size_t>(k)];
  const double sink = glm::dot(s, c.normal_world), along = glm::dot(s, u);
  if (!(sink > 0.0)) return 0.0;  // A is positive definite: only round-off or a bad input gets here
  if (along >= 0.0) return mu;
  return std::min(mu, (1.0 - cut.min_sink_fraction) * sink / -along);
}

}  // namespace

ContactDistributionWorkspace::ContactDistributionWorkspace(int max_contacts)
    : max_contacts_(max_contacts),
      A_(static_cast<size_t>(6 * edges * max_contacts)),
      lambda_(static_cast<size_t>(edges * max_contacts)),
      nnls_(edges * max_contacts) {}

DistributionResult distribute_root_wrench(std::span<PlannedContact> contacts, const Vec3& origin,
                                          const Vec3& moment, const Vec3& force, double regularization,
                                          const ConeCut& cut, ContactDistributionWorkspace& w) {
  const int k_count = std::min(static_cast<int>(contacts.size()), w.max_contacts_);
  for (PlannedContact& c : contacts) c.force_world_n = Vec3(0.0);
  DistributionResult out;
  if (k_count > 0) {
    // Column (k, e): the wrench about the root's origin of a unit push along edge e of contact k.
    for (int k = 0; k < k_count; ++k) {
      const PlannedContact& c = contacts[static_cast<size_t>(k)];
      Vec3 t1, t2;
      tangents(c.normal_world, t1, t2);
      const double mu = std::max(c.friction, 0.0);
      const Vec3 u[edges] = {t1, -t1, t2, -t2};
      Vec3 d[edges];
      for (int e = 0; e < edges; ++e) d[e] = c.normal_world + edge_friction(c, mu, u[e], k, cut) * u[e];
      const Vec3 lever = c.point_world_m - origin;
      for (int e = 0; e < edges; ++e) {
        double* column = &w.A_[static_cast<size_t>(6 * (edges * k + e))];
        const Vec3 m = glm::cross(lever, d[e]);
        column[0] = m.x, column[1] = m.y, column[2] = m.z;
        column[3] = d[e].x, column[4] = d[e].y, column[5] = d[e].z;
      }
    }
    const double b[6] = {moment.x, moment.y, moment.z, force.x, force.y, force.z};
    const int n = edges * k_count;
    out.iterations = nnls_regularized(w.A_, 6, n, b, regularization, w.lambda_, w.nnls_);
    for (int k = 0; k < k_count; ++k) {
      PlannedContact& c = contacts[static_cast<size_t>(k)];
      for (int e = 0; e < edges; ++e) {
        const double* column = &w.A_[static_cast<size_t>(6 * (edges * k + e))];
        c.force_world_n += w.lambda_[static_cast<size_t>(edges * k + e)] * Vec3(column[3], column[4], column[5]);
      }
      out.total_force_n += c.force_world_n;
      out.residual_moment_nm += glm::cross(c.point_world_m - origin, c.force_world_n);
    }
  }
  out.residual_moment_nm = moment - out.residual_moment_nm;
  out.residual_force_n = force - out.total_force_n;
  return out;
}

}  // namespace pdtrack
