#pragma once
// What keys and the mouse do. One table binds keys to actions (the help
// panel lists the same table); real and scripted key presses both enter
// through on_key and reach the application as Commands (actions.hpp).
// Mouse: left drag orbits, middle drag pans, the wheel zooms, a left click
// without a drag pushes the body under the cursor, a right drag throws a
// ball at the point where it was pressed, faster the longer the drag (a
// right click: at the panel's speed).
#include <filesystem>
#include <span>
#include <vector>

#include "actions.hpp"
#include "camera.hpp"
#include "window.hpp"

namespace sandbox {

struct KeyBinding {
  int glfw_key;
  Action action;
  const char* key_label;
  const char* description;
};

std::span<const KeyBinding> key_bindings();

// What the input drives: the sandbox application.
class Controls {
 public:
  virtual ~Controls() = default;
  virtual void perform(const Command& command) = 0;
  virtual void click(double x_px, double y_px) = 0;  // window coordinates, origin top-left
  // A ball at the point under (x, y); speed_m_s <= 0: the panel's speed.
  virtual void throw_at(double x_px, double y_px, double speed_m_s) = 0;
  virtual void add_clips(const std::vector<std::filesystem::path>& files) = 0;
};

// A right drag in progress (drawn by the panel: the line and its speed).
struct ThrowDrag {
  bool active = false;
  double from_x_px = 0, from_y_px = 0, to_x_px = 0, to_y_px = 0;
  double speed_m_s = 0;  // 0 while it is still a click
};

class Input final : public InputSink {
 public:
  Input(Controls& controls, OrbitCamera& camera, const Window& window) : controls_(controls), camera_(camera), window_(window) {}

  void on_key(int glfw_key, int mods) override;
  void on_mouse_button(int button, bool pressed, double x_px, double y_px) override;
  void on_cursor(double x_px, double y_px) override;
  void on_scroll(double steps) override;
  void on_drop(const std::vector<std::filesystem::path>& files) override;
  const ThrowDrag& throw_drag() const { return throw_drag_; }

 private:
  enum class Drag { none, orbit, pan, throw_ball };
  Controls& controls_;
  OrbitCamera& camera_;
  const Window& window_;
  Drag drag_ = Drag::none;
  double last_x_ = 0, last_y_ = 0, press_x_ = 0, press_y_ = 0;
  bool moved_ = false;
  ThrowDrag throw_drag_;
};

}  // namespace sandbox
