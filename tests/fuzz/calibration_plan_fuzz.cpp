// libFuzzer target for the calibration plan parser (shared/calibration/calibration_plan_file.h),
// built with clang's -fsanitize=fuzzer,address,undefined by tests/fuzz/run_fuzz.sh. Properties
// beyond "no crash, no undefined behaviour": a refusal names a key and an offset within the
// text; an accepted plan holds what the parser promises (segments and sines within capacity,
// finite values, whole periods, gains and limits within range), and playing it gives finite
// torques within its clamp at every segment's start, middle and end.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "shared/calibration/calibration_plan_file.h"

namespace {

using namespace ep::calibration;

CalibrationPlan g_plan;  // static, as in the firmware

void check_accepted(const CalibrationPlan& plan) {
  if (plan.segment_count < 1 || plan.segment_count > kMaxSegments) std::abort();
  if (plan.control_period_us < 100 || plan.duration_s() > kMaxPlanDurationS + 1e-6) std::abort();
  for (int joint = 0; joint < kJointCount; ++joint) {
    const std::size_t j = std::size_t(joint);
    if (!(plan.torque_limit_nm[j] > 0.0f) || !std::isfinite(plan.stiffness_nm_per_rad[j]) ||
        !std::isfinite(plan.damping_nm_s_per_rad[j]) || !std::isfinite(plan.centre_rad[j])) {
      std::abort();
    }
  }
  std::array<float, kJointCount> angle{}, velocity{}, torque{};
  std::uint64_t start = 0;
  for (int index = 0; index < plan.segment_count; ++index) {
    const Segment& segment = plan.segments[std::size_t(index)];
    if (segment.ticks == 0 || segment.name.back() != '\0') std::abort();
    for (const JointSignal& signal : segment.joints) {
      if (signal.sine_count > kMaxSines) std::abort();
      if (!std::isfinite(signal_bound_rad(signal))) std::abort();
    }
    for (const std::uint64_t tick : {start, start + segment.ticks / 2, start + segment.ticks - 1}) {
      for (const float state : {0.0f, 3.0f, -3.0f}) {
        angle.fill(state);
        velocity.fill(10.0f * state);
        plan_torque(plan, tick, angle, velocity, torque);
        for (int joint = 0; joint < kJointCount; ++joint) {
          const float value = torque[std::size_t(joint)];
          if (!std::isfinite(value) || std::abs(value) > plan.torque_limit_nm[std::size_t(joint)]) {
            std::abort();
          }
        }
      }
    }
    start += segment.ticks;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const PlanFileResult result = parse_calibration_plan(text, g_plan);
  if (result.ok) {
    check_accepted(g_plan);
  } else if (result.message[0] == '\0' || result.offset > size ||
             std::memchr(result.message.data(), '\0', result.message.size()) == nullptr) {
    std::abort();  // a refusal that names nothing, or points outside the text
  }
  return 0;
}
