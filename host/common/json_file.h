// Reading a whole JSON file, with the file named in every error.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace ep {

// Throws InputError when the file cannot be read or is not valid JSON.
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace ep
