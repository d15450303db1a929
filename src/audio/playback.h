// meihua audio: playing decoded audio through SDL2 from a given position, seeking while
// playing (scrubbing), and reporting the position for a playhead to follow.
//
// AudioPlayer is the device itself and fails to open cleanly when there is no audio
// driver or device (CI, Xvfb, SDL_AUDIODRIVER naming a driver that does not exist).
// Playback wraps it: with no device it keeps the same clock silently, and says so once
// (take_notice()), so the caller plays on without sound.
//
// Threads: SDL calls the mix callback on its own thread; every method here may be called
// from one other thread (the UI's).
#pragma once

#include "audio/decode.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

namespace meihua::audio {

class AudioPlayer {
 public:
  // Opens the default output device for mono float samples at the audio's rate (SDL
  // converts to what the device takes). nullptr, with `error` set to one line, when the
  // audio subsystem or the device cannot be opened.
  static std::unique_ptr<AudioPlayer> open(std::shared_ptr<const DecodedAudio> audio, std::string* error);
  ~AudioPlayer();
  AudioPlayer(const AudioPlayer&) = delete;
  AudioPlayer& operator=(const AudioPlayer&) = delete;

  void play(double from);  // from `from` seconds (clamped to the audio)
  void pause();
  void seek(double t);     // playing or paused; clamped to [0, duration]
  bool playing() const { return playing_.load(); }
  // Seconds of audio played so far, smooth between the device's buffer requests. It leads
  // what is audible by the device's own latency (one buffer, `buffer_seconds()`, at most).
  double position() const;
  double buffer_seconds() const;
  std::string driver() const { return driver_; }  // "pulseaudio", "alsa", "disk", ...

 private:
  AudioPlayer() = default;
  static void mix(void* user, uint8_t* stream, int len);

  std::shared_ptr<const DecodedAudio> audio_;
  uint32_t device_ = 0;
  int buffer_frames_ = 0;
  std::string driver_;
  std::atomic<int64_t> frame_{0};  // the next frame the callback hands the device
  std::atomic<bool> playing_{false};
  // When the last buffer was handed over, and its first frame (for position()).
  mutable std::mutex clock_mutex_;
  std::chrono::steady_clock::time_point last_mix_{};
  int64_t last_mix_frame_ = -1;
};

class Playback {
 public:
  // Tries to open a device; without one, plays silently.
  explicit Playback(std::shared_ptr<const DecodedAudio> audio);

  bool audible() const { return player_ != nullptr; }
  // The first call after a failed open returns why there is no sound ("no audio device
  // (...): playing silently"); every later call, and every call with a device, "".
  std::string take_notice();

  void play(double from);
  void pause();
  void seek(double t);
  bool playing() const;
  double position() const;
  double duration() const { return duration_; }

 private:
  std::unique_ptr<AudioPlayer> player_;
  std::string notice_;
  double duration_ = 0.0;
  // The silent clock: `origin_` seconds at `started_` while playing; `origin_` when paused.
  bool silent_playing_ = false;
  double origin_ = 0.0;
  std::chrono::steady_clock::time_point started_{};
};

}  // namespace meihua::audio
