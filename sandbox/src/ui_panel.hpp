#pragma once
// The Dear ImGui panel (clip picker, method, beta, gains, reference frame,
// scale, push size, live error plots, the paper's mean/max table) and the
// help panel (H). The panel only reads: every change made in it comes back
// as a Command, which the application performs as it does a key's.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "actions.hpp"
#include "simulation.hpp"

namespace sandbox {

class Window;

struct ViewToggles {
  bool help = false, panel = true, targets = false;
  bool simulated = true, desired = true, shadows = true, follow = true;
  bool paused = false;
  float push_impulse_ns = 40.0f;
};

struct ClipEntry {
  std::filesystem::path file;
  std::string label;
};

struct PanelContext {
  std::span<const ClipEntry> clips;
  int current_clip = 0;
  std::string clip_error;    // the last load failure, shown in the panel
  std::string last_capture;  // the last F12 file
  std::span<const double> kp_choices;
  double frames_per_s = 0;
  double fixed_step_s = 0;  // > 0: a fixed time per frame (bounded run), real time does not apply
};

struct PanelOutput {
  std::vector<Command> commands;  // in the order the controls were used
  double panel_right_px = 0;      // where the panel ends (0 when hidden)
};

// The method as the panel reports it, read from the tracker's live options
// (the status lines of scripted runs print the same).
std::string reported_method(const Simulation& simulation);

class UiPanel {
 public:
  explicit UiPanel(Window& window);  // after the window's own callbacks: ImGui chains to them
  ~UiPanel();
  UiPanel(const UiPanel&) = delete;
  UiPanel& operator=(const UiPanel&) = delete;

  void begin_frame();
  PanelOutput draw(const Simulation& simulation, const ViewToggles& view, const PanelContext& context);
  void end_frame();  // renders onto the window's framebuffer

 private:
  void draw_help(const ViewToggles& view, std::vector<Command>& commands);
  std::vector<float> plot_buffer_;
};

}  // namespace sandbox
