// libFuzzer target: any text as a configuration, trajectory or shaper file. Every loader must either
// return a value or refuse with ConfigError (std::invalid_argument) naming the problem:
// anything else (another exception, a crash, a sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "memfd_input.hpp"
#include "quell/accel/config.hpp"
#include "quell/config.hpp"
#include "quell/motion/trajectory.hpp"
#include "quell/plant/config.hpp"
#include "quell/shaper/shaper_file.hpp"

namespace {

template <class Load>
void loads_or_refuses(Load&& load) {
  try {
    load();
  } catch (const std::invalid_argument&) {
    // ConfigError and the libraries' own range checks: a clear refusal.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string& path = quell::fuzz::input_file(data, size);
  loads_or_refuses([&] { (void)quell::plant::load_plant_config(path); });
  loads_or_refuses([&] { (void)quell::accel::load_accel_config(path); });
  loads_or_refuses([&] { (void)quell::shaper::read_shaper_file(path); });
  loads_or_refuses([&] {
    auto limits = quell::motion::JointLimits::defaults();
    (void)quell::motion::load_trajectory_file(path, limits);
  });
  // The reader itself, with every kind of value a key can hold.
  loads_or_refuses([&] {
    quell::ConfigReader r(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    double x = 0;
    int64_t n = 0;
    bool b = false;
    std::string text;
    std::vector<double> xs;
    std::vector<std::vector<double>> rows;
    r.number("a.x", x, -1e3, 1e3, "m");
    r.integer("a.n", n, 0, 100);
    r.boolean("a.b", b);
    r.text("a.text", text, 64);
    r.numbers("a.xs", xs, 1, 8, -1, 1, "");
    r.number_rows("a.rows", rows, 1, 8, 3, -360, 360, "deg");
    r.reject_unknown_keys();
  });
  return 0;
}
