#include "pdtrack/pre_tick_hub.hpp"

#include <BulletDynamics/Dynamics/btDynamicsWorld.h>

#include <vector>

namespace pdtrack {
namespace {

void dispatch(btDynamicsWorld* world, btScalar step_s) {
  static_cast<PreTickHub*>(world->getWorldUserInfo())->run(step_s);
}

}  // namespace

int PreTickHub::add(Callback callback, TickPhase phase) {
  entries_.push_back(std::make_unique<Entry>(Entry{next_handle_, phase, std::move(callback)}));
  return next_handle_++;
}

void PreTickHub::remove(int handle) {
  if (running_) {
    for (auto& e : entries_)
      if (e->handle == handle) e->removed = true;
    return;
  }
  std::erase_if(entries_, [&](const auto& e) { return e->handle == handle; });
}

void PreTickHub::install_on(btDynamicsWorld& world) { world.setInternalTickCallback(dispatch, this, true); }

void PreTickHub::run(double step_s) {
  struct Running {  // also when a callback throws
    PreTickHub& hub;
    explicit Running(PreTickHub& h) : hub(h) { hub.running_ = true; }
    ~Running() {
      hub.running_ = false;
      std::erase_if(hub.entries_, [](const auto& e) { return e->removed; });
    }
  } running(*this);
  // By index, up to the entries there were when the tick began.
  const size_t count = entries_.size();
  for (TickPhase phase : {TickPhase::clear_forces, TickPhase::apply_forces})
    for (size_t k = 0; k < count; ++k) {
      Entry& e = *entries_[k];
      if (e.phase == phase && !e.removed) e.callback(step_s);
    }
}

}  // namespace pdtrack
