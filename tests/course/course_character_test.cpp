// load_character on the course format: a .bvh with its three companions is a skinned character.
#include <filesystem>

#include <gtest/gtest.h>

#include "marionette/character/character.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

TEST(CourseCharacter, LoadsTheMeshBesideTheBvh) {
  const Character c = load_character(testing::test_data("course/arm/arm.bvh").string());
  EXPECT_EQ(c.skeleton.joint_count(), 2);
  ASSERT_EQ(c.meshes.size(), 1u);
  EXPECT_EQ(c.meshes[0].vertex_count(), 20u);
  EXPECT_EQ(c.meshes[0].joint_count(), 2u);
  ASSERT_EQ(c.clips.size(), 1u);
  EXPECT_EQ(c.clips[0].channels()->frame_count, 3);
  EXPECT_TRUE(c.warnings.empty());
}

TEST(CourseCharacter, ABvhAloneHasNoMesh) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Character c = load_character(testing::shared_data("bvh/lafan1/Geno_bind.bvh").string());
  EXPECT_TRUE(c.meshes.empty());
  EXPECT_EQ(c.skeleton.joint_count(), 75);
}

}  // namespace
}  // namespace marionette
