#pragma once
// Owning handles for OpenGL objects, and shader programs built from GLSL sources. Functions come through
// libepoxy, which dispatches to GLX or EGL, whichever context is current.
#include <span>
#include <stdexcept>
#include <string_view>
#include <utility>

#include <epoxy/gl.h>

namespace marionette {

// A rectangle of a framebuffer in pixels, from the lower left as OpenGL counts (or of a window, from its top
// left, where the app says so).
struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;
  float aspect() const { return static_cast<float>(width) / static_cast<float>(height > 0 ? height : 1); }
};

namespace gl {

// A shader that does not compile or link; the message holds the driver's log.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void delete_buffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_texture(GLuint id);
void delete_framebuffer(GLuint id);
void delete_renderbuffer(GLuint id);
void delete_query(GLuint id);
void delete_program(GLuint id);

// One GL object name, deleted with the handle (while its context is current). Move-only.
template <void (*Delete)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  GLuint get() const { return id_; }
  void reset() {
    if (id_ != 0) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

using Buffer = Handle<delete_buffer>;
using VertexArray = Handle<delete_vertex_array>;
using Texture = Handle<delete_texture>;
using Framebuffer = Handle<delete_framebuffer>;
using Renderbuffer = Handle<delete_renderbuffer>;
using Query = Handle<delete_query>;
using Program = Handle<delete_program>;

Buffer make_buffer();
VertexArray make_vertex_array();
Texture make_texture();
Framebuffer make_framebuffer();
Renderbuffer make_renderbuffer();
Query make_query();

// Compiles and links; `feedback` names vertex outputs that transform feedback captures, interleaved.
// Throws Error with the log.
Program link_program(std::string_view name, std::string_view vertex, std::string_view fragment,
                     std::span<const char* const> feedback = {});

// Whether the current context draws on the CPU (Mesa's llvmpipe or softpipe), where multisampling costs more
// than the rest of a frame.
bool software_renderer();

// The location of a uniform the program must have (Error otherwise: a renamed uniform fails loudly).
GLint uniform(const Program& program, const char* name);

}  // namespace gl
}  // namespace marionette
