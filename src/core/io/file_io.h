// meihua core: reading and saving whole files safely.
//
// Reading refuses anything that is not a regular file (a FIFO, a device, a directory, a
// socket) before reading a byte, so a named pipe given as FILE cannot hang a command, and
// refuses files over a size limit before allocating for them.
//
// Saving never leaves a broken target (docs/hardening.md, "Safe saves"): every file
// meihua writes goes to a temporary file beside its target, every write and the close are
// checked, and only a complete file is renamed over the target; on failure the target is
// as it was. The temporary is created with O_TMPFILE and locked (flock) before it is
// given its name `.NAME.XXXXXX.meihua-tmp` (shortened for long names), so a save's
// temporary is never unlocked while it has a name; a save removes the named temporaries
// of its target whose lock is free (left by a save that was killed).
//
// Links: a save writes through a symlink only when it ends at an existing regular file
// (the kernel follows it, with its protection of links in sticky folders); a dangling
// link, a loop of links and a link to anything but a regular file are refused, as are
// FIFOs, devices, sockets and directories in the target's place.
#pragma once

#include "core/error.h"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace meihua {

// Reads all of `path` into `out`. On failure returns a one-line reason without the path
// (e.g. "cannot open: No such file or directory", "is a FIFO (named pipe), not a regular
// file", "the file is 67108865 bytes, more than the 67108864 bytes (64 MiB) it may hold").
std::optional<Error> read_regular_file(const std::string& path, size_t max_bytes, std::string& out);

// nullopt when `path` names a regular file (following links); else why it is not one, as
// read_regular_file words it. Does not open the file.
std::optional<Error> check_regular_file(const std::string& path);

// Opens `path` for reading only when it is a regular file: looks first (stat, without
// opening), opens with O_NONBLOCK (a FIFO swapped in meanwhile cannot block the open)
// and checks the opened file again (fstat). Returns the descriptor (blocking mode,
// close-on-exec) in `fd`, or why not, worded as read_regular_file does.
std::optional<Error> open_regular_file(const std::string& path, int& fd);

// Where a save of `path` writes under the link rule above: `path` itself (a regular file
// or a name not yet taken) or the regular file its links end at. Else a one-line reason
// with the path ("cannot save over x.png: is a FIFO (named pipe), not a regular file",
// "cannot save x.json: it is a symlink to a file that does not exist").
std::optional<Error> check_save_target(const std::string& path, std::string* target = nullptr);

// One file being saved: open() checks the target and creates the locked temporary,
// write() appends (checked), commit() syncs (when asked), closes (checked) and renames the
// temporary over the target. Destroying it uncommitted removes the temporary.
class AtomicFile {
 public:
  AtomicFile() = default;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() { abandon(); }

  // `sync`: fsync the data before the rename and the folder after it, and first remove the
  // stale temporaries of the target (the performance file, exports, screenshots);
  // rendered frames skip both (see remove_stale_temporaries_in_folder).
  std::optional<Error> open(const std::string& path, bool sync = true);
  std::optional<Error> write(std::string_view bytes);
  std::optional<Error> commit();
  // Removes the temporary (nothing is replaced). Safe to call at any time.
  void abandon();

  bool is_open() const { return fd_ >= 0; }
  int descriptor() const { return fd_; }
  // The temporary (open for reading and writing), its name (for another program to
  // write, e.g. ffmpeg) and the target's.
  const std::string& temporary_path() const { return tmp_; }
  const std::string& target_path() const { return target_; }

 private:
  std::optional<Error> fail(const std::string& what, int e);
  int fd_ = -1;
  bool sync_ = true;
  bool existed_ = false;
  std::string path_, target_, folder_, tmp_;
};

// Replaces the contents of `path` with `text` through an AtomicFile. nullopt on success,
// else what failed and where (e.g. "cannot write perf.json: No space left on device").
std::optional<Error> write_file_atomically(const std::string& path, std::string_view text, bool sync = true);

// The file a save of `path` writes: the regular file its links end at, or `path` itself
// (also when the save would be refused).
std::string resolve_save_target(const std::string& path);

// Removes the temporaries a killed save of `path` left (those no live save holds), as
// every save does first. For a file that is removed rather than saved again (an editor's
// autosave file once the document is saved), so nothing of it stays behind.
void remove_stale_save_temporaries(const std::string& path);

// Removes the temporaries of any target in `folder` that no live save holds (for a writer
// of many files to one folder, such as the render's frames, whose unsynced saves do not
// each sweep the folder). Shortened names of long targets are left to their own saves.
void remove_stale_temporaries_in_folder(const std::string& folder);

// Whether `name` (a file name, no folder) is one of our temporaries for target `base`.
bool is_save_temporary_name(std::string_view name, std::string_view base);

}  // namespace meihua
