#pragma once
// Which of the character's bodies may collide with each other, and why
// (docs/contacts.md). Decided once per prepared motion, from the clip:
//  1. parent-child pairs never (a joint's two bodies touch by construction);
//  2. pairs whose shapes overlap in the rest pose never (the shapes meet
//     where the body model's solids meet, e.g. round the shoulders);
//  3. pairs that the clip's desired motion itself brings into penetration
//     deeper than ContactSettings::scan_tolerance_m, for that clip: the
//     animation moves through them (forearms across the trunk), and a
//     tracker that collided them would fight the motion it must follow;
//  4. then the user's per-pair overrides.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "model/collision_geometry.hpp"
#include "pdtrack/contact.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

class SelfCollisionTable {
 public:
  SelfCollisionTable() = default;
  explicit SelfCollisionTable(std::vector<PairVerdict> pairs, int body_count);

  // Every pair a < b, in order (0,1), (0,2), ..., (1,2), ...
  std::span<const PairVerdict> pairs() const { return pairs_; }
  const PairVerdict& pair(int a, int b) const;
  bool collides(int a, int b) const { return a != b && ((mask_[static_cast<size_t>(a)] >> b) & 1u) != 0; }
  // Bit j set when body j may collide with `body`.
  std::uint64_t mask(int body) const { return mask_[static_cast<size_t>(body)]; }
  int body_count() const { return static_cast<int>(mask_.size()); }
  int enabled_pairs() const;

 private:
  std::vector<PairVerdict> pairs_;
  std::vector<std::uint64_t> mask_;
};

// `rest`: the model's rest pose; desired_frame(n), n < frames: the desired
// motion's configurations (applied to `model`, the simulated one).
// self_collision off: every pair off (rule "off") but the user's enabled ones.
SelfCollisionTable self_collision_table(const Model& model, std::span<const CollisionGeometry> geometry,
                                        const State& rest, const std::function<const State&(int)>& desired_frame,
                                        int frames, const ContactSettings& settings);

}  // namespace pdtrack
