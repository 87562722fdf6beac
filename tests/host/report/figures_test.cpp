// The report generators: SVG and HTML that parse, figures that show the numbers given, and
// the helpers they share (text escaping, base64, number text).
#include <random>

#include <gtest/gtest.h>

#include "host/common/number_text.h"
#include "host/report/base64.h"
#include "host/report/body_matrices.h"
#include "host/report/chart_axes.h"
#include "host/report/html_report.h"
#include "host/report/leg_drawing.h"
#include "host/report/muscle_color.h"
#include "host/report/svg_document.h"
#include "host/report/sweep_figures.h"
#include "tests/support/designs.h"
#include "tests/support/xml_check.h"

namespace ep::report {
namespace {

TEST(SvgDocument, EscapesTextAndParsesAsXml) {
  SvgDocument svg(200, 100);
  svg.title("a <title> & \"quotes\"");
  svg.text({10, 20}, "q_T < 15 m & 'fell'", 12);
  svg.polyline({{0, 0}, {10, 10}}, {"#000", 1, "2,2", 0.5});
  svg.polygon({{0, 0}, {10, 0}, {5, 5}}, "#f00", 0.3);
  svg.circle({5, 5}, 2, "#fff");
  const std::string text = svg.str();
  EXPECT_NE(text.find("q_T &lt; 15 m &amp; &apos;fell&apos;"), std::string::npos);
  const test::XmlCheck check = test::check_well_formed(text);
  EXPECT_TRUE(check.valid) << check.messages;
}

TEST(Base64, MatchesTheRfc4648TestVectors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(FixedText, WritesFixedDecimalsWithoutANegativeZero) {
  EXPECT_EQ(fixed_text(3.14159, 2), "3.14");
  EXPECT_EQ(fixed_text(-0.0001, 2), "0.00");
  EXPECT_EQ(fixed_text(-1.5, 1), "-1.5");
  EXPECT_EQ(fixed_text(2.5, 1, 6), "   2.5");
  EXPECT_EQ(fixed_text(-0.0001, 1, 5), "  0.0");
}

TEST(NiceTicks, CoverTheRangeWithRoundSteps) {
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> value(-1000, 1000);
  for (int trial = 0; trial < 2000; ++trial) {
    double low = value(generator);
    double high = low + std::abs(value(generator)) * std::pow(10.0, int(trial % 7) - 4) + 1e-9;
    const std::vector<double> ticks = nice_ticks(low, high, 5);
    ASSERT_GE(ticks.size(), 2u);
    EXPECT_LE(ticks.front(), low + 1e-9 * std::abs(low));
    EXPECT_GE(ticks.back(), high - 1e-9 * std::abs(high));
    EXPECT_LE(ticks.size(), 12u) << low << " .. " << high;
    const double step = ticks[1] - ticks[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                std::abs(mantissa - 5) < 1e-6 || std::abs(mantissa - 10) < 1e-6)
        << step;
  }
}

// How often `needle` occurs in `text` (overlapping occurrences counted).
std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t count = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

experiment::GroupStatistics synthetic_group(const std::string& label, double slope, int evaluated,
                                            int neurons_per_layer = 1) {
  experiment::GroupStatistics group;
  group.label = label;
  group.neurons_per_layer = neurons_per_layer;
  group.runs = 3;
  group.runs_evaluated = evaluated;
  group.parameters = 87;
  for (int iteration = 1; iteration <= 20; ++iteration) {
    group.iteration.push_back(iteration);
    group.best_distance_mean_m.push_back(slope * iteration);
    group.best_distance_std_m.push_back(0.5);
    group.generation_mean_distance_m.push_back(0.5 * slope * iteration);
  }
  group.final_distance_mean_m = slope * 20;
  group.final_distance_std_m = 1.25;
  group.success_rate = slope > 0.75 ? 1.0 : 0.0;
  group.training_wall_s = 120;
  return group;
}

TEST(TrainingCurves, DrawOnePanelPerSizeAndParse) {
  const std::vector<experiment::GroupStatistics> groups = {synthetic_group("[1]", 1.0, 3),
                                                           synthetic_group("[2]", 0.5, 3),
                                                           synthetic_group("[4]", 0.25, 0)};
  const std::string svg = training_curves_svg(groups, "A & co", 15);
  const test::XmlCheck check = test::check_well_formed(svg);
  EXPECT_TRUE(check.valid) << check.messages;
  for (const char* heading : {"N = [1] (3 seeds)", "N = [2] (3 seeds)", "N = [4] (3 seeds)"}) {
    EXPECT_NE(svg.find(heading), std::string::npos) << heading;
  }
  // One band (polygon) and one mean line (polyline) per panel with data.
  const std::size_t polygons = occurrences(svg, "<polygon");
  EXPECT_EQ(polygons, 3u);
  // And the generation's mean, dotted, in each.
  const std::size_t dotted = occurrences(svg, "stroke-dasharray=\"2,2\"");
  EXPECT_EQ(dotted, 3u);
}

TEST(TrainingCurves, DrawWithoutTheGenerationMeanWhenTheLogsHaveNone) {
  std::vector<experiment::GroupStatistics> groups = {synthetic_group("[1]", 1.0, 3)};
  groups[0].generation_mean_distance_m.clear();
  const std::string svg = training_curves_svg(groups, "A", 15);
  EXPECT_TRUE(test::check_well_formed(svg).valid);
  EXPECT_EQ(svg.find("stroke-dasharray=\"2,2\""), std::string::npos);
}

TEST(DistanceBySize, PlacesEachWidthOnALogAxisOneLinePerSweep) {
  const std::vector<experiment::GroupStatistics> a = {synthetic_group("[1]", 1.0, 1, 1)};
  const std::vector<experiment::GroupStatistics> c = {synthetic_group("[4,4]", 0.1, 1, 4),
                                                      synthetic_group("[8,8]", 0.2, 1, 8),
                                                      synthetic_group("[16,16]", 0.3, 0, 16)};
  const std::vector<NamedStatistics> named = {{"paper/A, embodied", a},
                                              {"paper/C, conventional", c}};
  const std::string svg = distance_by_size_svg(named, 15);
  const test::XmlCheck check = test::check_well_formed(svg);
  EXPECT_TRUE(check.valid) << check.messages;
  for (const char* text : {"paper/A, embodied", "paper/C, conventional", ">1<", ">2<", ">4<",
                           ">8<", ">16<"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
  // A marker per evaluated size (1, 4 and 8; 16 has no evaluated run), and one line, C's.
  const std::size_t markers = occurrences(svg, "<circle");
  EXPECT_EQ(markers, 3u);
  const std::size_t lines = occurrences(svg, "<polyline");
  EXPECT_EQ(lines, 1u);
}

TEST(SizeSummary, ShowsBothExperimentsAndParses) {
  const std::vector<experiment::GroupStatistics> a = {synthetic_group("[1]", 1.0, 3),
                                                      synthetic_group("[2]", 0.9, 2)};
  const std::vector<experiment::GroupStatistics> c = {synthetic_group("[1,1]", 0.1, 3),
                                                      synthetic_group("[2,2]", 0.2, 0)};
  const std::vector<NamedStatistics> named = {{"A: embodied", a}, {"C: conventional", c}};
  const std::string svg = size_summary_svg(named, 15);
  const test::XmlCheck check = test::check_well_formed(svg);
  EXPECT_TRUE(check.valid) << check.messages;
  EXPECT_NE(svg.find("A: embodied"), std::string::npos);
  EXPECT_NE(svg.find("C: conventional"), std::string::npos);
  EXPECT_NE(svg.find(">[2,2]<"), std::string::npos);
}

TEST(BodyMatrices, PrintTheSignPatternOfR) {
  body::BodyDesign<double> design{};
  for (int index = 0; index < body::kMomentArmCount; ++index) {
    design.moment_arm_m[std::size_t(index)] = 0.001 * (index + 1);
  }
  design.stiffness.fill(321.5);
  design.bias_m.fill(0.01);
  const std::string text = body_matrices_text(design);
  // Row 5 (hip_knee_flexor) is [-r5, -r6, 0] = [-0.006, -0.007, 0].
  EXPECT_NE(text.find(" 5 hip_knee_flexor      -0.006  -0.007   0.000"), std::string::npos) << text;
  EXPECT_NE(text.find("321.50"), std::string::npos);
  const std::string latex = body_matrices_latex(design);
  EXPECT_NE(latex.find("-0.006 & -0.007 & 0.000 \\\\"), std::string::npos) << latex;
  std::size_t rows = 0;
  for (std::size_t at = latex.find("\\\\"); at != std::string::npos;
       at = latex.find("\\\\", at + 1)) {
    ++rows;
  }
  EXPECT_EQ(rows, 20u);  // 10 rows of R, 10 of K
}

TEST(MuscleColors, DarkenWithStiffnessAndGreyOutUnbuildableMuscles) {
  body::BodyDesign<double> design{};
  design.moment_arm_m.fill(0.02);
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    design.stiffness[std::size_t(muscle)] = 100.0 * (muscle + 1);
  }
  design.moment_arm_m[13] = -0.01;  // muscle 9 (ankle_flexor) cannot be built
  const auto colors = muscle_colors(design);
  for (int muscle = 1; muscle < 9; ++muscle) {
    EXPECT_LT(colors[std::size_t(muscle)].green, colors[std::size_t(muscle - 1)].green) << muscle;
  }
  EXPECT_EQ(hex_color(colors[9]), hex_color(kUnbuildableMuscleColor));
  EXPECT_FALSE(body::muscle_buildable(design, 9));
  EXPECT_TRUE(body::muscle_buildable(design, 8));
}

TEST(LegDrawing, DrawsEveryMuscleOnceAndParses) {
  LegGeometry geometry;
  geometry.chain = {{{0, 0}, {0.05, -0.14}, {-0.03, -0.26}, {-0.02, -0.34}}};
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    geometry.muscle_route[std::size_t(muscle)] = {{0.01 * muscle, -0.01}, {0.01 * muscle, -0.2}};
  }
  const Design design = test::hand_made_design();
  const std::string svg = leg_drawing_svg(geometry, *design.body, "hand-made <body>");
  const test::XmlCheck check = test::check_well_formed(svg);
  EXPECT_TRUE(check.valid) << check.messages;
  const std::size_t lines = occurrences(svg, "<polyline");
  EXPECT_EQ(lines, 2u + 10u);  // the bones in each panel, every muscle in one of them
  EXPECT_NE(svg.find("mono-articular muscles"), std::string::npos);
  EXPECT_NE(svg.find("bi-articular muscles"), std::string::npos);
}

}  // namespace
}  // namespace ep::report
