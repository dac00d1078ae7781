// libFuzzer target: any bytes as a recording of quell-learn (CSV t,ax,ay,az). The reader must
// return 100 finite samples or more, within the sensor's range, at a rate it takes, or refuse
// with a ConfigError naming the problem: anything else (another exception, a crash, a sanitizer
// report, a recording that breaks those promises) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "memfd_input.hpp"
#include "quell/app/offline.hpp"
#include "quell/config.hpp"
#include "quell/limits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string& path = quell::fuzz::input_file(data, size);
  try {
    const auto r = quell::app::read_recording(path);
    // (Even sampling, which a Recording does not show, is the unit tests'.)
    const double rate_Hz = 1 / r.dt_s;
    if (!(r.dt_s > 0) || !(rate_Hz >= quell::app::kMinRecordingRate_Hz - 1e-9) ||
        !(rate_Hz <= quell::app::kMaxRecordingRate_Hz * (1 + 1e-9)) || !std::isfinite(r.t0_s) || r.samples.size() < 100)
      std::abort();
    for (const auto& s : r.samples) {
      for (int i = 0; i < 3; ++i) {
        if (!(std::abs(s[i]) <= quell::limits::kMaxAcceleration_m_s2)) std::abort();
      }
    }
  } catch (const quell::ConfigError&) {
    // A clear refusal.
  }
  return 0;
}
