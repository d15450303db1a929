#include "ui/key_taps.h"

namespace meihua::ui {

void KeyTaps::push(int key, int action, int mods, double time) {
  if (action != 1 && action != 2) return;
  if (taps_.size() >= kMaxPending) return;
  taps_.push_back({key, mods, action == 2, time});
}

std::vector<KeyTap> KeyTaps::take() {
  std::vector<KeyTap> out;
  out.swap(taps_);
  return out;
}

}  // namespace meihua::ui
