#include "gl_debug.hpp"

#include <epoxy/gl.h>

#include <cstdio>

namespace sandbox {

struct GlDebugThunk {
  static void GLAPIENTRY on_message(GLenum, GLenum type, GLuint id, GLenum severity, GLsizei, const GLchar* text,
                                   const void* user) {
    auto* self = static_cast<GlErrorCheck*>(const_cast<void*>(user));
    // Errors and undefined behaviour fail the check; performance hints and
    // notifications from the driver do not.
    const bool fatal = type == GL_DEBUG_TYPE_ERROR || type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR ||
                       type == GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR || severity == GL_DEBUG_SEVERITY_HIGH;
    if (!fatal) return;
    char line[600];
    std::snprintf(line, sizeof line, "debug output (id %u): %s", id, text);
    self->report(line);
  }
};

GlErrorCheck::GlErrorCheck(bool enabled) : enabled_(enabled) {
  if (!enabled_) return;
  GLint flags = 0;
  glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
  if ((epoxy_gl_version() >= 43 || epoxy_has_gl_extension("GL_KHR_debug")) && (flags & GL_CONTEXT_FLAG_DEBUG_BIT)) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);  // the message arrives inside the call that caused it
    glDebugMessageCallback(&GlDebugThunk::on_message, this);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
    debug_output_ = true;
  }
  std::fprintf(stderr, "pdtrack-sandbox: GL checks on (%s), GL %s, %s\n",
               debug_output_ ? "debug output + glGetError" : "glGetError only",
               reinterpret_cast<const char*>(glGetString(GL_VERSION)),
               reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
}

GlErrorCheck::~GlErrorCheck() {
  if (debug_output_) glDebugMessageCallback(nullptr, nullptr);
}

void GlErrorCheck::report(const char* what) {
  ++errors_;
  if (errors_ <= 20) std::fprintf(stderr, "pdtrack-sandbox: GL error in frame %lld: %s\n", frame_, what);
}

void GlErrorCheck::end_frame(long long frame) {
  if (!enabled_) return;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    char line[64];
    std::snprintf(line, sizeof line, "glGetError 0x%04x", e);
    report(line);
  }
  frame_ = frame + 1;
}

}  // namespace sandbox
