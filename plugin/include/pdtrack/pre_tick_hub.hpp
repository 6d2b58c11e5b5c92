#pragma once
// The ODE-style hook: callbacks run before every internal fixed step of a
// Bullet world, where controllers compute and apply their forces.
//
// A game that owns its btDynamicsWorld installs a hub on it (install_on);
// PhysicsWorld (physics_world.hpp) does that for the worlds it makes.
#include <functional>
#include <memory>
#include <vector>

class btDynamicsWorld;

namespace pdtrack {

// Before each step the hub runs its clear_forces callbacks, then its
// apply_forces ones, each group in the order added. A tracker resets its
// character's forces (to gravity) in the first group and applies its
// torques in the second, so a game's force callback (apply_forces, the
// default) is never wiped out, whether it was added before or after the
// tracker.
enum class TickPhase { clear_forces, apply_forces };

class PreTickHub {
 public:
  using Callback = std::function<void(double step_s)>;

  // Registers a callback; the handle removes it. A callback may add or
  // remove callbacks while the hub runs: removed ones do not run again (not
  // even later in the same tick), added ones run from the next tick.
  int add(Callback callback, TickPhase phase = TickPhase::apply_forces);
  void remove(int handle);

  // Makes `world` call run() before each internal step (replaces the world's
  // internal pre-tick callback; a game with its own can call run() from it).
  void install_on(btDynamicsWorld& world);

  void run(double step_s);

 private:
  struct Entry {
    int handle;
    TickPhase phase;
    Callback callback;
    bool removed = false;  // removed while the hub ran: erased when it ends
  };
  // Held by pointer, so that a callback that adds another (reallocating the
  // vector) or removes itself is never moved or destroyed while it runs.
  std::vector<std::unique_ptr<Entry>> entries_;
  int next_handle_ = 1;
  bool running_ = false;
};

}  // namespace pdtrack
