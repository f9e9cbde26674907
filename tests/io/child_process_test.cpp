#include "marionette/io/child_process.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "support/sanitizer.hpp"

namespace marionette {
namespace {

using testing::kAddressSanitizer;
using End = ChildOutcome::End;

TEST(ChildProcess, TheReplyComesBackWhole) {
  const ChildOutcome o = run_in_child([](std::string& reply) { reply.assign(300000, 'r'); }, {});
  EXPECT_EQ(o.end, End::Replied);
  EXPECT_EQ(o.reply, std::string(300000, 'r'));
}

TEST(ChildProcess, ACrashEndsTheChildOnly) {
  const ChildLimits limits;
  const ChildOutcome o = run_in_child([](std::string&) { std::abort(); }, limits);
  EXPECT_EQ(o.end, End::Signaled);
  EXPECT_EQ(o.signal, SIGABRT);
  EXPECT_TRUE(o.reply.empty());
  EXPECT_EQ(o.describe(limits), "one that crashed it (signal 6, SIGABRT)");
}

TEST(ChildProcess, AHangIsKilledAtTheTimeLimit) {
  ChildLimits limits;
  limits.seconds = 0.3;
  const ChildOutcome o = run_in_child(
      [](std::string& reply) {
        reply = "never sent";
        for (;;) ::pause();
      },
      limits);
  EXPECT_EQ(o.end, End::TimedOut);
  EXPECT_TRUE(o.reply.empty());
  EXPECT_EQ(o.describe(limits), "one that it did not finish within 0.3 s");
}

TEST(ChildProcess, ExceptionsAndOversizedRepliesAreFailures) {
  ChildLimits limits;
  EXPECT_EQ(run_in_child([](std::string&) { throw std::runtime_error("x"); }, limits).end, End::Exited);
  limits.max_reply_bytes = 1000;
  EXPECT_EQ(run_in_child([](std::string& reply) { reply.assign(5000, 'r'); }, limits).end, End::ReplyTooLarge);
}

TEST(ChildProcess, MemoryIsLimited) {
  if (kAddressSanitizer) GTEST_SKIP() << "RLIMIT_AS is not applied under AddressSanitizer";
  ChildLimits limits;
  limits.memory_bytes = std::size_t{64} << 20;
  const ChildOutcome o = run_in_child(
      [](std::string& reply) {
        std::vector<char> big(std::size_t{1} << 30, 'x');
        reply = big.back();
      },
      limits);
  EXPECT_EQ(o.end, End::OutOfMemory);
  EXPECT_EQ(o.describe(limits), "one that needs more than 64 MiB of memory");
}

}  // namespace
}  // namespace marionette
