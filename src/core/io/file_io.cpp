#include "core/io/file_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

namespace meihua {
namespace {

constexpr const char* kTempSuffix = ".meihua-tmp";
constexpr size_t kTempRandomChars = 6;

std::string errno_text(int e) { return std::strerror(e); }

// Why a file of this type cannot be read as a document (empty for a regular file).
std::string not_regular_reason(mode_t mode) {
  if (S_ISREG(mode)) return {};
  if (S_ISDIR(mode)) return "is a directory, not a regular file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISCHR(mode)) return "is a character device, not a regular file";
  if (S_ISBLK(mode)) return "is a block device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

std::string size_reason(uint64_t size, size_t max_bytes) {
  std::string limit = std::to_string(max_bytes) + " bytes";
  if (max_bytes % (1u << 20) == 0) limit += " (" + std::to_string(max_bytes >> 20) + " MiB)";
  return "the file is " + (size == 0 ? std::string("more than ") + std::to_string(max_bytes) + " bytes"
                                     : std::to_string(size) + " bytes") +
         ", more than the " + limit + " it may hold";
}

struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string folder_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string name_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string join(const std::string& folder, const std::string& name) {
  return folder == "/" ? "/" + name : folder + "/" + name;
}

// Removes temporaries of ours for `base` in `folder` whose writer is gone: a live save
// holds an exclusive flock on its temporary, a killed one's lock went with it.
void remove_stale_temporaries(const std::string& folder, const std::string& base) {
  DIR* d = ::opendir(folder.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    if (!is_save_temporary_name(e->d_name, base)) continue;
    const std::string path = join(folder, e->d_name);
    const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;  // a link of that name (O_NOFOLLOW) or gone: not ours to touch
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      ::unlink(path.c_str());
    }
    ::close(fd);
  }
  ::closedir(d);
}

}  // namespace

std::optional<Error> check_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "cannot open: " + errno_text(errno);
  if (std::string why = not_regular_reason(st.st_mode); !why.empty()) return why;
  return std::nullopt;
}

std::optional<Error> read_regular_file(const std::string& path, size_t max_bytes, std::string& out) {
  out.clear();
  if (path.empty()) return std::string("cannot open: the file name is empty");
  // Look before opening: opening a FIFO for reading blocks until a writer comes, and
  // opening a device can have effects of its own.
  if (auto why = check_regular_file(path)) return why;
  // O_NONBLOCK: should the name have become a FIFO since, open() still returns at once.
  Fd f(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK));
  if (f.fd < 0) return "cannot open: " + errno_text(errno);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) return "cannot stat: " + errno_text(errno);
  if (std::string why = not_regular_reason(st.st_mode); !why.empty()) return why;
  if (static_cast<uint64_t>(st.st_size) > max_bytes) return size_reason(static_cast<uint64_t>(st.st_size), max_bytes);
  out.resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  while (true) {
    if (got == out.size()) {
      if (out.size() > max_bytes) return size_reason(0, max_bytes);
      // The file may have grown since fstat: read on, in steps, up to the limit + 1.
      out.resize(std::min(out.size() + (64u << 10), max_bytes + 1));
      if (got == out.size()) return size_reason(0, max_bytes);
    }
    const ssize_t n = ::read(f.fd, out.data() + got, out.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      out.clear();
      return "cannot read: " + errno_text(e);
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  out.resize(got);
  if (out.size() > max_bytes) {
    const size_t size = out.size();
    out.clear();
    return size_reason(size, max_bytes);
  }
  return std::nullopt;
}

std::string resolve_save_target(const std::string& path) {
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::string link(static_cast<size_t>(st.st_size > 0 ? st.st_size : 255) + 1, '\0');
    const ssize_t n = ::readlink(p.c_str(), link.data(), link.size());
    if (n <= 0) return p;
    link.resize(static_cast<size_t>(n));
    p = link[0] == '/' ? link : join(folder_of(p), link);
  }
  return p;  // a loop of links: the save fails on it with the system's message
}

void remove_stale_save_temporaries(const std::string& path) {
  if (path.empty()) return;
  const std::string target = resolve_save_target(path);
  const std::string base = name_of(target);
  if (base.empty() || base == "." || base == "..") return;
  remove_stale_temporaries(folder_of(target), base);
}

bool is_save_temporary_name(std::string_view name, std::string_view base) {
  // .BASE.XXXXXX.meihua-tmp
  const std::string_view suffix = kTempSuffix;
  if (name.size() != 1 + base.size() + 1 + kTempRandomChars + suffix.size()) return false;
  if (name[0] != '.' || name.substr(1, base.size()) != base || name[1 + base.size()] != '.') return false;
  return name.substr(name.size() - suffix.size()) == suffix;
}

std::optional<Error> write_file_atomically(const std::string& path, std::string_view text) {
  if (path.empty()) return std::string("cannot save: the file name is empty");
  const std::string target = resolve_save_target(path);
  const std::string folder = folder_of(target);
  const std::string base = name_of(target);
  if (base.empty() || base == "." || base == "..") return "cannot save " + path + ": not a file name";

  struct stat old {};
  const bool exists = ::stat(target.c_str(), &old) == 0;
  // A directory is left to rename() to refuse; a FIFO or a device is never replaced.
  if (exists && !S_ISREG(old.st_mode) && !S_ISDIR(old.st_mode)) return "cannot save over " + path + ": " + not_regular_reason(old.st_mode);

  remove_stale_temporaries(folder, base);

  // A unique name, created exclusively: O_EXCL fails on anything already there, a
  // symlink included, so the temporary can never be someone else's file.
  static const char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::random_device seed;
  std::mt19937_64 rng((static_cast<uint64_t>(seed()) << 32) ^ seed() ^ static_cast<uint64_t>(::getpid()));
  std::string tmp;
  int fd = -1;
  int err = 0;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    std::string name = "." + base + ".";
    for (size_t i = 0; i < kTempRandomChars; ++i) name += kChars[rng() % (sizeof kChars - 1)];
    name += kTempSuffix;
    tmp = join(folder, name);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    err = errno;
    if (fd < 0 && err != EEXIST) break;
  }
  if (fd < 0) return "cannot create a temporary file in " + folder + " for " + base + ": " + errno_text(err);
  // Held until close: tells a later save this temporary is being written, not stale.
  ::flock(fd, LOCK_EX);

  auto abandon = [&](const std::string& what, int e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return what + " " + tmp + ": " + errno_text(e);
  };
  if (exists && S_ISREG(old.st_mode)) {
    // Keep the target's owner where we may (else the file stays ours), then its mode.
    if (::fchown(fd, old.st_uid, old.st_gid) != 0) {
      // Not ours to give away: keep the permission bits below all the same.
    }
    if (::fchmod(fd, old.st_mode & 07777) != 0) return abandon("cannot set the mode of", errno);
  }
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return abandon("cannot write", errno);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) return abandon("cannot fsync", errno);
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    return "cannot rename " + tmp + " over " + target + ": " + errno_text(e);
  }
  if (::close(fd) != 0) {
    // The data was fsync'ed and the rename is done; a failing close cannot undo either.
  }
  // Make the rename itself durable.
  const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return std::nullopt;
}

}  // namespace meihua
