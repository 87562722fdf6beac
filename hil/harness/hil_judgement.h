// How a HIL run is judged against its scenario's expectations (hil/scenario/scenario.h): the
// rules apart from the running, so they can be tested on made-up outcomes.
#pragma once

#include <string>

#include "hil/harness/hil_run.h"

namespace ep::hil {

// "seed N: what", the form of every per-seed failure.
std::string seed_failure(const SeedOutcome& seed, const std::string& what);

// The per-seed rules: the expected SAFE cause, reached within `safe_within_ticks` of the tick
// the fault became detectable; or, with no SAFE expected, none and a final RUN. Appends to
// `seed.failures`.
void judge_seed(SeedOutcome& seed, const Expectation& expect);

// The run's rules, over all seeds: their failures, no command beyond the actuator limit (one
// protocol step of `torque_step_nm` allowed), the mean distance against the expectation. Fills
// the means, `failures` and `passed`.
void judge_run(HilOutcome& outcome, const Expectation& expect, double torque_step_nm);

}  // namespace ep::hil
