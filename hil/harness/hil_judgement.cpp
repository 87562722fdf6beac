#include "hil/harness/hil_judgement.h"

#include <algorithm>

namespace ep::hil {

std::string seed_failure(const SeedOutcome& seed, const std::string& what) {
  return "seed " + std::to_string(seed.seed) + ": " + what;
}

void judge_seed(SeedOutcome& seed, const Expectation& expect) {
  if (expect.safe_cause) {
    if (seed.safe_cause != *expect.safe_cause) {
      seed.failures.push_back(seed_failure(
          seed, "expected SAFE with cause " + *expect.safe_cause + ", got " +
                    (seed.safe_cause.empty() ? std::string("no SAFE") : seed.safe_cause)));
    } else if (!seed.safe_latency_ticks) {
      seed.failures.push_back(seed_failure(seed, "the fault never became detectable"));
    } else if (*seed.safe_latency_ticks > expect.safe_within_ticks) {
      seed.failures.push_back(seed_failure(
          seed, "SAFE " + std::to_string(*seed.safe_latency_ticks) +
                    " ticks after the fault became detectable (allowed " +
                    std::to_string(expect.safe_within_ticks) + ")"));
    }
  } else if (!seed.safe_cause.empty()) {
    seed.failures.push_back(seed_failure(seed, "went SAFE (" + seed.safe_cause + ")"));
  }
  if (seed.final_state == "ARMING" || (!expect.safe_cause && seed.final_state != "RUN")) {
    seed.failures.push_back(seed_failure(seed, "final state " + seed.final_state));
  }
}

void judge_run(HilOutcome& outcome, const Expectation& expect, double torque_step_nm) {
  outcome.failures.clear();
  outcome.distance_m = 0;
  outcome.host_distance_m = 0;
  outcome.max_command_nm = 0;
  for (const SeedOutcome& seed : outcome.seeds) {
    outcome.failures.insert(outcome.failures.end(), seed.failures.begin(), seed.failures.end());
    outcome.distance_m += seed.distance_m / double(outcome.seeds.size());
    outcome.host_distance_m += seed.host_distance_m / double(outcome.seeds.size());
    outcome.max_command_nm = std::max(outcome.max_command_nm, seed.counters.max_command_nm);
  }
  if (outcome.max_command_nm > outcome.torque_limit_nm + torque_step_nm) {
    outcome.failures.push_back("a command of " + std::to_string(outcome.max_command_nm) +
                               " N m exceeded the actuator limit " +
                               std::to_string(outcome.torque_limit_nm) + " N m");
  }
  if (expect.min_distance_ratio &&
      !(outcome.distance_m >= *expect.min_distance_ratio * outcome.host_distance_m)) {
    outcome.failures.push_back("mean distance " + std::to_string(outcome.distance_m) +
                               " m is below " + std::to_string(*expect.min_distance_ratio) +
                               " x the host's " + std::to_string(outcome.host_distance_m) + " m");
  }
  if (expect.min_distance_m && !(outcome.distance_m >= *expect.min_distance_m)) {
    outcome.failures.push_back("mean distance " + std::to_string(outcome.distance_m) +
                               " m is below " + std::to_string(*expect.min_distance_m) + " m");
  }
  outcome.passed = outcome.failures.empty();
}

}  // namespace ep::hil
