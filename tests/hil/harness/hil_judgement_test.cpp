// The rules a HIL run is judged by (hil/harness/hil_judgement.h), on made-up outcomes: each
// expectation can fail, and says why.
#include "hil/harness/hil_judgement.h"

#include <gtest/gtest.h>

namespace ep::hil {
namespace {

SeedOutcome safe_seed(const std::string& cause, std::int64_t latency_ticks) {
  SeedOutcome seed;
  seed.seed = 7;
  seed.final_state = "SAFE";
  seed.safe_cause = cause;
  seed.safe_latency_ticks = latency_ticks;
  return seed;
}

Expectation expecting(const std::string& cause) {
  Expectation expect;
  expect.safe_cause = cause;
  expect.safe_within_ticks = 2;
  return expect;
}

TEST(HilJudgement, SafeWithTheExpectedCauseInTimePasses) {
  SeedOutcome seed = safe_seed("motor_error", 2);
  judge_seed(seed, expecting("motor_error"));
  EXPECT_TRUE(seed.failures.empty());
}

TEST(HilJudgement, TheWrongCauseALateSafeOrAnUndetectableFaultFail) {
  SeedOutcome wrong = safe_seed("feedback_timeout", 0);
  judge_seed(wrong, expecting("motor_error"));
  ASSERT_EQ(wrong.failures.size(), 1u);
  EXPECT_EQ(wrong.failures[0], "seed 7: expected SAFE with cause motor_error, got feedback_timeout");

  SeedOutcome late = safe_seed("motor_error", 3);
  judge_seed(late, expecting("motor_error"));
  ASSERT_EQ(late.failures.size(), 1u);
  EXPECT_NE(late.failures[0].find("3 ticks after the fault became detectable (allowed 2)"),
            std::string::npos);

  SeedOutcome undetectable = safe_seed("motor_error", 0);
  undetectable.safe_latency_ticks.reset();
  judge_seed(undetectable, expecting("motor_error"));
  ASSERT_EQ(undetectable.failures.size(), 1u);
  EXPECT_NE(undetectable.failures[0].find("never became detectable"), std::string::npos);

  SeedOutcome running;
  running.seed = 7;
  running.final_state = "RUN";
  judge_seed(running, expecting("motor_error"));
  ASSERT_EQ(running.failures.size(), 1u);
  EXPECT_NE(running.failures[0].find("got no SAFE"), std::string::npos);
}

TEST(HilJudgement, WithoutAnExpectedFaultTheFirmwareMustStayInRun) {
  SeedOutcome running;
  running.final_state = "RUN";
  judge_seed(running, Expectation{});
  EXPECT_TRUE(running.failures.empty());
  SeedOutcome tripped = safe_seed("feedback_timeout", 0);
  judge_seed(tripped, Expectation{});
  EXPECT_EQ(tripped.failures.size(), 2u) << "went SAFE, and did not end in RUN";
  SeedOutcome never_armed;
  never_armed.final_state = "ARMING";
  judge_seed(never_armed, Expectation{});
  EXPECT_EQ(never_armed.failures.size(), 1u);
}

HilOutcome outcome_of(std::initializer_list<std::pair<double, double>> distances) {
  HilOutcome outcome;
  outcome.torque_limit_nm = 12.0;
  for (const auto& [hil, host] : distances) {
    SeedOutcome seed;
    seed.distance_m = hil;
    seed.host_distance_m = host;
    seed.counters.max_command_nm = 6.0;
    outcome.seeds.push_back(seed);
  }
  return outcome;
}

TEST(HilJudgement, TheMeanDistanceIsJudgedAgainstTheHostsMean) {
  Expectation expect;
  expect.min_distance_ratio = 0.9;
  HilOutcome enough = outcome_of({{17.0, 19.0}, {18.0, 19.0}});  // 17.5 / 19 = 92%
  judge_run(enough, expect, 0.006);
  EXPECT_TRUE(enough.passed);
  EXPECT_DOUBLE_EQ(enough.distance_m, 17.5);
  EXPECT_DOUBLE_EQ(enough.host_distance_m, 19.0);
  HilOutcome short_of_it = outcome_of({{16.0, 19.0}, {17.0, 19.0}});  // 16.5 / 19 = 87%
  judge_run(short_of_it, expect, 0.006);
  EXPECT_FALSE(short_of_it.passed);
  ASSERT_EQ(short_of_it.failures.size(), 1u);
  EXPECT_NE(short_of_it.failures[0].find("below 0.9"), std::string::npos);
  Expectation absolute;
  absolute.min_distance_m = 17.0;
  judge_run(short_of_it, absolute, 0.006);
  EXPECT_FALSE(short_of_it.passed);
}

TEST(HilJudgement, ACommandBeyondTheActuatorLimitFailsTheRun) {
  HilOutcome outcome = outcome_of({{1.0, 1.0}});
  outcome.seeds[0].counters.max_command_nm = 12.005;  // within one protocol step
  judge_run(outcome, Expectation{}, 0.006);
  EXPECT_TRUE(outcome.passed);
  outcome.seeds[0].counters.max_command_nm = 12.01;
  judge_run(outcome, Expectation{}, 0.006);
  EXPECT_FALSE(outcome.passed);
  EXPECT_NE(outcome.failures[0].find("exceeded the actuator limit"), std::string::npos);
}

TEST(HilJudgement, ASeedsFailureFailsTheRun) {
  HilOutcome outcome = outcome_of({{1.0, 1.0}, {1.0, 1.0}});
  outcome.seeds[1].failures.push_back("seed 2: bit-exact check: 1 of 10 ticks differ");
  judge_run(outcome, Expectation{}, 0.006);
  EXPECT_FALSE(outcome.passed);
  EXPECT_EQ(outcome.failures, outcome.seeds[1].failures);
}

}  // namespace
}  // namespace ep::hil
