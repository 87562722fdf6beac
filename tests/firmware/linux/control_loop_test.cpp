// The firmware's control loop (firmware/linux/control_loop.h) against in-process motors: it
// arms them, commands every tick at the weights' rate, stops with zero torque and exit frames,
// follows SYNC frames in lockstep, turns a failed send into SAFE, and allocates nothing on its
// thread once running (malloc is interposed and counted per thread). Events are scripted by
// the motors' frame count, not by timing or helper threads.
#include "firmware/linux/control_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <random>
#include <vector>

#include "tests/support/constant_torque_weights.h"
#include "tests/support/loopback_motors.h"

// glibc lets a program interpose malloc; these count the calls of threads that ask to be counted.
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* pointer, std::size_t size);
extern "C" void __libc_free(void* pointer);

namespace {
thread_local bool g_counting = false;
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" void* malloc(std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1);
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1);
  return __libc_realloc(pointer, size);
}
extern "C" void free(void* pointer) { __libc_free(pointer); }

namespace ep::firmware {
namespace {

class ControlLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    weights_ = test::constant_torque_weights(2.0f);
    weights_.control_period_us = 2500;  // 400 Hz: 60% of one bus
    ASSERT_EQ(core_.start(&weights_, config_), State::arming);
    options_.period_ns = 2500000;
  }
  fixed::ControllerWeights weights_;
  motor::ActuatorsConfig config_{};
  FirmwareCore core_;
  test::LoopbackMotors motors_{config_.ranges};
  TelemetryQueue telemetry_;
  LoopControl control_;
  LoopOptions options_;
  LoopStatistics statistics_;
};

TEST_F(ControlLoopTest, ArmsAndCommandsEveryMotorEveryTick) {
  options_.max_ticks = 100;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(statistics_.ticks, 100u);
  EXPECT_EQ(core_.state(), State::run);
  for (int motor = 0; motor < 6; ++motor) {
    EXPECT_TRUE(motors_.armed[std::size_t(motor)]);
    EXPECT_NEAR(motors_.last_torque_nm[std::size_t(motor)], 2.0f, 0.01f);
  }
  // One tick of arming, then six commands per tick.
  EXPECT_EQ(motors_.motion_frames, 6u * 99u);
  TelemetrySample sample;
  std::uint64_t samples = 0;
  while (telemetry_.pop(sample)) ++samples;
  EXPECT_EQ(samples, 100u);
  EXPECT_EQ(sample.state, State::run);
  EXPECT_EQ(statistics_.jitter.count(), 100u);
  std::printf("400 Hz for 100 ticks: lateness p50 %lld us, p99 %lld us, max %lld us, overruns %llu\n",
              (long long)(statistics_.jitter.quantile_ns(0.5) / 1000),
              (long long)(statistics_.jitter.quantile_ns(0.99) / 1000),
              (long long)(statistics_.jitter.max_ns() / 1000),
              (unsigned long long)statistics_.overruns);
}

TEST_F(ControlLoopTest, StopsWithZeroTorqueThenExitFramesThenReturns) {
  motors_.stop_request = &control_.stop;  // as a signal would, after 20 ticks of RUN
  motors_.stop_after_motion_frames = 6 * 20;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(core_.state(), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::stop_requested);
  for (int motor = 0; motor < 6; ++motor) {
    EXPECT_FALSE(motors_.armed[std::size_t(motor)]);
    EXPECT_NEAR(motors_.last_torque_nm[std::size_t(motor)], 0.0f, 0.01f);
  }
  EXPECT_EQ(motors_.exit_frames, 6u * kExitMotorModeTicks);
}

TEST_F(ControlLoopTest, FollowsSyncFramesInLockstep) {
  options_.source = TickSource::sync;
  options_.max_ticks = 50;
  motors_.sync_every_wait = true;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(statistics_.ticks, 50u);
  EXPECT_EQ(statistics_.sync_timeouts, 0u);
  EXPECT_EQ(core_.state(), State::run);
}

// The bus opens before the loop runs (DDS, memory locking in between): a producer's SYNCs of
// that time wait in the queue, and the loop's first tick finds them all.
TEST_F(ControlLoopTest, SyncsQueuedBeforeTheLoopRanStartItsFirstTickWithoutSafe) {
  options_.source = TickSource::sync;
  options_.max_ticks = 50;
  for (int queued = 0; queued < 3; ++queued) motors_.send_sync();
  motors_.sync_every_wait = true;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(statistics_.ticks, 50u);
  EXPECT_EQ(statistics_.sync_timeouts, 0u);
  EXPECT_EQ(core_.bus_counters().early_syncs, 0u);
  EXPECT_EQ(core_.state(), State::run);
}

TEST_F(ControlLoopTest, FramesOnTheSyncIdThatAreNotEmptyStartNoTickAndGoSafe) {
  options_.source = TickSource::sync;
  options_.sync_timeout_ns = 2000000;
  options_.max_ticks = 10;
  motors_.sync_every_wait = true;
  motors_.sync_size = 1;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  // Every tick was forced by the timeout: none of those frames started one.
  EXPECT_EQ(statistics_.sync_timeouts, statistics_.ticks);
  EXPECT_EQ(core_.state(), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::bad_sync);
  EXPECT_GE(core_.bus_counters().bad_sync_frames, config_.bad_sync_frames);
}

TEST_F(ControlLoopTest, ForcesTicksWhenSyncStopsSoTheWatchdogStillRuns) {
  options_.source = TickSource::sync;
  options_.sync_timeout_ns = 2000000;
  options_.max_ticks = 20;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(statistics_.sync_timeouts, 20u);
}

TEST_F(ControlLoopTest, SyncThatStopsAfterItWasHeardGoesSafe) {
  options_.source = TickSource::sync;
  options_.sync_timeout_ns = 2000000;
  options_.max_ticks = 40;
  motors_.sync_every_wait = true;
  motors_.sync_frame_limit = 20;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(core_.state(), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::sync_lost);
  EXPECT_GT(statistics_.sync_timeouts, 0u);
}

TEST_F(ControlLoopTest, AFailedSendIsABusErrorAndGoesSafe) {
  options_.max_ticks = 30;
  motors_.fail_sends.store(true);
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(core_.state(), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::bus_error);
  EXPECT_GT(statistics_.send_failures, 0u);
}

TEST_F(ControlLoopTest, ASilentMotorTripsTheWatchdog) {
  options_.max_ticks = 40;
  motors_.silence_after_motion_frames = 6 * 10;
  motors_.motor_to_silence = 4;
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(core_.cause(), SafeCause::feedback_timeout);
}

TEST_F(ControlLoopTest, TakesCompatibleNewWeightsBetweenTicks) {
  fixed::ControllerWeights next = test::constant_torque_weights(-1.0f);
  next.control_period_us = weights_.control_period_us;
  options_.max_ticks = 40;
  control_.new_weights.store(&next);
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(WeightsReload(control_.reload_result.load()), WeightsReload::accepted);
  EXPECT_EQ(core_.weights(), &next);
  EXPECT_NEAR(motors_.last_torque_nm[0], -1.0f, 0.01f);
  EXPECT_EQ(control_.new_weights.load(), nullptr);  // taken exactly once
}

TEST_F(ControlLoopTest, AllocatesNothingOnItsThreadOnceRunning) {
  options_.max_ticks = 400;  // one second at 400 Hz, through arming into RUN
  g_counting = true;  // this thread is the loop's
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  g_counting = false;
  const long allocations = g_allocations.load();
  ASSERT_EQ(statistics_.ticks, 400u);
  EXPECT_EQ(core_.state(), State::run);
  EXPECT_EQ(allocations, 0);
  // The counter does count: one allocation on a counted thread shows up.
  g_counting = true;
  void* probe = std::malloc(16);
  g_counting = false;
  std::free(probe);
  EXPECT_EQ(g_allocations.load(), allocations + 1);
}

TEST(JitterHistogram, GivesQuantilesAndMaximum) {
  JitterHistogram histogram;
  for (int sample = 1; sample <= 100; ++sample) histogram.record(sample * 1000 - 500);
  EXPECT_EQ(histogram.count(), 100u);
  EXPECT_EQ(histogram.quantile_ns(0.5), 50000);
  EXPECT_EQ(histogram.quantile_ns(0.99), 99000);
  EXPECT_EQ(histogram.max_ns(), 99500);
  histogram.record(-5);  // early counts as on time
  histogram.record(1000000000);  // past the last bin: in it, and the maximum
  EXPECT_EQ(histogram.max_ns(), 1000000000);
}

// Property: whatever was recorded, p50 <= p99 <= max, and each is an upper bound of its
// quantile; a lateness below one bin (the case that printed "p99 1 us, max 0 us") included.
TEST(JitterHistogram, QuantilesNeverContradictTheMaximum) {
  JitterHistogram sub_microsecond;
  for (int sample = 0; sample < 50; ++sample) sub_microsecond.record(400);
  EXPECT_LE(sub_microsecond.quantile_ns(0.99), sub_microsecond.max_ns());
  EXPECT_EQ(sub_microsecond.quantile_ns(0.99) / 1000, sub_microsecond.max_ns() / 1000);

  std::mt19937_64 random(20261215);
  std::uniform_int_distribution<std::int64_t> lateness(-2000, 30000000);
  for (int trial = 0; trial < 200; ++trial) {
    JitterHistogram histogram;
    std::vector<std::int64_t> samples(1 + random() % 300);
    for (std::int64_t& sample : samples) {
      sample = trial % 2 ? lateness(random) : lateness(random) % 3000;
      histogram.record(sample);
      sample = std::max<std::int64_t>(sample, 0);
    }
    std::sort(samples.begin(), samples.end());
    const std::int64_t p50 = histogram.quantile_ns(0.5);
    const std::int64_t p99 = histogram.quantile_ns(0.99);
    EXPECT_LE(p50, p99);
    EXPECT_LE(p99, histogram.max_ns());
    EXPECT_EQ(histogram.max_ns(), samples.back());
    EXPECT_GE(p99, samples[std::size_t(0.99 * double(samples.size() - 1))]);
  }
}

TEST_F(ControlLoopTest, ACalibrationPlanPlayedOutStopsTheMotorsAndEndsTheLoop) {
  calibration::CalibrationPlan plan;
  plan.control_period_us = 2500;
  plan.segment_count = 1;
  plan.segments[0].ticks = 50;
  plan.torque_limit_nm.fill(1.0f);
  plan.stiffness_nm_per_rad.fill(2.0f);
  ASSERT_EQ(core_.start(&weights_, config_, &plan), State::arming);
  options_.max_ticks = 1000;  // a safety net: the plan must end the loop long before
  run_control_loop(core_, motors_, telemetry_, control_, options_, statistics_);
  EXPECT_EQ(core_.state(), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::plan_complete);
  // Arming, the plan's 50 ticks, its zero-torque tick, the exit frames, and the quiet tick after
  // them on which the loop ends (as after an operator's stop).
  EXPECT_EQ(statistics_.ticks, 1u + 50u + 1u + kExitMotorModeTicks + 1u);
  for (int motor = 0; motor < 6; ++motor) EXPECT_FALSE(motors_.armed[std::size_t(motor)]);
}

}  // namespace
}  // namespace ep::firmware
