#pragma once
// The GPU half of character -> pose -> skinned mesh -> pixels: draws an AnimatedCharacter's grid, skeleton and
// skin into the bound framebuffer, skinning on the CPU or in the vertex shader.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "marionette/playback/animated_character.hpp"
#include "marionette/render/camera.hpp"
#include "marionette/render/gl.hpp"

namespace marionette {

// The app's views, in the order of their number keys 1-5.
enum class View : std::uint8_t { Skeleton, CpuLinear, GpuLinear, CpuDualQuaternion, GpuDualQuaternion };
inline constexpr int kViewCount = 5;
std::string_view view_name(View view);  // "skeleton", "CPU LBS", "GPU LBS", "CPU DQS", "GPU DQS"
inline bool is_skin_view(View view) { return view != View::Skeleton; }
inline bool is_gpu_view(View view) { return view == View::GpuLinear || view == View::GpuDualQuaternion; }
inline SkinningMethod view_method(View view) {
  return view == View::CpuDualQuaternion || view == View::GpuDualQuaternion ? SkinningMethod::DualQuaternion
                                                                            : SkinningMethod::Linear;
}

enum class Shading : std::uint8_t {
  Lit,         // directional key and fill lights that follow the camera
  Weights,     // each joint's colour (joint_colour), blended by the vertex weights
  Difference,  // |LBS - DQS| per vertex, blue 0 to red at difference_range(), skinned on the GPU
};

// Extra lines and points a tool draws over the scene (trajectories, markers), in the character's model space
// like its joints (the renderer takes them to the world by the character's normalization()), and over
// everything else: they are not hidden by the skin.
struct OverlayVertex {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector4f colour = Eigen::Vector4f::Ones();  // RGBA
  float pixels = 1.0f;                               // a point's diameter; ignored by lines
};
struct Overlay {
  std::vector<OverlayVertex> lines;   // pairs of ends
  std::vector<OverlayVertex> points;  // round dots
  void clear() {
    lines.clear();
    points.clear();
  }
  void line(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector4f& colour) {
    lines.push_back({a, colour, 1.0f});
    lines.push_back({b, colour, 1.0f});
  }
  void point(const Eigen::Vector3f& p, const Eigen::Vector4f& colour, float pixels) {
    points.push_back({p, colour, pixels});
  }
};

struct DrawSettings {
  View view = View::Skeleton;
  Shading shading = Shading::Lit;
  bool joint_axes = true;  // each joint's frame as red, green, blue lines
  bool skeleton_over_skin = false;
  bool back_faces = false;  // the inside of open or inconsistently wound meshes (slower)
  bool grid = true;
  int selected_joint = -1;
  const Overlay* overlay = nullptr;  // drawn last when set
};

// Distinct colours for neighbouring indices: hues a golden angle apart.
Eigen::Vector3f joint_colour(int joint);

struct LineVertex;  // renderer.cpp: a position, a colour and a size in pixels

class Renderer {
 public:
  // Compiles the programs; an OpenGL 3.3 core context must be current, here and in every call.
  Renderer();

  // Uploads the character's meshes; call again when the character changes.
  void set_character(const AnimatedCharacter& character);
  // Model-space distance that the difference view shows in full red: 2% of the character's size.
  double difference_range() const { return difference_range_; }

  // Clears `viewport` of the bound framebuffer and draws into it. The CPU views draw the vertices of
  // character.skin_on_cpu, which the caller runs first (and times).
  void draw(const AnimatedCharacter& character, const OrbitCamera& camera, const DrawSettings& settings,
            const Viewport& viewport);

  // The GPU's skinning of one mesh by `method` for the character's current pose, read back through
  // transform feedback: per vertex position x y z, then normal x y z, in model space.
  std::vector<float> capture_gpu_skinning(const AnimatedCharacter& character, std::size_t mesh, SkinningMethod method);

 private:
  struct Mesh {
    gl::VertexArray vertex_array;
    gl::Buffer vertices, cpu_positions, cpu_normals, indices, palette_buffer;
    gl::Texture palette;
    GLsizei index_count = 0;
    GLsizei vertex_count = 0;
    int influences = 1;
  };

  // Returns whether some joint scales or shears, so that DQS must blend the stretch as well.
  bool upload_palette(const Mesh& mesh, std::span<const Transform> matrices);
  void use_skin_program(const AnimatedCharacter& character, const Mesh& mesh, int skinning, bool stretch,
                        Shading shading, const Eigen::Matrix4f& view_projection, const OrbitCamera& camera);
  void draw_skin(const AnimatedCharacter& character, const OrbitCamera& camera, const DrawSettings& settings,
                 const Eigen::Matrix4f& view_projection);
  void draw_grid(const Eigen::Matrix4f& view_projection, const Eigen::Vector3f& centre);
  void draw_skeleton(const AnimatedCharacter& character, const DrawSettings& settings,
                     const Eigen::Matrix4f& view_projection);
  void draw_overlay(const AnimatedCharacter& character, const Overlay& overlay, const Eigen::Matrix4f& view_projection);
  // Lines (vertex pairs) then points, through the lines program in the character's world.
  void draw_line_vertices(const AnimatedCharacter& character, const std::vector<LineVertex>& vertices, int line_count,
                          const Eigen::Matrix4f& view_projection);

  gl::Program lines_, skin_;
  gl::VertexArray lines_array_, grid_array_;
  gl::Buffer lines_buffer_, grid_buffer_;
  GLsizei grid_vertex_count_ = 0;
  float grid_radius_ = 1.0f, grid_spacing_ = 1.0f;
  Eigen::Vector2i grid_cell_ = Eigen::Vector2i::Zero();  // the grid's centre, in cells
  float line_width_ = 1.0f;
  std::vector<Mesh> meshes_;
  double model_size_ = 1.0;  // the character's longest side in model units
  double difference_range_ = 0.02;
};

}  // namespace marionette
