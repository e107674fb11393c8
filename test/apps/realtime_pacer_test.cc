// The real-time pacer: absolute deadlines, overruns, period-error figures. These check
// behaviour against the monotonic clock (a tick must not start before its deadline; a tick
// that starts after it is counted), not speed.
#include "realtime_pacer.h"

#include <time.h>

#include <gtest/gtest.h>

namespace steerfeel::apps {
namespace {

double NowS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void BusyFor(double s) {
  const double end = NowS() + s;
  while (NowS() < end) {
  }
}

TEST(RealTimePacer, NoTickStartsBeforeItsAbsoluteDeadline) {
  RealTimePacer p(2e-3);
  ASSERT_FALSE(p.WaitForTick(0));
  const double t0 = NowS();
  for (int k = 1; k <= 50; ++k) {
    p.WaitForTick(k);
    // Deadline k: t0 + k * 2 ms (tick 0 started at t0, within the clock's resolution).
    ASSERT_GE(NowS(), t0 + k * 2e-3 - 1e-4) << "tick " << k;
  }
  // 50 ticks of 2 ms cannot take less than 100 ms; the deadlines are absolute, so the work
  // between ticks (none here) does not add up either.
  EXPECT_GE(NowS() - t0, 0.1 - 1e-4);
  EXPECT_EQ(p.ticks(), 51);
}

TEST(RealTimePacer, ATickWhoseDeadlineHasPassedIsAnOverrun) {
  // 20 ms periods, so a loaded machine's scheduling delays (a few ms) do not decide the test.
  RealTimePacer p(20e-3);
  p.WaitForTick(0);
  EXPECT_FALSE(p.WaitForTick(1));
  BusyFor(70e-3);  // the work of tick 1 (from 20 ms) takes 3.5 periods: it ends at ~90 ms
  EXPECT_TRUE(p.WaitForTick(2));   // deadline 40 ms has passed
  EXPECT_TRUE(p.WaitForTick(3));   // 60 ms: still behind, back to back, no skipping
  EXPECT_TRUE(p.WaitForTick(4));   // 80 ms
  EXPECT_FALSE(p.WaitForTick(6));  // 120 ms: caught up
  EXPECT_EQ(p.overruns(), 3);
  // The largest period error is at least the ~50 ms by which tick 2 was late.
  EXPECT_GE(p.PeriodErrorMaxUs(), 45000.0);
  const auto stats = p.Stats();
  ASSERT_EQ(stats.size(), 5u);
  EXPECT_EQ(stats[0].first, "overruns");
  EXPECT_EQ(stats[0].second, 3.0);
}

TEST(RealTimePacer, RejectsAPeriodOutsideItsRange) {
  EXPECT_THROW(RealTimePacer(0.0), std::invalid_argument);
  EXPECT_THROW(RealTimePacer(1e-6), std::invalid_argument);
  EXPECT_THROW(RealTimePacer(11.0), std::invalid_argument);
}

TEST(RealTimePacerStart, TicksBeforeTheFirstPacedTickAreNotPacedAndTheClockStartsThere) {
  // steerfeel-plant-node: tick 0 waits for the feel node (here 60 ms of work); the clock starts
  // at tick 1, so tick 2 is due 20 ms after tick 1, not 40 ms after tick 0.
  RealTimePacer p(20e-3, /*first_paced_tick=*/1);
  EXPECT_FALSE(p.WaitForTick(0));
  BusyFor(60e-3);
  EXPECT_FALSE(p.WaitForTick(1));  // starts the clock: never late
  const double t1 = NowS();
  EXPECT_FALSE(p.WaitForTick(2));
  EXPECT_GE(NowS() - t1, 20e-3 - 1e-4);
  EXPECT_EQ(p.overruns(), 0);
  EXPECT_EQ(p.ticks(), 2);  // the unpaced tick 0 is not counted
}

}  // namespace
}  // namespace steerfeel::apps
