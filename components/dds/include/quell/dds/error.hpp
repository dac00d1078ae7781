// Errors of the DDS layer: every failing Cyclone call becomes a DdsError that carries the
// call, the entity it concerned and Cyclone's own text (dds_strretcode).
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace quell::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(dds_return_t code, std::string_view call, std::string_view entity);
  [[nodiscard]] dds_return_t code() const noexcept { return code_; }

 private:
  dds_return_t code_;
};

// Throws DdsError when `rc` is negative; returns it otherwise (entity handles, counts).
inline dds_return_t check(dds_return_t rc, std::string_view call, std::string_view entity) {
  if (rc < 0) throw DdsError(rc, call, entity);
  return rc;
}

// A failure of the lockstep protocol: a gap, a timeout, a peer that died, stalled or failed.
// The text always names the peer or the stream at fault.
class LockstepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SIGINT or SIGTERM arrived while waiting.
class ShutdownRequested : public std::runtime_error {
 public:
  explicit ShutdownRequested(int signal_number);
  [[nodiscard]] int signal_number() const noexcept { return signal_; }

 private:
  int signal_;
};

}  // namespace quell::dds
