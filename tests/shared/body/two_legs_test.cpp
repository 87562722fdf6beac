// Splitting robot vectors into legs (shared/body/two_legs.h).
#include "shared/body/two_legs.h"

#include <gtest/gtest.h>

namespace ep::body {
namespace {

TEST(TwoLegs, JointVectorsSplitLeftThenRightInActuatedOrder) {
  const RobotJointVector<double> joints = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(leg_joints(joints, 0), (JointVector<double>{1, 2, 3}));
  EXPECT_EQ(leg_joints(joints, 1), (JointVector<double>{4, 5, 6}));
}

TEST(TwoLegs, SettingOneLegLeavesTheOtherAlone) {
  RobotJointVector<double> joints{};
  set_leg_joints(joints, 1, JointVector<double>{7, 8, 9});
  EXPECT_EQ(joints, (RobotJointVector<double>{0, 0, 0, 7, 8, 9}));
  set_leg_joints(joints, 0, JointVector<double>{1, 2, 3});
  EXPECT_EQ(joints, (RobotJointVector<double>{1, 2, 3, 7, 8, 9}));
}

TEST(TwoLegs, MuscleVectorsHoldTheLeftLegsTenMusclesFirst) {
  RobotMuscleVector<int> muscles{};
  for (int index = 0; index < kMuscleCount; ++index) muscles[std::size_t(index)] = index;
  const MuscleVector<int> left = leg_muscles(muscles, 0);
  const MuscleVector<int> right = leg_muscles(muscles, 1);
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    EXPECT_EQ(left[std::size_t(muscle)], muscle);
    EXPECT_EQ(right[std::size_t(muscle)], 10 + muscle);
  }
}

}  // namespace
}  // namespace ep::body
