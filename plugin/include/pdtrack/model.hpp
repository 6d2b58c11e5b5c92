#pragma once
// The immutable multibody model: a tree of rigid bodies in regular numbering
// (Featherstone, "Rigid Body Dynamics Algorithms", ch. 4; the paper's sec. 2.2).
//
// Body 0 is the root, joined to the world by a 6-DOF free joint; every other
// body i is joined to its parent lambda(i) < i by a 3-DOF spherical joint i.
// Body frames (docs/conventions.md): origin at the body's own joint, +z along
// the segment towards its primary child, so that d_i (paper eq. 6) is the
// distance along +z to that child's joint.
//
// Built once, never changed: the mutable part lives in State (state.hpp),
// as Pinocchio keeps Model apart from Data.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pdtrack/math.hpp"

namespace pdtrack {

// A homogeneous solid of the Hanavan-Kwon body model (docs/body-model.md):
// in its own frame its axis runs along +z from 0 to length_m, its a
// semi-axes along x and its b semi-axes along y; body_from_solid and
// origin_m place that frame in the body's. Its mass properties:
// model/solid.hpp.
enum class SolidKind {
  elliptical_frustum,   // a(t), b(t) linear in t = z/L: cones, cylinders and the general "elliptical solid"
  ellipsoid,            // semi-axes a (x), b (y), c = L/2 (z), centred at z0 + L/2
  elliptical_cylinder_cap,  // the part x >= h*a of an elliptical cylinder (clavicle split, docs/body-model.md)
  elliptical_cylinder_core, // an elliptical cylinder less both caps |x| >= h*a
};

struct Solid {
  SolidKind kind = SolidKind::elliptical_frustum;
  double a0_m = 0, b0_m = 0;  // semi-axes at the z0 end (ellipsoid, cylinder parts: the only ones)
  double a1_m = 0, b1_m = 0;  // semi-axes at the far end (frustum only)
  double length_m = 0;        // extent along the axis
  double cut = 0.5;           // h of the cap/core kinds, as a fraction of a
  // Placement in the body frame: body_from_solid rotation and the position of
  // the solid's z = 0 end centre. Solids of the trunk and limbs use identity.
  Quat body_from_solid = Quat(1, 0, 0, 0);
  Vec3 origin_m = Vec3(0.0);
};

// Earth's gravity in pdtrack's world frame (Z up): the default of the
// models and of PhysicsWorld, written here once.
inline Vec3 standard_gravity_world() { return Vec3(0.0, 0.0, -9.81); }

struct Body {
  std::string name;
  int parent = -1;                       // lambda(i); -1 for the root
  Vec3 origin_in_parent_m = Vec3(0.0);   // this body's joint, in the parent's frame
  double length_m = 0.0;                 // d_i: along +z to the primary child's joint (leaf: segment length)
  double mass_kg = 0.0;
  Vec3 com_m = Vec3(0.0);                // centre of mass in this body's frame
  Vec3 inertia_com_kgm2 = Vec3(0.0);     // principal moments about the COM, along this body's axes
  Solid solid;                           // the shape the mass came from (for drawing and checks)
};

class Model {
 public:
  // Validates the tree (regular numbering, positive masses and inertias that
  // satisfy the triangle inequality) and precomputes the paper's index arrays.
  // Throws std::invalid_argument naming the offending body.
  explicit Model(std::vector<Body> bodies, Vec3 gravity_world_m_s2 = standard_gravity_world());

  int body_count() const { return static_cast<int>(bodies_.size()); }
  // 6 for the root plus 3 per spherical joint.
  int dof() const { return 6 + 3 * (body_count() - 1); }
  // First generalised coordinate of joint i: root [0, 6), joint i >= 1 at 6 + 3 (i - 1).
  static int dof_offset(int i) { return i == 0 ? 0 : 6 + 3 * (i - 1); }

  const Body& body(int i) const { return bodies_[static_cast<size_t>(i)]; }
  std::span<const Body> bodies() const { return bodies_; }
  int parent(int i) const { return body(i).parent; }
  const Vec3& gravity_world() const { return gravity_world_; }
  double total_mass_kg() const { return total_mass_kg_; }

  // kappa(i): the joints supporting body i, from the root down to and including joint i.
  std::span<const int> supporting_joints(int i) const { return slice(kappa_, i); }
  // nu(i): the joints supported by body i (its whole subtree, i excluded).
  std::span<const int> supported_joints(int i) const { return slice(nu_, i); }
  // mu(i): the joints connected to body i, i.e. its children.
  std::span<const int> children(int i) const { return slice(mu_, i); }
  bool is_leaf(int i) const { return children(i).empty(); }
  std::span<const int> leaves() const { return leaves_; }
  // The child the body's +z axis points at (-1 for a leaf): the first child
  // whose joint lies on the +z axis at distance d_i, else the first child.
  int primary_child(int i) const { return primary_child_[static_cast<size_t>(i)]; }

  // Index of the body with this name, or -1.
  int find(std::string_view name) const;

 private:
  struct Slices {
    std::vector<int> begin;  // size n + 1
    std::vector<int> items;
  };
  static std::span<const int> slice(const Slices& s, int i) {
    const auto b = static_cast<size_t>(s.begin[static_cast<size_t>(i)]);
    const auto e = static_cast<size_t>(s.begin[static_cast<size_t>(i) + 1]);
    return std::span<const int>(s.items).subspan(b, e - b);
  }

  std::vector<Body> bodies_;
  Vec3 gravity_world_;
  double total_mass_kg_ = 0.0;
  Slices kappa_, nu_, mu_;
  std::vector<int> leaves_;
  std::vector<int> primary_child_;
};

}  // namespace pdtrack
