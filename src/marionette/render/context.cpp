#include "marionette/render/context.hpp"

#include <array>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>

namespace marionette {

struct HeadlessContext::State {
  ContextKind kind = ContextKind::EglSurfaceless;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLFWwindow* window = nullptr;
};

namespace {

constexpr std::array kKinds = {ContextKind::EglDevice, ContextKind::EglSurfaceless, ContextKind::GlfwHidden};

bool has_extension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  for (std::string_view rest(list); !rest.empty();) {
    const std::size_t end = std::min(rest.find(' '), rest.size());
    if (rest.substr(0, end) == name) return true;
    rest.remove_prefix(std::min(end + 1, rest.size()));
  }
  return false;
}

// Initialises `display`, creates a 3.3 core context on it and makes it current with no surface. Returns
// why it failed, or an empty string.
std::string start_egl(EGLDisplay display, HeadlessContext::State& state) {
  if (display == EGL_NO_DISPLAY) return "no EGL display";
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE)
    return fmt::format("eglInitialize failed (0x{:x})", eglGetError());
  state.display = display;
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) return "the display has no desktop OpenGL";
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) return "no EGL_KHR_surfaceless_context";
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &configs) != EGL_TRUE || configs == 0) {
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) return "no EGL config for OpenGL";
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attributes[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  state.context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (state.context == EGL_NO_CONTEXT) return fmt::format("no OpenGL 3.3 core context (0x{:x})", eglGetError());
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, state.context) != EGL_TRUE)
    return fmt::format("eglMakeCurrent failed (0x{:x})", eglGetError());
  return {};
}

// The first GPU device: Mesa's software device is left to the surfaceless platform.
std::string start_egl_device(HeadlessContext::State& state) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_device_enumeration") || !has_extension(client, "EGL_EXT_platform_device"))
    return "no EGL_EXT_device_enumeration";
  std::array<EGLDeviceEXT, 16> devices{};
  EGLint count = 0;
  if (eglQueryDevicesEXT(static_cast<EGLint>(devices.size()), devices.data(), &count) != EGL_TRUE)
    return "eglQueryDevicesEXT failed";
  std::string why = "no GPU device";
  for (EGLint i = 0; i < count; ++i) {
    if (has_extension(eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software")) continue;
    why = start_egl(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), state);
    if (why.empty()) return why;
    if (state.display != EGL_NO_DISPLAY) eglTerminate(state.display);
    state = {};
  }
  return why;
}

std::string start_egl_surfaceless(HeadlessContext::State& state) {
  if (!has_extension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_MESA_platform_surfaceless"))
    return "no EGL_MESA_platform_surfaceless";
  return start_egl(eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), state);
}

std::string glfw_error() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text != nullptr ? text : "unknown GLFW error";
}

std::string start_glfw_hidden(HeadlessContext::State& state) {
  if (glfwInit() != GLFW_TRUE) return glfw_error();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  state.window = glfwCreateWindow(16, 16, "marionette", nullptr, nullptr);
  if (state.window == nullptr) {
    const std::string why = glfw_error();
    glfwTerminate();
    return why;
  }
  glfwMakeContextCurrent(state.window);
  return {};
}

void stop(HeadlessContext::State& state) {
  if (state.window != nullptr) {
    glfwDestroyWindow(state.window);
    glfwTerminate();
  }
  if (state.display != EGL_NO_DISPLAY) {
    eglMakeCurrent(state.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (state.context != EGL_NO_CONTEXT) eglDestroyContext(state.display, state.context);
    eglTerminate(state.display);
  }
  state = {};
}

std::string start(ContextKind kind, HeadlessContext::State& state) {
  state.kind = kind;
  switch (kind) {
    case ContextKind::EglDevice: return start_egl_device(state);
    case ContextKind::EglSurfaceless: return start_egl_surfaceless(state);
    case ContextKind::GlfwHidden: return start_glfw_hidden(state);
  }
  return "unknown context kind";
}

}  // namespace

std::string_view context_kind_name(ContextKind kind) {
  switch (kind) {
    case ContextKind::EglDevice: return "egl-device";
    case ContextKind::EglSurfaceless: return "egl-surfaceless";
    case ContextKind::GlfwHidden: return "glfw";
  }
  return "unknown";
}

std::optional<ContextKind> parse_context_kind(std::string_view name) {
  for (ContextKind kind : kKinds)
    if (context_kind_name(kind) == name) return kind;
  return std::nullopt;
}

HeadlessContext::HeadlessContext(std::optional<ContextKind> kind) : state_(std::make_unique<State>()) {
  std::string failures;
  for (ContextKind k : kKinds) {
    if (kind && *kind != k) continue;
    std::string why = start(k, *state_);
    if (why.empty() && epoxy_gl_version() < 33) why = fmt::format("OpenGL {} < 3.3", epoxy_gl_version() / 10.0);
    if (why.empty()) return;
    stop(*state_);
    failures += fmt::format("{}{}: {}", failures.empty() ? "" : "; ", context_kind_name(k), why);
  }
  throw std::runtime_error("no OpenGL 3.3 context without a window (" + failures + ")");
}

HeadlessContext::~HeadlessContext() { stop(*state_); }

ContextKind HeadlessContext::kind() const { return state_->kind; }

std::string HeadlessContext::description() const {
  const auto text = [](GLenum name) { return reinterpret_cast<const char*>(glGetString(name)); };
  return fmt::format("{}: {}, OpenGL {}", context_kind_name(state_->kind), text(GL_RENDERER), text(GL_VERSION));
}

}  // namespace marionette
