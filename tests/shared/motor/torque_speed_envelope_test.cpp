// The torque-speed envelope (shared/motor/torque_speed_envelope.h).
#include "shared/motor/torque_speed_envelope.h"

#include <random>

#include <gtest/gtest.h>

namespace ep::motor {
namespace {

constexpr TorqueSpeedLimits<double> kAk80{12.0, 38.0};

TEST(ActuatorModel, DeliversPeakTorqueAtRest) {
  EXPECT_EQ(deliverable_torque_nm(kAk80, 20.0, 0.0), 12.0);
  EXPECT_EQ(deliverable_torque_nm(kAk80, -20.0, 0.0), -12.0);
  EXPECT_EQ(deliverable_torque_nm(kAk80, 5.0, 0.0), 5.0);
}

TEST(ActuatorModel, MotoringTorqueFallsLinearlyToZeroAtNoLoadSpeed) {
  EXPECT_DOUBLE_EQ(deliverable_torque_nm(kAk80, 20.0, 19.0), 6.0);
  EXPECT_DOUBLE_EQ(deliverable_torque_nm(kAk80, -20.0, -19.0), -6.0);
  EXPECT_EQ(deliverable_torque_nm(kAk80, 20.0, 38.0), 0.0);
  EXPECT_EQ(deliverable_torque_nm(kAk80, 20.0, 50.0), 0.0);
}

TEST(ActuatorModel, BrakingMayUseThePeak) {
  EXPECT_EQ(deliverable_torque_nm(kAk80, -20.0, 30.0), -12.0);
  EXPECT_EQ(deliverable_torque_nm(kAk80, 20.0, -50.0), 12.0);
}

TEST(ActuatorModel, NeverExceedsTheEnvelopeNorReversesTheCommand) {
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> torque(-40.0, 40.0);
  std::uniform_real_distribution<double> speed(-60.0, 60.0);
  for (int trial = 0; trial < 10000; ++trial) {
    const double commanded = torque(generator);
    const double velocity = speed(generator);
    const double delivered = deliverable_torque_nm(kAk80, commanded, velocity);
    EXPECT_LE(std::abs(delivered), 12.0);
    EXPECT_LE(std::abs(delivered), std::abs(commanded));
    EXPECT_GE(delivered * commanded, 0.0);
    if (delivered * velocity > 0.0) {
      EXPECT_LE(std::abs(delivered), 12.0 * (1.0 - std::abs(velocity) / 38.0) + 1e-12);
    }
  }
}

}  // namespace
}  // namespace ep::motor
