// parse_bvh on small inline texts: the grammar, layout variations, numbers, names, warnings, limits.
#include <charconv>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "allocation_tracker.hpp"
#include "bvh_test_support.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/io/input_error.hpp"
#include "support/joints.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

using testing::parse_error;
using testing::same_bits;
using testing::same_bvh;
using C = Channel;
using testing::channels_of;

// Two joints below a 6-channel root, each with an End Site, and 2 frames.
constexpr std::string_view kSample =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 1 2 3\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Chest\n"
    "\t{\n"
    "\t\tOFFSET 0 5.5 -0.25\n"
    "\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 2 0\n"
    "\t\t}\n"
    "\t}\n"
    "\tJOINT Leg\n"
    "\t{\n"
    "\t\tOFFSET -1 -2 0\n"
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 -3 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0333333\n"
    "1 2 3 4 5 6 7 8 9 10 11 12\n"
    "-1 -2 -3 -4 -5 -6 -7 -8 -9 -10 -11 -12\n";

// A hierarchy wrapped around one joint body, for tests about a single joint.
std::string one_root(std::string_view body, std::string_view motion = "MOTION\nFrames: 0\nFrame Time: 1\n") {
  return fmt::format("HIERARCHY\nROOT R\n{{\n{}\n}}\n{}", body, motion);
}

TEST(BvhReader, ReadsTheSampleExactly) {
  const BvhFile f = parse_bvh(kSample, "t.bvh");
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  ASSERT_EQ(s.joint_count(), 3);
  EXPECT_EQ(s.joint(0).name, "Hips");
  EXPECT_EQ(s.joint(1).name, "Chest");
  EXPECT_EQ(s.joint(2).name, "Leg");
  EXPECT_EQ(std::vector<int>(s.parents().begin(), s.parents().end()), (std::vector<int>{-1, 0, 0}));
  EXPECT_EQ(s.joint(0).offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.joint(1).offset, Eigen::Vector3d(0, 5.5, -0.25));
  EXPECT_EQ(s.joint(2).offset, Eigen::Vector3d(-1, -2, 0));
  EXPECT_EQ(channels_of(l, 0),
            (std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation}));
  EXPECT_EQ(channels_of(l, 1), (std::vector<C>{C::Zrotation, C::Yrotation, C::Xrotation}));
  EXPECT_EQ(channels_of(l, 2), (std::vector<C>{C::Xrotation, C::Yrotation, C::Zrotation}));
  EXPECT_EQ(l.euler_order(0)->name(), "ZXY");
  EXPECT_EQ(l.euler_order(1)->name(), "ZYX");
  EXPECT_EQ(l.euler_order(2)->name(), "XYZ");
  EXPECT_EQ(l.channel_count(), 12);
  EXPECT_EQ(l.offset(0), 0);
  EXPECT_EQ(l.offset(1), 6);
  EXPECT_EQ(l.offset(2), 9);
  EXPECT_EQ(s.roots(), std::vector<int>{0});
  ASSERT_EQ(s.end_sites().size(), 2u);
  EXPECT_EQ(s.end_sites()[0].parent, 1);
  EXPECT_EQ(s.end_sites()[0].offset, Eigen::Vector3d(0, 2, 0));
  EXPECT_EQ(s.end_sites()[1].parent, 2);
  EXPECT_EQ(s.end_sites()[1].offset, Eigen::Vector3d(0, -3, 0));

  const ChannelClip& m = f.motion;
  EXPECT_EQ(m.frame_count, 2);
  EXPECT_EQ(m.channel_count(), 12);
  EXPECT_EQ(m.frame_time, 0.0333333);
  std::vector<double> expected;
  for (int i = 1; i <= 12; ++i) expected.push_back(i);
  for (int i = 1; i <= 12; ++i) expected.push_back(-i);
  EXPECT_EQ(m.values, expected);
  EXPECT_TRUE(f.warnings.empty());
}

TEST(BvhReader, SeveralRootsAndATopLevelJoint) {
  const BvhFile f = parse_bvh(
      "HIERARCHY\n"
      "ROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT A1\n {\n  OFFSET 1 0 0\n  CHANNELS 1 Zrotation\n  End Site\n  {\n   OFFSET 1 0 0\n  }\n }\n}\n"
      "JOINT B\n{\n OFFSET 5 0 0\n CHANNELS 1 Yrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n"
      "ROOT C\n{\n OFFSET 9 0 0\n CHANNELS 0\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3 4 5\n",
      "t.bvh");
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  ASSERT_EQ(s.joint_count(), 4);
  EXPECT_EQ(s.joint(0).name, "A");
  EXPECT_EQ(s.joint(1).name, "A1");
  EXPECT_EQ(s.joint(2).name, "B");
  EXPECT_EQ(s.joint(3).name, "C");
  EXPECT_EQ(std::vector<int>(s.parents().begin(), s.parents().end()), (std::vector<int>{-1, 0, -1, -1}));
  EXPECT_EQ(s.roots(), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(s.joint(2).offset, Eigen::Vector3d(5, 0, 0));
  EXPECT_TRUE(channels_of(l, 3).empty());
  ASSERT_EQ(s.end_sites().size(), 2u);
  EXPECT_EQ(s.end_sites()[0].parent, 1);
  EXPECT_EQ(s.end_sites()[1].parent, 2);
  EXPECT_EQ(l.offset(2), 4);
  EXPECT_EQ(f.motion.values, (std::vector<double>{1, 2, 3, 4, 5}));
}

TEST(BvhReader, JointSiteWithoutChannelsOrChildrenIsAnEndSite) {
  const BvhFile f = parse_bvh(
      "HIERARCHY\nROOT R\n{\n\tOFFSET 0 0 0\n\tCHANNELS 1 Zrotation\n"
      "\tJOINT Site\n\t{\n\t\tOFFSET 1 2 3\n\t\tCHANNELS 0\n\t}\n"  // becomes an End Site
      "\tJOINT Arm\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 1 Xrotation\n"
      "\t\tJOINT Site\n\t\t{\n\t\t\tOFFSET 4 5 6\n\t\t}\n"  // no CHANNELS line: also one
      "\t}\n"
      "\tJOINT Site\n\t{\n\t\tOFFSET 7 8 9\n\t\tCHANNELS 1 Yrotation\n\t}\n"  // animated: a joint
      "}\n"
      "MOTION\nFrames: 1\nFrame Time: 1\n10 20 30\n",
      "t.bvh");
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  ASSERT_EQ(s.joint_count(), 3);
  EXPECT_EQ(s.joint(0).name, "R");
  EXPECT_EQ(s.joint(1).name, "Arm");
  EXPECT_EQ(s.joint(2).name, "Site");
  EXPECT_EQ(s.joint(2).parent, 0);
  EXPECT_EQ(channels_of(l, 2), std::vector<C>{C::Yrotation});
  ASSERT_EQ(s.end_sites().size(), 2u);
  EXPECT_EQ(s.end_sites()[0].parent, 0);
  EXPECT_EQ(s.end_sites()[0].offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.end_sites()[1].parent, 1);
  EXPECT_EQ(s.end_sites()[1].offset, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(l.channel_count(), 3);
  EXPECT_EQ(f.motion.values, (std::vector<double>{10, 20, 30}));
  EXPECT_TRUE(f.warnings.empty());
}

TEST(BvhReader, JointSiteWithAChildStaysAJoint) {
  const BvhFile f = parse_bvh(one_root("OFFSET 0 0 0\nCHANNELS 0\nJOINT Site\n{\nOFFSET 0 1 0\nCHANNELS 0\n"
                                       "End Site\n{\nOFFSET 0 1 0\n}\n}\n"),
                              "t.bvh");
  ASSERT_EQ(f.skeleton.joint_count(), 2);
  EXPECT_EQ(f.skeleton.joint(1).name, "Site");
  ASSERT_EQ(f.skeleton.end_sites().size(), 1u);
  EXPECT_EQ(f.skeleton.end_sites()[0].parent, 1);
}

TEST(BvhReader, RootNamedSiteStaysAJoint) {
  // An End Site needs a parent, so a childless, channel-less root named Site is kept as a joint.
  const BvhFile f = parse_bvh(
      "HIERARCHY\nROOT Site\n{\nOFFSET 1 2 3\nCHANNELS 0\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 1\n",
      "t.bvh");
  ASSERT_EQ(f.skeleton.joint_count(), 1);
  EXPECT_EQ(f.skeleton.joint(0).name, "Site");
  EXPECT_EQ(f.skeleton.joint(0).offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(f.skeleton.end_sites().empty());
}

TEST(BvhReader, EndSiteMayListNoChannels) {
  const BvhFile f = parse_bvh(one_root("OFFSET 0 0 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 0 1 0\nCHANNELS 0\n}"), "t.bvh");
  ASSERT_EQ(f.skeleton.end_sites().size(), 1u);
  EXPECT_EQ(f.skeleton.end_sites()[0].offset, Eigen::Vector3d(0, 1, 0));
}

TEST(BvhReader, ChannelCountsZeroToSixInAnyOrder) {
  // Positions and rotations interleaved; each joint's values are its slice of the row in listed order.
  const BvhFile f = parse_bvh(
      "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "JOINT J1\n{\nOFFSET 0 0 0\nCHANNELS 1 Yrotation\n"
      "JOINT J2\n{\nOFFSET 0 0 0\nCHANNELS 2 Zposition Xrotation\n"
      "JOINT J3\n{\nOFFSET 0 0 0\nCHANNELS 3 Yrotation Xposition Zrotation\n"
      "JOINT J4\n{\nOFFSET 0 0 0\nCHANNELS 4 Zrotation Yposition Xrotation Xposition\n"
      "JOINT J5\n{\nOFFSET 0 0 0\nCHANNELS 5 Xrotation Zposition Yrotation Yposition Zrotation\n"
      "JOINT J6\n{\nOFFSET 0 0 0\nCHANNELS 6 Zrotation Xposition Yrotation Yposition Xrotation Zposition\n"
      "}\n}\n}\n}\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 1\n"
      "1  2 3  4 5 6  7 8 9 10  11 12 13 14 15  16 17 18 19 20 21\n",
      "t.bvh");
  const Skeleton& s = f.skeleton;
  const ChannelLayout& l = f.motion.layout;
  ASSERT_EQ(s.joint_count(), 7);
  EXPECT_EQ(channels_of(l, 0), std::vector<C>{});
  EXPECT_EQ(channels_of(l, 1), std::vector<C>{C::Yrotation});
  EXPECT_EQ(channels_of(l, 2), (std::vector<C>{C::Zposition, C::Xrotation}));
  EXPECT_EQ(channels_of(l, 3), (std::vector<C>{C::Yrotation, C::Xposition, C::Zrotation}));
  EXPECT_EQ(channels_of(l, 4), (std::vector<C>{C::Zrotation, C::Yposition, C::Xrotation, C::Xposition}));
  EXPECT_EQ(channels_of(l, 5), (std::vector<C>{C::Xrotation, C::Zposition, C::Yrotation, C::Yposition, C::Zrotation}));
  EXPECT_EQ(channels_of(l, 6),
            (std::vector<C>{C::Zrotation, C::Xposition, C::Yrotation, C::Yposition, C::Xrotation, C::Zposition}));
  for (int j = 0; j < 7; ++j) EXPECT_EQ(l.offset(j), j * (j - 1) / 2) << j;
  EXPECT_EQ(l.channel_count(), 21);
  EXPECT_FALSE(l.euler_order(0));
  EXPECT_FALSE(l.euler_order(1));
  EXPECT_FALSE(l.euler_order(4));
  EXPECT_EQ(l.euler_order(5)->name(), "XYZ");
  EXPECT_EQ(l.euler_order(6)->name(), "ZYX");
  ASSERT_EQ(f.motion.values.size(), 21u);
  for (int i = 0; i < 21; ++i) EXPECT_EQ(f.motion.values[i], i + 1);
}

TEST(BvhReader, RepeatedRotationChannelsAreAllowed) {
  const BvhFile f = parse_bvh(one_root("OFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Zrotation"), "t.bvh");
  EXPECT_EQ(channels_of(f.motion.layout, 0), (std::vector<C>{C::Zrotation, C::Xrotation, C::Zrotation}));
  EXPECT_EQ(f.motion.layout.euler_order(0)->name(), "ZXZ");
}

TEST(BvhReader, FramesAndFrameTimeWithTabsAndSpaces) {
  const BvhFile f = parse_bvh(one_root("OFFSET 0 0 0\nCHANNELS 1 Xrotation",
                                       "MOTION\r\nFrames:\t3\r\nFrame   Time:\t \t.0083333\t \r\n1\r\n2\r\n3\r\n"),
                              "t.bvh");
  EXPECT_EQ(f.motion.frame_count, 3);
  EXPECT_EQ(f.motion.frame_time, 0.0083333);
  EXPECT_EQ(f.motion.values, (std::vector<double>{1, 2, 3}));
}

// Every layout variation of the sample reads to the same result as the sample.
std::string replace_all(std::string s, std::string_view from, std::string_view to) {
  std::string out;
  std::size_t pos = 0;
  for (std::size_t hit; (hit = s.find(from, pos)) != std::string::npos; pos = hit + from.size()) {
    out.append(s, pos, hit - pos);
    out += to;
  }
  out.append(s, pos, std::string::npos);
  return out;
}

TEST(BvhReader, LineEndsBlanksAndBlankLinesDoNotMatter) {
  const BvhFile reference = parse_bvh(kSample, "t.bvh");
  const std::string sample(kSample);
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"CRLF", replace_all(sample, "\n", "\r\n")},
      {"CR only", replace_all(sample, "\n", "\r")},
      {"tabs to spaces", replace_all(sample, "\t", "    ")},
      {"spaces to runs of tabs and spaces", replace_all(sample, " ", " \t  \t")},
      {"trailing blanks", replace_all(sample, "\n", " \t \n")},
      {"blank lines", replace_all(sample, "\n", "\n\n \t\n")},
      {"blank CRLF lines", replace_all(sample, "\n", "\r\n\r\n\t\r\n")},
      {"form feeds and vertical tabs", replace_all(sample, " ", "\f \v")},
      {"no final line end", sample.substr(0, sample.size() - 1)},
      {"leading blank lines", "\n\n  \n" + sample},
      {"trailing blank lines", sample + "\n \t\n\n"},
  };
  for (const auto& [what, text] : variants) {
    SCOPED_TRACE(what);
    BvhFile f;
    ASSERT_NO_THROW(f = parse_bvh(text, "t.bvh"));
    EXPECT_TRUE(same_bvh(f, reference));
    EXPECT_TRUE(f.warnings.empty());
  }
}

TEST(BvhReader, MixedLineEndsInOneFile) {
  // Each line end chosen at random among LF, CRLF and CR.
  const BvhFile reference = parse_bvh(kSample, "t.bvh");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::string text;
    for (char c : kSample) {
      if (c != '\n') {
        text += c;
        continue;
      }
      const char* ends[] = {"\n", "\r\n", "\r"};
      text += ends[rng() % 3];
    }
    EXPECT_TRUE(same_bvh(parse_bvh(text, "t.bvh"), reference)) << trial;
  }
}

TEST(BvhReader, NumberForms) {
  const BvhFile f = parse_bvh(one_root("OFFSET .0083333 -0 1e-05\nCHANNELS 6 Xposition Yposition Zposition "
                                       "Xrotation Yrotation Zrotation",
                                       "MOTION\nFrames: 2\nFrame Time: .0083333\n"
                                       "+1.5 -0 1e-05 .5 -.25 5.\n"
                                       "1E3 -1.5e+2 +0 0.000 -0.0000 123456789012345678901234567890\n"),
                              "t.bvh");
  const Eigen::Vector3d& o = f.skeleton.joint(0).offset;
  EXPECT_EQ(o.x(), 0.0083333);
  EXPECT_TRUE(same_bits(o.y(), -0.0));
  EXPECT_EQ(o.z(), 1e-05);
  EXPECT_EQ(f.motion.frame_time, 0.0083333);
  const std::vector<double>& v = f.motion.values;
  ASSERT_EQ(v.size(), 12u);
  EXPECT_EQ(v[0], 1.5);
  EXPECT_TRUE(same_bits(v[1], -0.0));
  EXPECT_EQ(v[2], 1e-05);
  EXPECT_EQ(v[3], 0.5);
  EXPECT_EQ(v[4], -0.25);
  EXPECT_EQ(v[5], 5.0);
  EXPECT_EQ(v[6], 1000.0);
  EXPECT_EQ(v[7], -150.0);
  EXPECT_TRUE(same_bits(v[8], 0.0));
  EXPECT_TRUE(same_bits(v[9], 0.0));
  EXPECT_TRUE(same_bits(v[10], -0.0));
  EXPECT_EQ(v[11], 123456789012345678901234567890.0);
}

TEST(BvhReader, PlusSignOnOffsets) {
  const BvhFile f = parse_bvh(one_root("OFFSET +1.5 +0 +2e1\nCHANNELS 0"), "t.bvh");
  EXPECT_EQ(f.skeleton.joint(0).offset, Eigen::Vector3d(1.5, 0, 20));
}

TEST(BvhReader, NamesWithColonsSpacesAndNonAsciiBytes) {
  const BvhFile f = parse_bvh(
      "HIERARCHY\nROOT mixamorig:Hips\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "JOINT Left Upper Arm \t\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "JOINT Schulter_l\xc3\xa4nge\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "JOINT \xe8\x85\x95\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "JOINT raw\xff\xfe bytes\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "}\nMOTION\nFrames: 0\nFrame Time: 1\n",
      "t.bvh");
  const Skeleton& s = f.skeleton;
  ASSERT_EQ(s.joint_count(), 5);
  EXPECT_EQ(s.joint(0).name, "mixamorig:Hips");
  EXPECT_EQ(s.joint(1).name, "Left Upper Arm");
  EXPECT_EQ(s.joint(2).name, "Schulter_l\xc3\xa4nge");
  EXPECT_EQ(s.joint(3).name, "\xe8\x85\x95");
  EXPECT_EQ(s.joint(4).name, "raw\xff\xfe bytes");
  EXPECT_EQ(s.find("mixamorig:Hips"), 0);
}

TEST(BvhReader, BraceOnTheSameLineAsTheName) {
  const BvhFile f = parse_bvh(
      "HIERARCHY\nROOT Hips {\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n"
      " JOINT Chest{\n  OFFSET 0 1 0\n  CHANNELS 1 Xrotation\n"
      "  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n"
      " JOINT Two Words \t{ \n  OFFSET 0 1 0\n  CHANNELS 0\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 1\n1 2\n",
      "t.bvh");
  ASSERT_EQ(f.skeleton.joint_count(), 3);
  EXPECT_EQ(f.skeleton.joint(0).name, "Hips");
  EXPECT_EQ(f.skeleton.joint(1).name, "Chest");
  EXPECT_EQ(f.skeleton.joint(2).name, "Two Words");
  EXPECT_EQ(f.skeleton.joint(2).parent, 0);
}

TEST(BvhReader, OnlyTheLastBraceIsTheJointsBrace) {
  const BvhFile f = read_bvh(testing::test_data("bvh_valid/brace_names.bvh"));
  ASSERT_EQ(f.skeleton.joint_count(), 2);
  EXPECT_EQ(f.skeleton.joint(0).name, "a{");
  EXPECT_EQ(f.skeleton.joint(1).name, "{");
  EXPECT_EQ(f.motion.values, (std::vector<double>{10, 20, -10, -20}));
}

TEST(BvhReader, RepeatedNamesAreRenamedWithAWarning) {
  const BvhFile f = parse_bvh(
      "HIERARCHY\nROOT Arm\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "JOINT Arm\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "  JOINT Arm\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "JOINT Arm_2\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "}\nMOTION\nFrames: 0\nFrame Time: 1\n",
      "dup.bvh");
  const Skeleton& s = f.skeleton;
  ASSERT_EQ(s.joint_count(), 4);
  EXPECT_EQ(s.joint(0).name, "Arm");
  EXPECT_EQ(s.joint(1).name, "Arm_2");
  EXPECT_EQ(s.joint(2).name, "Arm_3");
  EXPECT_EQ(s.joint(3).name, "Arm_2_2");
  EXPECT_EQ(f.warnings, (std::vector<std::string>{
                            "dup.bvh:6:7: warning: joint name \"Arm\" repeats; renamed \"Arm_2\"",
                            "dup.bvh:11:9: warning: joint name \"Arm\" repeats; renamed \"Arm_3\"",
                            "dup.bvh:16:7: warning: joint name \"Arm_2\" repeats; renamed \"Arm_2_2\"",
                        }));
}

TEST(BvhReader, TwentyThousandJointsOfOneNameAreRenamedInOnePass) {
  // A chain of 20 000 joints all called "j": renaming used to look up j_2, j_3, ... afresh for each joint.
  constexpr int kJoints = 20000;
  std::string text = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int j = 1; j < kJoints; ++j) text += "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  for (int j = 0; j < kJoints; ++j) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.1\n0\n";
  const BvhFile f = parse_bvh(text, "chain.bvh");
  ASSERT_EQ(f.skeleton.joint_count(), kJoints);
  for (int j = 0; j < kJoints; ++j) ASSERT_EQ(f.skeleton.joint(j).name, j == 0 ? "j" : fmt::format("j_{}", j + 1));
  EXPECT_EQ(f.warnings.size(), static_cast<std::size_t>(kJoints - 1));
  EXPECT_EQ(f.warnings.back(), fmt::format("chain.bvh:{}:7: warning: joint name \"j\" repeats; renamed \"j_{}\"",
                                           2 + 4 * (kJoints - 1), kJoints));
}

TEST(BvhReader, AJointNamedSiteThatBecomesAnEndSiteGivesItsNameBack) {
  const BvhFile f = parse_bvh(
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\nJOINT Site\n{\nOFFSET 0 1 0\n}\n"
      "JOINT Site\n{\nOFFSET 0 1 0\nCHANNELS 0\nJOINT b\n{\nOFFSET 0 1 0\nCHANNELS 0\n}\n}\n}\n"
      "MOTION\nFrames: 0\nFrame Time: 0.1\n",
      "site.bvh");
  ASSERT_EQ(f.skeleton.joint_count(), 3);
  EXPECT_EQ(f.skeleton.joint(1).name, "Site");
  EXPECT_EQ(f.skeleton.end_sites().size(), 1u);
  EXPECT_TRUE(f.warnings.empty());
}

TEST(BvhReader, MoreRowsThanDeclaredReadsTheDeclaredCountWithAWarning) {
  const BvhFile f = parse_bvh(one_root("OFFSET 0 0 0\nCHANNELS 2 Xrotation Yrotation",
                                       "MOTION\nFrames: 2\nFrame Time: 1\n1 2\n3 4\n\n5 6\n  7 8\n"),
                              "extra.bvh");
  EXPECT_EQ(f.motion.frame_count, 2);
  EXPECT_EQ(f.motion.values, (std::vector<double>{1, 2, 3, 4}));
  // Line 13 is the first ignored row; the extra rows are not parsed, only counted.
  EXPECT_EQ(f.warnings, std::vector<std::string>{
                            "extra.bvh:13:1: warning: 2 motion rows after the 2 declared by \"Frames:\" ignored"});
}

TEST(BvhReader, ExtraRowsAfterZeroFramesAreIgnoredWithAWarning) {
  const BvhFile f = parse_bvh(
      one_root("OFFSET 0 0 0\nCHANNELS 1 Xrotation", "MOTION\r\nFrames: 0\r\nFrame Time: 1\r\n\r\n  x y\r\n"), "t.bvh");
  EXPECT_EQ(f.motion.frame_count, 0);
  EXPECT_TRUE(f.motion.values.empty());
  EXPECT_EQ(f.warnings,
            std::vector<std::string>{"t.bvh:11:3: warning: 1 motion row after the 0 declared by \"Frames:\" ignored"});
}

TEST(BvhReader, BlankLinesBetweenMotionRowsAreSkipped) {
  const BvhFile f = parse_bvh(one_root("OFFSET 0 0 0\nCHANNELS 2 Xrotation Yrotation",
                                       "MOTION\nFrames: 3\nFrame Time: 1\n\n1 2\n \t\n\n3 4\r\n\r\n5 6"),
                              "t.bvh");
  EXPECT_EQ(f.motion.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(f.warnings.empty());
}

TEST(BvhReader, SkeletonWithoutChannels) {
  const BvhFile f =
      parse_bvh(one_root("OFFSET 1 2 3\nCHANNELS 0", "MOTION\nFrames: 2\nFrame Time: 0.5\n\n\n"), "t.bvh");
  EXPECT_EQ(f.motion.channel_count(), 0);
  EXPECT_EQ(f.motion.frame_count, 2);
  EXPECT_TRUE(f.motion.values.empty());
}

TEST(BvhReader, DeepChainLoadsWithoutRecursion) {
  // 100 000 nested joints: the reader keeps open joints on its own stack, not the call stack.
  constexpr int kDepth = 100000;
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n";
  for (int i = 1; i < kDepth; ++i) fmt::format_to(std::back_inserter(text), "JOINT j{}\n{{\nOFFSET 0 1 0\n", i);
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int i = 0; i < kDepth; ++i) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 1\n45\n";
  const BvhFile f = parse_bvh(text, "deep.bvh");
  ASSERT_EQ(f.skeleton.joint_count(), kDepth);
  EXPECT_EQ(f.skeleton.joint(kDepth - 1).name, fmt::format("j{}", kDepth - 1));
  EXPECT_EQ(f.skeleton.joint(kDepth - 1).parent, kDepth - 2);
  ASSERT_EQ(f.skeleton.end_sites().size(), 1u);
  EXPECT_EQ(f.skeleton.end_sites()[0].parent, kDepth - 1);
  EXPECT_EQ(f.motion.values, std::vector<double>{45});
  // Written back, it stays small: indentation is capped, not quadratic in the depth.
  const std::string written = format_bvh(f.skeleton, f.motion);
  EXPECT_LT(written.size(), 250u * kDepth);  // about 160 bytes a joint
  EXPECT_EQ(parse_bvh(written, "deep_again.bvh").skeleton.joint_count(), kDepth);
}

TEST(BvhReader, Utf8ByteOrderMarkIsSkipped) {
  const BvhFile f = parse_bvh(
      "\xEF\xBB\xBFHIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\n"
      "Frames: 1\nFrame Time: 0.5\n7\n",
      "bom.bvh");
  EXPECT_EQ(f.skeleton.joint(0).name, "a");
  EXPECT_EQ(f.motion.values, std::vector<double>{7});
}

TEST(BvhReader, FrameCountBeyondIntFailsCleanly) {
  EXPECT_EQ(
      parse_error(one_root("OFFSET 0 0 0\nCHANNELS 1 Xrotation", "MOTION\nFrames: 99999999999\nFrame Time: 1\n1\n")),
      "8:9: expected a frame count (a whole number from 0 to 2147483647), found \"99999999999\"");
}

TEST(BvhReader, HugeDeclaredFrameCountAllocatesOnlyWhatTheTextHolds) {
  const std::string text = one_root("OFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation",
                                    "MOTION\nFrames: 2000000000\nFrame Time: 1\n1 2 3\n");
  testing::reset_largest_allocation();
  EXPECT_EQ(parse_error(text),
            "11:1: expected 2000000000 motion rows (\"Frames: 2000000000\"), found end of file "
            "after 1 row");
  // 6e9 values were declared; a few KiB is all this text can justify.
  EXPECT_LT(testing::largest_allocation(), std::size_t{1} << 20);
}

TEST(BvhReader, HugeFrameCountWithoutChannelsIsRejected) {
  // Rows of a skeleton without channels are empty, so only the lines after the frame time back the count.
  const std::string text = one_root("OFFSET 0 0 0\nCHANNELS 0", "MOTION\nFrames: 2000000000\nFrame Time: 1\n\n");
  EXPECT_EQ(parse_error(text),
            "8:9: expected a frame count of at most 3 for a skeleton without channels (one "
            "line per frame), found \"2000000000\"");
}

// Motion rows of random layout and number forms against a naive reader: many short rows, and rows of 12 000
// values (over 64 KiB each).
TEST(BvhReader, MotionMatchesANaiveReader) {
  std::mt19937_64 rng(12345);
  for (const int channels : {1, 3, 7, 12000}) {
    SCOPED_TRACE(channels);
    std::string hierarchy = "HIERARCHY\n";
    const int joints = (channels + 5) / 6;
    int left = channels;
    for (int j = 0; j < joints; ++j) {
      const int n = std::min(left, 6);
      left -= n;
      fmt::format_to(std::back_inserter(hierarchy), "ROOT r{}\n{{\nOFFSET 0 0 0\nCHANNELS {}", j, n);
      const char* names[] = {" Xposition", " Yposition", " Zposition", " Xrotation", " Yrotation", " Zrotation"};
      for (int c = 0; c < n; ++c) hierarchy += names[c];
      hierarchy += "\n}\n";
    }
    const int frames = channels > 1000 ? 12 : 40000 / channels;
    std::string text = hierarchy + fmt::format("MOTION\nFrames: {}\nFrame Time: 0.01\n", frames);
    std::vector<double> expected;
    const char* blanks[] = {" ", "  ", "\t", " \t ", "\f", "\v"};
    const char* ends[] = {"\n", "\r\n", "\r", " \n", "\n\n", "\t\r\n \r\n"};
    for (int f = 0; f < frames; ++f) {
      std::string row;
      if (rng() % 8 == 0) row += blanks[rng() % 6];
      for (int c = 0; c < channels; ++c) {
        if (c > 0) row += blanks[rng() % 6];
        std::string number;
        switch (rng() % 6) {
          case 0:
            number = fmt::format("{}", static_cast<double>(static_cast<std::int64_t>(rng() % 2000001) - 1000000) / 1e4);
            break;
          case 1: number = fmt::format("{:.6f}", std::ldexp(static_cast<double>(rng() % 1000000), -10)); break;
          case 2: number = fmt::format("{:e}", static_cast<double>(rng()) * 1e-15); break;
          case 3: number = fmt::format("-{}.{:07}", rng() % 1000, rng() % 10000000); break;
          case 4: number = fmt::format("{}", rng() % 100); break;
          default:
            number =
                fmt::format("{:.17g}", std::bit_cast<double>((rng() & 0x3fffffffffffffffULL) | 0x3000000000000000ULL));
            break;
        }
        double v = 0;
        std::from_chars(number.data(), number.data() + number.size(), v);
        expected.push_back(v);
        row += number;
      }
      text += row + ends[rng() % 6];
    }
    const BvhFile parsed = parse_bvh(text, "t.bvh");
    ASSERT_EQ(parsed.motion.values.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      ASSERT_TRUE(same_bits(parsed.motion.values[i], expected[i]))
          << i << ": " << parsed.motion.values[i] << " vs " << expected[i];
    EXPECT_TRUE(parsed.warnings.empty());
  }
}

TEST(BvhReader, MotionErrorsFarIntoTheFileNameTheirLine) {
  // A bad value 25 000 CR-ended rows in: the message's line and column count every line before it.
  std::string text = one_root("OFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation",
                              "MOTION\r\nFrames: 30000\r\nFrame Time: 1\r\n");
  const int first_row_line = 10;
  for (int f = 0; f < 30000; ++f) text += f == 25000 ? "1.25 -2.5 1.2.3\r" : "1.25 -2.5 3.75\r";
  EXPECT_EQ(parse_error(text), fmt::format("{}:11: expected a number, found \"1.2.3\"", first_row_line + 25000));
  std::string short_row = text;
  short_row.replace(short_row.find("1.2.3"), 5, "");
  EXPECT_EQ(parse_error(short_row),
            fmt::format("{}:11: expected 3 values in motion row 25001, found 2 values", first_row_line + 25000));
}

TEST(BvhReader, FileNameIsTheMessagePrefix) {
  EXPECT_EQ(testing::input_error_of([] { parse_bvh("HIERARCHY\nROOT\n", "some/dir/walk.bvh"); }),
            "some/dir/walk.bvh:2:5: expected a joint name, found end of line");
}

TEST(BvhReader, ReadBvhReportsAMissingFile) {
  EXPECT_EQ(testing::input_error_of([] { read_bvh("/nonexistent/dir/x.bvh"); }),
            "/nonexistent/dir/x.bvh: cannot open: No such file or directory");
}

}  // namespace
}  // namespace marionette
