// shaper.toml: a shaper per axis as a controller loads it (docs/architecture.md "shaper.toml").
// Every launch writes its best one; `--shaper FILE` runs one as the fixed mode `given`:
//   u_i(t) = Σ_k A_k r_i(t − T_k)  (eq. 15 with any number of impulses)
// Each axis [theta1], [theta2], [theta3] holds `amplitude` and `time_s`, of equal length (1 to
// limits::kMaxImpulses), the first impulse at 0, the times non-decreasing up to
// limits::kMaxImpulseTime_s, the amplitudes in [-2, 2] summing to 1 (the move ends where it
// should). Top-level `mode`, `M_m_s` and `M_over_M_none` say where it came from; a reader
// needs none of them.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "quell/shaper/impulses.hpp"

namespace quell::shaper {

struct ShaperFile {
  std::array<ImpulseSequence, 3> axes;  // [θ1, θ2, θ3]; one impulse {1, 0}: the axis unshaped
  std::string mode;                     // the launch's mode it is the final run of ("" unsaid)
  std::optional<double> M_m_s;          // that run's M (eq. 18)
  std::optional<double> M_over_M_none;
};

// Reads `path` strictly: an unknown key, a missing axis or array, or an impulse outside the
// rules above is a ConfigError naming the file and the key.
ShaperFile read_shaper_file(const std::string& path);
// The same from TOML text (`name` stands for the file in messages).
ShaperFile parse_shaper_file(std::string_view text, const std::string& name);
// The file's text; every number written so that it reads back to the same double.
std::string shaper_file_text(const ShaperFile& file);

}  // namespace quell::shaper
