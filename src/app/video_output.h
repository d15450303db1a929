// meihua app: the MP4 of `meihua render --video OUT`, saved like every file meihua
// writes. Before any frame is rendered the path is checked (a FIFO, a device, a folder, a
// dangling link or a missing folder: one line, exit 2) and a locked temporary is created
// beside it; ffmpeg writes that temporary, which replaces OUT only when ffmpeg exited 0
// and the file is a complete MP4 (its boxes cover the file exactly and hold the index,
// "moov"). Else one line, exit 1, and OUT is as it was.
#pragma once

#include "core/io/file_io.h"

#include <string>
#include <vector>

namespace meihua::app {

class VideoOutput {
 public:
  // Checks `path` and creates the temporary; throws CommandError.
  void prepare(const std::string& path);
  // The output argument for ffmpeg (its format is given with -f mp4: the temporary's
  // name does not end in .mp4).
  std::vector<std::string> ffmpeg_output_args() const;
  // Runs ffmpeg (`argv`, ending before the output arguments) and saves the result; throws
  // CommandError on failure.
  void encode(std::vector<std::string> argv);

 private:
  std::string path_;
  AtomicFile file_;
};

// "" when the file behind `fd` is a complete MP4 (ISO BMFF: top-level boxes from the
// first byte to the last, "ftyp" first and a "moov" among them); else what is wrong.
std::string mp4_problem(int fd);

}  // namespace meihua::app
