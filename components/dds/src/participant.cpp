#include "quell/dds/participant.hpp"

#include <cstdlib>
#include <map>
#include <mutex>

#include "quell/dds/error.hpp"
#include "quell/dds/qos.hpp"
#include "quell_loopback_config.hpp"  // generated from deploy/cyclonedds-loopback.xml

namespace quell::dds {

namespace {

// Domains created here with the built-in configuration, shared by the participants of this
// process (tests put several in one process): deleting a domain deletes its participants,
// so it goes only with the last of them.
struct DomainRegistry {
  std::mutex mutex;
  std::map<dds_domainid_t, std::pair<dds_entity_t, int>> domains;  // handle, users

  void acquire(dds_domainid_t id) {
    std::lock_guard lock(mutex);
    auto& [handle, users] = domains[id];
    if (users++ == 0) {
      handle = dds_create_domain(id, kLoopbackConfigXml);
      if (handle < 0) {
        const dds_return_t rc = handle;
        domains.erase(id);
        throw DdsError(rc, "dds_create_domain (built-in loopback configuration)",
                       "domain " + std::to_string(id));
      }
    }
  }
  void release(dds_domainid_t id) {
    std::lock_guard lock(mutex);
    auto it = domains.find(id);
    if (it == domains.end()) return;
    if (--it->second.second == 0) {
      dds_delete(it->second.first);
      domains.erase(it);
    }
  }
};

DomainRegistry& registry() {
  static DomainRegistry instance;
  return instance;
}

}  // namespace

bool Participant::uses_builtin_loopback_config() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri == nullptr || *uri == '\0';
}

const char* Participant::builtin_loopback_config() { return kLoopbackConfigXml; }

Participant::Participant(dds_domainid_t domain, const std::string& component)
    : domain_(domain), component_(component) {
  if (uses_builtin_loopback_config()) {
    registry().acquire(domain);
    holds_domain_ = true;
  }
  Qos qos;
  qos.identity(component);
  participant_ = dds_create_participant(domain, qos.get(), nullptr);
  if (participant_ < 0) {
    const dds_return_t rc = participant_;
    if (holds_domain_) registry().release(domain);
    throw DdsError(rc, "dds_create_participant", component + " on domain " + std::to_string(domain));
  }
}

Participant::~Participant() {
  dds_delete(participant_);
  if (holds_domain_) registry().release(domain_);
}

}  // namespace quell::dds
