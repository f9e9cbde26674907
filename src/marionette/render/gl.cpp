#include "marionette/render/gl.hpp"

#include <string>

#include <fmt/format.h>

namespace marionette::gl {

void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
void delete_query(GLuint id) { glDeleteQueries(1, &id); }
void delete_program(GLuint id) { glDeleteProgram(id); }

namespace {

template <class Make>
GLuint generate(Make make) {
  GLuint id = 0;
  make(1, &id);
  return id;
}

std::string shader_log(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(length), '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return log;
}

std::string program_log(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(length), '\0');
  glGetProgramInfoLog(program, length, nullptr, log.data());
  return log;
}

GLuint compile(std::string_view program, GLenum kind, std::string_view source) {
  const GLuint shader = glCreateShader(kind);
  const char* text = source.data();
  const auto length = static_cast<GLint>(source.size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = shader_log(shader);
    glDeleteShader(shader);
    throw Error(fmt::format("{} {} shader: {}", program, kind == GL_VERTEX_SHADER ? "vertex" : "fragment", log));
  }
  return shader;
}

}  // namespace

Buffer make_buffer() { return Buffer(generate(glGenBuffers)); }
VertexArray make_vertex_array() { return VertexArray(generate(glGenVertexArrays)); }
Texture make_texture() { return Texture(generate(glGenTextures)); }
Framebuffer make_framebuffer() { return Framebuffer(generate(glGenFramebuffers)); }
Renderbuffer make_renderbuffer() { return Renderbuffer(generate(glGenRenderbuffers)); }
Query make_query() { return Query(generate(glGenQueries)); }

Program link_program(std::string_view name, std::string_view vertex, std::string_view fragment,
                     std::span<const char* const> feedback) {
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex);
  GLuint fs = 0;
  try {
    fs = compile(name, GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  Program program(glCreateProgram());
  glAttachShader(program.get(), vs);
  glAttachShader(program.get(), fs);
  if (!feedback.empty())
    glTransformFeedbackVaryings(program.get(), static_cast<GLsizei>(feedback.size()), feedback.data(),
                                GL_INTERLEAVED_ATTRIBS);
  glLinkProgram(program.get());
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) throw Error(fmt::format("{} program: {}", name, program_log(program.get())));
  return program;
}

bool software_renderer() {
  const std::string_view renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return renderer.find("llvmpipe") != std::string_view::npos || renderer.find("softpipe") != std::string_view::npos;
}

GLint uniform(const Program& program, const char* name) {
  const GLint location = glGetUniformLocation(program.get(), name);
  if (location < 0) throw Error(fmt::format("shader uniform {} not found (unused uniforms are removed)", name));
  return location;
}

}  // namespace marionette::gl
