// meihua audio: reading a drum recording (WAV, FLAC, OGG through libsndfile) into mono
// float samples, writing one back (tests, exports), and a min/max waveform summary for a
// timeline to draw.
//
// Bounded: a file is refused before any sample is decoded when it is not a regular file,
// is larger than kMaxAudioFileBytes, or its header announces more than kMaxAudioFrames
// sample frames; decoding stops with an error if the data turns out longer than the
// header said. The decoded samples therefore never take more than kMaxAudioFrames * 4
// bytes (110 MiB; twice that for a moment while a file whose header understated its
// length grows its buffer), plus a read buffer of 4096 frames.
#pragma once

#include "core/error.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace meihua::audio {

constexpr int64_t kMaxAudioFrames = 28'800'000;           // 10 min at 48 kHz, 10.9 min at 44.1 kHz
constexpr uint64_t kMaxAudioFileBytes = uint64_t{1} << 30;  // 1 GiB
constexpr int kMaxAudioChannels = 16;
constexpr int kMinSampleRate = 8000;
constexpr int kMaxSampleRate = 192000;

struct DecodedAudio {
  std::vector<float> samples;  // mono: the channels averaged; non-finite samples read as 0
  int sample_rate = 0;         // Hz
  int channels = 0;            // channels in the file
  std::string format;          // "WAV", "FLAC", "OGG", ...

  double duration() const { return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0; }
};

// Either the audio, or a one-line error that starts with the file's name.
struct AudioResult {
  std::optional<DecodedAudio> audio;
  std::optional<Error> error;
  bool ok() const { return audio.has_value(); }
};

// Reads a file (the format is taken from its content, not its name).
AudioResult decode_audio_file(const std::string& path);
// What a file holds, known once its header is read.
struct AudioInfo {
  int sample_rate = 0;
  int channels = 0;
  std::string format;
  int64_t frames = 0;  // as the header says
};
// Reads a file block by block without keeping it: the same checks and errors as
// decode_audio_file; `on_open` is called once the header has passed them, then
// `on_block` with each block of mono samples (at most 4096), in order. Memory: two
// blocks, whatever the file's length.
std::optional<Error> stream_audio_file(const std::string& path, const std::function<void(const AudioInfo&)>& on_open,
                                       const std::function<void(std::span<const float>)>& on_block);
// The same checks on the file and its header, without decoding any sample.
std::optional<Error> probe_audio_file(const std::string& path, AudioInfo* info = nullptr);
// Decodes an in-memory file through libsndfile's virtual I/O; `name` labels errors.
AudioResult decode_audio_memory(std::span<const uint8_t> data, std::string_view name = "<memory>");

enum class AudioFileFormat { wav_pcm16, wav_float, flac_pcm16, ogg_vorbis };
// Writes mono `samples` at `sample_rate`, `repeat` times over (a long test file without
// holding it); returns an error message, or nullopt.
std::optional<Error> write_audio_file(const std::string& path, std::span<const float> samples, int sample_rate,
                                            AudioFileFormat format, int repeat = 1);

// min/max of the samples in one slice of time.
struct WaveformBucket {
  float min = 0.0f;
  float max = 0.0f;
};

// A min/max summary of decoded audio at any zoom: built once (one pass), then each
// summary() call costs O(buckets * kBlock + samples / kBlock) at most.
class Waveform {
 public:
  static constexpr size_t kBlock = 256;  // samples a precomputed min/max pair covers

  Waveform() = default;
  // Shares the samples (no copy).
  explicit Waveform(std::shared_ptr<const DecodedAudio> audio);

  // `buckets` equal slices of [t0, t1) seconds; a slice outside the audio is {0, 0}.
  // Exact: the same as scanning every sample of each slice.
  std::vector<WaveformBucket> summary(double t0, double t1, size_t buckets) const;
  double duration() const { return audio_ ? audio_->duration() : 0.0; }

 private:
  WaveformBucket range(size_t begin, size_t end) const;  // sample indices [begin, end)

  std::shared_ptr<const DecodedAudio> audio_;
  std::vector<WaveformBucket> blocks_;
};

}  // namespace meihua::audio
