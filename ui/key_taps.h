// meihua editor: key presses as GLFW reports them (no ImGui).
//
// ImGui 1.86 looks at the keyboard once a frame, so a key pressed and released between two
// frames (a quick tap, or ten taps while one slow frame draws) is lost there. The window's
// key callback pushes every press and auto-repeat here instead; the shortcuts take them
// once a frame, so every tap counts.
#pragma once

#include <cstddef>
#include <vector>

namespace meihua::ui {

struct KeyTap {
  int key = 0;      // GLFW_KEY_*
  int mods = 0;     // GLFW_MOD_* bits at the press
  bool repeat = false;  // an auto-repeat of a held key
  double time = 0.0;    // when it came (glfwGetTime seconds): tap tempo times the taps
};

class KeyTaps {
 public:
  // From the GLFW key callback: action GLFW_PRESS (1) or GLFW_REPEAT (2) is recorded,
  // GLFW_RELEASE (0) ignored.
  void push(int key, int action, int mods, double time = 0.0);
  // Every tap since the last take(), oldest first; empties the queue.
  std::vector<KeyTap> take();
  size_t pending() const { return taps_.size(); }

 private:
  static constexpr size_t kMaxPending = 256;  // a stalled frame cannot grow the queue forever
  std::vector<KeyTap> taps_;
};

}  // namespace meihua::ui
