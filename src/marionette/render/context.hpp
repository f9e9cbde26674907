#pragma once
// An OpenGL 3.3 core context without a window, for rendering into framebuffers on a server, in CI or on a
// desktop.
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace marionette {

enum class ContextKind {
  EglDevice,       // a GPU's EGL device (EGL_EXT_device_enumeration): NVIDIA or Mesa, no display server
  EglSurfaceless,  // Mesa's surfaceless platform (EGL_MESA_platform_surfaceless), llvmpipe on a CPU
  GlfwHidden,      // a hidden GLFW window, where a display exists
};

std::string_view context_kind_name(ContextKind kind);  // "egl-device", "egl-surfaceless", "glfw"
std::optional<ContextKind> parse_context_kind(std::string_view name);

class HeadlessContext {
 public:
  // The first kind that gives a 3.3 core context, in the order above, or only `kind`. The context is current
  // on the calling thread until destroyed. Throws std::runtime_error saying why each kind failed.
  explicit HeadlessContext(std::optional<ContextKind> kind = std::nullopt);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  ContextKind kind() const;
  // "egl-surfaceless: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6"
  std::string description() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace marionette
