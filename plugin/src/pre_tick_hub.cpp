#include "pdtrack/pre_tick_hub.hpp"

#include <BulletDynamics/Dynamics/btDynamicsWorld.h>

#include <algorithm>

namespace pdtrack {
namespace {

void dispatch(btDynamicsWorld* world, btScalar step_s) {
  static_cast<PreTickHub*>(world->getWorldUserInfo())->run(step_s);
}

}  // namespace

int PreTickHub::add(Callback callback) {
  entries_.push_back({next_handle_, std::move(callback)});
  return next_handle_++;
}

void PreTickHub::remove(int handle) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.handle == handle; }),
                 entries_.end());
}

void PreTickHub::install_on(btDynamicsWorld& world) { world.setInternalTickCallback(dispatch, this, true); }

void PreTickHub::run(double step_s) {
  for (auto& e : entries_) e.callback(step_s);
}

}  // namespace pdtrack
