#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <thread>

#include "gtamp/core/deadline.hpp"

namespace gtamp {
namespace {

using namespace std::chrono_literals;

TEST(Deadline, ExpiresAfterItsDuration) {
  // Generous margins: the test machine may be loaded.
  const Deadline d = Deadline::in(0.25);
  EXPECT_FALSE(d.expired());
  EXPECT_GT(d.remaining(), 0.0);
  EXPECT_LE(d.remaining(), 0.25);
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(d.expired());
  EXPECT_EQ(d.remaining(), 0.0);
}

TEST(Deadline, ZeroAndNegativeDurationsAreAlreadyExpired) {
  EXPECT_TRUE(Deadline::in(0.0).expired());
  EXPECT_TRUE(Deadline::in(-5.0).expired());
  EXPECT_EQ(Deadline::in(-5.0).remaining(), 0.0);
}

TEST(Deadline, NeverDoesNotExpireButReportsALargeRemainder) {
  const Deadline d = Deadline::never();
  EXPECT_FALSE(d.expired());
  EXPECT_GT(d.remaining(), 1e6);
}

TEST(Deadline, HugeAndInfiniteDurationsNeverExpire) {
  // 1e10 s is past the steady clock's nanosecond range: it must saturate, not wrap around.
  for (double s : {1e10, 1e12, 1e300, std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(Deadline::in(s).expired()) << s;
    EXPECT_GT(Deadline::in(s).remaining(), 1e6) << s;
    EXPECT_FALSE(Deadline::never().capped(s).expired()) << s;
    EXPECT_LE(Deadline::in(10.0).capped(s).remaining(), 10.0) << s;
  }
  EXPECT_FALSE(Deadline::in(1e8).expired());
  EXPECT_GT(Deadline::in(1e8).remaining(), 0.99e8);
}

TEST(Deadline, CancelTokenIsSharedByCopies) {
  CancelToken token;
  const CancelToken copy = token;
  const Deadline d = Deadline::never(token);
  const Deadline d_copy = d;
  const Deadline timed = Deadline::in(100.0, copy);
  EXPECT_FALSE(d.expired());
  EXPECT_FALSE(timed.expired());
  copy.cancel();                   // cancelling through one copy ...
  EXPECT_TRUE(token.cancelled());  // ... is seen by all of them
  EXPECT_TRUE(d.expired());
  EXPECT_TRUE(d_copy.expired());
  EXPECT_TRUE(timed.expired());
  EXPECT_EQ(d.remaining(), 0.0);
  EXPECT_EQ(timed.remaining(), 0.0);
}

TEST(Deadline, IndependentTokensAreIndependent) {
  CancelToken a, b;
  a.cancel();
  EXPECT_TRUE(a.cancelled());
  EXPECT_FALSE(b.cancelled());
  EXPECT_FALSE(Deadline::never(b).expired());
}

TEST(Deadline, CancelFromAnotherThread) {
  CancelToken token;
  const Deadline d = Deadline::never(token);
  std::thread t([token] {
    std::this_thread::sleep_for(20ms);
    token.cancel();
  });
  const auto start = std::chrono::steady_clock::now();
  while (!d.expired() && std::chrono::steady_clock::now() - start < 5s) std::this_thread::yield();
  t.join();
  EXPECT_TRUE(d.expired());
}

TEST(Deadline, CappedTakesTheEarlierDeadline) {
  // A never deadline capped to 0.25 s expires after 0.25 s.
  const Deadline capped_never = Deadline::never().capped(0.25);
  EXPECT_FALSE(capped_never.expired());
  EXPECT_LE(capped_never.remaining(), 0.25);
  // A 0.25 s deadline capped to 100 s still expires after 0.25 s.
  const Deadline short_one = Deadline::in(0.25);
  const Deadline capped_long = short_one.capped(100.0);
  EXPECT_LE(capped_long.remaining(), 0.25);
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(capped_never.expired());
  EXPECT_TRUE(capped_long.expired());
  // A long deadline capped to a short time ends at the short time.
  const Deadline capped_short = Deadline::in(100.0).capped(0.02);
  EXPECT_LE(capped_short.remaining(), 0.02);
  EXPECT_GT(Deadline::in(100.0).capped(50.0).remaining(), 40.0);
}

TEST(Deadline, CappedKeepsTheToken) {
  CancelToken token;
  const Deadline capped = Deadline::in(100.0, token).capped(50.0);
  const Deadline capped2 = Deadline::in(1.0, token).capped(50.0);
  EXPECT_FALSE(capped.expired());
  token.cancel();
  EXPECT_TRUE(capped.expired());
  EXPECT_TRUE(capped2.expired());
}

}  // namespace
}  // namespace gtamp
