// What a component knows of its peers, from the Status topic and the liveliness of the Status
// writers, as pure logic (no DDS): who reported what for which trial, who is alive, and
// whether some peer's failure must end the trial.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "Status.h"

namespace quell::lockstep {

class PeerTable {
 public:
  using Clock = std::chrono::steady_clock;
  using Handle = uint64_t;  // the Status writer's publication handle

  struct Peer {
    std::string component;
    Handle writer = 0;
    quell_StatusState state = quell_STATUS_READY;
    uint32_t trial = 0;
    uint32_t inputs = 0;
    uint32_t ticks_done = 0;
    quell_DropCounts dropped{};
    std::string text;
    bool reported = false;                // has published a Status at all
    bool alive = true;                    // its Status writer's liveliness
    bool left = false;                    // its Status writer is gone (process ended)
    Clock::time_point not_alive_since{};  // valid while !alive
  };

  // `self` is this component's name (its own Status is ignored); `coordinator` the name of
  // the component that runs the trials; `grace` how long a peer may be without liveliness
  // before it counts as dead or stalled.
  PeerTable(std::string self, std::string coordinator, Clock::duration grace);

  void on_status(const quell_Status& status, Handle writer);
  // Liveliness of one Status writer changed (Cyclone reports the last handle that changed).
  void on_liveliness(Handle writer, bool alive, Clock::time_point now);
  // Every Status writer is alive again (the reader counts none not alive).
  void all_alive();
  // A Status writer disappeared (deleted, or its participant's lease expired).
  void on_writer_left(Handle writer, Clock::time_point now);

  // The first reason why the current trial cannot go on, if any: a peer reported ERROR; a
  // peer lost liveliness, or left, and the grace passed without the coordinator's (or its
  // own) FINISHED arriving. Peers leaving after either FINISHED are fine.
  [[nodiscard]] std::optional<std::string> fault(Clock::time_point now) const;

  // When fault() may next change by the clock alone (a grace expiring), if ever: never for
  // peers that FINISHED, or once the coordinator has.
  [[nodiscard]] std::optional<Clock::time_point> next_deadline() const;

  [[nodiscard]] const Peer* find(const std::string& component) const;
  [[nodiscard]] bool coordinator_finished() const;
  // Components that reported `state` for `trial`.
  [[nodiscard]] std::vector<std::string> in_state(quell_StatusState state, uint32_t trial) const;

 private:
  Peer* by_handle(Handle writer);

  std::string self_;
  std::string coordinator_;
  Clock::duration grace_;
  std::map<std::string, Peer> peers_;
  std::map<Handle, std::string> handles_;
};

const char* to_string(quell_StatusState state) noexcept;

}  // namespace quell::lockstep
