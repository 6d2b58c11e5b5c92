#pragma once
// A btMultiBodyDynamicsWorld set up for tracking: explicit gravity, one
// fixed step per tick (100 Hz by default), pre-tick callbacks through a
// PreTickHub, and a time accumulator for a game loop that renders at its
// own rate.
#include <memory>

#include "pdtrack/model.hpp"
#include "pdtrack/pre_tick_hub.hpp"

class btMultiBodyDynamicsWorld;

namespace pdtrack {

class PhysicsWorld {
 public:
  explicit PhysicsWorld(double tick_s = 0.01, Vec3 gravity_world_m_s2 = standard_gravity_world());
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  btMultiBodyDynamicsWorld& bullet() { return *world_; }
  PreTickHub& pre_tick() { return hub_; }
  double tick_s() const { return tick_s_; }
  double time_s() const { return static_cast<double>(ticks_) * tick_s_; }
  long long ticks() const { return ticks_; }

  // Exactly one fixed step: the pre-tick callbacks, then Bullet's step.
  void step();
  // Runs as many fixed steps as `elapsed_s` (plus the carried remainder)
  // holds, at most `max_ticks`; returns how many ran. A game that falls
  // further behind than that (a hitch, a breakpoint) loses the rest of the
  // backlog rather than spiralling: dropped_ticks() counts those ticks.
  int advance(double elapsed_s, int max_ticks = 10);
  long long dropped_ticks() const { return dropped_ticks_; }
  // The fraction of a tick carried over, in [0, 1): for interpolated rendering.
  double interpolation_alpha() const { return remainder_s_ / tick_s_; }

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
  btMultiBodyDynamicsWorld* world_ = nullptr;
  PreTickHub hub_;
  double tick_s_;
  double remainder_s_ = 0.0;
  long long ticks_ = 0;
  long long dropped_ticks_ = 0;
};

}  // namespace pdtrack
