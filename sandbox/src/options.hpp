#pragma once
// The command line (CLI11): interactive by default; --frames N makes a
// bounded, deterministic run for tests and screenshots (docs/sandbox.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "simulation.hpp"

namespace sandbox {

struct Options {
  std::vector<std::filesystem::path> motions;  // clips (a rig: each of its animations) for the picker; none: the default motion
  std::filesystem::path character;             // a rig whose fitted character the other clips drive (its skinned mesh shows)
  bool solids = false;                         // start with the solids, not a rig's skinned mesh (M)
  int frames = 0;                              // 0: run until the window closes
  std::filesystem::path screenshot;            // PNG of the last frame (with --frames)
  bool screenshot_with_ui = false;
  SimulationSettings simulation;               // --method, --reference, --beta, --kp, --scale
  std::string keys;                            // scripted keys "2@50,3@100"
  std::string clicks;                          // scripted clicks "320:180@60"
  std::string drags;                           // scripted right drags "320:180-420:180@60" (throws)
  std::string drops;                           // scripted file drops "hero.x;b.bvh@40" (the drop callback's handler)
  int width = 1280, height = 720;
  std::filesystem::path data_dir;              // the project's data/ (default motion)
  std::filesystem::path getup_dir;             // the DeepMimic get-up clips' folder; none: a fallen character is lifted
  std::filesystem::path capture_dir = ".";     // where F12 writes
  bool check_gl = false;                       // fail (exit 3) on any GL error
  double frame_dt_s = 0;                       // simulated seconds per frame; 0: the wall clock (with --frames: one tick)
  bool wall_clock = false;                     // with --frames: still the wall clock (measures real time)
  bool hide_panel = false;
  bool show_targets = false;
  bool show_contacts = false;                  // contact points and normals (O)
  bool contacts_tab = false;                   // the panel opens on its contacts tab
  bool strength_tab = false;                   // ... or its strength tab (state, root, muscles)
  bool show_collision_shapes = false;          // the simulated character as its collision shapes (L)
  double throw_speed_m_s = 0;                  // B's and a right click's speed; 0: the default (throwing.hpp)
  double ball_mass_kg = 0;                     // the balls' mass; 0: the default (throwing.hpp)
  // The camera: yaw and pitch (degrees), distance (m), and the height above
  // the floor of the point it looks at; empty: the defaults (camera.hpp).
  std::string camera;
  bool hide_desired = false, hide_simulated = false;
  bool vsync = true;
};

// Parses argv; returns an exit code when the program should stop now
// (--help, a bad argument), else nullopt.
std::optional<int> parse_options(int argc, char** argv, Options& options);

}  // namespace sandbox
