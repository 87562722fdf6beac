#include "host/cli/default_model.h"

#include <string>

#include "host/common/input_error.h"

namespace ep::cli {
namespace {

// `relative` under the shipped models: beside an installed `ep`, else in the source tree.
std::filesystem::path shipped_file(const std::filesystem::path& relative, const char* option) {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = executable.parent_path().parent_path() / "share" /
                                            "embodied-perceptron" / "models" / relative;
    if (std::filesystem::is_regular_file(installed)) return installed;
  }
  const std::filesystem::path source = std::filesystem::path(EP_SOURCE_MODEL_DIR) / relative;
  if (std::filesystem::is_regular_file(source)) return source;
  throw InputError("cannot find the shipped " + relative.string() +
                   " (looked beside the program and in " + std::string(EP_SOURCE_MODEL_DIR) +
                   "); name one with " + option);
}

}  // namespace

std::filesystem::path default_model_path() { return shipped_file("wheel_leg.xml", "--model"); }

std::filesystem::path default_variations_path() {
  return shipped_file("variations/default.toml", "--variations");
}

}  // namespace ep::cli
