// Writing outputs so that nothing is ever half-written: the content goes to a temporary file
// beside the target, is flushed, and is renamed over the target in one step.
#pragma once

#include <filesystem>
#include <string_view>

namespace ep {

// Writes `content` to `path` atomically. Throws InputError (naming the path and the system's
// reason) when the folder is missing or not writable; the target is then left untouched.
// `permissions`: of the finished file (0600 for secrets: it never exists with wider ones).
void write_file_atomically(const std::filesystem::path& path, std::string_view content,
                           unsigned permissions = 0644);

}  // namespace ep
