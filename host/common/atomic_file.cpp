#include "host/common/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "host/common/input_error.h"

namespace ep {

void write_file_atomically(const std::filesystem::path& path, std::string_view content,
                           unsigned permissions) {
  const std::filesystem::path folder =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::string temporary = (folder / ("." + path.filename().string() + ".XXXXXX")).string();
  const int descriptor = mkstemp(temporary.data());
  if (descriptor < 0) {
    throw InputError("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  auto fail = [&](const char* what) {
    const int saved = errno;
    ::close(descriptor);
    std::remove(temporary.c_str());
    throw InputError("cannot write '" + path.string() + "' (" + what +
                     "): " + std::strerror(saved));
  };
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t result = ::write(descriptor, content.data() + written, content.size() - written);
    if (result < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    written += std::size_t(result);
  }
  if (::fsync(descriptor) != 0) fail("fsync");
  if (::close(descriptor) != 0) {
    std::remove(temporary.c_str());
    throw InputError("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  // mkstemp creates 0600, so a secret is never readable by others, even for a moment.
  ::chmod(temporary.c_str(), mode_t(permissions));
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    std::remove(temporary.c_str());
    throw InputError("cannot write '" + path.string() + "': " + std::strerror(saved));
  }
}

}  // namespace ep
