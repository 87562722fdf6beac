// One control step of the exported fixed-point controller (target: under 1 us for the
// single neuron), next to the float design it came from. The shipped trained design is exported
// as `ep export` does; each iteration runs the integer controller on the next observation of a
// simulated walk, so branches and table lookups see real data. Prints the time per step;
// asserts nothing.
#include <benchmark/benchmark.h>

#include "host/design/design_file.h"
#include "host/export/calibration.h"
#include "host/export_checks/design_export.h"
#include "host/sim/design_command_source.h"
#include "host/sim/design_model.h"
#include "shared/fixed/fixed_controller.h"
#include "shared/fixed/scale_conversion.h"
#include "tests/support/paths.h"

namespace {

struct Fixture {
  ep::DesignFile file = ep::load_design_file(ep::test::trained_design_path());
  ep::RobotModel robot = ep::load_design_model(file, file.config);
  ep::DesignExport exported;
  ep::ObservationSet observations;
  std::vector<std::int16_t> quantized;  // observations at the input scale, row-major

  explicit Fixture(ep::MuscleRealization muscles)
      : exported(ep::export_design(file, robot, options(muscles))),
        observations(ep::simulated_observations(robot, exported.config, file.design, {7000})) {
    for (const double value : observations.values) {
      quantized.push_back(ep::fixed::quantize_int16(value, exported.weights.input_scale));
    }
  }
  static ep::ExportOptions options(ep::MuscleRealization muscles) {
    ep::ExportOptions result;
    result.muscles = muscles;
    return result;
  }
};

void BM_FixedPointControllerStep(benchmark::State& state) {
  static Fixture physical(ep::MuscleRealization::physical);
  static Fixture emulated(ep::MuscleRealization::emulated);
  const Fixture& fixture = state.range(0) == 0 ? physical : emulated;
  const std::size_t rows = fixture.observations.rows();
  const std::size_t width = std::size_t(fixture.observations.size);
  ep::fixed::ControllerStep step;
  std::size_t row = 0;
  for (auto _ : state) {
    ep::fixed::run_controller(fixture.exported.weights, fixture.quantized.data() + row * width,
                              step);
    benchmark::DoNotOptimize(step.torque.data());
    row = row + 1 == rows ? 0 : row + 1;
  }
  state.SetLabel(state.range(0) == 0 ? "physical: tau = R'^T f_a'" : "emulated: whole body");
}
BENCHMARK(BM_FixedPointControllerStep)->Arg(0)->Arg(1);

void BM_FloatDesignStep(benchmark::State& state) {
  static Fixture physical(ep::MuscleRealization::physical);
  ep::DesignCommandSource command(physical.file.design, ep::MuscleRealization::physical);
  ep::JointArray torque{};
  ep::body::RobotMuscleVector<double> force{};
  std::size_t row = 0;
  for (auto _ : state) {
    command.command(physical.observations.row(row), torque, force);
    benchmark::DoNotOptimize(torque.data());
    row = row + 1 == physical.observations.rows() ? 0 : row + 1;
  }
  state.SetLabel("double precision reference, physical");
}
BENCHMARK(BM_FloatDesignStep);

}  // namespace

BENCHMARK_MAIN();
