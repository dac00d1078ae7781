// A domain participant (RAII). Cyclone reads its configuration from CYCLONEDDS_URI; when that
// is unset or empty, Quell uses the loopback configuration (deploy/cyclonedds-loopback.xml,
// compiled in), so nothing Quell starts by default talks to any interface but `lo`.
#pragma once

#include <dds/dds.h>

#include <string>

namespace quell::dds {

class Participant {
 public:
  // `component` names this process to its peers (participant user data and entity name).
  Participant(dds_domainid_t domain, const std::string& component);
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  ~Participant();

  [[nodiscard]] dds_entity_t handle() const noexcept { return participant_; }
  [[nodiscard]] dds_domainid_t domain() const noexcept { return domain_; }
  [[nodiscard]] const std::string& component() const noexcept { return component_; }

  // True when this process runs on the compiled-in loopback configuration.
  [[nodiscard]] static bool uses_builtin_loopback_config();
  // The compiled-in loopback configuration (the text of deploy/cyclonedds-loopback.xml).
  [[nodiscard]] static const char* builtin_loopback_config();

 private:
  dds_domainid_t domain_;
  std::string component_;
  dds_entity_t participant_ = 0;
  bool holds_domain_ = false;
};

}  // namespace quell::dds
