#include "quell/accel/config.hpp"

namespace quell::accel {

void read_accel_config(ConfigReader& r, AccelParams& p) {
  r.number("sensor.noise_density_ug_rtHz", p.noise_density_ug_rtHz, 0, 1e5, "ug/sqrt(Hz)");
  std::vector<double> bias{p.bias_m_s2[0], p.bias_m_s2[1], p.bias_m_s2[2]};
  r.numbers("sensor.bias_m_s2", bias, 3, 3, -100, 100, "m/s^2");
  p.bias_m_s2 = Vector3(bias[0], bias[1], bias[2]);
  r.number("sensor.lsb_m_s2", p.lsb_m_s2, 0, 10, "m/s^2");
  r.positive("sensor.range_m_s2", p.range_m_s2, 1e4, "m/s^2");
  r.reject_unknown_keys();
}

AccelParams load_accel_config(const std::string& path) {
  AccelParams p;
  if (path.empty()) return p;
  ConfigReader reader(path);
  read_accel_config(reader, p);
  return p;
}

}  // namespace quell::accel
