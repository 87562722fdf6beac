// The report's table cells and sentences, from group statistics given by hand.
#include "host/report/report_tables.h"

#include <gtest/gtest.h>

namespace ep::report {
namespace {

experiment::GroupStatistics evaluated_group(const std::string& label) {
  experiment::GroupStatistics group;
  group.label = label;
  group.runs = 1;
  group.runs_evaluated = 1;
  group.final_distance_mean_m = 1.04;
  return group;
}

TEST(PassedOverText, NamesEachGroupsSetAsideCandidateAndIsEmptyWithoutOne) {
  std::vector<experiment::GroupStatistics> groups = {
      evaluated_group("[4,4]"), evaluated_group("[8,8]"), evaluated_group("[16,16]")};
  EXPECT_EQ(passed_over_text(groups), "");
  groups[0].passed_over = experiment::PassedOverCandidate{29.7349, 300};
  groups[2].passed_over = experiment::PassedOverCandidate{12.5, 41};
  EXPECT_EQ(passed_over_text(groups),
            "The validated selection prefers a design whose joints stay within the motors' "
            "rated RMS torque to any above it, and so set aside these farther candidates above "
            "it: [4,4]: 29.73 m on the validation postures (generation 300); [16,16]: 12.50 m on "
            "the validation postures (generation 41).");
}

}  // namespace
}  // namespace ep::report
