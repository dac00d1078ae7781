// The campaign's trials and records on the topics (idl/Trial.idl, idl/TrialResult.idl): the one
// place where the campaign core's types meet the IDL's.
#pragma once

#include "Trial.h"
#include "TrialResult.h"
#include "quell/campaign/campaign.hpp"

namespace quell::app {

// The Trial a chain runs (the single-process one reads the same). A trial the topic cannot hold
// (more than MAX_IMPULSES impulses, a mode name too long) is a bug: std::logic_error.
quell_Trial to_topic(const campaign::Trial& trial);
quell_AxisShaper to_topic(const campaign::Shaper& shaper);
// What external tools see of a run.
quell_TrialResult to_topic(uint32_t robot, const campaign::RunRecord& run);

}  // namespace quell::app
