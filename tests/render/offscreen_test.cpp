// Drawing into a framebuffer without a window: what each view puts on screen, and the camera's framing.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/playback/animated_character.hpp"
#include "marionette/render/camera.hpp"
#include "marionette/render/renderer.hpp"
#include "render_test_support.hpp"

namespace marionette {
namespace {

constexpr int kWidth = 320, kHeight = 240;

class Offscreen : public ::testing::Test {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_GL();
    character_ = std::make_unique<AnimatedCharacter>(builtin_character());
    ASSERT_FALSE(character_->meshes().empty()) << "the built-in character has no skin";
    renderer_ = std::make_unique<Renderer>();
    renderer_->set_character(*character_);
    target_ = std::make_unique<OffscreenTarget>(kWidth, kHeight);
    camera_.frame(character_->framing_bounds().cast<float>(), static_cast<float>(kWidth) / kHeight);
  }

  Image draw(View view, Shading shading = Shading::Lit, double time = 0.5, bool grid = true) {
    character_->update({0, time, WrapMode::Loop, false, nullptr});
    if (is_skin_view(view) && !is_gpu_view(view)) character_->skin_on_cpu(view_method(view));
    DrawSettings settings;
    settings.view = view;
    settings.shading = shading;
    settings.grid = grid;
    target_->bind();
    renderer_->draw(*character_, camera_, settings, {0, 0, kWidth, kHeight});
    return target_->read();
  }

  // Where a model-space point of the current pose lands on the image, in pixels from the top left, and its
  // distance from the eye.
  Eigen::Vector3d on_screen(const Eigen::Vector3d& model_point) const {
    const Eigen::Vector3f world = (character_->normalization() * model_point).cast<float>();
    const Eigen::Vector4f clip = camera_.view_projection(static_cast<float>(kWidth) / kHeight) * world.homogeneous();
    return {(clip.x() / clip.w() * 0.5 + 0.5) * kWidth, (0.5 - clip.y() / clip.w() * 0.5) * kHeight, clip.w()};
  }

  std::unique_ptr<AnimatedCharacter> character_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<OffscreenTarget> target_;
  OrbitCamera camera_;
};

TEST_F(Offscreen, TheSkinCoversMoreThanTheSkeleton) {
  const double skeleton = testing::covered_fraction(draw(View::Skeleton));
  const double skin = testing::covered_fraction(draw(View::GpuLinear));
  EXPECT_GT(skeleton, 0.01);  // bones, joints, axes and the grid
  EXPECT_GT(skin, skeleton + 0.03);
}

TEST_F(Offscreen, CpuAndGpuSkinningDrawTheSamePixels) {
  EXPECT_LT(testing::changed_fraction(draw(View::CpuLinear), draw(View::GpuLinear)), 0.002);
  EXPECT_LT(testing::changed_fraction(draw(View::CpuDualQuaternion), draw(View::GpuDualQuaternion)), 0.002);
}

TEST_F(Offscreen, ShadingsDiffer) {
  const Image lit = draw(View::GpuLinear, Shading::Lit);
  const Image weights = draw(View::GpuLinear, Shading::Weights);
  const Image difference = draw(View::GpuLinear, Shading::Difference);
  EXPECT_GT(testing::changed_fraction(lit, weights), 0.03);
  EXPECT_GT(testing::changed_fraction(lit, difference), 0.03);
  EXPECT_GT(testing::changed_fraction(weights, difference), 0.03);
}

Eigen::Vector3d pixel(const Image& image, int x, int y) {
  const std::size_t p = (static_cast<std::size_t>(y) * image.width + x) * 4;
  return Eigen::Vector3d(image.rgba[p], image.rgba[p + 1], image.rgba[p + 2]) / 255.0;
}

// How far `seen` is from `colour` lit by some brightness: the shader scales a weight colour by 0.45 to 1.15
// (clamped at 1) for the light on the surface.
double lit_colour_error(const Eigen::Vector3d& seen, const Eigen::Vector3d& colour) {
  double best = std::numeric_limits<double>::infinity();
  for (double light = 0.45; light <= 1.15; light += 0.01)
    best = std::min(best, (seen - (light * colour).cwiseMin(1.0)).cwiseAbs().maxCoeff());
  return best;
}

// The weights view shows, at a vertex bound to one joint only, that joint's colour (joint_colour) and no
// other's: checked at every such vertex that faces the camera, is nearest to it among the vertices around
// it on screen, and whose neighbours there are all bound to the same joint.
TEST_F(Offscreen, WeightsViewShowsEachVertexItsJointsColour) {
  const Image image = draw(View::CpuLinear, Shading::Weights, 0.5, false);
  const SkinnedMesh& mesh = character_->meshes()[0];
  const std::span<const Eigen::Vector3f> positions = character_->cpu_positions(0);
  const std::span<const Eigen::Vector3f> normals = character_->cpu_normals(0);
  const auto single_joint = [&](std::size_t v) {
    return mesh.vertex_weights(v)[0] > 0.999f ? int{mesh.vertex_joints(v)[0]} : -1;
  };
  std::vector<Eigen::Vector3d> screen(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) screen[v] = on_screen(positions[v].cast<double>());
  const Eigen::Vector3f eye = camera_.eye();
  int checked = 0, wrong = 0;
  for (std::size_t v = 0; v < positions.size(); v += 7) {
    const int joint = single_joint(v);
    const Eigen::Vector3f world = (character_->normalization() * positions[v].cast<double>()).cast<float>();
    const Eigen::Vector3f normal = (character_->normalization().linear() * normals[v].cast<double>()).cast<float>();
    if (joint < 0 || normal.normalized().dot((eye - world).normalized()) < 0.8f) continue;
    const int x = static_cast<int>(screen[v].x()), y = static_cast<int>(screen[v].y());
    if (x < 0 || y < 0 || x >= kWidth || y >= kHeight) continue;
    bool alone = true;  // no vertex nearer the eye, nor one of another joint, within three pixels
    for (std::size_t u = 0; u < positions.size() && alone; ++u)
      if ((screen[u] - screen[v]).head<2>().norm() < 3.0)
        alone = single_joint(u) == joint && screen[u].z() >= screen[v].z() - 0.05;
    if (!alone) continue;
    ++checked;
    const Eigen::Vector3d seen = pixel(image, x, y);
    const auto error_for = [&](int j) { return lit_colour_error(seen, joint_colour(j).cast<double>()); };
    const double error = error_for(joint);
    int nearest = joint;
    for (int j = 0; j < character_->skeleton().joint_count(); ++j)
      if (error_for(j) < error_for(nearest)) nearest = j;
    if (error > 0.05 || nearest != joint) {
      ++wrong;
      ADD_FAILURE() << "vertex " << v << " of joint " << character_->skeleton().joint(joint).name << " at (" << x
                    << ", " << y << ") shows " << seen.transpose() << ", nearest to joint " << nearest;
      if (wrong > 5) break;
    }
  }
  EXPECT_GE(checked, 20) << "too few vertices to check";
}

// Playback moves the foot on screen by as much as its joints move, projected through the same camera: the
// picture of the foot at the first time is found again, in the second picture, where the projection says.
TEST_F(Offscreen, PlaybackMovesTheFootByItsProjectedDistance) {
  constexpr double kFirst = 0.3, kSecond = 0.5;
  constexpr int kPatch = 6, kSearch = 25;  // half sizes, in pixels
  const Image first = draw(View::GpuLinear, Shading::Lit, kFirst, false);
  const Skeleton& s = character_->skeleton();
  // The middle of the foot, between the ankle and the ball, which move as one.
  const auto foot_on_screen = [&](int side) {
    const Eigen::Vector3d ankle = character_->model()[*s.find(side == 0 ? "LeftFoot" : "RightFoot")].translation();
    const Eigen::Vector3d ball = character_->model()[*s.find(side == 0 ? "LeftToeBase" : "RightToeBase")].translation();
    return on_screen((ankle + ball) / 2);
  };
  // The foot nearer the eye, which the other leg does not hide.
  const int side = foot_on_screen(0).z() < foot_on_screen(1).z() ? 0 : 1;
  const Eigen::Vector3d from = foot_on_screen(side);
  const Image second = draw(View::GpuLinear, Shading::Lit, kSecond, false);
  const Eigen::Vector2d expected = (foot_on_screen(side) - from).head<2>();
  ASSERT_GT(expected.norm(), 8.0) << "the foot barely moves between the two times; pick others";
  // The offset at which the second picture best matches the patch around the foot in the first.
  const int x0 = static_cast<int>(from.x()), y0 = static_cast<int>(from.y());
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d found(0, 0);
  for (int dy = -kSearch; dy <= kSearch; ++dy)
    for (int dx = -kSearch; dx <= kSearch; ++dx) {
      double difference = 0.0;
      for (int y = y0 - kPatch; y <= y0 + kPatch; ++y)
        for (int x = x0 - kPatch; x <= x0 + kPatch; ++x) {
          const int xs = std::clamp(x + dx, 0, kWidth - 1), ys = std::clamp(y + dy, 0, kHeight - 1);
          difference +=
              (pixel(first, std::clamp(x, 0, kWidth - 1), std::clamp(y, 0, kHeight - 1)) - pixel(second, xs, ys))
                  .squaredNorm();
        }
      if (difference < best) {
        best = difference;
        found = {dx, dy};
      }
    }
  EXPECT_LT((found - expected).norm(), std::max(2.5, 0.2 * expected.norm()))
      << (side == 0 ? "left" : "right") << " foot: moved " << found.transpose() << " px, its joint "
      << expected.transpose();
}

TEST(OrbitCamera, FramingShowsTheWholeBox) {
  const Eigen::AlignedBox3f box(Eigen::Vector3f(-0.3f, 0.0f, -0.2f), Eigen::Vector3f(0.4f, 1.8f, 0.25f));
  for (float aspect : {0.5f, 1.0f, 16.0f / 9.0f}) {
    OrbitCamera camera;
    camera.frame(box, aspect);
    const Eigen::Matrix4f to_clip = camera.view_projection(aspect);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector4f clip =
          to_clip * box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner)).homogeneous();
      ASSERT_GT(clip.w(), 0.0f);
      EXPECT_LE(std::abs(clip.x() / clip.w()), 1.0f) << "aspect " << aspect << ", corner " << corner;
      EXPECT_LE(std::abs(clip.y() / clip.w()), 1.0f) << "aspect " << aspect << ", corner " << corner;
    }
  }
}

}  // namespace
}  // namespace marionette
