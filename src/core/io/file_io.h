// meihua core: reading and saving whole files safely.
//
// Reading refuses anything that is not a regular file (a FIFO, a device, a directory, a
// socket) before reading a byte, so a named pipe given as FILE cannot hang a command, and
// refuses files over a size limit before allocating for them.
//
// Saving never leaves a broken target: the text goes to a temporary file created
// exclusively (O_CREAT | O_EXCL, so never through a link) under a unique name in the
// target's folder, gets the target's permission bits, is fsync'ed and renamed over the
// target, and the folder is fsync'ed. A symlink target is written through: its final
// destination is replaced and the link stays a link. Temporaries are named
// `.NAME.XXXXXX.meihua-tmp` and held under an exclusive flock() while written; a save
// removes the ones of the same target left by a save that was killed (their lock is gone).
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

// Replaces the contents of `path` with `text` as described above. nullopt on success, else
// what failed and where (e.g. "cannot create a temporary file in /x for perf.json: Not a directory").
std::optional<Error> write_file_atomically(const std::string& path, std::string_view text);

// The file a save of `path` writes: `path` itself, or where its chain of symlinks ends.
std::string resolve_save_target(const std::string& path);

// Removes the temporaries a killed save of `path` left (those no live save holds), as
// every save does first. For a file that is removed rather than saved again (an editor's
// autosave file once the document is saved), so nothing of it stays behind.
void remove_stale_save_temporaries(const std::string& path);

// Whether `name` (a file name, no folder) is one of our temporaries for target `base`.
bool is_save_temporary_name(std::string_view name, std::string_view base);

}  // namespace meihua
