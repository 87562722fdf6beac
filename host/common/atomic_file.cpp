#include "host/common/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "host/common/input_error.h"

namespace ep {

AtomicFile::AtomicFile(std::filesystem::path path, unsigned permissions)
    : path_(std::move(path)), permissions_(permissions) {
  const std::filesystem::path folder =
      path_.parent_path().empty() ? std::filesystem::path(".") : path_.parent_path();
  temporary_ = (folder / ("." + path_.filename().string() + ".XXXXXX")).string();
  descriptor_ = mkstemp(temporary_.data());
  if (descriptor_ < 0) {
    throw InputError("cannot write '" + path_.string() + "': " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (descriptor_ >= 0) {
    ::close(descriptor_);
    std::remove(temporary_.c_str());
  }
}

void AtomicFile::fail(const char* what) {
  const int saved = errno;
  ::close(descriptor_);
  descriptor_ = -1;
  std::remove(temporary_.c_str());
  throw InputError("cannot write '" + path_.string() + "' (" + what + "): " + std::strerror(saved));
}

void AtomicFile::append(std::string_view content) {
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t result = ::write(descriptor_, content.data() + written, content.size() - written);
    if (result < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    written += std::size_t(result);
  }
}

void AtomicFile::commit() {
  if (::fsync(descriptor_) != 0) fail("fsync");
  const int descriptor = descriptor_;
  descriptor_ = -1;
  if (::close(descriptor) != 0) {
    const int saved = errno;
    std::remove(temporary_.c_str());
    throw InputError("cannot write '" + path_.string() + "': " + std::strerror(saved));
  }
  // mkstemp creates 0600, so a secret is never readable by others, even for a moment.
  ::chmod(temporary_.c_str(), mode_t(permissions_));
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int saved = errno;
    std::remove(temporary_.c_str());
    throw InputError("cannot write '" + path_.string() + "': " + std::strerror(saved));
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content,
                           unsigned permissions) {
  AtomicFile file(path, permissions);
  file.append(content);
  file.commit();
}

}  // namespace ep
