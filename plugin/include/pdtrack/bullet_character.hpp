#pragma once
// A Model as a double-precision Bullet btMultiBody (../shared/docs/bullet-notes.md):
// floating base = the root, one spherical link per other body, each link's
// frame at its centre of mass with the body's axes (inertia diagonal).
//
// All conversions between our generalised coordinates (state.hpp: root origin,
// world-frame root velocity) and Bullet's (base centre of mass, spatial
// conventions) live here and nowhere else.
#include <memory>
#include <span>

#include "pdtrack/math.hpp"
#include "pdtrack/state.hpp"

class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace pdtrack {

class BulletCharacter {
 public:
  // Builds the btMultiBody (not yet in any world). No damping, no velocity
  // clamp that motion can reach, gyroscopic term on.
  explicit BulletCharacter(const Model& model);
  ~BulletCharacter();
  BulletCharacter(const BulletCharacter&) = delete;
  BulletCharacter& operator=(const BulletCharacter&) = delete;

  const Model& model() const { return model_; }
  btMultiBody& multibody() { return *body_; }

  // Adding to a world; the character must be removed before the world dies.
  void add_to(btMultiBodyDynamicsWorld& world);
  void remove_from(btMultiBodyDynamicsWorld& world);

  // Writes the configuration and velocity into Bullet (and refreshes its caches).
  void set_state(const State& state);
  // Reads the current configuration and generalised velocity back.
  void read_state(State& state) const;
  // World poses of every body at its joint origin, from Bullet's own
  // forward kinematics run now on its current joint state (never the
  // step-old transforms the world cached at the start of the step).
  void read_poses(std::span<BodyPose> poses) const;

  // Starts a tick's forces from a clean slate: clears every force and torque
  // on the multibody and adds gravity: the world's, the one source of it
  // (the model's when the character is in no world). Call it from a
  // TickPhase::clear_forces callback, before anything adds forces (a
  // Tracker does this for its character): a world that takes several
  // internal steps per stepSimulation() call keeps forces between them, and
  // this makes each step's forces exactly gravity plus what is added after it.
  void begin_tick();
  // Holds every body's world angular speed to max_rad_s: from the root to
  // the leaves, a body turning faster has its joint's relative velocity (the
  // root: its angular velocity) scaled down along its own axis, just enough;
  // linear velocities are left alone. Should that raise the kinetic energy
  // (slowing one joint can speed a body up), every velocity is scaled by one
  // factor instead, so that the fastest body turns at max_rad_s. It never
  // adds energy. Returns how many joints (the root counts as one) it slowed.
  int clamp_angular_speeds(double max_rad_s);

  // Adds generalised forces for the next step (layout in state.hpp): joint
  // torques, and the root's [moment about its origin; force] as Bullet's base
  // torque about the COM and base force, in the world frame.
  void add_generalized_forces(std::span<const double> tau);
  // Adds an external force at a point (both in world coordinates) on a body.
  void add_external_force(int body, const Vec3& force_world_n, const Vec3& point_world_m);

  // Forward dynamics oracle: the generalised accelerations Bullet's
  // articulated-body algorithm gives for the current state under `tau`, the
  // model's gravity and `external` forces (a world force at a world point
  // of a body), in our coordinates. Leaves no forces behind.
  struct PointForce {
    int body;
    Vec3 force_world_n, point_world_m;
  };
  void forward_dynamics(std::span<const double> tau, std::span<double> qddot,
                        std::span<const PointForce> external = {});

 private:
  void write_velocities(const State& s);  // the root's and the joints' velocities of s, positions untouched
  struct Scratch;
  void clear_forces_to_gravity(const Vec3& g);
  const Model& model_;
  btMultiBodyDynamicsWorld* world_ = nullptr;  // the world it was added to
  std::unique_ptr<btMultiBody> body_;
  std::unique_ptr<Scratch> scratch_;  // Bullet's work arrays, reused (no allocation per tick)
};

}  // namespace pdtrack
