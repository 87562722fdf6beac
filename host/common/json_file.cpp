#include "host/common/json_file.h"

#include <fstream>

#include "host/common/file_paths.h"
#include "host/common/input_error.h"

namespace ep {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  require_input_file("JSON file", path);
  std::ifstream stream(path);
  if (!stream) throw InputError("cannot read '" + path.string() + "'");
  try {
    return nlohmann::json::parse(stream);
  } catch (const nlohmann::json::exception& error) {
    throw InputError("'" + path.string() + "' is not valid JSON (" + error.what() + ")");
  }
}

}  // namespace ep
