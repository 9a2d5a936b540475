// CSV recordings of the glove (common/glove): ReplaySource::from_csv_string
// with the glove model of deploy/glove, as vdr-glove --source replay reads a
// recording, then samples across the whole recording.

#include "fuzz_support.hpp"
#include "glove_model.hpp"

#include <vdr/glove/error.hpp>
#include <vdr/glove/replay_source.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    vdr::glove::ReplaySource source = vdr::glove::ReplaySource::from_csv_string(
        vdr::fuzz::text_of(data, size), "fuzz.csv", vdr::fuzz::deploy_glove_model());
    const double duration_s = source.duration_s();
    for (const double t_s :
         {-1.0, 0.0, duration_s / 3.0, duration_s / 2.0, duration_s, duration_s + 1.0}) {
      (void)source.sample_at(t_s);
    }
    (void)source.describe();
  } catch (const vdr::glove::GloveError&) {
  }
  return 0;
}
