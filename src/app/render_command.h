// meihua app: headless rendering of a performance to PNG frames (and a video), the body
// of `meihua render`, shared with `meihua demo --out DIR`.
#pragma once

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
  // The camera follows the performer (smoothed from frame to frame) at the default angle,
  // framing it to about half the image (--camera follow).
  bool camera_follow = false;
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

}  // namespace meihua::app
