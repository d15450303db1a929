// Rhythm and exaggeration: how an item's time divides among its phases (anticipation,
// action, reaction, hold), and the exaggerated amplitudes with what they had to clamp.
#include "core/choreography/builder.h"

#include <fmt/format.h>

#include <algorithm>

namespace meihua::choreography_builder {

bool Builder::plan_phases(const RoutineItem& item, double t0, const std::array<double, 3>& n, double flight, Phases* out) {
  *out = Phases{};
  const ItemTiming& tm = item.timing;
  if (item.beats <= 0.0 && tm.is_default()) return true;
  const double natural = n[0] + n[1] + n[2];
  const double total = item.beats > 0.0 ? beats_to_seconds(tempo_, t0, item.beats) : natural + flight;
  if (total <= flight + 0.05) {
    return fail(fmt::format("length {:.2f} beats ({:.2f} s) is shorter than the flight ({:.2f} s) plus the other phases",
                    item.beats, total, flight));
  }
  const double ground = total - flight;
  std::array<double, 4> w = {tm.anticipation, tm.action, tm.reaction, tm.hold};
  const bool weighted = w[0] + w[1] + w[2] + w[3] > 0.0;
  if (!weighted) w = {n[0], n[1], n[2], 0.0};
  std::array<double, 4> s{};
  if (!weighted && tm.accent < 0.0 && tm.swing == 0.0) {
    // The design's proportions: one scale (exactly what a length alone always gave).
    const double scale = ground / natural;
    out->scale = {scale, scale, scale};
    return true;
  }
  auto split = [](double time, double a, double b, double na, double nb, double* sa, double* sb) {
    if (a + b <= 0.0) {
      a = na;
      b = nb;
    }
    if (a + b <= 0.0) {
      a = 0.0;
      b = 1.0;
    }
    *sa = time * a / (a + b);
    *sb = time - *sa;
  };
  if (tm.accent >= 0.0) {
    if (item.beats > 0.0 && tm.accent > item.beats + 1e-9) {
      return fail(fmt::format("timing: the accent at beat {:g} is past the item's end ({:g} beats)", tm.accent, item.beats));
    }
    const double at = tm.accent + tm.swing;
    if (at <= 0.0) return fail(fmt::format("timing: the accent at beat {:g} (swing {:g}) leaves no time before it", tm.accent, tm.swing));
    const double pre = beats_to_seconds(tempo_, t0, at) - flight;
    const double post = total - flight - pre;
    if (pre < 0.05) {
      return fail(fmt::format("timing: the accent at beat {:g} comes {:.2f} s after the start; the flight alone takes {:.2f} s",
                      tm.accent, pre + flight, flight));
    }
    if (post < -1e-9) {
      return fail(fmt::format("timing: the accent at beat {:g} (swing {:g}) is past the item's end", tm.accent, tm.swing));
    }
    split(pre, w[0], w[1], n[0], n[1], &s[0], &s[1]);
    // After the accent: the reaction's keys need time; the rest is hold.
    if (w[2] + w[3] <= 0.0 && n[2] <= 0.0) {
      s[2] = 0.0;
      s[3] = std::max(post, 0.0);
    } else {
      split(std::max(post, 0.0), w[2], w[3], n[2], 0.0, &s[2], &s[3]);
    }
  } else {
    const double sum = w[0] + w[1] + w[2] + w[3];
    for (size_t k = 0; k < 4; ++k) s[k] = ground * w[k] / sum;
    if (tm.swing != 0.0) {
      const double d = tm.swing * 60.0 / tempo_.bpm_at_time(t0);
      const double pre = s[0] + s[1], post = s[2] + s[3];
      if (pre + d < 0.05 || post - d < 0.0) {
        return fail(fmt::format("timing: a swing of {:g} beats leaves no time {} the accent", tm.swing,
                                d < 0.0 ? "before" : "after"));
      }
      for (size_t k = 0; k < 2; ++k) s[k] *= (pre + d) / pre;
      if (post > 0.0) {
        for (size_t k = 2; k < 4; ++k) s[k] *= (post - d) / post;
      }
    }
  }
  static const char* names[3] = {"anticipation", "action", "reaction"};
  for (size_t k = 0; k < 3; ++k) {
    if (n[k] > 0.0) {
      if (s[k] < 1e-3) return fail(std::string("timing leaves no time for the ") + names[k] + " (its keys need some)");
      out->scale[k] = s[k] / n[k];
    } else {
      out->pause[k] = s[k];
    }
  }
  out->hold = s[3];
  return true;
}

void Builder::amplify(const GraphNode& node, PoserParams& params) {
  if (x_ == 1.0f) return;
  for (const GraphPoser& gp : node.posers) exaggerate_params(gp.poser, params, x_, &clamp_note_);
}

void Builder::note(const std::string& what) {
  if (clamp_note_.find(what) != std::string::npos) return;
  clamp_note_ += (clamp_note_.empty() ? "" : "; ") + what;
}

void Builder::check_crouch(const glm::vec3& before, const PoserParams& params, int target_pole) {
  if (x_ <= 1.0f || target_pole >= 0) return;
  const float asked = poser_param(Poser::PT2, params, "depth");
  const float got = before.y - st_.pelvis.y;
  if (got < asked - 0.005f) {
    note(fmt::format("crouch {:.2f} m reached of the {:.2f} m asked (the legs fold no further)", got, asked));
  }
}

}  // namespace meihua::choreography_builder
