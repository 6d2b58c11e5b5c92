#pragma once
// The GLFW window and its OpenGL 3.3 core context (functions through
// libepoxy). GLFW's C callbacks reach this object through the window's user
// pointer -- the only global state GLFW requires -- and go on to an InputSink.
#include <filesystem>
#include <string>
#include <vector>

struct GLFWwindow;

namespace sandbox {

class InputSink {
 public:
  virtual ~InputSink() = default;
  virtual void on_key(int glfw_key, int mods) = 0;  // presses and repeats
  virtual void on_mouse_button(int button, bool pressed, double x_px, double y_px) = 0;
  virtual void on_cursor(double x_px, double y_px) = 0;
  virtual void on_scroll(double steps) = 0;
  virtual void on_drop(const std::vector<std::filesystem::path>& files) = 0;
};

struct WindowSettings {
  int width = 1280, height = 720;
  std::string title = "pdtrack sandbox";
  bool debug_context = false;  // for GL debug output (--check-gl)
  bool vsync = true;
};

class Window {
 public:
  explicit Window(const WindowSettings& settings);  // throws std::runtime_error
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  void set_sink(InputSink* sink) { sink_ = sink; }
  // Set once the UI is up: events the UI wants are not forwarded to the sink.
  void set_ui_captures_input(bool (*wants_mouse)(), bool (*wants_keyboard)());

  bool should_close() const;
  void request_close();
  void poll_events();
  void swap_buffers();
  void framebuffer_size(int& width_px, int& height_px) const;
  void window_size(int& width, int& height) const;  // screen coordinates (cursor positions)

 private:
  static Window& of(GLFWwindow* w);
  GLFWwindow* window_ = nullptr;
  InputSink* sink_ = nullptr;
  bool (*ui_wants_mouse_)() = nullptr;
  bool (*ui_wants_keyboard_)() = nullptr;
};

}  // namespace sandbox
