#pragma once
// The contact-aware controller's distribution (docs/contacts.md): contact
// forces that best supply the root's required wrench (the RNEA's root
// output for the desired accelerations), each inside its friction cone:
//   minimise |sum_k W_k f_k - w_root|^2 + eps |lambda|^2,  f_k = sum_e lambda_ke d_ke,  lambda >= 0,
// with d_ke the four edges n + mu t of the pyramid inscribed in contact k's
// cone and W_k f = [(p_k - o_root) x f; f] the wrench f at p_k exerts about
// the root's origin, in the root's generalised-force layout [moment; force].
// What no force can supply (a foot in the air, a moment the support cannot
// give, a slope steeper than the friction) stays with the root: the residual.
#include <span>
#include <vector>

#include "math/nnls.hpp"
#include "pdtrack/contact.hpp"

namespace pdtrack {

// The pyramids cut to forces the ground cannot refuse (docs/contact-control.md,
// "Forces the ground cannot refuse"): per contact, `response_to_normal` =
// A n, the point's acceleration per newton pushed along its normal
// (dynamics/contact_inertia.hpp). An edge d then keeps its friction only as
// far as n . A d >= min_sink_fraction n . A n: pushed along any planned
// direction, the point still sinks into the surface, so that a contact
// that delivered nothing would let it sink, and must push. Empty: the
// full pyramids.
struct ConeCut {
  std::span<const Vec3> response_to_normal;
  double min_sink_fraction = 0.0;
};

struct DistributionResult {
  Vec3 residual_moment_nm = Vec3(0.0);  // about the root's origin, world frame
  Vec3 residual_force_n = Vec3(0.0);
  Vec3 total_force_n = Vec3(0.0);       // the planned contact forces' sum
  int iterations = 0;                   // of the NNLS; -1: its bound was reached (forces still feasible)
};

class ContactDistributionWorkspace {
 public:
  explicit ContactDistributionWorkspace(int max_contacts);
  int max_contacts() const { return max_contacts_; }

 private:
  friend DistributionResult distribute_root_wrench(std::span<PlannedContact>, const Vec3&, const Vec3&,
                                                         const Vec3&, double, const ConeCut&,
                                                         ContactDistributionWorkspace&);
  int max_contacts_;
  std::vector<double> A_, lambda_;
  NnlsWorkspace nnls_;
};

// Fills each contact's force_world_n (contacts past the workspace's capacity
// get none). `root_moment_nm` / `root_force_n`: the root's required
// generalised force, about its origin `root_origin_world_m`.
DistributionResult distribute_root_wrench(std::span<PlannedContact> contacts, const Vec3& root_origin_world_m,
                                          const Vec3& root_moment_nm, const Vec3& root_force_n,
                                          double regularization, const ConeCut& cut,
                                          ContactDistributionWorkspace& workspace);

}  // namespace pdtrack
