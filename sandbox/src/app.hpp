#pragma once
// The sandbox application: owns the window, renderer, UI and simulation, and
// runs the game loop -- fixed 100 Hz physics ticks through
// pdtrack::PhysicsWorld::advance, rendering once per display frame with the
// poses interpolated between the last two ticks (docs/sandbox.md).
#include <memory>
#include <string>
#include <vector>

#include "camera.hpp"
#include "gl_debug.hpp"
#include "input.hpp"
#include "key_script.hpp"
#include "meshes.hpp"
#include "options.hpp"
#include "renderer.hpp"
#include "simulation.hpp"
#include "ui_panel.hpp"
#include "window.hpp"

namespace sandbox {

class App final : public Controls {
 public:
  explicit App(const Options& options);  // throws std::runtime_error (no display, no loadable clip)
  ~App() override;
  // The loop; returns the process exit code.
  int run();

  // The one dispatch: keys, scripted keys and the panel all end here.
  void perform(const Command& command) override;
  void click(double x_px, double y_px) override;
  void throw_at(double x_px, double y_px, double speed_m_s) override;
  void add_clips(const std::vector<std::filesystem::path>& files) override;

 private:
  bool select_clip(int index);  // false (and clip_error_ set) if it does not load
  void character_changed();     // the tracker was rebuilt: new models, new meshes
  void use_clip(LoadedClip clip);  // its rig (or none) for the skinned mesh
  void set_scale(double scale);  // rebuilds the tracker at the same clip frame
  void render_frame(double elapsed_s);
  // A ball from just in front of the eye, aimed (throwing.hpp) at the first
  // thing along `ray`: the simulated character, else the floor, else a point 10 m out.
  void throw_along(const Ray& ray, double speed_m_s, const char* how);
  void print_hits();
  void print_state_changes();
  FloorPlane floor() const;
  void save_exr();
  void print_status(const std::string& event) const;

  Options options_;
  RigCache rigs_;
  std::shared_ptr<const pdtrack::Rig> character_;  // --character: the rig every other clip drives
  std::shared_ptr<const pdtrack::Rig> rig_;        // the current clip's rig (its own, or character_), or none
  int rig_animation_ = -1;                         // the rig's animation the clip is (-1: another clip)
  pdtrack::RigPose rig_pose_;
  std::vector<ClipEntry> clips_;
  int current_clip_ = 0;
  std::string clip_error_, last_capture_;

  // Construction order matters: the GL context first, the UI after the
  // window's callbacks are installed.
  Window window_;
  GlErrorCheck gl_check_;
  Renderer renderer_;
  UiPanel ui_;
  OrbitCamera camera_;
  Input input_;
  ViewToggles view_;
  std::unique_ptr<Simulation> sim_;
  std::vector<Mesh> simulated_meshes_, desired_meshes_;  // also the picker's
  std::vector<pdtrack::BodyPose> simulated_poses_, desired_poses_;
  std::vector<PropDraw> prop_draws_;

  void deliver_scripted_events();

  std::vector<ScriptedKey> script_;
  std::vector<ScriptedClick> clicks_;
  std::vector<ScriptedDrag> drags_;
  std::vector<ScriptedDrop> drops_;
  size_t next_scripted_ = 0, next_click_ = 0, next_drag_ = 0, next_drop_ = 0;
  long long frame_ = 0;
  bool quit_ = false, exr_pending_ = false, camera_snapped_ = false;
  int pushed_body_ = -1;
  double frames_per_s_ = 0;
  bool reported_slow_ = false;
};

}  // namespace sandbox
