// Drawing into a framebuffer without a window: what each view puts on screen, and the camera's framing.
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

  Image draw(View view, Shading shading = Shading::Lit, double time = 0.5) {
    character_->update({0, time, WrapMode::Loop, false, nullptr});
    if (is_skin_view(view) && !is_gpu_view(view)) character_->skin_on_cpu(view_method(view));
    DrawSettings settings;
    settings.view = view;
    settings.shading = shading;
    target_->bind();
    renderer_->draw(*character_, camera_, settings, {0, 0, kWidth, kHeight});
    return target_->read();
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

TEST_F(Offscreen, PlaybackMovesTheSkin) {
  EXPECT_GT(testing::changed_fraction(draw(View::GpuLinear, Shading::Lit, 0.0), draw(View::GpuLinear, Shading::Lit, 0.5)),
            0.01);
}

TEST(OrbitCamera, FramingShowsTheWholeBox) {
  const Eigen::AlignedBox3f box(Eigen::Vector3f(-0.3f, 0.0f, -0.2f), Eigen::Vector3f(0.4f, 1.8f, 0.25f));
  for (float aspect : {0.5f, 1.0f, 16.0f / 9.0f}) {
    OrbitCamera camera;
    camera.frame(box, aspect);
    const Eigen::Matrix4f to_clip = camera.view_projection(aspect);
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector4f clip = to_clip * box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(corner)).homogeneous();
      ASSERT_GT(clip.w(), 0.0f);
      EXPECT_LE(std::abs(clip.x() / clip.w()), 1.0f) << "aspect " << aspect << ", corner " << corner;
      EXPECT_LE(std::abs(clip.y() / clip.w()), 1.0f) << "aspect " << aspect << ", corner " << corner;
    }
  }
}

}  // namespace
}  // namespace marionette
