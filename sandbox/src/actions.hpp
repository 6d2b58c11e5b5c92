#pragma once
// Everything the user can do to the sandbox, whatever it comes from: a key
// (the binding table in input.cpp), a scripted key (--keys, through the same
// table) or the panel all become a Command, and App::perform is the one
// place that carries Commands out.
#include "pdtrack/settings.hpp"

namespace sandbox {

enum class Action {
  // Bound to keys (input.cpp's table; the help panel lists it).
  toggle_help,
  method_local,
  method_world,
  method_lincomp,
  method_ffcomp,
  beta_down,
  beta_up,
  toggle_scale,
  toggle_pause,
  single_tick,
  restart,
  next_clip,
  previous_clip,
  cycle_gains,
  save_exr,
  toggle_targets,
  toggle_panel,
  toggle_skin,  // a rig's skinned mesh <-> the solids
  reset_camera,
  toggle_contact,        // contact mode on / off (rebuilds the tracker)
  toggle_contact_aware,  // the contact-aware controller on / off (live)
  toggle_plant_feet,     // contact mode's planted feet on / off (rebuilds the tracker)
  throw_ball,            // at the centre of the view, at the panel's speed
  drop_box,              // above the character's shoulders
  clear_props,
  toggle_contact_points, // draw the contact points and normals
  cycle_root_mode,       // full -> limited -> free -> full (pdtrack::RootMode)
  root_budget_down,      // the limited root's moment budget -/+ 0.05 m g x 1 m
  root_budget_up,
  muscles_down,          // every joint's muscle strength -/+ 0.1 (MuscleStrength::per_body)
  muscles_up,
  kill,                  // Tracker::kill: dead (limp) until revived
  revive,                // Tracker::revive: recovering, from where it lies
  toggle_collision_shapes,  // draw the simulated character as its collision shapes
  quit,
  // The panel's controls that set a value (Command::value).
  set_beta,            // beta in [0, 1]
  set_kp,              // kp, kv = 2 sqrt(kp)
  set_reference,       // a pdtrack::ReferenceFrame, as a number
  select_clip,         // the clip's index
  set_push_impulse,    // N s
  set_throw_speed,     // m/s
  set_ball_mass,       // kg
  reset_stats,
  toggle_simulated,
  toggle_desired,
  toggle_shadows,
  toggle_follow,
  set_root_mode,          // a pdtrack::RootMode, as a number
  set_root_force_budget,  // the limited root's force budget, fraction of m g
  set_root_moment_budget, // its moment budget, fraction of m g x 1 m
  set_muscle_strength,    // in [0, 1]: every joint (Command::body < 0) or Command::body's
};

struct Command {
  Action action;
  double value = 0;  // for the set_* and select_clip actions
  int body = -1;     // set_muscle_strength: the body (< 0: every joint)
};

// The key's action that selects `method` (1, 2, 3, 4).
inline Action method_action(pdtrack::ErrorMethod method) {
  switch (method) {
    case pdtrack::ErrorMethod::local: return Action::method_local;
    case pdtrack::ErrorMethod::world: return Action::method_world;
    case pdtrack::ErrorMethod::linear_compensation: return Action::method_lincomp;
    case pdtrack::ErrorMethod::feedforward_compensation: return Action::method_ffcomp;
  }
  return Action::method_local;
}

}  // namespace sandbox
