#include "host/common/file_paths.h"
#include "host/config/toml_config.h"

#include <sstream>
#include <toml++/toml.h>

#include "host/common/input_error.h"

namespace ep {
namespace {

nlohmann::json to_json(const toml::node& node, const std::string& where) {
  if (const toml::table* table = node.as_table()) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [key, value] : *table) {
      object[std::string(key.str())] = to_json(value, where + "." + std::string(key.str()));
    }
    return object;
  }
  if (const toml::array* array = node.as_array()) {
    nlohmann::json list = nlohmann::json::array();
    for (const toml::node& item : *array) list.push_back(to_json(item, where));
    return list;
  }
  if (const auto* integer = node.as_integer()) return integer->get();
  if (const auto* floating = node.as_floating_point()) return floating->get();
  if (const auto* text = node.as_string()) return text->get();
  if (const auto* boolean = node.as_boolean()) return boolean->get();
  throw InputError("config" + where + ": dates and times are not settings");
}

}  // namespace

nlohmann::json read_toml_config(const std::filesystem::path& path, std::string_view what) {
  require_input_file(what, path);
  // Debian builds toml++ with exceptions: a syntax error arrives as toml::parse_error.
  try {
    const toml::table table = toml::parse_file(path.string());
    return to_json(table, "");
  } catch (const toml::parse_error& error) {
    std::ostringstream message;
    message << what << " '" << path.string() << "' is not valid TOML (line "
            << error.source().begin.line << ", column " << error.source().begin.column
            << "): " << error.description();
    throw InputError(message.str());
  }
}

}  // namespace ep
