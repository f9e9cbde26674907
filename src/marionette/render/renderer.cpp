#include "marionette/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "marionette/render/offscreen.hpp"
#include "marionette/render/shaders.hpp"
#include "marionette/skinning/dual_quaternion.hpp"

namespace marionette {

// A vertex of the lines program: grid, bones, joints, axes, overlays.
struct LineVertex {
  Eigen::Vector3f position;
  Eigen::Vector4f colour;
  float size = 1.0f;
};

namespace {

// The static part of a skinned vertex, as the skin program's attributes 0-5 read it: at most kGpuInfluences
// influences (the CPU views skin with all of them).
struct SkinVertex {
  std::array<float, 3> position;
  std::array<float, 3> normal;
  std::array<std::uint16_t, kGpuInfluences> joints;
  std::array<float, kGpuInfluences> weights;
};

const Eigen::Vector4f kBone(0.86f, 0.86f, 0.80f, 1.0f);
const Eigen::Vector4f kJoint(1.0f, 0.80f, 0.25f, 1.0f);
const Eigen::Vector4f kSelected(1.0f, 0.12f, 0.08f, 1.0f);
constexpr float kJointPixels = 8.0f, kSelectedPixels = 14.0f;

template <class T>
void buffer_data(GLenum target, const gl::Buffer& buffer, const std::vector<T>& data, GLenum usage) {
  glBindBuffer(target, buffer.get());
  glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), usage);
}

// Replaces the contents of a vertex buffer of the same size (a fresh store, so no wait for the last draw).
void upload(const gl::Buffer& buffer, std::span<const Eigen::Vector3f> data) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size_bytes()), data.data(), GL_STREAM_DRAW);
}

void float_attribute(GLuint index, int size, GLsizei stride, std::size_t offset) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
}

void joint_attribute(GLuint index, GLsizei stride, std::size_t offset) {
  glEnableVertexAttribArray(index);
  glVertexAttribIPointer(index, 4, GL_UNSIGNED_SHORT, stride, reinterpret_cast<const void*>(offset));
}

void line_attributes() {
  float_attribute(0, 3, sizeof(LineVertex), offsetof(LineVertex, position));
  float_attribute(1, 4, sizeof(LineVertex), offsetof(LineVertex, colour));
  float_attribute(2, 1, sizeof(LineVertex), offsetof(LineVertex, size));
}

std::vector<SkinVertex> skin_vertices(const SkinnedMesh& mesh) {
  std::vector<SkinVertex> out(mesh.vertex_count());
  for (std::size_t v = 0; v < out.size(); ++v) {
    SkinVertex& s = out[v];
    Eigen::Map<Eigen::Vector3f>(s.position.data()) = mesh.positions[v];
    Eigen::Map<Eigen::Vector3f>(s.normal.data()) = mesh.normals[v];
    s.joints.fill(0);
    s.weights.fill(0.0f);
    // The heaviest come first (validate_skinned_mesh): those that fit, renormalised.
    const std::size_t kept = std::min<std::size_t>(mesh.influences_per_vertex, kGpuInfluences);
    std::ranges::copy(mesh.vertex_joints(v).first(kept), s.joints.begin());
    std::ranges::copy(mesh.vertex_weights(v).first(kept), s.weights.begin());
    const float sum = std::accumulate(s.weights.begin(), s.weights.end(), 0.0f);
    for (float& w : s.weights) w /= sum;
  }
  return out;
}

// Lines on y = 0 every `spacing`, out to `radius` around the grid point (x, z) = `cell` * spacing; the x and z
// axes in red and blue, as Blender draws them.
std::vector<LineVertex> grid_lines(float spacing, float radius, const Eigen::Vector2i& cell) {
  std::vector<LineVertex> out;
  const int n = static_cast<int>(std::ceil(radius / spacing));
  const float r = static_cast<float>(n) * spacing;
  const float cx = static_cast<float>(cell.x()) * spacing, cz = static_cast<float>(cell.y()) * spacing;
  const Eigen::Vector4f plain(0.5f, 0.5f, 0.5f, 0.45f);
  for (int i = -n; i <= n; ++i) {
    const float c = static_cast<float>(i) * spacing;
    const Eigen::Vector4f along_x = i + cell.y() == 0 ? Eigen::Vector4f(0.85f, 0.30f, 0.30f, 0.9f) : plain;
    const Eigen::Vector4f along_z = i + cell.x() == 0 ? Eigen::Vector4f(0.30f, 0.45f, 0.90f, 0.9f) : plain;
    out.push_back({{cx - r, 0, cz + c}, along_x});
    out.push_back({{cx + r, 0, cz + c}, along_x});
    out.push_back({{cx + c, 0, cz - r}, along_z});
    out.push_back({{cx + c, 0, cz + r}, along_z});
  }
  return out;
}

Eigen::Matrix4f to_matrix4f(const Transform& t) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.topRows<3>() = t.matrix().cast<float>();
  return m;
}

}  // namespace

std::string_view view_name(View view) {
  constexpr std::array<std::string_view, kViewCount> names = {"skeleton", "CPU LBS", "GPU LBS", "CPU DQS", "GPU DQS"};
  return names[static_cast<int>(view)];
}

Eigen::Vector3f joint_colour(int joint) {
  const float hue = std::fmod(static_cast<float>(joint) * 0.618034f, 1.0f) * 6.0f;
  const float s = 0.70f, v = 0.95f;
  const auto channel = [&](float offset) {
    const float k = std::fmod(offset + hue, 6.0f);
    return v - v * s * std::clamp(std::min(k, 4.0f - k), 0.0f, 1.0f);
  };
  return {channel(5.0f), channel(3.0f), channel(1.0f)};
}

Renderer::Renderer()
    : lines_(gl::link_program("lines", shaders::kLinesVertex, shaders::kLinesFragment)),
      lines_array_(gl::make_vertex_array()),
      grid_array_(gl::make_vertex_array()),
      lines_buffer_(gl::make_buffer()),
      grid_buffer_(gl::make_buffer()) {
  const std::array<const char*, 2> feedback = {"v_position", "v_normal"};
  skin_ = gl::link_program("skin", shaders::kSkinVertex, shaders::kSkinFragment, feedback);
  for (const auto& [array, buffer] : {std::pair{&lines_array_, &lines_buffer_}, {&grid_array_, &grid_buffer_}}) {
    glBindVertexArray(array->get());
    glBindBuffer(GL_ARRAY_BUFFER, buffer->get());
    line_attributes();
  }
  glBindVertexArray(0);
  // Lines wider than 1 pixel are optional in a core profile; take what the driver offers, up to 2.
  std::array<GLfloat, 2> widths{1.0f, 1.0f};
  glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, widths.data());
  line_width_ = std::clamp(2.0f, widths[0], widths[1]);
}

void Renderer::set_character(const AnimatedCharacter& character) {
  const Eigen::AlignedBox3d& bounds = character.world_bounds();
  const double world_size = std::max(bounds.sizes().maxCoeff(), 1e-9);
  model_size_ = world_size / character.normalization().linear()(0, 0);
  difference_range_ = 0.02 * model_size_;
  // A grid cell of half the decade of the character's size: 0.5 for a person of 1.8 after normalisation.
  grid_spacing_ = static_cast<float>(std::pow(10.0, std::floor(std::log10(world_size)))) / 2;
  grid_radius_ = static_cast<float>(3 * world_size);
  grid_vertex_count_ = 0;  // built at the next draw, around the camera's target

  meshes_.clear();
  for (const SkinnedMesh& source : character.meshes()) {
    Mesh mesh{gl::make_vertex_array(), gl::make_buffer(), gl::make_buffer(), gl::make_buffer(),
              gl::make_buffer(),       gl::make_buffer(), gl::make_texture()};
    mesh.index_count = static_cast<GLsizei>(3 * source.triangles.size());
    mesh.vertex_count = static_cast<GLsizei>(source.vertex_count());
    mesh.influences = std::min(source.influences_per_vertex, kGpuInfluences);
    glBindVertexArray(mesh.vertex_array.get());
    buffer_data(GL_ARRAY_BUFFER, mesh.vertices, skin_vertices(source), GL_STATIC_DRAW);
    float_attribute(0, 3, sizeof(SkinVertex), offsetof(SkinVertex, position));
    float_attribute(1, 3, sizeof(SkinVertex), offsetof(SkinVertex, normal));
    joint_attribute(2, sizeof(SkinVertex), offsetof(SkinVertex, joints));
    joint_attribute(3, sizeof(SkinVertex), offsetof(SkinVertex, joints) + 4 * sizeof(std::uint16_t));
    float_attribute(4, 4, sizeof(SkinVertex), offsetof(SkinVertex, weights));
    float_attribute(5, 4, sizeof(SkinVertex), offsetof(SkinVertex, weights) + 4 * sizeof(float));
    const std::vector<Eigen::Vector3f> zeros(source.vertex_count(), Eigen::Vector3f::Zero());
    buffer_data(GL_ARRAY_BUFFER, mesh.cpu_positions, zeros, GL_STREAM_DRAW);
    float_attribute(6, 3, sizeof(Eigen::Vector3f), 0);
    buffer_data(GL_ARRAY_BUFFER, mesh.cpu_normals, zeros, GL_STREAM_DRAW);
    float_attribute(7, 3, sizeof(Eigen::Vector3f), 0);
    buffer_data(GL_ELEMENT_ARRAY_BUFFER, mesh.indices, source.triangles, GL_STATIC_DRAW);
    glBindVertexArray(0);
    // Sized once: a texture buffer attached to an empty store may keep reading it as empty.
    buffer_data(GL_TEXTURE_BUFFER, mesh.palette_buffer,
                std::vector<Eigen::Vector4f>(source.joint_count() * shaders::kPaletteTexels), GL_STREAM_DRAW);
    glBindTexture(GL_TEXTURE_BUFFER, mesh.palette.get());
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, mesh.palette_buffer.get());
    meshes_.push_back(std::move(mesh));
  }
}

bool Renderer::upload_palette(const Mesh& mesh, std::span<const Transform> matrices) {
  std::vector<Eigen::Vector4f> texels(matrices.size() * shaders::kPaletteTexels);
  bool stretch = false;
  for (std::size_t j = 0; j < matrices.size(); ++j) {
    const Transform& m = matrices[j];
    Eigen::Vector4f* t = &texels[j * shaders::kPaletteTexels];
    for (int row = 0; row < 3; ++row) t[row] = m.matrix().row(row).cast<float>();
    // As SkinningJob splits them: rigid joints exactly, the others by polar decomposition.
    const bool rigid = is_rigid(m);
    stretch = stretch || !rigid;
    const RigidAndStretch split =
        rigid ? RigidAndStretch{DualQuaternion::from_rigid(Eigen::Quaterniond(m.linear()), m.translation())}
              : polar_decompose(m);
    t[3] = split.rigid.real.coeffs().cast<float>();
    t[4] = split.rigid.dual.coeffs().cast<float>();
    for (int row = 0; row < 3; ++row) {
      const Eigen::Vector3f r = split.stretch.row(row).transpose().cast<float>();
      t[5 + row] = Eigen::Vector4f(r.x(), r.y(), r.z(), 0.0f);
    }
    const Eigen::Vector3f colour = joint_colour(static_cast<int>(j));
    t[8] = Eigen::Vector4f(colour.x(), colour.y(), colour.z(), 1.0f);
  }
  glBindBuffer(GL_TEXTURE_BUFFER, mesh.palette_buffer.get());
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(texels.size() * sizeof(Eigen::Vector4f)),
                  texels.data());
  return stretch;
}

void Renderer::use_skin_program(const AnimatedCharacter& character, const Mesh& mesh, int skinning, bool stretch,
                                Shading shading, const Eigen::Matrix4f& view_projection, const OrbitCamera& camera) {
  glUseProgram(skin_.get());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, mesh.palette.get());
  glUniform1i(gl::uniform(skin_, "u_palette"), 0);
  glUniform1i(gl::uniform(skin_, "u_skinning"), skinning);
  glUniform1i(gl::uniform(skin_, "u_influences"), mesh.influences);
  glUniform1i(gl::uniform(skin_, "u_stretch"), stretch ? 1 : 0);
  glUniform1i(gl::uniform(skin_, "u_shading"), static_cast<int>(shading));
  glUniform1f(gl::uniform(skin_, "u_difference_scale"), static_cast<float>(1.0 / difference_range_));
  glUniformMatrix4fv(gl::uniform(skin_, "u_model"), 1, GL_FALSE, to_matrix4f(character.normalization()).data());
  glUniformMatrix4fv(gl::uniform(skin_, "u_view_projection"), 1, GL_FALSE, view_projection.data());
  // Key light from above the camera's right shoulder, fill from the lower left.
  const Eigen::Matrix3f to_world = camera.view().topLeftCorner<3, 3>().transpose();
  const Eigen::Vector3f key = to_world * Eigen::Vector3f(0.5f, 0.7f, 0.6f).normalized();
  const Eigen::Vector3f fill = to_world * Eigen::Vector3f(-0.7f, -0.1f, 0.5f).normalized();
  glUniform3fv(gl::uniform(skin_, "u_eye"), 1, camera.eye().data());
  glUniform3fv(gl::uniform(skin_, "u_key_light"), 1, key.data());
  glUniform3fv(gl::uniform(skin_, "u_fill_light"), 1, fill.data());
}

void Renderer::draw(const AnimatedCharacter& character, const OrbitCamera& camera, const DrawSettings& settings,
                    const Viewport& viewport) {
  glViewport(viewport.x, viewport.y, viewport.width, viewport.height);
  glScissor(viewport.x, viewport.y, viewport.width, viewport.height);
  glEnable(GL_SCISSOR_TEST);
  glClearColor(0.17f, 0.18f, 0.20f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glEnable(GL_MULTISAMPLE);
  const Eigen::Matrix4f view_projection = camera.view_projection(viewport.aspect());
  const bool skin = is_skin_view(settings.view) && !meshes_.empty();
  if (skin) draw_skin(character, camera, settings, view_projection);
  if (settings.grid) draw_grid(view_projection, camera.target);
  if (!skin || settings.skeleton_over_skin) {
    if (skin) glDisable(GL_DEPTH_TEST);
    draw_skeleton(character, settings, view_projection);
  }
  if (settings.overlay != nullptr) draw_overlay(character, *settings.overlay, view_projection);
  glBindVertexArray(0);
  glUseProgram(0);
}

void Renderer::draw_skin(const AnimatedCharacter& character, const OrbitCamera& camera, const DrawSettings& settings,
                         const Eigen::Matrix4f& view_projection) {
  const int skinning = !is_gpu_view(settings.view) ? 0 : view_method(settings.view) == SkinningMethod::Linear ? 1 : 2;
  // Opaque, and without the faces turned away: on llvmpipe blending doubles the cost of the skin's pixels
  // and the back faces double it again.
  glDisable(GL_BLEND);
  if (!settings.back_faces) glEnable(GL_CULL_FACE);
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const Mesh& mesh = meshes_[m];
    const bool stretch = upload_palette(mesh, character.skinning_matrices(m));
    if (skinning == 0) {
      upload(mesh.cpu_positions, character.cpu_positions(m));
      upload(mesh.cpu_normals, character.cpu_normals(m));
    }
    use_skin_program(character, mesh, skinning, stretch, settings.shading, view_projection, camera);
    glBindVertexArray(mesh.vertex_array.get());
    glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
}

void Renderer::draw_grid(const Eigen::Matrix4f& view_projection, const Eigen::Vector3f& centre) {
  // The grid goes where the camera looks (a character walking off it, say), a whole cell at a time.
  const Eigen::Vector2i cell(static_cast<int>(std::lround(centre.x() / grid_spacing_)),
                             static_cast<int>(std::lround(centre.z() / grid_spacing_)));
  if (grid_vertex_count_ == 0 || cell != grid_cell_) {
    const std::vector<LineVertex> grid = grid_lines(grid_spacing_, grid_radius_, cell);
    buffer_data(GL_ARRAY_BUFFER, grid_buffer_, grid, GL_STATIC_DRAW);
    grid_vertex_count_ = static_cast<GLsizei>(grid.size());
    grid_cell_ = cell;
  }
  glUseProgram(lines_.get());
  const Eigen::Vector2f fade_centre = cell.cast<float>() * grid_spacing_;
  glUniform2f(gl::uniform(lines_, "u_fade_centre"), fade_centre.x(), fade_centre.y());
  glUniformMatrix4fv(gl::uniform(lines_, "u_model"), 1, GL_FALSE, Eigen::Matrix4f::Identity().eval().data());
  glUniformMatrix4fv(gl::uniform(lines_, "u_view_projection"), 1, GL_FALSE, view_projection.data());
  glUniform1i(gl::uniform(lines_, "u_round_points"), 0);
  glUniform1f(gl::uniform(lines_, "u_fade_radius"), grid_radius_);
  glLineWidth(1.0f);
  glDepthMask(GL_FALSE);  // the translucent grid must not hide the feet below y = 0
  glBindVertexArray(grid_array_.get());
  glDrawArrays(GL_LINES, 0, grid_vertex_count_);
  glDepthMask(GL_TRUE);
}

void Renderer::draw_skeleton(const AnimatedCharacter& character, const DrawSettings& settings,
                             const Eigen::Matrix4f& view_projection) {
  const Skeleton& s = character.skeleton();
  const std::span<const Transform> model = character.model();
  std::vector<LineVertex> vertices;  // lines, then points
  const auto bone = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    vertices.push_back({a.cast<float>(), kBone});
    vertices.push_back({b.cast<float>(), kBone});
  };
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.joint(j).parent >= 0) bone(model[s.joint(j).parent].translation(), model[j].translation());
  for (std::size_t e = 0; e < s.end_sites().size(); ++e)
    bone(model[s.end_sites()[e].parent].translation(), character.end_sites()[e]);
  const float axis_length = static_cast<float>(0.04 * model_size_);
  for (int j = 0; settings.joint_axes && j < s.joint_count(); ++j) {
    const float length = j == settings.selected_joint ? 2.5f * axis_length : axis_length;
    const Eigen::Vector3f origin = model[j].translation().cast<float>();
    // The columns of the joint's linear part, normalised: its frame even under scale.
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector4f colour(0.15f, 0.15f, 0.15f, 1.0f);
      colour[a] = 1.0f;
      vertices.push_back({origin, colour});
      vertices.push_back({origin + length * model[j].linear().col(a).cast<float>().normalized(), colour});
    }
  }
  const auto line_count = static_cast<GLsizei>(vertices.size());
  for (int j = 0; j < s.joint_count(); ++j) {
    const bool selected = j == settings.selected_joint;
    vertices.push_back({model[j].translation().cast<float>(), selected ? kSelected : kJoint,
                        selected ? kSelectedPixels : kJointPixels});
  }
  // The selected joint last, so that it is drawn over its neighbours.
  if (settings.selected_joint >= 0 && settings.selected_joint < s.joint_count())
    std::swap(vertices[line_count + settings.selected_joint], vertices.back());

  draw_line_vertices(character, vertices, line_count, view_projection);
}

void Renderer::draw_line_vertices(const AnimatedCharacter& character, const std::vector<LineVertex>& vertices,
                                  int line_count, const Eigen::Matrix4f& view_projection) {
  glUseProgram(lines_.get());
  glUniformMatrix4fv(gl::uniform(lines_, "u_model"), 1, GL_FALSE, to_matrix4f(character.normalization()).data());
  glUniformMatrix4fv(gl::uniform(lines_, "u_view_projection"), 1, GL_FALSE, view_projection.data());
  glUniform1f(gl::uniform(lines_, "u_fade_radius"), 0.0f);
  buffer_data(GL_ARRAY_BUFFER, lines_buffer_, vertices, GL_STREAM_DRAW);
  glBindVertexArray(lines_array_.get());
  glLineWidth(line_width_);
  glUniform1i(gl::uniform(lines_, "u_round_points"), 0);
  glDrawArrays(GL_LINES, 0, line_count);
  glUniform1i(gl::uniform(lines_, "u_round_points"), 1);
  glDrawArrays(GL_POINTS, line_count, static_cast<GLsizei>(vertices.size()) - line_count);
  glLineWidth(1.0f);
}

void Renderer::draw_overlay(const AnimatedCharacter& character, const Overlay& overlay,
                            const Eigen::Matrix4f& view_projection) {
  if (overlay.lines.empty() && overlay.points.empty()) return;
  std::vector<LineVertex> vertices;
  vertices.reserve(overlay.lines.size() + overlay.points.size());
  for (const OverlayVertex& v : overlay.lines) vertices.push_back({v.position, v.colour, v.pixels});
  for (const OverlayVertex& v : overlay.points) vertices.push_back({v.position, v.colour, v.pixels});
  glDisable(GL_DEPTH_TEST);
  draw_line_vertices(character, vertices, static_cast<int>(overlay.lines.size()), view_projection);
  glEnable(GL_DEPTH_TEST);
}

std::vector<float> Renderer::capture_gpu_skinning(const AnimatedCharacter& character, std::size_t mesh_index,
                                                  SkinningMethod method) {
  const Mesh& mesh = meshes_.at(mesh_index);
  const bool stretch = upload_palette(mesh, character.skinning_matrices(mesh_index));
  use_skin_program(character, mesh, method == SkinningMethod::Linear ? 1 : 2, stretch, Shading::Lit,
                   Eigen::Matrix4f::Identity(), OrbitCamera{});
  std::vector<float> out(6 * static_cast<std::size_t>(mesh.vertex_count));
  // A draw needs a complete framebuffer even with rasterisation off, and a windowless context has none.
  const OffscreenTarget framebuffer(1, 1, 0);
  framebuffer.bind();
  const gl::Buffer feedback = gl::make_buffer();
  glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, feedback.get());
  glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(out.size() * sizeof(float)), nullptr,
               GL_STATIC_READ);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, feedback.get());
  glEnable(GL_RASTERIZER_DISCARD);
  glBindVertexArray(mesh.vertex_array.get());
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, mesh.vertex_count);
  glEndTransformFeedback();
  glDisable(GL_RASTERIZER_DISCARD);
  glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, static_cast<GLsizeiptr>(out.size() * sizeof(float)), out.data());
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  glUseProgram(0);
  return out;
}

}  // namespace marionette
