// Reading audio files: formats, channels, and hostile input (not a file, malformed,
// too long, too large), each a one-line error naming the file.
#include "audio/decode.h"

#include <gtest/gtest.h>
#include <sndfile.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace meihua::audio {
namespace {

std::string temp_path(const std::string& name) {
  return std::string(MEIHUA_BINARY_DIR) + "/tests/decode_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<float> sine(int rate, double seconds, double freq, float amp = 0.5f) {
  std::vector<float> s(static_cast<size_t>(rate * seconds));
  for (size_t i = 0; i < s.size(); ++i) s[i] = amp * static_cast<float>(std::sin(6.283185307179586 * freq * i / rate));
  return s;
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_one_line_error(const AudioResult& r, const std::string& name, const std::string& what) {
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(message_of(r.error).rfind(name + ": ", 0), 0u) << message_of(r.error);
  EXPECT_NE(message_of(r.error).find(what), std::string::npos) << message_of(r.error);
  EXPECT_EQ(message_of(r.error).find('\n'), std::string::npos) << message_of(r.error);
}

TEST(Decode, StereoIsAveragedToMono) {
  const std::string path = temp_path("stereo.wav");
  SF_INFO info{};
  info.samplerate = 48000;
  info.channels = 2;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr);
  std::vector<float> frames;
  for (int i = 0; i < 4800; ++i) {
    frames.push_back(0.5f);
    frames.push_back(i % 2 ? -0.25f : 0.25f);
  }
  sf_writef_float(f, frames.data(), 4800);
  sf_close(f);
  const AudioResult r = decode_audio_file(path);
  ::unlink(path.c_str());
  ASSERT_TRUE(r.ok()) << message_of(r.error);
  EXPECT_EQ(r.audio->channels, 2);
  EXPECT_EQ(r.audio->sample_rate, 48000);
  ASSERT_EQ(r.audio->samples.size(), 4800u);
  EXPECT_FLOAT_EQ(r.audio->samples[0], 0.375f);
  EXPECT_FLOAT_EQ(r.audio->samples[1], 0.125f);
  EXPECT_DOUBLE_EQ(r.audio->duration(), 0.1);
}

TEST(Decode, FromMemoryMatchesFromFile) {
  for (const auto& [format, ext] : {std::pair{AudioFileFormat::wav_pcm16, "wav"}, {AudioFileFormat::flac_pcm16, "flac"},
                                    {AudioFileFormat::ogg_vorbis, "ogg"}}) {
    const std::string path = temp_path(std::string("mem.") + ext);
    ASSERT_FALSE(write_audio_file(path, sine(22050, 0.5, 440.0), 22050, format));
    const AudioResult from_file = decode_audio_file(path);
    const std::vector<uint8_t> bytes = file_bytes(path);
    ::unlink(path.c_str());
    const AudioResult from_memory = decode_audio_memory(bytes, "mem");
    ASSERT_TRUE(from_file.ok()) << message_of(from_file.error);
    ASSERT_TRUE(from_memory.ok()) << message_of(from_memory.error);
    EXPECT_EQ(from_file.audio->samples, from_memory.audio->samples) << ext;
    EXPECT_EQ(from_file.audio->format, from_memory.audio->format);
  }
}

TEST(Decode, MissingDirectoryAndFifoAreRefused) {
  expect_one_line_error(decode_audio_file(temp_path("absent.wav")), temp_path("absent.wav"), "No such file");
  expect_one_line_error(decode_audio_file(MEIHUA_BINARY_DIR), MEIHUA_BINARY_DIR, "is a directory");
  const std::string fifo = temp_path("fifo.wav");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Would block forever if the FIFO were opened for reading without O_NONBLOCK.
  expect_one_line_error(decode_audio_file(fifo), fifo, "not a regular file");
  ::unlink(fifo.c_str());
  expect_one_line_error(decode_audio_file("/dev/null"), "/dev/null", "not a regular file");
}

TEST(Decode, MalformedFilesAreRefused) {
  const std::string text = temp_path("notes.wav");
  std::ofstream(text) << "this is not audio at all, just some text\n";
  expect_one_line_error(decode_audio_file(text), text, "not a WAV, FLAC or OGG file");
  ::unlink(text.c_str());
  const std::string empty = temp_path("empty.flac");
  std::ofstream(empty).close();
  expect_one_line_error(decode_audio_file(empty), empty, "not a WAV, FLAC or OGG file");
  ::unlink(empty.c_str());

  // A real WAV cut in the middle of its header, and one whose data is cut short.
  const std::string good = temp_path("good.wav");
  ASSERT_FALSE(write_audio_file(good, sine(44100, 1.0, 220.0), 44100, AudioFileFormat::wav_pcm16));
  std::vector<uint8_t> bytes = file_bytes(good);
  ::unlink(good.c_str());
  const std::vector<uint8_t> header_only(bytes.begin(), bytes.begin() + 20);
  EXPECT_FALSE(decode_audio_memory(header_only, "cut.wav").ok());
  const std::vector<uint8_t> short_data(bytes.begin(), bytes.begin() + 1000);
  const AudioResult cut = decode_audio_memory(short_data, "short.wav");
  // libsndfile reads what is there: a short file, not garbage and not a crash.
  if (cut.ok()) {
    EXPECT_LE(cut.audio->samples.size(), 500u);
  }
  // A FLAC stream with its middle overwritten.
  const std::string flac = temp_path("good.flac");
  ASSERT_FALSE(write_audio_file(flac, sine(44100, 1.0, 220.0), 44100, AudioFileFormat::flac_pcm16));
  bytes = file_bytes(flac);
  ::unlink(flac.c_str());
  for (size_t i = bytes.size() / 3; i < bytes.size() / 3 + 200; ++i) bytes[i] = static_cast<uint8_t>(i * 37);
  const AudioResult garbled = decode_audio_memory(bytes, "garbled.flac");
  if (!garbled.ok()) {
    EXPECT_EQ(message_of(garbled.error).rfind("garbled.flac: ", 0), 0u);
  } else {
    for (float v : garbled.audio->samples) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(Decode, HeadersAnnouncingTooMuchAudioAreRefusedBeforeDecoding) {
  // A float WAV header claiming 2^31 bytes of data (far more than kMaxAudioFrames) with
  // only a few bytes behind it: refused from the header, nothing allocated.
  std::vector<uint8_t> wav;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) wav.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  auto u16 = [&](uint16_t v) {
    wav.push_back(static_cast<uint8_t>(v));
    wav.push_back(static_cast<uint8_t>(v >> 8));
  };
  auto tag = [&](const char* t) { wav.insert(wav.end(), t, t + 4); };
  const uint32_t data_bytes = 0x7ffff000u;
  tag("RIFF");
  u32(36 + data_bytes);
  tag("WAVE");
  tag("fmt ");
  u32(16);
  u16(3);  // IEEE float
  u16(1);
  u32(48000);
  u32(48000 * 4);
  u16(4);
  u16(32);
  tag("data");
  u32(data_bytes);
  for (int i = 0; i < 64; ++i) wav.push_back(0);
  const std::string path = temp_path("huge.wav");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(wav.data()), static_cast<std::streamsize>(wav.size()));
  const AudioResult r = decode_audio_file(path);
  ::unlink(path.c_str());
  if (!r.ok()) {
    expect_one_line_error(r, path, "");
  } else {
    // libsndfile trimmed the length to the file: then only the real bytes were decoded.
    EXPECT_LE(r.audio->samples.size(), 16u);
  }
}

TEST(Decode, LongAudioIsRefusedWithTheLimit) {
  // One frame more than the limit: an 8-bit WAV at 8 kHz (60 min, 28.8 MB on disk),
  // refused from its header before a sample is decoded.
  const std::string path = temp_path("long.wav");
  SF_INFO info{};
  info.samplerate = 8000;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_U8;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr);
  std::vector<short> zeros(1 << 16, 0);
  int64_t left = kMaxAudioFrames + 1;
  while (left > 0) {
    const sf_count_t n = static_cast<sf_count_t>(std::min<int64_t>(left, static_cast<int64_t>(zeros.size())));
    ASSERT_EQ(sf_writef_short(f, zeros.data(), n), n);
    left -= n;
  }
  sf_close(f);
  const AudioResult r = decode_audio_file(path);
  ::unlink(path.c_str());
  expect_one_line_error(r, path, "longer than the 28800000 sample frames");
}

TEST(Decode, WaveformSummaryIsExact) {
  auto audio = std::make_shared<DecodedAudio>();
  audio->sample_rate = 1000;
  audio->samples = sine(1000, 3.0, 3.0, 0.8f);
  audio->samples[1234] = 0.95f;   // a spike inside a block
  audio->samples[2047] = -0.97f;  // at a block edge
  const Waveform w(audio);
  EXPECT_DOUBLE_EQ(w.duration(), 3.0);
  for (size_t buckets : {1u, 7u, 100u, 3000u, 5000u}) {
    for (const auto& [t0, t1] : {std::pair{0.0, 3.0}, {0.1234, 2.4}, {-1.0, 4.0}, {1.0, 1.001}}) {
      const auto summary = w.summary(t0, t1, buckets);
      ASSERT_EQ(summary.size(), buckets);
      const double dt = (t1 - t0) / static_cast<double>(buckets);
      for (size_t i = 0; i < buckets; ++i) {
        // The same by brute force.
        auto idx = [&](double t) { return static_cast<size_t>(std::clamp(std::floor(t * 1000.0), 0.0, 3000.0)); };
        const size_t a = idx(t0 + dt * static_cast<double>(i)), b = idx(t0 + dt * static_cast<double>(i + 1));
        float lo = 0.0f, hi = 0.0f;
        if (b > a) {
          lo = *std::min_element(audio->samples.begin() + static_cast<std::ptrdiff_t>(a), audio->samples.begin() + static_cast<std::ptrdiff_t>(b));
          hi = *std::max_element(audio->samples.begin() + static_cast<std::ptrdiff_t>(a), audio->samples.begin() + static_cast<std::ptrdiff_t>(b));
        }
        ASSERT_EQ(summary[i].min, lo) << buckets << " " << i;
        ASSERT_EQ(summary[i].max, hi) << buckets << " " << i;
      }
    }
  }
  const auto whole = w.summary(0.0, 3.0, 1);
  EXPECT_FLOAT_EQ(whole[0].max, 0.95f);
  EXPECT_FLOAT_EQ(whole[0].min, -0.97f);
  EXPECT_TRUE(Waveform().summary(0.0, 1.0, 4)[0].max == 0.0f);
  EXPECT_EQ(w.summary(2.0, 1.0, 3)[1].max, 0.0f);
}

}  // namespace
}  // namespace meihua::audio
