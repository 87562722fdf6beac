#include "host/cli/default_model.h"

#include "host/common/input_error.h"

namespace ep::cli {

std::filesystem::path default_model_path() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = executable.parent_path().parent_path() / "share" /
                                            "embodied-perceptron" / "models" / "wheel_leg.xml";
    if (std::filesystem::is_regular_file(installed)) return installed;
  }
  const std::filesystem::path source = std::filesystem::path(EP_SOURCE_MODEL_DIR) / "wheel_leg.xml";
  if (std::filesystem::is_regular_file(source)) return source;
  throw InputError(
      "cannot find the shipped model wheel_leg.xml (looked beside the program and in " +
      std::string(EP_SOURCE_MODEL_DIR) + "); name one with --model");
}

}  // namespace ep::cli
