#pragma once
// The ODE-style hook: callbacks run before every internal fixed step of a
// Bullet world, where controllers compute and apply their forces.
//
// A game that owns its btDynamicsWorld installs a hub on it (install_on);
// PhysicsWorld (physics_world.hpp) does that for the worlds it makes.
#include <functional>
#include <vector>

class btDynamicsWorld;

namespace pdtrack {

class PreTickHub {
 public:
  using Callback = std::function<void(double step_s)>;

  // Registers a callback; the handle removes it. Callbacks run in the order added.
  int add(Callback callback);
  void remove(int handle);

  // Makes `world` call run() before each internal step (replaces the world's
  // internal pre-tick callback; a game with its own can call run() from it).
  void install_on(btDynamicsWorld& world);

  void run(double step_s);

 private:
  struct Entry {
    int handle;
    Callback callback;
  };
  std::vector<Entry> entries_;
  int next_handle_ = 1;
};

}  // namespace pdtrack
