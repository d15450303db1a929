#include "app/video_output.h"

#include "app/command.h"
#include "app/spawn.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace meihua::app {

std::string mp4_problem(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return std::string("cannot stat it: ") + std::strerror(errno);
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size == 0) return "it is empty";
  uint64_t at = 0;
  bool moov = false;
  for (int box = 0; at < size; ++box) {
    unsigned char h[16];
    if (size - at < 8 || ::pread(fd, h, 8, static_cast<off_t>(at)) != 8) return "it ends inside a box header";
    uint64_t length = (uint64_t{h[0]} << 24) | (uint64_t{h[1]} << 16) | (uint64_t{h[2]} << 8) | h[3];
    const std::string type(reinterpret_cast<const char*>(h + 4), 4);
    if (length == 1) {
      if (size - at < 16 || ::pread(fd, h + 8, 8, static_cast<off_t>(at + 8)) != 8) return "it ends inside a box header";
      length = 0;
      for (int i = 8; i < 16; ++i) length = (length << 8) | h[i];
      if (length < 16) return "a box is shorter than its header";
    } else if (length == 0) {
      length = size - at;  // the last box, to the end of the file
    } else if (length < 8) {
      return "a box is shorter than its header";
    }
    if (box == 0 && type != "ftyp") return "it does not start with an ftyp box (not an MP4)";
    if (length > size - at) return "it is truncated (the " + type + " box runs past the end)";
    if (type == "moov") moov = true;
    at += length;
  }
  if (!moov) return "moov atom not found (the index of the video is missing)";
  return {};
}

void VideoOutput::prepare(const std::string& path) {
  path_ = path;
  if (auto why = check_save_target(path)) throw CommandError(kExitUsage, "render: --video: " + why->message);
  if (auto why = file_.open(path)) {
    // A folder that does not exist is a bad path; anything else (permissions, no space)
    // a failure to write.
    std::string target;
    check_save_target(path, &target);
    const size_t slash = target.rfind('/');
    const std::string folder = slash == std::string::npos ? "." : slash == 0 ? "/" : target.substr(0, slash);
    struct stat st {};
    const bool bad_folder = ::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode);
    throw CommandError(bad_folder ? kExitUsage : kExitFailure, "render: --video: " + why->message);
  }
}

std::vector<std::string> VideoOutput::ffmpeg_output_args() const {
  // "file:" keeps ffmpeg from reading the name as a protocol or an option.
  return {"-f", "mp4", "file:" + file_.temporary_path()};
}

void VideoOutput::encode(std::vector<std::string> argv) {
  for (std::string& a : ffmpeg_output_args()) argv.push_back(std::move(a));
  std::string spawn_error, ffmpeg_said;
  const int status = run_program(argv, &spawn_error, file_.temporary_path(), &ffmpeg_said);
  if (status != 0) {
    file_.abandon();
    const std::string why = status < 0 ? spawn_error
                                       : "exit status " + std::to_string(status) + (ffmpeg_said.empty() ? "" : ": " + ffmpeg_said);
    throw CommandError(kExitFailure, "render: ffmpeg failed to write " + path_ + " (" + why + "); the file is as it was");
  }
  // ffmpeg may exit 0 having failed to write (a full disk): look at what it left.
  if (std::string problem = mp4_problem(file_.descriptor()); !problem.empty()) {
    file_.abandon();
    throw CommandError(kExitFailure, "render: ffmpeg did not write a complete " + path_ + " (" + problem +
                                         (ffmpeg_said.empty() ? "" : "; ffmpeg: " + ffmpeg_said) + "); the file is as it was");
  }
  if (auto e = file_.commit()) throw CommandError(kExitFailure, "render: " + e->message);
}

}  // namespace meihua::app
