#include "quell/plant/config.hpp"

namespace quell::plant {

void read_plant_config(ConfigReader& r, PlantConfig& c) {
  auto& k = c.robot.links;
  r.positive("gravity_m_s2", c.robot.gravity_m_s2, 100, "m/s^2");
  r.positive("links.l_a_m", k.l_a_m, 10, "m");
  r.positive("links.l_b_m", k.l_b_m, 10, "m");
  r.positive("links.l_c_m", k.l_c_m, 10, "m");
  r.positive("links.l_d_m", k.l_d_m, 10, "m");
  r.positive("links.m_a_kg", k.m_a_kg, 1e4, "kg");
  r.positive("links.m_b_kg", k.m_b_kg, 1e4, "kg");
  r.positive("links.m_c_kg", k.m_c_kg, 1e4, "kg");
  r.positive("links.m_d_kg", k.m_d_kg, 1e4, "kg");
  r.number("links.l_ga_m", k.l_ga_m, 0, 10, "m");
  r.number("links.l_gb_m", k.l_gb_m, 0, 10, "m");
  r.number("links.l_gc_m", k.l_gc_m, 0, 10, "m");
  r.number("links.l_gd_m", k.l_gd_m, 0, 10, "m");
  r.number("links.J_a_kgm2", k.J_a_kgm2, 0, 1e5, "kg*m^2");
  r.number("links.J_b_kgm2", k.J_b_kgm2, 0, 1e5, "kg*m^2");
  r.number("links.J_c_kgm2", k.J_c_kgm2, 0, 1e5, "kg*m^2");
  r.number("links.J_d_kgm2", k.J_d_kgm2, 0, 1e5, "kg*m^2");
  if (!(k.l_d_m > k.l_b_m)) {
    throw ConfigError(r.name() + ": links.l_d_m must exceed links.l_b_m (the tip is l_d - l_b in front of the elbow)");
  }
  const char* axes[3] = {"drive.swing", "drive.arm2", "drive.arm3"};
  for (int i = 0; i < 3; ++i) {
    auto& d = c.robot.drives[i];
    const std::string a = axes[i];
    r.positive(a + ".motor_inertia_kgm2", d.motor_inertia_kgm2, 10, "kg*m^2");
    r.positive(a + ".gear_ratio", d.gear_ratio, 1e4, "");
    r.number(a + ".motor_viscous_Nms", d.motor_viscous_Nms, 0, 1e3, "N*m*s/rad");
    r.number(a + ".link_viscous_Nms", d.link_viscous_Nms, 0, 1e6, "N*m*s/rad");
    r.number(a + ".spring_damping_Nms", d.spring_damping_Nms, 0, 1e6, "N*m*s/rad");
    r.positive(a + ".k_low_Nm_rad", d.stiffness.k_low_Nm_rad, 1e10, "N*m/rad");
    r.positive(a + ".k_high_Nm_rad", d.stiffness.k_high_Nm_rad, 1e10, "N*m/rad");
    r.positive(a + ".transition_rad", d.stiffness.transition_rad, 1, "rad");
    if (d.stiffness.k_high_Nm_rad < d.stiffness.k_low_Nm_rad) {
      throw ConfigError(r.name() + ": " + a + ".k_high_Nm_rad must be at least " + a +
                        ".k_low_Nm_rad (the drive stiffens under load)");
    }
  }
  auto& t = c.tolerances;
  r.positive("integrator.relative_tolerance", t.relative, 1e-2, "");
  r.positive("integrator.abs_motor_angle_rad", t.motor_angle_rad, 1e-2, "rad");
  r.positive("integrator.abs_link_angle_rad", t.link_angle_rad, 1e-2, "rad");
  r.positive("integrator.abs_motor_rate_rad_s", t.motor_rate_rad_s, 1e-2, "rad/s");
  r.positive("integrator.abs_link_rate_rad_s", t.link_rate_rad_s, 1e-2, "rad/s");
  r.reject_unknown_keys();
}

PlantConfig load_plant_config(const std::string& path) {
  PlantConfig config;
  if (path.empty()) return config;
  ConfigReader reader(path);
  read_plant_config(reader, config);
  return config;
}

}  // namespace quell::plant
