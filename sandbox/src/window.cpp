#include "window.hpp"

#include <epoxy/gl.h>
// After epoxy: GLFW must not pull in a GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <stdexcept>

namespace sandbox {

Window& Window::of(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }

Window::Window(const WindowSettings& s) {
  glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "pdtrack-sandbox: GLFW %d: %s\n", code, text); });
  if (!glfwInit()) throw std::runtime_error("cannot initialise GLFW (is there a display? see docs/sandbox.md for Xvfb)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, s.debug_context ? GLFW_TRUE : GLFW_FALSE);
  // Multisampling happens in the renderer's own framebuffer, so the window
  // needs no multisampled visual (Xvfb offers few).
  glfwWindowHint(GLFW_SAMPLES, 0);
  window_ = glfwCreateWindow(s.width, s.height, s.title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw std::runtime_error("cannot create an OpenGL 3.3 core window");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(s.vsync ? 1 : 0);
  glfwSetWindowUserPointer(window_, this);

  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    Window& self = of(w);
    if (action == GLFW_RELEASE || !self.sink_) return;
    if (self.ui_wants_keyboard_ && self.ui_wants_keyboard_()) return;
    self.sink_->on_key(key, mods);
  });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
    Window& self = of(w);
    if (!self.sink_) return;
    // A release always goes through, so that a drag that ends over the UI ends.
    if (action == GLFW_PRESS && self.ui_wants_mouse_ && self.ui_wants_mouse_()) return;
    double x = 0, y = 0;
    glfwGetCursorPos(w, &x, &y);
    self.sink_->on_mouse_button(button, action == GLFW_PRESS, x, y);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
    Window& self = of(w);
    if (self.sink_) self.sink_->on_cursor(x, y);
  });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) {
    Window& self = of(w);
    if (!self.sink_ || (self.ui_wants_mouse_ && self.ui_wants_mouse_())) return;
    self.sink_->on_scroll(dy);
  });
  glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
    Window& self = of(w);
    if (!self.sink_) return;
    std::vector<std::filesystem::path> files(paths, paths + count);
    self.sink_->on_drop(files);
  });
}

Window::~Window() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::set_ui_captures_input(bool (*wants_mouse)(), bool (*wants_keyboard)()) {
  ui_wants_mouse_ = wants_mouse;
  ui_wants_keyboard_ = wants_keyboard;
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }
void Window::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::poll_events() { glfwPollEvents(); }
void Window::swap_buffers() { glfwSwapBuffers(window_); }
void Window::framebuffer_size(int& w, int& h) const { glfwGetFramebufferSize(window_, &w, &h); }
void Window::window_size(int& w, int& h) const { glfwGetWindowSize(window_, &w, &h); }

}  // namespace sandbox
