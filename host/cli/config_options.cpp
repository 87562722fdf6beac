#include "host/cli/config_options.h"

#include <string>

#include "host/config/settings.h"
#include "host/config/toml_config.h"

namespace ep::cli {

RunConfig run_config_from_options(const ParsedCommandLine& parsed,
                                  std::span<const SettingAlias> aliases) {
  RunConfig config = default_run_config();
  if (const std::string* path = parsed.value("config")) {
    apply_config_json(config, read_toml_config(*path), "config '" + *path + "'");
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
  validate_run_config(config);
  return config;
}

}  // namespace ep::cli
