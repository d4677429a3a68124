#include "ui/gfx/shader_program.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "core/util/error.h"
#include "egonav_shaders.h"

namespace egonav::ui {

std::string ShaderSource(const std::string& name) {
  if (const char* dir = std::getenv("EGONAV_SHADERS"); dir && *dir) {
    const std::filesystem::path path = std::filesystem::path(dir) / name;
    std::ifstream in(path);
    if (!in) throw Error("shader", path.string(), "cannot be read ($EGONAV_SHADERS is set)");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  for (const auto& f : embedded::kShaderFiles)
    if (name == f.name) return f.source;
  throw Error("shader", name, "is not among the shaders embedded from shaders/");
}

bool HasGl33() {
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  while (glGetError() != GL_NO_ERROR) {}  // pre-3.0 contexts reject the query
  return major > 3 || (major == 3 && minor >= 3);
}

namespace {

GLuint Compile(GLenum type, const std::string& file) {
  const std::string src = ShaderSource(file);
  const char* text = src.c_str();
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw Error("shader", file, std::string("does not compile: ") + log);
  }
  return shader;
}

}  // namespace

ShaderProgram ShaderProgram::FromFiles(const std::string& vertex_file, const std::string& fragment_file) {
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex_file);
  GLuint fs = 0;
  try {
    fs = Compile(GL_FRAGMENT_SHADER, fragment_file);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  ShaderProgram p;
  p.id_ = glCreateProgram();
  glAttachShader(p.id_, vs);
  glAttachShader(p.id_, fs);
  glLinkProgram(p.id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p.id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(p.id_, sizeof(log), nullptr, log);
    throw Error("shader", vertex_file + " + " + fragment_file, std::string("does not link: ") + log);
  }
  return p;
}

ShaderProgram::~ShaderProgram() {
  if (id_) glDeleteProgram(id_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept : id_(std::exchange(other.id_, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteProgram(id_);
    id_ = std::exchange(other.id_, 0);
  }
  return *this;
}

}  // namespace egonav::ui
