#include "marionette/io/unique_names.hpp"

#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace marionette {
namespace {

TEST(UniqueNames, RepeatsGetTheFirstFreeSuffix) {
  UniqueNames names;
  EXPECT_EQ(names.take("a"), "a");
  EXPECT_EQ(names.take("a_3"), "a_3");  // a name the file gives itself
  EXPECT_EQ(names.take("a"), "a_2");
  EXPECT_EQ(names.take("a"), "a_4");  // past a_3, which is taken
  EXPECT_EQ(names.take("a_2"), "a_2_2");
  EXPECT_EQ(names.take(""), "");
  EXPECT_EQ(names.take(""), "_2");
  EXPECT_TRUE(names.taken("a_4"));
  EXPECT_FALSE(names.taken("a_5"));
}

TEST(UniqueNames, AReleasedNameCanBeTakenAgain) {
  UniqueNames names;
  EXPECT_EQ(names.take("Site"), "Site");
  names.release("Site");
  EXPECT_FALSE(names.taken("Site"));
  EXPECT_EQ(names.take("Site"), "Site");
  EXPECT_EQ(names.take("Site"), "Site_2");
}

TEST(UniqueNames, TwentyThousandRepeatsOfOneName) {
  UniqueNames names;
  for (int k = 1; k <= 20000; ++k) ASSERT_EQ(names.take("j"), k == 1 ? "j" : fmt::format("j_{}", k));
  // Names that collide with the suffixes handed out continue after them.
  EXPECT_EQ(names.take("j_20000"), "j_20000_2");
  EXPECT_EQ(names.take("j"), "j_20001");
}

}  // namespace
}  // namespace marionette
