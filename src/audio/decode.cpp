#include "audio/decode.h"

#include "core/io/file_io.h"

#include <sndfile.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

namespace meihua::audio {
namespace {

constexpr sf_count_t kChunkFrames = 4096;

std::string format_name(int format) {
  switch (format & SF_FORMAT_TYPEMASK) {
    case SF_FORMAT_WAV: return "WAV";
    case SF_FORMAT_WAVEX: return "WAV";
    case SF_FORMAT_RF64: return "WAV";
    case SF_FORMAT_FLAC: return "FLAC";
    case SF_FORMAT_OGG: return "OGG";
    default: return "";
  }
}

std::string minutes(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f min", seconds / 60.0);
  return buf;
}

// Checks an opened file's header, then reads every frame into mono samples, handing
// them to `on_block` kChunkFrames at a time. `name` labels errors. Closes `file`.
std::optional<Error> stream_open_file(SNDFILE* file, const SF_INFO& info, std::string_view name,
                                      const std::function<void(const AudioInfo&)>& on_open,
                                      const std::function<void(std::span<const float>)>& on_block) {
  const std::string n(name);
  auto fail = [&](std::string message) -> std::optional<Error> {
    sf_close(file);
    return n + ": " + std::move(message);
  };
  const std::string format = format_name(info.format);
  if (format.empty()) {
    return fail("not a WAV, FLAC or OGG file (libsndfile format 0x" + [&] {
      char buf[16];
      std::snprintf(buf, sizeof buf, "%x", static_cast<unsigned>(info.format & SF_FORMAT_TYPEMASK) >> 16);
      return std::string(buf);
    }() + ")");
  }
  if (info.channels < 1 || info.channels > kMaxAudioChannels) {
    return fail("has " + std::to_string(info.channels) + " channels (1 to " + std::to_string(kMaxAudioChannels) +
                " can be read)");
  }
  if (info.samplerate < kMinSampleRate || info.samplerate > kMaxSampleRate) {
    return fail("sample rate " + std::to_string(info.samplerate) + " Hz is outside " + std::to_string(kMinSampleRate) +
                " to " + std::to_string(kMaxSampleRate) + " Hz");
  }
  if (info.frames < 0) return fail("the header gives a negative length");
  // libsndfile gives the largest count when it cannot find the end (a truncated OGG).
  if (info.frames == SF_COUNT_MAX) return fail("cannot tell its length: the file is truncated or damaged");
  if (info.frames > kMaxAudioFrames) {
    return fail(minutes(static_cast<double>(info.frames) / info.samplerate) + " of audio at " +
                std::to_string(info.samplerate) + " Hz is longer than the " + std::to_string(kMaxAudioFrames) +
                " sample frames (10 min at 48 kHz) meihua reads");
  }
  on_open(AudioInfo{info.samplerate, info.channels, format, static_cast<int64_t>(info.frames)});
  if (!on_block) {  // the header only
    sf_close(file);
    return std::nullopt;
  }
  std::vector<float> chunk(static_cast<size_t>(kChunkFrames) * static_cast<size_t>(info.channels));
  std::vector<float> mono(static_cast<size_t>(kChunkFrames));
  const float scale = 1.0f / static_cast<float>(info.channels);
  int64_t total = 0;
  while (true) {
    const sf_count_t got = sf_readf_float(file, chunk.data(), kChunkFrames);
    if (got <= 0) break;
    if (total + got > kMaxAudioFrames) {
      return fail("the audio data is longer than the " + std::to_string(kMaxAudioFrames) +
                  " sample frames (10 min at 48 kHz) meihua reads");
    }
    total += got;
    for (sf_count_t f = 0; f < got; ++f) {
      float sum = 0.0f;
      const float* frame = chunk.data() + f * info.channels;
      for (int c = 0; c < info.channels; ++c) sum += std::isfinite(frame[c]) ? frame[c] : 0.0f;
      const float v = sum * scale;
      mono[static_cast<size_t>(f)] = std::isfinite(v) ? v : 0.0f;
    }
    on_block(std::span<const float>(mono.data(), static_cast<size_t>(got)));
  }
  const int err = sf_error(file);
  if (err != SF_ERR_NO_ERROR) return fail(std::string("malformed audio data: ") + sf_error_number(err));
  if (total == 0) return fail("holds no audio samples");
  sf_close(file);
  return std::nullopt;
}

// Reads every frame of an opened file into mono samples. Closes `file`.
AudioResult read_open_file(SNDFILE* file, const SF_INFO& info, std::string_view name) {
  AudioResult result;
  DecodedAudio audio;
  auto on_open = [&](const AudioInfo& i) {
    audio.sample_rate = i.sample_rate;
    audio.channels = i.channels;
    audio.format = i.format;
    audio.samples.reserve(static_cast<size_t>(i.frames));
  };
  auto on_block = [&](std::span<const float> block) {
    // Grow by doubling but never past the limit (the header's length may be short).
    const size_t need = audio.samples.size() + block.size();
    if (need > audio.samples.capacity()) {
      audio.samples.reserve(std::min(static_cast<size_t>(kMaxAudioFrames), std::max(need, 2 * audio.samples.capacity())));
    }
    audio.samples.insert(audio.samples.end(), block.begin(), block.end());
  };
  if (auto e = stream_open_file(file, info, name, on_open, on_block)) {
    result.error = std::move(e);
    return result;
  }
  result.audio = std::move(audio);
  return result;
}

std::string open_error(std::string_view name) {
  // sf_strerror(nullptr) is the error of the last failed open.
  return std::string(name) + ": not a WAV, FLAC or OGG file meihua can read (" + sf_strerror(nullptr) + ")";
}

// libsndfile's virtual I/O over a byte span.
struct MemoryFile {
  std::span<const uint8_t> data;
  sf_count_t pos = 0;
};

sf_count_t mem_length(void* user) { return static_cast<sf_count_t>(static_cast<MemoryFile*>(user)->data.size()); }
sf_count_t mem_seek(sf_count_t offset, int whence, void* user) {
  auto* m = static_cast<MemoryFile*>(user);
  const sf_count_t size = static_cast<sf_count_t>(m->data.size());
  sf_count_t base = 0;
  if (whence == SEEK_CUR) base = m->pos;
  if (whence == SEEK_END) base = size;
  // Guard the addition against overflow from hostile offsets.
  if ((offset > 0 && base > std::numeric_limits<sf_count_t>::max() - offset) || base + offset < 0) return -1;
  m->pos = std::min(base + offset, size);
  return m->pos;
}
sf_count_t mem_read(void* ptr, sf_count_t count, void* user) {
  auto* m = static_cast<MemoryFile*>(user);
  const sf_count_t size = static_cast<sf_count_t>(m->data.size());
  if (count <= 0 || m->pos >= size) return 0;
  const sf_count_t n = std::min(count, size - m->pos);
  std::memcpy(ptr, m->data.data() + m->pos, static_cast<size_t>(n));
  m->pos += n;
  return n;
}
sf_count_t mem_write(const void*, sf_count_t, void*) { return 0; }
sf_count_t mem_tell(void* user) { return static_cast<MemoryFile*>(user)->pos; }

}  // namespace

namespace {

// Opens `path` as an audio file with the checks decode_audio_file documents, then hands
// the open file to `read` (which closes it).
template <typename Read>
auto with_open_file(const std::string& path, Read&& read) -> std::optional<Error> {
  // Its type is checked before it is opened (a device can act on being opened), then
  // opened without blocking and checked again (core/io/file_io.h).
  int fd = -1;
  if (auto why = open_regular_file(path, fd)) {
    return path + ": " +
           (why->message == "is a directory, not a regular file" ? std::string("is a directory, not an audio file") : why->message);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return path + ": " + std::string("cannot stat: ") + std::strerror(e);
  }
  if (static_cast<uint64_t>(st.st_size) > kMaxAudioFileBytes) {
    ::close(fd);
    return path + ": the file is " + std::to_string(static_cast<uint64_t>(st.st_size) >> 20) + " MiB, more than the " +
           std::to_string(kMaxAudioFileBytes >> 20) + " MiB an audio file may hold";
  }
  SF_INFO info{};
  // SF_FALSE: libsndfile leaves the descriptor to us, on success and on failure alike.
  SNDFILE* file = sf_open_fd(fd, SFM_READ, &info, SF_FALSE);
  if (!file) {
    ::close(fd);
    return open_error(path);
  }
  std::optional<Error> e = read(file, info);  // closes `file`
  ::close(fd);
  return e;
}

}  // namespace

AudioResult decode_audio_file(const std::string& path) {
  AudioResult result;
  result.error = with_open_file(path, [&](SNDFILE* file, const SF_INFO& info) -> std::optional<Error> {
    result = read_open_file(file, info, path);
    return result.error;
  });
  return result;
}

std::optional<Error> probe_audio_file(const std::string& path, AudioInfo* info) {
  return with_open_file(path, [&](SNDFILE* file, const SF_INFO& sf) {
    return stream_open_file(file, sf, path, [&](const AudioInfo& i) { if (info) *info = i; }, nullptr);
  });
}

std::optional<Error> stream_audio_file(const std::string& path, const std::function<void(const AudioInfo&)>& on_open,
                                       const std::function<void(std::span<const float>)>& on_block) {
  return with_open_file(path, [&](SNDFILE* file, const SF_INFO& info) {
    return stream_open_file(file, info, path, on_open, on_block);
  });
}

AudioResult decode_audio_memory(std::span<const uint8_t> data, std::string_view name) {
  AudioResult result;
  if (data.size() > kMaxAudioFileBytes) {
    result.error = std::string(name) + ": more than the " + std::to_string(kMaxAudioFileBytes >> 20) +
                   " MiB an audio file may hold";
    return result;
  }
  MemoryFile mem{data, 0};
  SF_VIRTUAL_IO io{mem_length, mem_seek, mem_read, mem_write, mem_tell};
  SF_INFO info{};
  SNDFILE* file = sf_open_virtual(&io, SFM_READ, &info, &mem);
  if (!file) {
    result.error = open_error(name);
    return result;
  }
  return read_open_file(file, info, name);
}

std::optional<Error> write_audio_file(const std::string& path, std::span<const float> samples, int sample_rate,
                                            AudioFileFormat format, int repeat) {
  SF_INFO info{};
  info.samplerate = sample_rate;
  info.channels = 1;
  switch (format) {
    case AudioFileFormat::wav_pcm16: info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16; break;
    case AudioFileFormat::wav_float: info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT; break;
    case AudioFileFormat::flac_pcm16: info.format = SF_FORMAT_FLAC | SF_FORMAT_PCM_16; break;
    case AudioFileFormat::ogg_vorbis: info.format = SF_FORMAT_OGG | SF_FORMAT_VORBIS; break;
  }
  if (!sf_format_check(&info)) return path + ": libsndfile cannot write this format";
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  if (!file) return path + ": cannot create: " + sf_strerror(nullptr);
  // Integer formats clip instead of wrapping around at full scale.
  sf_command(file, SFC_SET_CLIPPING, nullptr, SF_TRUE);
  if (format == AudioFileFormat::ogg_vorbis) {
    double quality = 0.6;
    sf_command(file, SFC_SET_VBR_ENCODING_QUALITY, &quality, sizeof quality);
  }
  const sf_count_t n = static_cast<sf_count_t>(samples.size());
  std::string error;
  for (int r = 0; r < repeat && error.empty(); ++r) {
    const sf_count_t written = sf_writef_float(file, samples.data(), n);
    if (written != n) error = path + ": cannot write: " + sf_strerror(file);
  }
  if (sf_close(file) != 0 && error.empty()) error = path + ": cannot finish writing";
  if (!error.empty()) return error;
  return std::nullopt;
}

Waveform::Waveform(std::shared_ptr<const DecodedAudio> audio) : audio_(std::move(audio)) {
  if (!audio_) return;
  const std::vector<float>& s = audio_->samples;
  blocks_.resize((s.size() + kBlock - 1) / kBlock);
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const auto [lo, hi] = std::minmax_element(s.begin() + static_cast<std::ptrdiff_t>(b * kBlock),
                                              s.begin() + static_cast<std::ptrdiff_t>(std::min(s.size(), (b + 1) * kBlock)));
    blocks_[b] = {*lo, *hi};
  }
}

WaveformBucket Waveform::range(size_t begin, size_t end) const {
  const std::vector<float>& s = audio_->samples;
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  auto scan = [&](size_t a, size_t b) {
    for (size_t i = a; i < b; ++i) {
      lo = std::min(lo, s[i]);
      hi = std::max(hi, s[i]);
    }
  };
  const size_t first_full = (begin + kBlock - 1) / kBlock, last_full = end / kBlock;  // blocks [first, last)
  if (first_full >= last_full) {
    scan(begin, end);
  } else {
    scan(begin, first_full * kBlock);
    for (size_t b = first_full; b < last_full; ++b) {
      lo = std::min(lo, blocks_[b].min);
      hi = std::max(hi, blocks_[b].max);
    }
    scan(last_full * kBlock, end);
  }
  if (lo > hi) return {};
  return {lo, hi};
}

std::vector<WaveformBucket> Waveform::summary(double t0, double t1, size_t buckets) const {
  std::vector<WaveformBucket> out(buckets);
  if (!audio_ || buckets == 0 || !(t1 > t0) || !std::isfinite(t0) || !std::isfinite(t1)) return out;
  const double rate = audio_->sample_rate;
  const double n = static_cast<double>(audio_->samples.size());
  auto index = [&](double t) { return static_cast<size_t>(std::clamp(std::floor(t * rate), 0.0, n)); };
  const double dt = (t1 - t0) / static_cast<double>(buckets);
  for (size_t i = 0; i < buckets; ++i) {
    const size_t a = index(t0 + dt * static_cast<double>(i)), b = index(t0 + dt * static_cast<double>(i + 1));
    if (b > a) out[i] = range(a, b);
  }
  return out;
}

}  // namespace meihua::audio
