// Playback through SDL2: with no audio device it fails cleanly and Playback keeps time
// silently, saying so once; through SDL's "disk" driver (which writes what it would
// play to a file) the samples played from a position and after a seek are checked.
#include "audio/playback.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace meihua::audio {
namespace {

std::shared_ptr<const DecodedAudio> ramp(int rate, double seconds) {
  auto a = std::make_shared<DecodedAudio>();
  a->sample_rate = rate;
  a->channels = 1;
  a->samples.resize(static_cast<size_t>(rate * seconds));
  // Every sample different, so a position is recognisable from the samples alone.
  for (size_t i = 0; i < a->samples.size(); ++i) a->samples[i] = static_cast<float>(i) / static_cast<float>(a->samples.size());
  return a;
}

void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

TEST(Playback, NoDeviceFailsCleanly) {
  ::setenv("SDL_AUDIODRIVER", "no_such_driver", 1);
  std::string error;
  EXPECT_EQ(AudioPlayer::open(ramp(8000, 1.0), &error), nullptr);
  EXPECT_NE(error.find("no audio"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
  EXPECT_EQ(AudioPlayer::open(nullptr, &error), nullptr);
  EXPECT_EQ(error, "no audio to play");
  ::unsetenv("SDL_AUDIODRIVER");
}

TEST(Playback, AnAlsaDeviceThatIsNotThereFailsQuietly) {
  // SDL's ALSA driver with a card no machine has: one line in the notice, nothing on
  // stderr (alsa-lib would print its configuration errors there).
  ::setenv("SDL_AUDIODRIVER", "alsa", 1);
  ::setenv("AUDIODEV", "hw:97,3", 1);
  ::testing::internal::CaptureStderr();
  Playback p(ramp(8000, 1.0));
  const std::string printed = ::testing::internal::GetCapturedStderr();
  ::unsetenv("SDL_AUDIODRIVER");
  ::unsetenv("AUDIODEV");
  EXPECT_FALSE(p.audible());
  const std::string notice = p.take_notice();
  EXPECT_NE(notice.find("playing silently"), std::string::npos) << notice;
  EXPECT_EQ(notice.find('\n'), std::string::npos);
  EXPECT_EQ(printed, "");
}

TEST(Playback, SilentPlaybackKeepsTimeAndSaysSoOnce) {
  ::setenv("SDL_AUDIODRIVER", "no_such_driver", 1);
  Playback p(ramp(8000, 2.0));
  ::unsetenv("SDL_AUDIODRIVER");
  EXPECT_FALSE(p.audible());
  const std::string notice = p.take_notice();
  EXPECT_NE(notice.find("playing silently"), std::string::npos) << notice;
  EXPECT_EQ(p.take_notice(), "") << "said once";
  EXPECT_DOUBLE_EQ(p.duration(), 2.0);
  EXPECT_FALSE(p.playing());
  p.play(0.5);
  EXPECT_TRUE(p.playing());
  sleep_ms(100);
  const double t = p.position();
  EXPECT_GE(t, 0.5 + 0.09);
  EXPECT_LT(t, 0.5 + 1.0);  // generous: a loaded machine may stall us
  p.pause();
  const double paused = p.position();
  sleep_ms(30);
  EXPECT_DOUBLE_EQ(p.position(), paused);
  EXPECT_FALSE(p.playing());
  p.seek(1.25);
  EXPECT_DOUBLE_EQ(p.position(), 1.25);
  p.seek(-3.0);
  EXPECT_DOUBLE_EQ(p.position(), 0.0);
  p.seek(99.0);
  EXPECT_DOUBLE_EQ(p.position(), 2.0);
  p.play(1.99);
  sleep_ms(40);
  EXPECT_DOUBLE_EQ(p.position(), 2.0) << "stops at the end";
  EXPECT_FALSE(p.playing());
}

// Raw float samples SDL's disk driver wrote.
std::vector<float> read_floats(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::vector<float> out(bytes.size() / sizeof(float));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
  return out;
}

TEST(Playback, PlaysFromAPositionAndAfterASeekThroughTheDiskDriver) {
  const std::string out = std::string(MEIHUA_BINARY_DIR) + "/tests/playback_" + std::to_string(::getpid()) + ".raw";
  ::setenv("SDL_AUDIODRIVER", "disk", 1);
  ::setenv("SDL_DISKAUDIOFILE", out.c_str(), 1);
  const auto audio = ramp(8000, 3.0);
  std::string error;
  std::unique_ptr<AudioPlayer> player = AudioPlayer::open(audio, &error);
  ::unsetenv("SDL_AUDIODRIVER");
  ASSERT_NE(player, nullptr) << error;
  EXPECT_EQ(player->driver(), "disk");
  EXPECT_GT(player->buffer_seconds(), 0.0);
  EXPECT_FALSE(player->playing());
  EXPECT_DOUBLE_EQ(player->position(), 0.0);

  player->play(1.0);
  sleep_ms(400);  // about three of the driver's 128 ms buffers
  const double during = player->position();
  EXPECT_GT(during, 1.0);
  EXPECT_LT(during, 3.0);
  player->pause();
  const double stopped = player->position();
  EXPECT_GE(stopped, during);
  sleep_ms(150);
  EXPECT_DOUBLE_EQ(player->position(), stopped) << "paused: the position holds";
  player->seek(2.5);
  EXPECT_DOUBLE_EQ(player->position(), 2.5);
  player->play(2.5);
  // 0.5 s of audio to the end: it stops there by itself.
  for (int i = 0; i < 200 && player->playing(); ++i) sleep_ms(20);
  EXPECT_FALSE(player->playing());
  EXPECT_DOUBLE_EQ(player->position(), 3.0);
  player.reset();  // closes the device and the file
  ::unsetenv("SDL_DISKAUDIOFILE");

  const std::vector<float> written = read_floats(out);
  ::unlink(out.c_str());
  ASSERT_FALSE(written.empty());
  // The stream: (maybe silence), samples from 1.0 s on, (silence while paused is not
  // written: a paused device is not called), then from 2.5 s to the end, then silence.
  const auto& s = audio->samples;
  size_t i = 0;
  while (i < written.size() && written[i] == 0.0f) ++i;
  ASSERT_LT(i, written.size());
  EXPECT_FLOAT_EQ(written[i], s[8000]) << "starts at 1.0 s";
  size_t k = 8000;
  while (i < written.size() && k < s.size() && written[i] == s[k]) {
    ++i;
    ++k;
  }
  const size_t first_run = k - 8000;
  EXPECT_GE(first_run, 1000u) << "played a run of consecutive samples from 1.0 s";
  while (i < written.size() && written[i] == 0.0f) ++i;
  ASSERT_LT(i, written.size());
  EXPECT_FLOAT_EQ(written[i], s[20000]) << "after the seek: from 2.5 s";
  k = 20000;
  while (i < written.size() && k < s.size() && written[i] == s[k]) {
    ++i;
    ++k;
  }
  EXPECT_EQ(k, s.size()) << "played on to the end";
  for (; i < written.size(); ++i) ASSERT_EQ(written[i], 0.0f) << "silence after the end";
}

TEST(Playback, DummyDriverPlays) {
  ::setenv("SDL_AUDIODRIVER", "dummy", 1);
  Playback p(ramp(8000, 1.0));
  ::unsetenv("SDL_AUDIODRIVER");
  ASSERT_TRUE(p.audible()) << p.take_notice();
  EXPECT_EQ(p.take_notice(), "");
  p.play(0.2);
  sleep_ms(200);
  EXPECT_GT(p.position(), 0.2);
  p.pause();
  EXPECT_FALSE(p.playing());
}

}  // namespace
}  // namespace meihua::audio
