// meihua app: headless rendering of a performance to PNG frames (and a video), the body
// of `meihua render`, shared with `meihua demo --out DIR`.
#pragma once

#include "app/video_output.h"

#include "core/performance.h"

#include <cstdint>
#include <optional>

#include <glm/glm.hpp>
#include <string>

namespace meihua::app {

struct RenderOptions {
  std::string file;                 // performance file; "" = the built-in demo performance
  std::string out_dir;              // required: frames go to out_dir/frame_00000.png ...
  int64_t first_frame = 0;          // inclusive
  int64_t last_frame = -1;          // inclusive; -1 = the performance's last frame
  double fps = 0.0;                 // frames per second; 0 = the performance's fps
  unsigned width = 1280, height = 720;  // pixels
  std::string skinning = "lbs";     // "lbs" or "dqs"
  // Camera override: yaw and pitch in degrees, distance in metres, and the point it orbits
  // (pan), world metres (unset = frame the stage).
  std::optional<float> camera_yaw_deg, camera_pitch_deg, camera_distance;
  std::optional<glm::vec3> camera_target;
  // The camera follows the performer at the default angle, framing it to about half the
  // image, smoothed over a window of the motion around each frame's time, so a frame's
  // picture does not depend on the frames rendered before it (--camera follow).
  bool camera_follow = false;
  // Also draw the editor's marks (the jump's arc); a render shows the scene only by default.
  bool overlays = false;
  // "draft" (the device's defaults: fast on lavapipe) or "final": a 4096 shadow map with
  // filtered (5-tap PCF) edges and 4x MSAA, whatever it costs.
  std::string quality = "draft";
  std::string video;                // if set: also encode out.mp4 with ffmpeg (when installed)
  bool validate = false;            // Vulkan validation layers (also env MEIHUA_VALIDATE=1)
  std::string device;               // --device N|NAME ("" = best)
  bool progress = true;             // progress bar on stderr
};

// What a render measured (the bench's render_png_fps).
struct RenderStats {
  int frames = 0;
  double seconds = 0.0;  // wall time of the frame loop, PNG encoding included
  std::string device;    // the Vulkan device's name
};

// Renders the frames. Returns the exit code (0 ok); throws CommandError with a one-line
// message on failure (2 bad input, 3 no Vulkan device, 1 anything else).
int render_to_directory(const RenderOptions& options, RenderStats* stats = nullptr);

// Reads `render --camera TEXT` into `o` ("follow", or yaw,pitch,distance[,x,y,z]; "" =
// the default camera). Throws CommandError (exit 2) with a message that starts with `who`.
void parse_render_camera(const std::string& text, RenderOptions& o, const char* who);

// The last frame `render` can draw of `performance` at `fps` (frames 0..N).
int64_t last_render_frame(const Performance& performance, double fps);

// "frame_00042.png": the name `render` gives frame 42 (five digits at least).
std::string frame_file_name(int64_t frame);

// Encodes frames_dir/frame_NNNNN.png, `frames` of them from `first`, at `fps` into the MP4
// `output` (prepared: app/video_output.h, which replaces the old file only with a complete
// one) with ffmpeg, with the drum `performance` names (resolved against
// `performance_path`'s folder) cut to those frames. Throws CommandError (exit 1) when
// ffmpeg is missing or fails; `who` starts the message ("render", "farm mux").
void encode_video(const std::string& frames_dir, VideoOutput& output, const Performance& performance,
                  const std::string& performance_path, double fps, int64_t first, int64_t frames, const char* who);

}  // namespace meihua::app
