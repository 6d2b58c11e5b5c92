#include "input.hpp"

#include <GLFW/glfw3.h>

#include <cmath>

#include "throwing.hpp"

namespace sandbox {

std::span<const KeyBinding> key_bindings() {
  static const KeyBinding table[] = {
      {GLFW_KEY_H, Action::toggle_help, "H", "show / hide this help"},
      {GLFW_KEY_1, Action::method_local, "1", "Local Space error"},
      {GLFW_KEY_2, Action::method_world, "2", "World Space error"},
      {GLFW_KEY_3, Action::method_lincomp, "3", "Linear Compensation error"},
      {GLFW_KEY_4, Action::method_ffcomp, "4", "feed-forward compensation (World error on theta*)"},
      {GLFW_KEY_LEFT_BRACKET, Action::beta_down, "[", "beta - 0.1 (both compensations)"},
      {GLFW_KEY_RIGHT_BRACKET, Action::beta_up, "]", "beta + 0.1"},
      {GLFW_KEY_S, Action::toggle_scale, "S", "model scale 1.0 <-> 1.1 (rebuilds the character)"},
      {GLFW_KEY_SPACE, Action::toggle_pause, "Space", "pause / run"},
      {GLFW_KEY_PERIOD, Action::single_tick, ".", "one physics tick (10 ms)"},
      {GLFW_KEY_R, Action::restart, "R", "restart the clip"},
      {GLFW_KEY_N, Action::next_clip, "N", "next clip"},
      {GLFW_KEY_P, Action::previous_clip, "P", "previous clip"},
      {GLFW_KEY_G, Action::cycle_gains, "G", "cycle the gains kp (kv = 2 sqrt kp)"},
      {GLFW_KEY_F12, Action::save_exr, "F12", "save the frame as OpenEXR (colour + depth)"},
      {GLFW_KEY_T, Action::toggle_targets, "T", "show Linear Compensation targets z_i, theta'_i"},
      {GLFW_KEY_C, Action::toggle_contact, "C", "contact mode on / off (off: the paper's isolated character)"},
      {GLFW_KEY_A, Action::toggle_contact_aware, "A", "contact-aware controller on / off (the ground carries the body)"},
      {GLFW_KEY_F, Action::toggle_plant_feet, "F", "planted feet on / off (the desired feet held on the floor)"},
      {GLFW_KEY_B, Action::throw_ball, "B", "throw a ball from the camera at the centre of the view"},
      {GLFW_KEY_X, Action::drop_box, "X", "drop a box on the character"},
      {GLFW_KEY_K, Action::clear_props, "K", "remove the balls and boxes"},
      {GLFW_KEY_O, Action::toggle_contact_points, "O", "show contact points and normals"},
      {GLFW_KEY_U, Action::cycle_root_mode, "U", "root: full -> limited -> free (docs/recovery.md)"},
      {GLFW_KEY_MINUS, Action::root_budget_down, "-", "limited root's moment budget - 0.05 m g x 1 m"},
      {GLFW_KEY_EQUAL, Action::root_budget_up, "=", "limited root's moment budget + 0.05 m g x 1 m"},
      {GLFW_KEY_9, Action::muscles_down, "9", "every joint's muscle strength - 0.1"},
      {GLFW_KEY_0, Action::muscles_up, "0", "every joint's muscle strength + 0.1"},
      {GLFW_KEY_D, Action::kill, "D", "kill: limp, until revived"},
      {GLFW_KEY_V, Action::revive, "V", "revive: get up from where it lies"},
      {GLFW_KEY_L, Action::toggle_collision_shapes, "L", "draw the character's collision shapes (contact mode)"},
      {GLFW_KEY_TAB, Action::toggle_panel, "Tab", "show / hide the panel"},
      {GLFW_KEY_HOME, Action::reset_camera, "Home", "reset the camera"},
      {GLFW_KEY_M, Action::toggle_skin, "M", "a rig's skinned mesh <-> the solids"},
      {GLFW_KEY_ESCAPE, Action::quit, "Esc", "quit"},
  };
  return table;
}

void Input::on_key(int glfw_key, int) {
  for (const KeyBinding& b : key_bindings())
    if (b.glfw_key == glfw_key) {
      controls_.perform({b.action});
      return;
    }
}

void Input::on_mouse_button(int button, bool pressed, double x, double y) {
  if (pressed) {
    drag_ = button == GLFW_MOUSE_BUTTON_LEFT ? Drag::orbit : button == GLFW_MOUSE_BUTTON_RIGHT ? Drag::throw_ball : Drag::pan;
    last_x_ = press_x_ = x;
    last_y_ = press_y_ = y;
    moved_ = false;
    if (drag_ == Drag::throw_ball) throw_drag_ = {true, x, y, x, y, 0.0};
    return;
  }
  // A left press and release within a few pixels is a click, not an orbit.
  if (drag_ == Drag::orbit && button == GLFW_MOUSE_BUTTON_LEFT && !moved_) controls_.click(x, y);
  if (drag_ == Drag::throw_ball && button == GLFW_MOUSE_BUTTON_RIGHT) {
    on_cursor(x, y);
    controls_.throw_at(press_x_, press_y_, moved_ ? throw_drag_.speed_m_s : 0.0);
    throw_drag_ = {};
  }
  drag_ = Drag::none;
}

void Input::on_cursor(double x, double y) {
  const double dx = x - last_x_, dy = y - last_y_;
  last_x_ = x;
  last_y_ = y;
  if (drag_ == Drag::none) return;
  const double dragged_px = std::hypot(x - press_x_, y - press_y_);
  if (dragged_px > 4.0) moved_ = true;
  if (!moved_) return;
  if (drag_ == Drag::throw_ball) {
    throw_drag_.to_x_px = x;
    throw_drag_.to_y_px = y;
    throw_drag_.speed_m_s = throw_speed_from_drag(dragged_px);
  } else if (drag_ == Drag::orbit) {
    camera_.orbit(dx, dy);
  } else {
    int w = 0, h = 0;
    window_.window_size(w, h);
    camera_.pan(dx, dy, double(h));
  }
}

void Input::on_scroll(double steps) { camera_.zoom(steps); }

void Input::on_drop(const std::vector<std::filesystem::path>& files) { controls_.add_clips(files); }

}  // namespace sandbox
