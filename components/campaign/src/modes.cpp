#include "quell/campaign/modes.hpp"

#include "quell/campaign/mode_run.hpp"

namespace quell::campaign {

namespace {
constexpr ModeInfo kModes[] = {{"none", ShaperType::kNone, true, nullptr},
                               {"ist", ShaperType::kIst, true, nullptr},
                               {"tvist", ShaperType::kTvist, true, nullptr},
                               {"list", ShaperType::kList, true, start_list},
                               {"mlist", ShaperType::kMlist, true, start_mlist, true},
                               {"zv", ShaperType::kZv, false, nullptr},
                               {"zvd", ShaperType::kZvd, false, nullptr},
                               {"mzv", ShaperType::kMzv, false, nullptr},
                               {"ei", ShaperType::kEi, false, nullptr},
                               {"2hump_ei", ShaperType::kEi2Hump, false, nullptr},
                               {"3hump_ei", ShaperType::kEi3Hump, false, nullptr},
                               {"given", ShaperType::kGiven, false, nullptr}};
}  // namespace

const ModeInfo* find_mode(const std::string& name) {
  for (const auto& m : kModes) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

std::span<const ModeInfo> modes() { return kModes; }

std::string mode_list() {
  std::string out;
  for (const auto& m : kModes) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

std::string learning_mode_list() {
  std::vector<std::string> names;
  for (const auto& m : kModes) {
    if (m.learns()) names.emplace_back(m.name);
  }
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k)
    out += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return out;
}

std::vector<std::string> all_modes() {
  std::vector<std::string> out;
  for (const auto& m : kModes) {
    if (m.in_all) out.emplace_back(m.name);
  }
  return out;
}

bool is_mode(const std::string& name) { return find_mode(name) != nullptr; }

bool is_fixed_mode(const std::string& name) {
  const ModeInfo* m = find_mode(name);
  return m && !m->learns() && m->type != ShaperType::kNone && m->type != ShaperType::kGiven;
}

const char* shaper_type_name(ShaperType type) {
  for (const auto& m : kModes) {
    if (m.type == type) return m.name;
  }
  return "?";
}

ShaperType shaper_type_of(const std::string& name) {
  const ModeInfo* m = find_mode(name);
  return m ? m->type : ShaperType::kNone;
}

}  // namespace quell::campaign
