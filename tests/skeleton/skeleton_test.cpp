#include "marionette/skeleton/skeleton.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/pose.hpp"

namespace marionette {
namespace {

using C = Channel;

Skeleton arm() {
  Skeleton s;
  s.add_joint({"root", -1, {1, 2, 3}});
  s.add_joint({"upper", 0, {0, 10, 0}});
  s.add_joint({"lower", 1, {0, 5, 0}});
  s.add_end_site({2, {0, 4, 0}});
  return s;
}

ChannelLayout arm_layout() {
  return ChannelLayout({{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation},
                        {C::Xrotation, C::Yrotation, C::Zrotation},
                        {C::Zrotation}});
}

TEST(Skeleton, Lookup) {
  const Skeleton s = arm();
  EXPECT_EQ(s.joint_count(), 3);
  EXPECT_EQ(s.find("upper"), 1);
  EXPECT_FALSE(s.find("missing"));
  EXPECT_EQ(s.roots(), std::vector<int>{0});
  EXPECT_EQ((std::vector<int>(s.parents().begin(), s.parents().end())), (std::vector<int>{-1, 0, 1}));
}

TEST(ChannelLayout, OffsetsAndOrders) {
  const ChannelLayout l = arm_layout();
  EXPECT_EQ(l.joint_count(), 3);
  EXPECT_EQ(l.channel_count(), 10);
  EXPECT_EQ(l.offset(0), 0);
  EXPECT_EQ(l.offset(1), 6);
  EXPECT_EQ(l.offset(2), 9);
  EXPECT_EQ((std::vector<C>(l.channels(2).begin(), l.channels(2).end())), std::vector<C>{C::Zrotation});
  EXPECT_EQ(l.euler_order(0)->name(), "ZXY");
  EXPECT_EQ(l.euler_order(1)->name(), "XYZ");
  EXPECT_FALSE(l.euler_order(2));
  EXPECT_EQ(l.rotation_axes(2), std::vector<Axis>{Axis::Z});
  EXPECT_EQ(editing_order(&l, 0).name(), "ZXY");
  EXPECT_EQ(editing_order(&l, 2).name(), "XYZ");
  EXPECT_EQ(editing_order(nullptr, 0).name(), "XYZ");
  EXPECT_THROW(ChannelLayout({std::vector<C>(7, C::Xrotation)}), std::invalid_argument);
  ChannelLayout empty;
  EXPECT_EQ(empty.add_joint({}), 0);
  EXPECT_TRUE(empty.channels(0).empty());
  EXPECT_EQ(empty.channel_count(), 0);
}

TEST(Skeleton, RejectsBadParentsAndRepeatedNames) {
  Skeleton s = arm();
  EXPECT_THROW(s.add_joint({"x", 7, Eigen::Vector3d::Zero()}), std::invalid_argument);
  EXPECT_THROW(s.add_joint({"upper", 0, Eigen::Vector3d::Zero()}), std::invalid_argument);
  EXPECT_THROW(s.add_end_site({9, Eigen::Vector3d::Zero()}), std::invalid_argument);
}

TEST(Skeleton, FileOrderPutsEndSitesAfterTheirJointsSubtree) {
  Skeleton s;
  s.add_joint({"hips", -1, Eigen::Vector3d::Zero()});
  s.add_joint({"leg", 0, Eigen::Vector3d::Zero()});
  s.add_end_site({1, Eigen::Vector3d::Zero()});
  s.add_joint({"spine", 0, Eigen::Vector3d::Zero()});
  s.add_end_site({0, Eigen::Vector3d::Zero()});  // hips' own tip, listed after its child joints
  const auto order = file_order(s);
  ASSERT_EQ(order.size(), 5u);
  EXPECT_FALSE(order[0].is_end_site);
  EXPECT_EQ(order[1].index, 1);
  EXPECT_TRUE(order[2].is_end_site);
  EXPECT_EQ(order[2].index, 0);
  EXPECT_EQ(order[3].index, 2);
  EXPECT_TRUE(order[4].is_end_site);
  EXPECT_EQ(order[4].index, 1);
  EXPECT_EQ(end_site_name(s, 0), "leg_End");
}

TEST(Pose, ChannelsComposeInListedOrderAndPositionsReplaceTheOffset) {
  const Skeleton s = arm();
  Pose pose(s.joint_count());
  const std::vector<double> row = {7, 8, 9, 90, 0, 0, 0, 90, 0, 45};
  pose_from_channels(s, arm_layout(), row, pose);
  EXPECT_TRUE(pose.translations[0].isApprox(Eigen::Vector3d(7, 8, 9)));
  EXPECT_TRUE(pose.translations[1].isApprox(Eigen::Vector3d(0, 10, 0)));
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(std::acos(-1.0) / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(pose.rotations[0].isApprox(rz, 1e-12));
  // Partial position channels replace only their component.
  Skeleton partial;
  partial.add_joint({"r", -1, {1, 2, 3}});
  Pose p(1);
  pose_from_channels(partial, ChannelLayout({{C::Yposition}}), std::vector<double>{50}, p);
  EXPECT_THROW(pose_from_channels(partial, arm_layout(), row, p), std::invalid_argument);
  EXPECT_TRUE(p.translations[0].isApprox(Eigen::Vector3d(1, 50, 3)));
}

TEST(Pose, RepeatedAxesAndOrderMatter) {
  const std::vector<C> j = {C::Zrotation, C::Yrotation, C::Zrotation};
  const double deg = std::acos(-1.0) / 180;
  const std::vector<double> v = {30, 40, 50};
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(30 * deg, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(40 * deg, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(50 * deg, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(joint_rotation_from_channels(j, v).isApprox(expected, 1e-12));
  const std::vector<C> swapped = {C::Yrotation, C::Zrotation, C::Zrotation};
  EXPECT_FALSE(joint_rotation_from_channels(swapped, v).isApprox(expected, 1e-6));
}

TEST(Pose, RestPoseUsesOffsets) {
  const Skeleton s = arm();
  const Pose rest = rest_pose(s);
  EXPECT_TRUE(rest.translations[0].isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(rest.rotations[2].isApprox(Eigen::Quaterniond::Identity()));
}

}  // namespace
}  // namespace marionette
