#pragma once
// GL error checking for --check-gl: the debug output (KHR_debug, core in GL
// 4.3, which Mesa's llvmpipe has) where the context offers it, and
// glGetError after every frame everywhere.
namespace sandbox {

class GlErrorCheck {
 public:
  // Installs the debug callback if available; the context must be current.
  explicit GlErrorCheck(bool enabled);
  ~GlErrorCheck();
  GlErrorCheck(const GlErrorCheck&) = delete;
  GlErrorCheck& operator=(const GlErrorCheck&) = delete;

  // Drains glGetError; call once per frame.
  void end_frame(long long frame);
  int errors() const { return errors_; }
  bool enabled() const { return enabled_; }
  bool has_debug_output() const { return debug_output_; }

 private:
  void report(const char* what);
  bool enabled_ = false, debug_output_ = false;
  int errors_ = 0;
  long long frame_ = 0;
  friend struct GlDebugThunk;
};

}  // namespace sandbox
