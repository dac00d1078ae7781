#include "quell/dds/error.hpp"

#include <csignal>
#include <cstring>

namespace quell::dds {

DdsError::DdsError(dds_return_t code, std::string_view call, std::string_view entity)
    : std::runtime_error(std::string(call) + " failed for " + std::string(entity) + ": " +
                         dds_strretcode(code)),
      code_(code) {}

namespace {
std::string signal_text(int signal_number) {
  const char* abbrev = sigabbrev_np(signal_number);
  return abbrev != nullptr ? std::string("SIG") + abbrev : "signal " + std::to_string(signal_number);
}
}  // namespace

ShutdownRequested::ShutdownRequested(int signal_number)
    : std::runtime_error("stopped by " + signal_text(signal_number)), signal_(signal_number) {}

}  // namespace quell::dds
