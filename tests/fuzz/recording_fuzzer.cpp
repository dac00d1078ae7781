// libFuzzer target: any bytes as a recording of quell-learn (CSV t,ax,ay,az). The reader must
// either return evenly sampled, finite samples within the sensor's range or refuse with
// ConfigError naming the problem: anything else (another exception, a crash, a sanitizer
// report, a recording that breaks those promises) is a finding.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "quell/launch/offline.hpp"
#include "quell/limits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  // The reader reads a file: the input goes to one in /dev/shm (memory, private to this process).
  static const std::string path = "/dev/shm/quell-recording-fuzz-" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto r = quell::launch::read_recording(path);
    if (!(r.dt_s > 0) || 1 / r.dt_s < quell::launch::kMinRecordingRate_Hz - 1e-9 || !std::isfinite(r.t0_s))
      std::abort();
    for (const auto& s : r.samples) {
      for (int i = 0; i < 3; ++i) {
        if (!(std::abs(s[i]) <= quell::limits::kMaxAcceleration_m_s2)) std::abort();
      }
    }
  } catch (const std::invalid_argument&) {
    // ConfigError: a clear refusal.
  }
  return 0;
}
