// Test helper: `meihua_make_drum OUT BPM SECONDS [click|drum|silence]` writes a synthetic
// track (src/audio/synth.h, first beat at 0.41 s) as WAV, FLAC or OGG by OUT's extension.
#include "audio/decode.h"
#include "audio/synth.h"

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace meihua::audio;
  if (argc < 4) {
    std::fprintf(stderr, "usage: meihua_make_drum OUT BPM SECONDS [click|drum|silence]\n");
    return 2;
  }
  const std::string out = argv[1], kind = argc > 4 ? argv[4] : "drum";
  const double bpm = std::atof(argv[2]), seconds = std::atof(argv[3]);
  SynthTrack t = kind == "click" ? click_track(bpm, 0.41, seconds) : drum_pattern(bpm, 0.41, seconds);
  if (kind == "silence") t.samples.assign(t.samples.size(), 0.0f);
  const std::string ext = out.substr(out.rfind('.') + 1);
  const AudioFileFormat format = ext == "flac" ? AudioFileFormat::flac_pcm16
                                 : ext == "ogg" ? AudioFileFormat::ogg_vorbis
                                                : AudioFileFormat::wav_pcm16;
  if (const auto error = write_audio_file(out, t.samples, t.sample_rate, format)) {
    std::fprintf(stderr, "%s\n", error->message.c_str());
    return 1;
  }
  return 0;
}
