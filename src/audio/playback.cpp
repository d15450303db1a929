#include "audio/playback.h"

#include <SDL2/SDL.h>
#include <alsa/error.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meihua::audio {
namespace {

int64_t clamp_frame(double seconds, const DecodedAudio& a) {
  if (!std::isfinite(seconds) || seconds <= 0.0) return 0;
  const double f = std::floor(seconds * a.sample_rate);
  return static_cast<int64_t>(std::min(f, static_cast<double>(a.samples.size())));
}

// ALSA prints its configuration errors to stderr (a dozen lines on a machine without a
// sound card) while SDL probes it; SDL's own error says what failed, in one line.
void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

}  // namespace

std::unique_ptr<AudioPlayer> AudioPlayer::open(std::shared_ptr<const DecodedAudio> audio, std::string* error) {
  auto fail = [&](std::string message) -> std::unique_ptr<AudioPlayer> {
    if (error) *error = std::move(message);
    return nullptr;
  };
  if (!audio || audio->sample_rate <= 0 || audio->samples.empty()) return fail("no audio to play");
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  snd_lib_error_set_handler(&quiet_alsa);
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) return fail(std::string("no audio driver (") + SDL_GetError() + ")");
  std::unique_ptr<AudioPlayer> p(new AudioPlayer());
  p->audio_ = std::move(audio);
  SDL_AudioSpec want{};
  want.freq = p->audio_->sample_rate;
  want.format = AUDIO_F32SYS;
  want.channels = 1;
  want.samples = 1024;
  want.callback = &AudioPlayer::mix;
  want.userdata = p.get();
  SDL_AudioSpec have{};
  // No allowed changes: SDL converts our mono float stream to whatever the device wants.
  p->device_ = SDL_OpenAudioDevice(nullptr, 0, &want, &have, 0);
  if (p->device_ == 0) {
    const std::string why = SDL_GetError();
    SDL_QuitSubSystem(SDL_INIT_AUDIO);
    p->audio_.reset();
    p.reset();  // the destructor must not close a device that never opened
    return fail("no audio device (" + why + ")");
  }
  p->buffer_frames_ = have.samples;
  const char* driver = SDL_GetCurrentAudioDriver();
  p->driver_ = driver ? driver : "";
  return p;
}

AudioPlayer::~AudioPlayer() {
  if (device_ != 0) {
    SDL_CloseAudioDevice(device_);  // waits for the callback to return
    SDL_QuitSubSystem(SDL_INIT_AUDIO);
  }
}

void AudioPlayer::mix(void* user, uint8_t* stream, int len) {
  auto* self = static_cast<AudioPlayer*>(user);
  auto* out = reinterpret_cast<float*>(stream);
  const int64_t frames = len / static_cast<int>(sizeof(float));
  const std::vector<float>& s = self->audio_->samples;
  const int64_t n = static_cast<int64_t>(s.size());
  int64_t at = self->frame_.load();
  {
    std::lock_guard<std::mutex> lock(self->clock_mutex_);
    self->last_mix_ = std::chrono::steady_clock::now();
    self->last_mix_frame_ = at;
  }
  const int64_t copy = self->playing_.load() ? std::clamp<int64_t>(n - at, 0, frames) : 0;
  if (copy > 0) std::memcpy(out, s.data() + at, static_cast<size_t>(copy) * sizeof(float));
  std::memset(out + copy, 0, static_cast<size_t>(frames - copy) * sizeof(float));
  // A seek during this call wins: only advance from the frame we read.
  if (self->frame_.compare_exchange_strong(at, at + copy) && at + copy >= n && self->playing_.load()) {
    self->playing_.store(false);  // the end: stop there
  }
}

void AudioPlayer::play(double from) {
  SDL_LockAudioDevice(device_);
  frame_.store(clamp_frame(from, *audio_));
  playing_.store(true);
  {
    std::lock_guard<std::mutex> lock(clock_mutex_);
    last_mix_frame_ = -1;
  }
  SDL_UnlockAudioDevice(device_);
  SDL_PauseAudioDevice(device_, 0);
}

void AudioPlayer::pause() {
  SDL_LockAudioDevice(device_);
  playing_.store(false);
  SDL_UnlockAudioDevice(device_);
  SDL_PauseAudioDevice(device_, 1);
}

void AudioPlayer::seek(double t) {
  SDL_LockAudioDevice(device_);
  frame_.store(clamp_frame(t, *audio_));
  {
    std::lock_guard<std::mutex> lock(clock_mutex_);
    last_mix_frame_ = -1;
  }
  SDL_UnlockAudioDevice(device_);
}

double AudioPlayer::buffer_seconds() const {
  return static_cast<double>(buffer_frames_) / audio_->sample_rate;
}

double AudioPlayer::position() const {
  const double rate = audio_->sample_rate;
  std::lock_guard<std::mutex> lock(clock_mutex_);
  if (!playing_.load() || last_mix_frame_ < 0) return static_cast<double>(frame_.load()) / rate;
  // The buffer handed over at last_mix_ started at last_mix_frame_ and plays in real time.
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_mix_).count();
  const double f = static_cast<double>(last_mix_frame_) + std::min(since * rate, static_cast<double>(buffer_frames_));
  return std::min(f, static_cast<double>(frame_.load())) / rate;
}

Playback::Playback(std::shared_ptr<const DecodedAudio> audio) {
  duration_ = audio ? audio->duration() : 0.0;
  std::string error;
  player_ = AudioPlayer::open(std::move(audio), &error);
  if (!player_) notice_ = error + ": playing silently";
}

std::string Playback::take_notice() {
  std::string out;
  out.swap(notice_);
  return out;
}

void Playback::play(double from) {
  if (player_) {
    player_->play(from);
    return;
  }
  origin_ = std::clamp(std::isfinite(from) ? from : 0.0, 0.0, duration_);
  started_ = std::chrono::steady_clock::now();
  silent_playing_ = true;
}

void Playback::pause() {
  if (player_) {
    player_->pause();
    return;
  }
  origin_ = position();
  silent_playing_ = false;
}

void Playback::seek(double t) {
  if (player_) {
    player_->seek(t);
    return;
  }
  origin_ = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, duration_);
  started_ = std::chrono::steady_clock::now();
}

bool Playback::playing() const {
  if (player_) return player_->playing();
  return silent_playing_ && position() < duration_;
}

double Playback::position() const {
  if (player_) return player_->position();
  if (!silent_playing_) return origin_;
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  return std::min(origin_ + since, duration_);
}

}  // namespace meihua::audio
