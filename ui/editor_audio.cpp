#include "ui/editor_audio.h"

#include "core/io/tempo_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {

bool EditorAudio::sync(EditorModel& model, bool open_device) {
  if (model.doc.audio == named && model.path == for_file) return false;
  named = model.doc.audio;
  for_file = model.path;
  playback.reset();
  decoded.reset();
  waveform = audio::Waveform();
  beats.reset();
  beats_error.clear();
  error.clear();
  resolved.clear();
  last_playhead_ = -1.0;
  if (named.empty()) return true;
  resolved = resolve_audio_path(model.path, named);
  audio::AudioResult r = audio::decode_audio_file(resolved);
  if (!r.ok()) {
    error = message_of(r.error);
    model.status = "audio: " + error + " (the rest of the performance is unaffected)";
    return true;
  }
  decoded = std::make_shared<const audio::DecodedAudio>(std::move(*r.audio));
  waveform = audio::Waveform(decoded);
  audio::BeatTracking tracked = audio::track_beats(*decoded);
  if (tracked.result) beats = std::move(tracked.result);
  else beats_error = message_of(tracked.error);
  if (open_device) {
    playback = std::make_unique<audio::Playback>(decoded);
    const std::string notice = playback->take_notice();
    if (!notice.empty()) model.status = notice;
  }
  if (beats && !model.doc.tempo && model.status.empty()) {
    char line[160];
    std::snprintf(line, sizeof line, "drum: %.1f BPM, first beat %.3f s (confidence %.2f): Rhythm panel > Use the drum's beats", beats->bpm,
                  beats->offset, beats->confidence);
    model.status = line;
  }
  return true;
}

void EditorAudio::follow(EditorModel& model, double clock) {
  if (!playback) return;
  TimelineView& v = model.view;
  const double duration = model.duration();
  const bool moved = last_playhead_ >= 0.0 && std::abs(v.playhead - last_playhead_) > 1e-9;
  if (v.playing && std::abs(v.speed - 1.0) < 1e-9) {
    speed_notice_ = false;
    snippet_until_ = -1.0;
    if (!playback->playing()) {
      playback->play(v.playhead);
    } else {
      const double drift = playback->position() - v.playhead;
      if (std::abs(drift) > kResyncSeconds) {
        playback->seek(v.playhead);  // a jump: loop, scrub, step
      } else if (playback->position() < playback->duration()) {
        // The audio clock leads: the playhead follows it (within the routine).
        v.playhead = std::clamp(playback->position(), 0.0, std::max(duration, 0.0));
      }
    }
  } else if (v.playing) {
    if (playback->playing()) playback->pause();
    if (!speed_notice_) {
      model.status = "audio plays at 1x only: silent at this speed";
      speed_notice_ = true;
    }
  } else {
    if (moved) {  // scrubbing while paused: a short snippet at the new place
      playback->play(v.playhead);
      snippet_until_ = clock + kSnippetSeconds;
    } else if (playback->playing() && (snippet_until_ < 0.0 || clock >= snippet_until_)) {
      playback->pause();
      snippet_until_ = -1.0;
    }
  }
  last_playhead_ = v.playhead;
}

}  // namespace meihua::ui
