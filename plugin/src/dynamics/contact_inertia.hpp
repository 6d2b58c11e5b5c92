#pragma once
// The inverse inertia a contact point sees: A = J H^-1 J^T, the 3 x 3 block
// of the contact-space (Delassus) operator at one point, world frame. A
// force f at the point changes the point's acceleration by A f.
//
// The contact-aware controller needs it to plan only forces the ground
// cannot refuse (docs/contact-control.md, "Forces the ground cannot
// refuse"): Bullet's contact problem with our torques has the planned force
// as a solution, but when removing that force would let the point lift off
// (n . A f < 0, a large friction force at a single point whose moment turns
// the light foot), no force at all is a solution too, and a sequential
// impulse solver may well find that one: the ankle's torque, computed for
// the planned force, then turns the foot over in a tick.
//
// H = L^T L by Featherstone's LTL factorisation (Rigid Body Dynamics
// Algorithms, 2008, sec. 6.5): with the coordinates in the model's order
// (a parent's before its children's) L keeps H's branch-induced sparsity,
// so J^T's columns, non-zero only on the chain from the point's body to the
// root, give A = Z^T Z with L^T Z = J^T solved on that chain alone.
#include <span>
#include <vector>

#include "dynamics/mass_matrix.hpp"
#include "pdtrack/model.hpp"

namespace pdtrack {

class ContactInertiaWorkspace {
 public:
  explicit ContactInertiaWorkspace(const Model& model);

 private:
  friend bool factor_contact_inertia(const Model&, const State&, ContactInertiaWorkspace&);
  friend Mat3 point_inverse_inertia(const Model&, std::span<const BodyPose>, const ContactInertiaWorkspace&, int,
                                    const Vec3&);
  MassMatrixWorkspace mass_;
  std::vector<double> H_;  // dof x dof, row-major
  // L by rows, each coordinate k's packed: L_kk, then L_ki for its ancestors
  // i nearest first (RBDA's expanded parent array, lambda), which are all
  // the non-zeros of row k; row_[k] is where row k starts in both arrays.
  std::vector<double> L_;
  std::vector<int> ancestors_;  // per row: its ancestors, nearest first (one fewer entry than L_'s row)
  std::vector<int> row_, depth_;
};

// H(q) and its LTL factor, once per state. False (never expected: H is
// positive definite) when a pivot is not positive or not finite.
bool factor_contact_inertia(const Model& model, const State& state, ContactInertiaWorkspace& workspace);

// A at `point_world_m` on `body` (the root too), for the state last factored;
// `poses`: that state's body poses (forward kinematics).
Mat3 point_inverse_inertia(const Model& model, std::span<const BodyPose> poses,
                           const ContactInertiaWorkspace& workspace, int body, const Vec3& point_world_m);

}  // namespace pdtrack
