// meihua editor: the performance's drum recording in the editor (no ImGui). Loads the
// audio the document names (again when the name or the file's folder changes), keeps a
// waveform summary for the timeline, offers the beats it detects, and plays it in step
// with the playhead: the audio clock leads while playing at 1x; a scrub while paused plays
// a short snippet; at other speeds it is silent (no time-stretching). With no audio device
// it plays silently and says so once.
#pragma once

#include "audio/beats.h"
#include "audio/decode.h"
#include "audio/playback.h"
#include "ui/editor_model.h"

#include <memory>
#include <optional>
#include <string>

namespace meihua::ui {

struct EditorAudio {
  static constexpr double kSnippetSeconds = 0.08;  // heard per scrub step while paused
  static constexpr double kResyncSeconds = 0.1;    // drift at which the audio seeks to the playhead

  std::string named;      // doc.audio as last loaded
  std::string for_file;   // model.path as last loaded (the name is relative to its folder)
  std::string resolved;   // the file read
  std::shared_ptr<const audio::DecodedAudio> decoded;
  audio::Waveform waveform;
  std::unique_ptr<audio::Playback> playback;
  std::string error;      // why the named audio is not loaded ("" when it is, or none is named)
  std::optional<audio::BeatResult> beats;  // what beat tracking found on it
  std::string beats_error;

  bool loaded() const { return decoded != nullptr; }

  // Reloads when the document names other audio (or moved folder). Returns true when it
  // (re)loaded or dropped the audio this call. Messages for the user go to model.status.
  bool sync(EditorModel& model, bool open_device = true);
  // Once a frame, after the playhead advanced: keeps the sound with the playhead.
  void follow(EditorModel& model, double clock);

 private:
  double last_playhead_ = -1.0;
  double snippet_until_ = -1.0;
  bool speed_notice_ = false;
};

}  // namespace meihua::ui
