// Writing outputs so that nothing is ever half-written: the content goes to a temporary file
// beside the target, is flushed, and is renamed over the target in one step.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace ep {

// Writes `content` to `path` atomically. Throws InputError (naming the path and the system's
// reason) when the folder is missing or not writable; the target is then left untouched.
// `permissions`: of the finished file (0600 for secrets: it never exists with wider ones).
void write_file_atomically(const std::filesystem::path& path, std::string_view content,
                           unsigned permissions = 0644);

// The same for output that is produced over time (a recording): append() writes to the
// temporary file as it goes, commit() makes it the target. Destroyed without commit() (an
// error, an exception), it removes the temporary file and leaves the target untouched.
class AtomicFile {
 public:
  // Throws InputError when the temporary file cannot be created beside `path`.
  explicit AtomicFile(std::filesystem::path path, unsigned permissions = 0644);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Throws InputError when the write fails (e.g. the disk is full).
  void append(std::string_view content);
  // Flushes to disk and renames over the target. Throws InputError on failure.
  void commit();

 private:
  [[noreturn]] void fail(const char* what);

  std::filesystem::path path_;
  std::string temporary_;
  unsigned permissions_;
  int descriptor_ = -1;
};

}  // namespace ep
