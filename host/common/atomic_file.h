// Writing outputs so that nothing is ever half-written: the content goes to a temporary file
// beside the target, is flushed, and is renamed over the target in one step.
#pragma once

#include <filesystem>
#include <string_view>

namespace ep {

// Writes `content` to `path` atomically. Throws InputError (naming the path and the system's
// reason) when the folder is missing or not writable; the target is then left untouched.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace ep
