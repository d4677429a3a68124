// GLSL programs from the files in shaders/. The sources are embedded at build
// time (shaders/embed_shaders.cmake); setting $EGONAV_SHADERS to a folder
// makes the app read the files from there instead, to iterate on them without
// rebuilding.
//
//   ShaderProgram overlay = ShaderProgram::FromFiles("overlay.vert", "overlay_point.frag");
//   glUseProgram(overlay.id()); glUniform2f(overlay.Uniform("u_image_size_px"), w, h);
#pragma once

#include <string>

#include "ui/gfx/gl.h"

namespace egonav::ui {

// The source of shaders/<name>: from $EGONAV_SHADERS when set, else the copy
// embedded at build time. Throws Error naming the file when neither has it.
std::string ShaderSource(const std::string& name);

// True when the current context is OpenGL 3.3 or newer (what the shaders need).
bool HasGl33();

class ShaderProgram {
 public:
  ShaderProgram() = default;
  // Compiles and links; throws Error naming the file and quoting the driver's log.
  static ShaderProgram FromFiles(const std::string& vertex_file, const std::string& fragment_file);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& other) noexcept;
  ShaderProgram& operator=(ShaderProgram&& other) noexcept;

  GLuint id() const { return id_; }
  GLint Uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

}  // namespace egonav::ui
