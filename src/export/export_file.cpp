#include "export/export_file.h"

#if __has_include("core/file_io.h")
#include "core/file_io.h"

namespace meihua {

std::optional<std::string> write_export_file(const std::string& path, std::string_view bytes) {
  return write_file_atomically(path, bytes);
}

}  // namespace meihua

#else
// Until the core's safe-save helper (core/file_io.h, write_file_atomically) is in this
// tree: the same temporary + fsync + rename sequence the performance save uses.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace meihua {

std::optional<std::string> write_export_file(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot create " + tmp + ": " + std::strerror(errno);
  auto abandon = [&](const char* what, int e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return std::string(what) + " " + tmp + ": " + std::strerror(e);
  };
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return abandon("cannot write", errno);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) return abandon("cannot fsync", errno);
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return "cannot close " + tmp + ": " + std::strerror(e);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return "cannot rename " + tmp + " over " + path + ": " + std::strerror(e);
  }
  return std::nullopt;
}

}  // namespace meihua
#endif
