// The modes a campaign runs and the shaper each trial carries: one table of the modes' names,
// the one Shaper type from the learner to shaper.toml.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "quell/impulse_rule.hpp"
#include "quell/shaper/impulses.hpp"

namespace quell::campaign {

// One axis's shaper as a trial carries it: its type, its impulses (eq. 15), and the mode it was
// designed for (frequency 0 where none was). TVIST's impulses are ZV's at the design frequency:
// T2 varies over the move, from the measured angles (eq. 21).
struct Shaper {
  ShaperType type = ShaperType::kNone;
  shaper::ImpulseSequence impulses{{1.0, 0.0}};
  double frequency_hz = 0, damping_ratio = 0;
  [[nodiscard]] static Shaper of(ShaperType type, shaper::ImpulseSequence impulses, double frequency_hz = 0,
                                 double damping_ratio = 0) {
    return {type, std::move(impulses), frequency_hz, damping_ratio};
  }
};

class Campaign;
class ModeRun;  // mode_run.hpp
// A learning mode's trials from the campaign's baseline on.
using ModeStart = std::unique_ptr<ModeRun> (*)(const Campaign& campaign);

// Every mode a launch can run, the one table of them (names on the command line, in
// summary.json, learning.db and TrialResult), in the order the command line lists them.
struct ModeInfo {
  const char* name;
  ShaperType type;    // the shaper type its trials carry
  bool in_all;        // run by --mode all
  ModeStart learner;  // a learning mode's trials (LIST, MLIST); none: one trial of its designed shaper
  // Its learner learns from the runs' samples (MLIST's model), not from their measures alone: a
  // stored run keeps them, for a resumed launch to replay it.
  bool learns_from_samples = false;
  [[nodiscard]] bool learns() const { return learner != nullptr; }
};
std::span<const ModeInfo> modes();
// "none, ist, tvist, list, mlist, zv, ..." (help texts and errors).
std::string mode_list();
// The learning modes: "list or mlist" (help texts and errors).
std::string learning_mode_list();
// The modes `--mode all` runs: "none, ist, tvist, list, mlist".
std::vector<std::string> all_modes();
// A name of modes(); anything else is refused.
bool is_mode(const std::string& name);
// The mode of `name` (nullptr: none is).
const ModeInfo* find_mode(const std::string& name);
// A fixed shaper Quell designs: neither the baseline, a learning mode nor the user's `given` one
// (the best fixed shaper of a launch is the lowest of these).
bool is_fixed_mode(const std::string& name);
// The name of a shaper type in summary.json ("zv", "list", ...: the first mode's of the table
// that carries it), and a mode's type (ShaperType::kNone for a name that is none).
const char* shaper_type_name(ShaperType type);
ShaperType shaper_type_of(const std::string& name);

}  // namespace quell::campaign
