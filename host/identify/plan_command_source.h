// A calibration plan played on the host as the firmware plays it (shared/calibration): per
// control period, the sensed joint state -> the plan's PD torque -> the motors' torque-speed
// envelope at the sensed velocity. The episode's command source on the stand, for `ep
// calibration-plan`'s checks of a plan on drawn robots.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "host/config/run_config.h"
#include "host/sim/command_source.h"
#include "shared/calibration/calibration_plan.h"

namespace ep::identify {

class PlanCommandSource final : public CommandSource {
 public:
  // `plan` must outlive this. `actuator`: the envelope the firmware limits to.
  PlanCommandSource(const calibration::CalibrationPlan& plan, const ActuatorConfig& actuator);

  void command(std::span<const double> observation, JointArray& commanded_torque_nm,
               body::RobotMuscleVector<double>& active_force_n) override;
  // Past the plan's last tick.
  bool finished() const override { return tick_ >= plan_.total_ticks(); }

  std::uint64_t tick() const { return tick_; }

 private:
  const calibration::CalibrationPlan& plan_;
  ActuatorConfig actuator_;
  std::uint64_t tick_ = 0;
};

}  // namespace ep::identify
