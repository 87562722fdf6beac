#include "host/common/file_paths.h"

#include <string>
#include <system_error>

#include "host/common/input_error.h"

namespace ep {
namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// The folder a path lies in: "." for a bare name ("out/" lies in "." too).
std::filesystem::path folder_of(const std::filesystem::path& path) {
  std::filesystem::path normal = path.lexically_normal();
  if (!normal.has_filename()) normal = normal.parent_path();
  const std::filesystem::path parent = normal.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

// The folder `path` lies in must exist and be a folder; `missing_note` follows the message when
// it does not exist.
void require_enclosing_folder(const std::string& name, const std::filesystem::path& path,
                              std::string_view missing_note) {
  const std::filesystem::path folder = folder_of(path);
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(folder, error);
  if (!std::filesystem::exists(status)) {
    throw InputError(name + " " + quoted(path) + ": its folder " + quoted(folder) +
                     " does not exist" + std::string(missing_note));
  }
  if (!std::filesystem::is_directory(status)) {
    throw InputError(name + " " + quoted(path) + ": " + quoted(folder) +
                     " is a file, not a folder");
  }
}

}  // namespace

void require_input_file(std::string_view what, const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    throw InputError(std::string(what) + " " + quoted(path) + " does not exist");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(quoted(path) + " is a folder, not a " + std::string(what));
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(std::string(what) + " " + quoted(path) + " is not a regular file");
  }
}

void require_output_folder(std::string_view option, const std::filesystem::path& path) {
  const std::string name(option);
  if (path.empty()) throw InputError(name + " needs a folder, got an empty path");
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status)) {
    if (!std::filesystem::is_directory(status)) {
      throw InputError(name + " " + quoted(path) + " is a file, not a folder");
    }
    return;
  }
  require_enclosing_folder(name, path, " (only the last folder of the path is created)");
}

void require_output_file(std::string_view option, const std::filesystem::path& path) {
  const std::string name(option);
  if (path.empty()) throw InputError(name + " needs a file, got an empty path");
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(name + " " + quoted(path) + " is a folder, not a file");
  }
  require_enclosing_folder(name, path, "");
}

void make_output_folder(std::string_view option, const std::filesystem::path& path) {
  require_output_folder(option, path);
  std::error_code error;
  std::filesystem::create_directory(path, error);
  if (error) {
    throw InputError(std::string(option) + " '" + path.string() +
                     "': cannot create it: " + error.message());
  }
}

}  // namespace ep
