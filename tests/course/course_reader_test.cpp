// The course format on samples written for these tests: tests/data/course/arm is a square tube of 20 vertices
// around a two-bone arm (Shoulder at the origin, Elbow at x = 10, wrist tip at x = 20), rings of 4 vertices at
// x = 0, 5, 10, 15, 20; rings below the elbow follow Shoulder, the elbow ring is shared half and half, the rest
// follow Elbow.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/bvh/bvh.hpp"
#include "marionette/course/course_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/skeleton/pose.hpp"
#include "support/posed_skin.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

fs::path arm_bvh() { return testing::test_data("course/arm/arm.bvh"); }

// A fresh folder under the test's temporary directory.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("course_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_LT((actual - expected).norm(), 1e-9) << actual.transpose() << " vs " << expected.transpose();
}

struct Arm {
  BvhFile bvh;
  SkinnedMesh mesh;
  std::vector<std::string> warnings;
};

Arm read_arm() {
  Arm arm;
  arm.bvh = read_bvh(arm_bvh());
  const std::optional<CourseFiles> files = find_course_files(arm_bvh(), arm.warnings);
  EXPECT_TRUE(files.has_value());
  if (files) arm.mesh = read_course_mesh(arm.bvh.skeleton, *files, arm.warnings);
  return arm;
}

// A chain Shoulder -> Elbow -> Wrist.
Skeleton shoulder_elbow_wrist() {
  Skeleton s;
  for (const char* name : {"Shoulder", "Elbow", "Wrist"}) {
    Joint j;
    j.name = name;
    j.parent = s.joint_count() - 1;
    s.add_joint(std::move(j));
  }
  return s;
}

TEST(CourseFiles, AreTheThreeFilesBesideTheBvh) {
  std::vector<std::string> warnings;
  const std::optional<CourseFiles> files = find_course_files(arm_bvh(), warnings);
  ASSERT_TRUE(files.has_value());
  EXPECT_EQ(files->bvh, arm_bvh());
  EXPECT_EQ(files->mesh, testing::test_data("course/arm/arm.bvhobj"));
  EXPECT_EQ(files->names, testing::test_data("course/arm/arm.names"));
  EXPECT_EQ(files->weights, testing::test_data("course/arm/arm.weights"));
  EXPECT_TRUE(warnings.empty());
}

TEST(CourseFiles, ABvhAloneIsMotionOnly) {
  const fs::path dir = scratch("alone");
  fs::copy_file(arm_bvh(), dir / "arm.bvh");
  std::vector<std::string> warnings;
  EXPECT_FALSE(find_course_files(dir / "arm.bvh", warnings).has_value());
  EXPECT_TRUE(warnings.empty());
}

TEST(CourseFiles, SomeButNotAllWarns) {
  const fs::path dir = scratch("partial");
  fs::copy_file(arm_bvh(), dir / "arm.bvh");
  fs::copy_file(testing::test_data("course/arm/arm.names"), dir / "arm.names");
  std::vector<std::string> warnings;
  EXPECT_FALSE(find_course_files(dir / "arm.bvh", warnings).has_value());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], (dir / "arm.bvh").string() +
                             ": warning: arm.names lies beside it but arm.bvhobj does not; read as motion only");
}

TEST(CourseMesh, ReadsTheArm) {
  const Arm arm = read_arm();
  const SkinnedMesh& m = arm.mesh;
  EXPECT_EQ(m.name, "arm");
  ASSERT_EQ(m.vertex_count(), 20u);
  EXPECT_EQ(m.triangles.size(), 16u * 2 + 2 * 2);  // 16 side quads, two square caps
  EXPECT_EQ(m.positions[0], Eigen::Vector3f(0, 1, 1));
  EXPECT_EQ(m.positions[19], Eigen::Vector3f(20, 1, -1));
  EXPECT_EQ(m.normals.size(), 20u);  // computed: the OBJ's vn lines are ignored
  EXPECT_TRUE(m.uvs.empty());
  // "f 1 2 6 5" fan-triangulated, and the last cap by negative (relative) indices.
  EXPECT_EQ(m.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 5}));
  EXPECT_EQ(m.triangles[1], (std::array<std::uint32_t, 3>{0, 5, 4}));
  EXPECT_EQ(m.triangles.back(), (std::array<std::uint32_t, 3>{16, 18, 19}));
  ASSERT_EQ(m.influences_per_vertex, 2);
  const int shoulder = 0, elbow = 1;
  EXPECT_EQ(m.vertex_joints(0)[0], shoulder);  // "1 1.0 1": k = 1, the first of two names
  EXPECT_EQ(m.vertex_weights(0)[0], 1.0f);
  EXPECT_EQ(m.vertex_weights(0)[1], 0.0f);
  EXPECT_EQ(m.vertex_joints(16)[0], elbow);  // "1 0.0 1": k = 0, the last name
  EXPECT_EQ(m.vertex_weights(8)[0], 0.5f);
  EXPECT_EQ(m.vertex_weights(8)[1], 0.5f);
  EXPECT_TRUE(arm.warnings.empty());
}

TEST(CourseMesh, BindsAtTheRestPose) {
  const Arm arm = read_arm();
  ASSERT_EQ(arm.mesh.joint_count(), 2u);
  EXPECT_TRUE(arm.mesh.inverse_bind[0].isApprox(Transform::Identity()));
  EXPECT_TRUE(arm.mesh.inverse_bind[1].isApprox(Transform(Eigen::Translation3d(-10, 0, 0))));
  // Skinned at the rest pose, the mesh is where the file put it.
  const Skeleton& s = arm.bvh.skeleton;
  const std::vector<Eigen::Vector3d> rest = testing::posed_skin(s, rest_pose(s), arm.mesh);
  for (std::size_t v = 0; v < rest.size(); ++v) expect_near(rest[v], arm.mesh.positions[v].cast<double>());
}

TEST(CourseMesh, FollowsTheMotion) {
  const Arm arm = read_arm();
  const Skeleton& s = arm.bvh.skeleton;
  Pose pose(s.joint_count());
  // Frame 1: the elbow bent 90 degrees about z, so the forearm points up +y.
  pose_from_channels(s, arm.bvh.motion.layout, arm.bvh.motion.frame(1), pose);
  std::vector<Eigen::Vector3d> p = testing::posed_skin(s, pose, arm.mesh);
  expect_near(p[0], {0, 1, 1});
  expect_near(p[16], {9, 10, 1});    // (20, 1, 1): 10 along the forearm from the elbow, 1 to its side
  expect_near(p[8], {9.5, 0.5, 1});  // the elbow ring: half of (10, 1, 1), half of (9, 0, 1)
  // Frame 2: the root moved to x = 5 and turned 90 degrees about z, the elbow back by 90.
  pose_from_channels(s, arm.bvh.motion.layout, arm.bvh.motion.frame(2), pose);
  p = testing::posed_skin(s, pose, arm.mesh);
  expect_near(p[0], {4, 0, 1});
  expect_near(p[16], {15, 11, 1});
  expect_near(p[8], {4.5, 10.5, 1});
}

TEST(CourseObj, FanTriangulatesAndIgnoresOtherStatements) {
  const std::string text =
      "# a pentagon and a triangle\r\nv 0 0 0\r\nv 1 0 0\r\nv 2 1 0 1.0\r\nv 1 2 0\r\nv 0 1 0\r\n\r\n"
      "vt 0 0\r\nvn 0 0 1\r\no thing\r\ng part\r\ns off\r\nusemtl m\r\nl 1 2\r\n"
      "f 1/1/1 2/1/1 3/1/1 4//1 5\r\nf -1 -2 -3\r\n";
  const CourseObj obj = parse_course_obj(text, "x.bvhobj");
  ASSERT_EQ(obj.positions.size(), 5u);
  EXPECT_EQ(obj.positions[2], Eigen::Vector3f(2, 1, 0));
  const std::vector<std::array<std::uint32_t, 3>> expected = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {4, 3, 2}};
  EXPECT_EQ(obj.triangles, expected);
}

TEST(CourseNames, MapToSkeletonJoints) {
  const Skeleton s = shoulder_elbow_wrist();
  EXPECT_EQ(parse_course_names("Wrist\n\nShoulder\r\n  Elbow  \n", "x.names", s, "x.bvh"), (std::vector<int>{2, 0, 1}));
}

TEST(CourseWeights, CountNamesFromTheEnd) {
  // Names Wrist, Shoulder, Elbow: k = 0 is Elbow, k = 1 Shoulder, k = 2 Wrist.
  const std::vector<int> names = {2, 0, 1};
  const auto influences =
      parse_course_weights("1 0.0 1\n2 2.0 0.25 1.0 0.75\n1 2.5 1\n1 1 1\n", "x.weights", names, 4, "x.bvhobj");
  ASSERT_EQ(influences.size(), 4u);
  EXPECT_EQ(influences[0][0].joint, 1);
  ASSERT_EQ(influences[1].size(), 2u);
  EXPECT_EQ(influences[1][0].joint, 2);
  EXPECT_EQ(influences[1][0].weight, 0.25f);
  EXPECT_EQ(influences[1][1].joint, 0);
  EXPECT_EQ(influences[2][0].joint, 2);  // the integer part selects: 2.5 is k = 2
  EXPECT_EQ(influences[3][0].joint, 0);  // a plain integer is k too
}

TEST(CourseWeights, RenormalisesWithAWarning) {
  const fs::path dir = scratch("renormalise");
  for (const char* ext : {".bvh", ".bvhobj", ".names"})
    fs::copy_file(testing::test_data(std::string("course/arm/arm") + ext), dir / (std::string("arm") + ext));
  // Shoulder 0.5 and Elbow 1.5 everywhere: renormalised to 0.25 and 0.75.
  std::string lines;
  for (int v = 0; v < 20; ++v) lines += "2 1.0 0.5 0.0 1.5\n";
  std::ofstream(dir / "arm.weights") << lines;
  std::vector<std::string> warnings;
  const BvhFile bvh = read_bvh(dir / "arm.bvh");
  const SkinnedMesh mesh = read_course_mesh(bvh.skeleton, *find_course_files(dir / "arm.bvh", warnings), warnings);
  EXPECT_EQ(mesh.vertex_weights(0)[0], 0.75f);
  EXPECT_EQ(mesh.vertex_joints(0)[0], 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind((dir / "arm.bvhobj").string() + ": mesh \"arm\": warning: ", 0), 0u) << warnings[0];
}

// Every one-byte change of the sample either parses or throws InputError: nothing else escapes, nothing
// reads out of bounds (the sanitizer build runs this too).
TEST(CourseParsers, OneByteChangesFailCleanly) {
  const std::string obj = read_file(testing::test_data("course/arm/arm.bvhobj"));
  const std::string weights = read_file(testing::test_data("course/arm/arm.weights"));
  const std::vector<int> names = {0, 1};
  for (const char c : std::string("x-/.9 \n\r")) {
    for (std::size_t i = 0; i < obj.size(); ++i) {
      std::string text = obj;
      text[i] = c;
      try {
        parse_course_obj(text, "arm.bvhobj");
      } catch (const InputError&) {
      }
    }
    for (std::size_t i = 0; i < weights.size(); ++i) {
      std::string text = weights;
      text[i] = c;
      try {
        parse_course_weights(text, "arm.weights", names, 20, "arm.bvhobj");
      } catch (const InputError&) {
      }
    }
  }
}

}  // namespace
}  // namespace marionette
