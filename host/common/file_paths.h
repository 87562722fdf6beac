// The checks every command makes on the files it names, before it does any work, so that a
// mistake costs seconds, not the minutes of a run that then cannot write (docs/commands/ep.md,
// "Files"). One rule for every command:
//   - a file it reads must exist and be a regular file;
//   - a folder it writes (--out DIR) may exist, or is created, but only as the last part of
//     the path: its parent must exist (a mistyped path does not grow folders from the root),
//     and it must not be a file;
//   - a file it writes: its folder must exist, and the path must not be a folder.
#pragma once

#include <filesystem>
#include <string_view>

namespace ep {

// Throws InputError "<what> 'PATH' does not exist" (or "is a folder, not a <what>", "is not a
// regular file"); `what` names the file for the user: "variations file", "design file".
void require_input_file(std::string_view what, const std::filesystem::path& path);

// Throws InputError naming `option` ("--out") unless `path` can be the command's output folder.
// Creates nothing.
void require_output_folder(std::string_view option, const std::filesystem::path& path);

// Throws InputError naming `option` unless `path` can be written as a file. Creates nothing.
void require_output_file(std::string_view option, const std::filesystem::path& path);

// require_output_folder, then creates the folder (one level); throws InputError when it cannot.
void make_output_folder(std::string_view option, const std::filesystem::path& path);

}  // namespace ep
