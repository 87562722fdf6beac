// The builder's measurements (host/export/measured_muscles.h): the template lists every muscle,
// a CSV of the spec's own values is no deviation at all, deviations come out in built units,
// and every malformed CSV is refused naming the muscle and the column.
#include "host/export/measured_muscles.h"

#include <sstream>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/export/scaled_design.h"
#include "shared/body/equivalence_transform.h"
#include "tests/support/paths.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

class MeasuredMusclesTest : public ::testing::Test {
 protected:
  RobotModel robot_ = RobotModel::load(test::model_path(), default_run_config());
  body::BodyDesign<double> body_ = *load_design_file(test::trained_design_path()).design.body;
  double scale_ = pulley_scale_for_radius(body_, 0.03);
  ManufacturingSpec spec_ =
      manufacturing_spec(body::scale_body_design(body_, scale_), scale_, robot_, SpringLimits{});

  // The spec's values as a builder would write them, each muscle's spring rate `rate` times
  // the spec's, natural length `length_mm` longer and every pulley `radius_mm` larger.
  std::string csv(double rate, double length_mm, double radius_mm,
                  const std::string& skip = "") const {
    std::ostringstream out;
    out.precision(17);
    out << "name,hip_radius_mm,knee_radius_mm,ankle_radius_mm,spring_coefficient_n_per_m2,"
           "natural_length_mm,notes\n";
    for (const MuscleSpec& muscle : spec_.muscles) {
      if (muscle.name == skip) continue;
      out << muscle.name;
      for (int joint = 0; joint < 3; ++joint) {
        out << ",";
        for (const PulleySpec& pulley : muscle.pulleys) {
          if (pulley.joint == joint) out << pulley.radius_m * 1e3 + radius_mm;
        }
      }
      out << "," << muscle.spring_coefficient_n_per_m2 * rate << ","
          << muscle.natural_length_m * 1e3 + length_mm << ",checked\n";
    }
    return out.str();
  }
};

TEST_F(MeasuredMusclesTest, TheTemplateListsEveryMuscleOfTheSpecWithEmptyMeasurements) {
  const std::string text = measured_template_csv(spec_);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 21);
  EXPECT_EQ(text.rfind("name,hip_radius_mm,knee_radius_mm,ankle_radius_mm,"
                       "spring_coefficient_n_per_m2,natural_length_mm\n",
                       0),
            0u);
  EXPECT_NE(text.find("\nankle_flexor_r,,,,,\n"), std::string::npos);
}

TEST_F(MeasuredMusclesTest, DeviationsComeOutInBuiltUnitsAndTheSpecItselfIsNone) {
  test::TemporaryDirectory directory;
  const MeasuredMuscles exact =
      read_measured_muscles_csv(directory.write("exact.csv", csv(1.0, 0.0, 0.0)), spec_);
  const MeasuredMuscles off =
      read_measured_muscles_csv(directory.write("off.csv", csv(1.1, -0.5, 0.2)), spec_);
  for (const MuscleSpec& muscle : spec_.muscles) {
    const MeasuredMuscle& none = exact[std::size_t(muscle.leg)][std::size_t(muscle.row)];
    const MeasuredMuscle& built = off[std::size_t(muscle.leg)][std::size_t(muscle.row)];
    EXPECT_NEAR(none.spring_rate_percent, 0.0, 1e-9);
    EXPECT_NEAR(none.natural_length_mm, 0.0, 1e-9);
    EXPECT_NEAR(built.spring_rate_percent, 10.0, 1e-9) << muscle.name;
    EXPECT_NEAR(built.natural_length_mm, -0.5, 1e-9) << muscle.name;
    for (int joint = 0; joint < 3; ++joint) {
      const bool spanned =
          std::any_of(muscle.pulleys.begin(), muscle.pulleys.end(),
                      [&](const PulleySpec& pulley) { return pulley.joint == joint; });
      EXPECT_NEAR(built.pulley_radius_mm[std::size_t(joint)], spanned ? 0.2 : 0.0, 1e-9);
    }
  }
}

TEST_F(MeasuredMusclesTest, RefusesAMalformedCsvNamingTheMuscleAndTheColumn) {
  test::TemporaryDirectory directory;
  auto refused = [&](const std::string& text, const std::string& named) {
    try {
      read_measured_muscles_csv(directory.write("bad.csv", text), spec_);
      ADD_FAILURE() << "accepted a CSV that should name " << named;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(named), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("bad.csv"), std::string::npos) << error.what();
    }
  };
  refused(csv(1.0, 0.0, 0.0, "knee_flexor_r"), "knee_flexor_r is missing");
  refused(csv(-1.0, 0.0, 0.0), "not a positive number");
  refused(csv(1.0, 0.0, 0.0) + "tail_l,,,,1,1\n", "unknown muscle 'tail_l'");
  refused(csv(1.0, 0.0, 0.0) + "hip_flexor_l,30,,,1,1\n", "hip_flexor_l is given twice");
  refused("name,spring_coefficient_n_per_m2\n", "no column 'natural_length_mm'");
  // A column the reader does not know, as a typo or an extra measurement, is refused.
  std::string extra_column = csv(1.0, 0.0, 0.0);
  extra_column.insert(extra_column.find('\n'), ",mass_g");
  refused(extra_column, "unknown column 'mass_g'");
  refused("name,name,hip_radius_mm\n", "column 'name' is given twice");
  std::string extra_pulley = csv(1.0, 0.0, 0.0);
  const std::size_t row = extra_pulley.find("\nknee_extensor_l,");
  extra_pulley.insert(row + 17, "5.0");  // a hip radius for a muscle that spans the knee alone
  refused(extra_pulley, "knee_extensor_l has no pulley at this joint");
  std::string empty = csv(1.0, 0.0, 0.0);
  const std::size_t line = empty.find("\nankle_extensor_l,");
  const std::size_t end = empty.find('\n', line + 1);
  empty.replace(line + 1, end - line - 1, "ankle_extensor_l,,,4.5,,67.9,");
  refused(empty, "ankle_extensor_l has no spring_coefficient_n_per_m2");
}

}  // namespace
}  // namespace ep
