#include "core/io/file_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <random>
#include <vector>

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

// The longest file name a folder takes (NAME_MAX on Linux file systems).
constexpr size_t kMaxNameBytes = 255;

// What a temporary's name for target `base` starts with: ".BASE." or, when that would
// make the name too long for the folder, ".PREFIX~HASH." (a prefix of BASE and a hash
// of all of it), so a target of any legal name length can be saved.
std::string temporary_stem(std::string_view base) {
  const size_t fixed = 1 + 1 + kTempRandomChars + std::string_view(kTempSuffix).size();
  std::string stem = ".";
  if (base.size() + fixed <= kMaxNameBytes) {
    stem.append(base);
    stem.push_back('.');
    return stem;
  }
  uint32_t h = 2166136261u;  // FNV-1a
  for (const char c : base) h = (h ^ static_cast<uint8_t>(c)) * 16777619u;
  char hash[9];
  std::snprintf(hash, sizeof hash, "%08x", h);
  const size_t keep = kMaxNameBytes - fixed - 1 - 8;
  stem.append(base.substr(0, keep));
  stem.push_back('~');
  stem.append(hash);
  stem.push_back('.');
  return stem;
}

// Whether the file system of `folder` has O_TMPFILE, so that its saves lock their
// temporaries before naming them (see create_locked_temporary).
bool names_temporaries_locked(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

// Where names come before locks (no O_TMPFILE): an unlocked temporary so young and empty
// that it may be a save that has just created it and not yet locked it.
bool may_be_a_starting_save(const struct stat& st) {
  if (st.st_size != 0) return false;
  struct timespec now {};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return now.tv_sec - st.st_ctim.tv_sec < 5;
}

// Removes temporaries of ours for `base` in `folder` whose writer is gone: a live save
// holds an exclusive flock on its temporary from before the temporary has a name, a
// killed one's lock went with it.
void remove_stale_temporaries(const std::string& folder, const std::string& base) {
  DIR* d = ::opendir(folder.c_str());
  if (!d) return;
  int locked_first = -1;  // names_temporaries_locked(folder), asked once when needed
  while (const dirent* e = ::readdir(d)) {
    if (!is_save_temporary_name(e->d_name, base)) continue;
    const std::string path = join(folder, e->d_name);
    const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;  // a link of that name (O_NOFOLLOW) or gone: not ours to touch
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0 &&
        !(may_be_a_starting_save(st) && !(locked_first < 0 ? (locked_first = names_temporaries_locked(folder)) : locked_first))) {
      // Still the file we locked? (A save may have renamed it over its target meanwhile
      // and another temporary taken the name.)
      struct stat now {};
      if (::lstat(path.c_str(), &now) == 0 && now.st_dev == st.st_dev && now.st_ino == st.st_ino) ::unlink(path.c_str());
    }
    ::close(fd);
  }
  ::closedir(d);
}

// The path of the file behind `fd`, as the kernel resolved it.
std::optional<std::string> path_of_descriptor(int fd) {
  const std::string proc = "/proc/self/fd/" + std::to_string(fd);
  std::string out(4096, '\0');
  const ssize_t n = ::readlink(proc.c_str(), out.data(), out.size());
  if (n <= 0 || static_cast<size_t>(n) >= out.size() || out[0] != '/') return std::nullopt;
  out.resize(static_cast<size_t>(n));
  return out;
}

// Creates a temporary in `folder` for target `base`, locked before it has a name: an
// O_TMPFILE file is locked, then linked in under a fresh unique name. Where the file
// system has no O_TMPFILE, a name is created exclusively (O_EXCL, so never through a
// link) and locked right after. Returns the descriptor and sets `tmp`, or -1 and `err`.
int create_locked_temporary(const std::string& folder, const std::string& base, std::string& tmp, int& err) {
  static const char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::random_device seed;
  std::mt19937_64 rng((static_cast<uint64_t>(seed()) << 32) ^ seed() ^ static_cast<uint64_t>(::getpid()));
  const std::string stem = temporary_stem(base);
  auto fresh_name = [&] {
    std::string name = stem;
    for (size_t i = 0; i < kTempRandomChars; ++i) name += kChars[rng() % (sizeof kChars - 1)];
    return join(folder, name + kTempSuffix);
  };
  int fd = ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
  if (fd >= 0) {
    ::flock(fd, LOCK_EX);
    const std::string proc = "/proc/self/fd/" + std::to_string(fd);
    for (int attempt = 0; attempt < 100; ++attempt) {
      tmp = fresh_name();
      if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) == 0) return fd;
      err = errno;
      if (err != EEXIST) break;
    }
    ::close(fd);
    // No /proc, or linking refused: the exclusive name below.
    if (err != ENOENT && err != EPERM && err != EXDEV && err != EOPNOTSUPP) return -1;
  } else {
    err = errno;
    // EOPNOTSUPP/EISDIR/EINVAL: no O_TMPFILE on this file system; anything else (no such
    // folder, no permission, no space) fails the same way below and is reported there.
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    tmp = fresh_name();
    fd = ::open(tmp.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::flock(fd, LOCK_EX);
      return fd;
    }
    err = errno;
    if (err != EEXIST) break;
  }
  return -1;
}

}  // namespace

std::optional<Error> check_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "cannot open: " + errno_text(errno);
  if (std::string why = not_regular_reason(st.st_mode); !why.empty()) return why;
  return std::nullopt;
}

std::optional<Error> open_regular_file(const std::string& path, int& fd) {
  fd = -1;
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
  const int flags = ::fcntl(f.fd, F_GETFL);
  if (flags >= 0) ::fcntl(f.fd, F_SETFL, flags & ~O_NONBLOCK);
  fd = f.fd;
  f.fd = -1;
  return std::nullopt;
}

std::optional<Error> read_regular_file(const std::string& path, size_t max_bytes, std::string& out) {
  out.clear();
  int raw = -1;
  if (auto why = open_regular_file(path, raw)) return why;
  Fd f(raw);
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) return "cannot stat: " + errno_text(errno);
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

std::optional<Error> check_save_target(const std::string& path, std::string* target) {
  if (path.empty()) return std::string("cannot save: the file name is empty");
  if (target) *target = path;
  const std::string base = name_of(path);
  if (base.empty() || base == "." || base == "..") return "cannot save " + path + ": not a file name";
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return std::nullopt;  // a new file (its folder is checked on creation)
    return "cannot save " + path + ": " + errno_text(errno);
  }
  if (S_ISREG(st.st_mode)) return std::nullopt;
  if (!S_ISLNK(st.st_mode)) return "cannot save over " + path + ": " + not_regular_reason(st.st_mode);
  // A link: the kernel follows it (O_PATH opens nothing, so no FIFO or device is touched),
  // with its own rules (fs.protected_symlinks in sticky folders).
  Fd f(::open(path.c_str(), O_PATH | O_CLOEXEC));
  if (f.fd < 0) {
    const int e = errno;
    if (e == ENOENT) return "cannot save " + path + ": it is a symlink to a file that does not exist";
    if (e == ELOOP) return "cannot save " + path + ": it is a loop of symlinks (or a chain of more than 40)";
    return "cannot save " + path + ": cannot follow its symlink: " + errno_text(e);
  }
  struct stat end {};
  if (::fstat(f.fd, &end) != 0) return "cannot save " + path + ": " + errno_text(errno);
  if (!S_ISREG(end.st_mode)) return "cannot save over " + path + ": it is a symlink to something that " + not_regular_reason(end.st_mode);
  std::optional<std::string> real = path_of_descriptor(f.fd);
  struct stat check {};
  if (!real || ::lstat(real->c_str(), &check) != 0 || check.st_dev != end.st_dev || check.st_ino != end.st_ino) {
    return "cannot save " + path + ": cannot tell where its symlink ends";
  }
  if (target) *target = *real;
  return std::nullopt;
}

std::string resolve_save_target(const std::string& path) {
  std::string target;
  if (check_save_target(path, &target)) return path;
  return target;
}

void remove_stale_temporaries_in_folder(const std::string& folder) {
  DIR* d = ::opendir(folder.c_str());
  if (!d) return;
  std::vector<std::string> bases;
  const size_t tail = 1 + kTempRandomChars + std::string_view(kTempSuffix).size();
  while (const dirent* e = ::readdir(d)) {
    const std::string_view name = e->d_name;
    if (name.size() <= tail + 1 || name[0] != '.' || name.substr(name.size() - std::string_view(kTempSuffix).size()) != kTempSuffix) continue;
    // ".BASE.XXXXXX.meihua-tmp": the target's name is what lies between.
    const std::string base(name.substr(1, name.size() - 1 - tail));
    if (is_save_temporary_name(name, base)) bases.push_back(base);
  }
  ::closedir(d);
  std::sort(bases.begin(), bases.end());
  bases.erase(std::unique(bases.begin(), bases.end()), bases.end());
  for (const std::string& base : bases) remove_stale_temporaries(folder, base);
}

void remove_stale_save_temporaries(const std::string& path) {
  if (path.empty()) return;
  const std::string target = resolve_save_target(path);
  const std::string base = name_of(target);
  if (base.empty() || base == "." || base == "..") return;
  remove_stale_temporaries(folder_of(target), base);
}

bool is_save_temporary_name(std::string_view name, std::string_view base) {
  // STEM + XXXXXX + .meihua-tmp, STEM = ".BASE." or, for long names, ".PREFIX~HASH."
  const std::string_view suffix = kTempSuffix;
  const std::string stem = temporary_stem(base);
  if (name.size() != stem.size() + kTempRandomChars + suffix.size()) return false;
  if (name.substr(0, stem.size()) != stem) return false;
  return name.substr(name.size() - suffix.size()) == suffix;
}

std::optional<Error> AtomicFile::fail(const std::string& what, int e) {
  abandon();
  return what + " " + path_ + ": " + errno_text(e);
}

std::optional<Error> AtomicFile::open(const std::string& path, bool sync) {
  abandon();
  path_ = path;
  sync_ = sync;
  if (auto why = check_save_target(path, &target_)) return why;
  folder_ = folder_of(target_);
  const std::string base = name_of(target_);

  struct stat old {};
  existed_ = ::stat(target_.c_str(), &old) == 0 && S_ISREG(old.st_mode);

  // (Unsynced saves - rendered frames, many to one folder - leave this to one sweep of the
  // folder by their writer: remove_stale_temporaries_in_folder.)
  if (sync) remove_stale_temporaries(folder_, base);

  int err = 0;
  fd_ = create_locked_temporary(folder_, base, tmp_, err);
  if (fd_ < 0) {
    tmp_.clear();
    return "cannot create a temporary file in " + folder_ + " for " + base + ": " + errno_text(err);
  }
  if (existed_) {
    // Keep the target's owner where we may (else the file stays ours), then its mode.
    if (::fchown(fd_, old.st_uid, old.st_gid) != 0) {
      // Not ours to give away: keep the permission bits below all the same.
    }
    if (::fchmod(fd_, old.st_mode & 07777) != 0) return fail("cannot set the mode of the temporary for", errno);
  }
  return std::nullopt;
}

std::optional<Error> AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) return "cannot write " + path_ + ": the file is not open";
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("cannot write", errno);
    }
    if (n == 0) return fail("cannot write", EIO);
    written += static_cast<size_t>(n);
  }
  return std::nullopt;
}

std::optional<Error> AtomicFile::commit() {
  if (fd_ < 0) return "cannot save " + path_ + ": the file is not open";
  if (sync_ && ::fsync(fd_) != 0) return fail("cannot fsync", errno);
  // The close is checked before the rename (some file systems report a failed write only
  // there, and then the old file must stay), on a duplicate: the temporary stays open and
  // locked until it has been renamed, so no other save takes it for a stale one.
  if (const int dup = ::dup(fd_); dup < 0 || ::close(dup) != 0) return fail("cannot write", errno);
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    const std::string tmp = tmp_;
    abandon();
    return "cannot rename " + tmp + " over " + target_ + ": " + errno_text(e);
  }
  ::close(fd_);  // the data is written (and synced when asked); nothing left to report
  fd_ = -1;
  tmp_.clear();
  if (sync_) {
    // Make the rename itself durable.
    const int dfd = ::open(folder_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }
  return std::nullopt;
}

void AtomicFile::abandon() {
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::optional<Error> write_file_atomically(const std::string& path, std::string_view text, bool sync) {
  AtomicFile file;
  if (auto e = file.open(path, sync)) return e;
  if (auto e = file.write(text)) return e;
  return file.commit();
}

}  // namespace meihua
