#include "host/cli/config_options.h"

#include <filesystem>
#include <string>

#include "host/cli/default_model.h"
#include "host/config/settings.h"
#include "host/config/toml_config.h"

namespace ep::cli {
namespace {

// A file setting as a training run reads it: "none" or an absolute path, a relative path in a
// config file being relative to that file's folder.
void resolve_file_setting(std::string& setting, const std::filesystem::path& config_folder) {
  if (setting == "none") return;
  std::filesystem::path path(setting);
  if (path.is_relative()) path = config_folder / path;
  setting = std::filesystem::absolute(path).lexically_normal().string();
}

// The files a training run reads (train.variations, "default" being the shipped file, and
// train.initial_design).
void resolve_files(RunConfig& config, const std::filesystem::path& config_folder) {
  if (config.train.variations == "default") {
    config.train.variations = default_variations_path().string();
  }
  resolve_file_setting(config.train.variations, config_folder);
  resolve_file_setting(config.train.initial_design, config_folder);
}

}  // namespace

RunConfig run_config_from_options(const ParsedCommandLine& parsed,
                                  std::span<const SettingAlias> aliases) {
  RunConfig config = default_run_config();
  if (const std::string* path = parsed.value("config")) {
    apply_config_json(config, read_toml_config(*path, "config file"), "config '" + *path + "'");
    resolve_files(config, std::filesystem::path(*path).parent_path());
  }
  for (const SettingAlias& alias : aliases) {
    const std::string* text = parsed.value(alias.option);
    if (!text) continue;
    // List settings also take the bare form "16,16" on the command line.
    const bool bare_list =
        alias.setting == "controller.hidden" && !text->empty() && text->front() != '[';
    apply_setting_text(config, alias.setting, bare_list ? "[" + *text + "]" : *text);
  }
  for (const auto& [key, text] : parsed.settings) apply_setting_text(config, key, text);
  resolve_files(config, std::filesystem::current_path());
  validate_run_config(config);
  return config;
}

RunConfig judging_config(const RunConfig& config, const ParsedCommandLine& parsed) {
  RunConfig judging = judging_step_config(config);
  if (const std::string* step = parsed.value("physics-step")) {
    apply_setting_text(judging, "episode.physics_step_s", *step);
  }
  validate_run_config(judging);
  return judging;
}

}  // namespace ep::cli
