// Facts about the real-world BVH files in ../shared/data/bvh, each checked against the file's text (see
// shared/data/SOURCES.md). Skipped without the data, failed without it when CI=true.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/bvh/bvh.hpp"
#include "marionette/io/file.hpp"
#include "support/joints.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using testing::shared_data;
using testing::shared_data_dir;
using C = Channel;
using testing::channels_of;

const std::vector<Channel> kPositions = {C::Xposition, C::Yposition, C::Zposition};

std::map<std::string, int> order_counts(const ChannelLayout& l) {
  std::map<std::string, int> counts;
  for (int j = 0; j < l.joint_count(); ++j) ++counts[l.euler_order(j) ? l.euler_order(j)->name() : "none"];
  return counts;
}

std::vector<double> first_values(const BvhFile& f, int frame, int n) {
  const auto row = f.motion.frame(frame);
  return {row.begin(), row.begin() + n};
}

// The rotation order of each CHANNELS line of the hierarchy, read with a plain line scan (independent of the
// reader), skipping CHANNELS 0.
std::vector<std::string> channel_orders_in_text(const std::string& text) {
  std::vector<std::string> orders;
  std::size_t pos = 0;
  const std::size_t motion = text.find("MOTION");
  while ((pos = text.find("CHANNELS", pos)) != std::string::npos && pos < motion) {
    const std::size_t end = text.find_first_of("\r\n", pos);
    const std::string line = text.substr(pos, end - pos);
    std::string order;
    for (std::size_t r = line.find("rotation"); r != std::string::npos; r = line.find("rotation", r + 1))
      order += line[r - 1];
    if (line.find("CHANNELS 0") == std::string::npos) orders.push_back(order);
    pos = end;
  }
  return orders;
}

// The count after "Frames:", read with a plain scan of the text (independent of the reader); -1 without one.
long long declared_frames(const std::string& text) {
  const std::size_t at = text.find("Frames:");
  return at == std::string::npos ? -1 : std::atoll(text.c_str() + at + 7);
}

// Every .bvh file under shared/data/bvh, whatever folders it gains: the log lists each file read, and a file
// that does not load fails by its name.
TEST(BvhSharedData, EveryFileLoads) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(shared_data("bvh")))
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no .bvh file under " << shared_data("bvh");
  for (const fs::path& path : files) {
    std::printf("reading %s\n", fs::relative(path, shared_data_dir()).c_str());
    BvhFile f;
    try {
      f = read_bvh(path);
    } catch (const std::exception& e) {
      ADD_FAILURE() << path.string() << " does not load: " << e.what();
      continue;
    }
    EXPECT_GT(f.skeleton.joint_count(), 0) << path;
    EXPECT_EQ(f.motion.frame_count, declared_frames(read_file(path))) << path;
    EXPECT_EQ(f.motion.values.size(), static_cast<std::size_t>(f.motion.frame_count) *
                                          static_cast<std::size_t>(f.motion.layout.channel_count()))
        << path;
  }
  std::printf("read %zu files\n", files.size());
}

TEST(BvhSharedData, Cmu0101) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const BvhFile f = read_bvh(shared_data("bvh/cmu/01_01.bvh"));
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  EXPECT_EQ(s.joint_count(), 31);
  EXPECT_EQ(s.end_sites().size(), 7u);
  EXPECT_EQ(f.motion.frame_count, 2752);
  EXPECT_EQ(f.motion.frame_time, 0.0083333);  // written ".0083333"
  EXPECT_EQ(order_counts(l), (std::map<std::string, int>{{"ZYX", 31}}));
  EXPECT_EQ(s.joint(0).name, "Hips");
  EXPECT_EQ(channels_of(l, 0),
            (std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Yrotation, C::Xrotation}));
  for (int j = 1; j < s.joint_count(); ++j) EXPECT_EQ(channels_of(l, j).size(), 3u) << s.joint(j).name;
  EXPECT_EQ(l.channel_count(), 96);
  EXPECT_EQ(s.joint(1).name, "LHipJoint");
  EXPECT_EQ(s.joint(1).parent, 0);
  EXPECT_EQ(first_values(f, 0, 4), (std::vector<double>{9.3722, 17.8693, -17.3198, 0}));
  EXPECT_EQ(first_values(f, 2751, 4), (std::vector<double>{8.8787, 17.8124, 38.5426, -186.9220}));
  EXPECT_TRUE(f.warnings.empty());
}

TEST(BvhSharedData, BoxingToesHasOneRowMoreThanDeclared) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const fs::path path = shared_data("bvh/misc/Boxing_Toes.bvh");
  const BvhFile f = read_bvh(path);
  EXPECT_EQ(f.skeleton.joint_count(), 21);
  EXPECT_EQ(f.skeleton.end_sites().size(), 5u);
  EXPECT_EQ(f.motion.frame_count, 3069);
  EXPECT_EQ(f.motion.frame_time, 0.01);
  EXPECT_EQ(order_counts(f.motion.layout), (std::map<std::string, int>{{"ZXY", 21}}));
  // The 3070th row, on line 3199, is the one ignored; the last one read is line 3198.
  EXPECT_EQ(f.warnings, std::vector<std::string>{path.string() + ":3199:1: warning: 1 motion row after the 3069 "
                                                                 "declared by \"Frames:\" ignored"});
  EXPECT_EQ(first_values(f, 0, 3), (std::vector<double>{-6.101614, 91.753342, 50.165031}));
  EXPECT_EQ(first_values(f, 3068, 3), (std::vector<double>{27.826735, 91.938004, -5.137216}));
}

TEST(BvhSharedData, GenoBindAndStance) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  for (const char* name : {"bvh/lafan1/Geno_bind.bvh", "bvh/lafan1/Geno_stance.bvh"}) {
    SCOPED_TRACE(name);
    const BvhFile f = read_bvh(shared_data(name));
    const Skeleton& s = f.skeleton;
    const ChannelLayout& l = f.motion.layout;
    EXPECT_EQ(s.joint_count(), 75);
    EXPECT_EQ(s.end_sites().size(), 21u);
    EXPECT_EQ(f.motion.frame_count, 2);
    EXPECT_EQ(f.motion.frame_time, 0.016667);
    for (int j = 0; j < s.joint_count(); ++j) {
      ASSERT_EQ(channels_of(l, j).size(), 6u) << s.joint(j).name;
      EXPECT_EQ(std::vector<C>(l.channels(j).begin(), l.channels(j).begin() + 3), kPositions);
    }
    EXPECT_EQ(order_counts(l), (std::map<std::string, int>{{"ZYX", 75}}));
    EXPECT_TRUE(f.warnings.empty());
  }
  const BvhFile bind = read_bvh(shared_data("bvh/lafan1/Geno_bind.bvh"));
  EXPECT_EQ(first_values(bind, 0, 7), (std::vector<double>{0.0136489431, 85.5290222, -2.13670418, -0.106775223,
                                                           0.990737582, -1.95232655, 2.30099286e-05}));
}

TEST(BvhSharedData, BandaiAllJointsSixChannelZxy) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const std::vector<std::pair<const char*, int>> files = {
      {"bvh/misc/bandai/dataset-1_dance-short_normal_001.bvh", 1901},
      {"bvh/misc/bandai/dataset-1_walk_normal_001.bvh", 195},
      {"bvh/misc/bandai/dataset-2_run_normal_001.bvh", 68}};
  for (const auto& [name, frames] : files) {
    SCOPED_TRACE(name);
    const BvhFile f = read_bvh(shared_data(name));
    const Skeleton& s = f.skeleton;
    const ChannelLayout& l = f.motion.layout;
    EXPECT_EQ(s.joint_count(), 22);
    EXPECT_EQ(s.end_sites().size(), 5u);
    EXPECT_EQ(f.motion.frame_count, frames);
    EXPECT_EQ(f.motion.frame_time, 0.0333333);
    EXPECT_EQ(s.joint(0).name, "joint_Root");
    for (int j = 0; j < s.joint_count(); ++j)
      EXPECT_EQ(channels_of(l, j),
                (std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation}))
          << s.joint(j).name;
    EXPECT_EQ(order_counts(l), (std::map<std::string, int>{{"ZXY", 22}}));
  }
}

TEST(BvhSharedData, SambaMixedOrdersPerJoint) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const fs::path path = shared_data("bvh/misc/samba_dancing_mixed_orders.bvh");
  const BvhFile f = read_bvh(path);
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  EXPECT_EQ(s.joint_count(), 53);
  EXPECT_EQ(s.end_sites().size(), 13u);
  EXPECT_EQ(f.motion.frame_count, 717);
  EXPECT_EQ(f.motion.frame_time, 0.0333333);
  EXPECT_EQ(order_counts(l),
            (std::map<std::string, int>{{"XYZ", 14}, {"XZY", 2}, {"YXZ", 1}, {"ZXY", 34}, {"ZYX", 2}}));
  const auto order_of = [&](const char* joint) { return l.euler_order(*s.find(joint))->name(); };
  EXPECT_EQ(s.joint(0).name, "Beta:Hips");
  EXPECT_EQ(order_of("Beta:Hips"), "YXZ");
  EXPECT_EQ(channels_of(l, 0),
            (std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Yrotation, C::Xrotation, C::Zrotation}));
  EXPECT_EQ(order_of("Beta:Spine"), "XYZ");
  EXPECT_EQ(order_of("Beta:Head"), "XYZ");
  EXPECT_EQ(order_of("Beta:LeftShoulder"), "ZXY");
  EXPECT_EQ(order_of("Beta:LeftForeArm"), "XZY");
  EXPECT_EQ(order_of("Beta:RightForeArm"), "XZY");
  EXPECT_EQ(order_of("Beta:LeftHand"), "ZYX");
  EXPECT_EQ(order_of("Beta:RightHand"), "ZYX");
  EXPECT_EQ(order_of("Beta:RightHandPinky3"), "ZXY");
  EXPECT_EQ(order_of("Beta:RightToeBase"), "XYZ");
  // Every joint, in file order, has the order its CHANNELS line lists.
  const std::vector<std::string> in_text = channel_orders_in_text(read_file(path));
  ASSERT_EQ(in_text.size(), 53u);
  for (int j = 0; j < s.joint_count(); ++j) EXPECT_EQ(l.euler_order(j)->name(), in_text[j]) << s.joint(j).name;
  EXPECT_EQ(first_values(f, 0, 4), (std::vector<double>{-1.4564, 90.7459, 25.6309, 83.9250}));
}

TEST(BvhSharedData, TposeJointSitesBecomeEndSites) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const BvhFile f = read_bvh(shared_data("bvh/misc/tpose_channels0_sites.bvh"));
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  EXPECT_EQ(s.joint_count(), 53);  // 66 JOINTs, of which 13 are "JOINT Site" with CHANNELS 0
  EXPECT_EQ(s.end_sites().size(), 13u);
  EXPECT_FALSE(s.find("Site"));
  EXPECT_EQ(s.joint(0).name, "Beta:Hips");  // a top-level JOINT as the root
  EXPECT_EQ(s.roots(), std::vector<int>{0});
  EXPECT_EQ(f.motion.frame_count, 1);
  EXPECT_EQ(l.channel_count(), 6 + 52 * 3);
  // The head's tip: "JOINT Site" below Beta:Head with OFFSET 0.0000 23.0297 0.1231.
  const int head = *s.find("Beta:Head");
  const auto tip =
      std::find_if(s.end_sites().begin(), s.end_sites().end(), [&](const EndSite& e) { return e.parent == head; });
  ASSERT_NE(tip, s.end_sites().end());
  EXPECT_EQ(tip->offset, Eigen::Vector3d(0, 23.0297, 0.1231));
  EXPECT_TRUE(f.warnings.empty());
  // The same rig as the samba file: same joints, parents and orders.
  const BvhFile samba = read_bvh(shared_data("bvh/misc/samba_dancing_mixed_orders.bvh"));
  ASSERT_EQ(samba.skeleton.joint_count(), s.joint_count());
  for (int j = 0; j < s.joint_count(); ++j) {
    EXPECT_EQ(samba.skeleton.joint(j).name, s.joint(j).name);
    EXPECT_EQ(samba.skeleton.joint(j).parent, s.joint(j).parent);
    EXPECT_EQ(channels_of(samba.motion.layout, j), channels_of(l, j));
  }
}

TEST(BvhSharedData, MixamoNamesWithColons) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const BvhFile f = read_bvh(shared_data("bvh/misc/mixamo_test_freebvh.bvh"));
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  EXPECT_EQ(s.joint_count(), 55);
  EXPECT_EQ(s.end_sites().size(), 15u);
  EXPECT_EQ(f.motion.frame_count, 69);
  EXPECT_EQ(s.joint(0).name, "mixamorig:Hips");
  EXPECT_EQ(s.joint(1).name, "mixamorig:Spine");
  for (int j = 0; j < s.joint_count(); ++j) EXPECT_EQ(s.joint(j).name.rfind("mixamorig:", 0), 0u) << s.joint(j).name;
  EXPECT_EQ(order_counts(l), (std::map<std::string, int>{{"ZYX", 55}}));
  EXPECT_EQ(first_values(f, 68, 3), (std::vector<double>{0.2396, 98.2948, 0.5226}));
}

TEST(BvhSharedData, MocapBankCrlf) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const fs::path path = shared_data("bvh/misc/mocapbank_test_mocapbank.bvh");
  ASSERT_NE(read_file(path).find("\r\n"), std::string::npos);
  const BvhFile f = read_bvh(path);
  EXPECT_EQ(f.skeleton.joint_count(), 19);
  EXPECT_EQ(f.skeleton.end_sites().size(), 5u);
  EXPECT_EQ(f.motion.frame_count, 455);
  EXPECT_EQ(f.motion.frame_time, 0.033333);  // "Frame Time:\t0.033333"
  EXPECT_EQ(order_counts(f.motion.layout), (std::map<std::string, int>{{"ZXY", 19}}));
  EXPECT_EQ(first_values(f, 0, 4), (std::vector<double>{-44.0003, 93.5663, 229.0256, -7.98}));
  EXPECT_EQ(first_values(f, 454, 4), (std::vector<double>{-47.3922, 94.1088, 230.5628, -3.80}));
}

TEST(BvhSharedData, BvhioExample) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const BvhFile f = read_bvh(shared_data("bvh/misc/bvhio_example.bvh"));
  EXPECT_EQ(f.skeleton.joint_count(), 18);
  EXPECT_EQ(f.skeleton.end_sites().size(), 5u);
  EXPECT_EQ(f.motion.frame_count, 2);  // a blank line between MOTION and "Frames:"
  EXPECT_EQ(order_counts(f.motion.layout), (std::map<std::string, int>{{"ZXY", 18}}));
  EXPECT_EQ(first_values(f, 1, 3), (std::vector<double>{7.81, 35.10, 86.47}));
}

TEST(BvhSharedData, Av8WalkXyz) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const BvhFile f = read_bvh(shared_data("bvh/misc/AV_8Walk_Meredith_HVHA_Rep1.bvh"));
  EXPECT_EQ(f.skeleton.joint_count(), 23);
  EXPECT_EQ(f.skeleton.end_sites().size(), 7u);
  EXPECT_EQ(f.motion.frame_count, 1064);
  EXPECT_EQ(f.motion.frame_time, 0.008333);
  EXPECT_EQ(order_counts(f.motion.layout), (std::map<std::string, int>{{"XYZ", 23}}));
  EXPECT_EQ(first_values(f, 1063, 3), (std::vector<double>{-17.5970, 32.5155, -155.1930}));
}

TEST(BvhSharedData, BandaiLocomotionSet) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  int files = 0;
  long long frames = 0;
  for (const auto& entry : fs::directory_iterator(shared_data("bvh/bandai-locomotion"))) {
    const BvhFile f = read_bvh(entry.path());
    EXPECT_EQ(f.skeleton.joint_count(), 22) << entry.path();
    EXPECT_EQ(f.motion.layout.channel_count(), 132) << entry.path();
    frames += f.motion.frame_count;
    ++files;
  }
  EXPECT_EQ(files, 145);
  EXPECT_EQ(frames, 21791);  // as SOURCES.md states
}

}  // namespace
}  // namespace marionette
