#include "quell/lockstep/peer_table.hpp"

namespace quell::lockstep {

const char* to_string(quell_StatusState state) noexcept {
  switch (state) {
    case quell_STATUS_READY:
      return "ready";
    case quell_STATUS_RUNNING:
      return "running";
    case quell_STATUS_DONE:
      return "done";
    case quell_STATUS_ERROR:
      return "error";
    case quell_STATUS_FINISHED:
      return "finished";
  }
  return "?";
}

PeerTable::PeerTable(std::string self, std::string coordinator, Clock::duration grace)
    : self_(std::move(self)), coordinator_(std::move(coordinator)), grace_(grace) {}

void PeerTable::on_status(const quell_Status& status, Handle writer) {
  const std::string component(status.component);
  if (component == self_) return;
  Peer& peer = peers_[component];
  if (peer.writer != 0 && peer.writer != writer) handles_.erase(peer.writer);
  peer.component = component;
  peer.writer = writer;
  peer.state = status.state;
  peer.trial = status.trial;
  peer.inputs = status.inputs;
  peer.ticks_done = status.ticks_done;
  peer.dropped = status.dropped;
  peer.text = status.text;
  peer.reported = true;
  peer.left = false;
  handles_[writer] = component;
}

PeerTable::Peer* PeerTable::by_handle(Handle writer) {
  const auto it = handles_.find(writer);
  if (it == handles_.end()) return nullptr;
  return &peers_[it->second];
}

void PeerTable::on_liveliness(Handle writer, bool alive, Clock::time_point now) {
  Peer* peer = by_handle(writer);
  if (peer == nullptr) return;  // another robot's component, or one not heard from yet
  if (peer->alive && !alive) peer->not_alive_since = now;
  peer->alive = alive;
}

void PeerTable::all_alive() {
  for (auto& [name, peer] : peers_) {
    if (!peer.left) peer.alive = true;
  }
}

void PeerTable::on_writer_left(Handle writer, Clock::time_point now) {
  Peer* peer = by_handle(writer);
  if (peer == nullptr) return;
  if (!peer->left) peer->not_alive_since = now;
  peer->left = true;
  peer->alive = false;
}

bool PeerTable::coordinator_finished() const {
  const auto it = peers_.find(coordinator_);
  return it != peers_.end() && it->second.state == quell_STATUS_FINISHED;
}

std::optional<std::string> PeerTable::fault(Clock::time_point now) const {
  const bool finished = coordinator_finished();
  for (const auto& [name, peer] : peers_) {
    if (peer.state == quell_STATUS_ERROR) {
      return name + " failed in trial " + std::to_string(peer.trial) + ": " + peer.text;
    }
    if (finished || peer.state == quell_STATUS_FINISHED) continue;
    // A peer that ends normally leaves right after the coordinator's FINISHED, which may
    // reach us later than its leaving does: leaving, like lost liveliness, is a fault only
    // once the grace has passed without that FINISHED.
    if (peer.left && now - peer.not_alive_since >= grace_) {
      return name + " left during the run (its process ended without finishing)";
    }
    if (!peer.alive && now - peer.not_alive_since >= grace_) {
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - peer.not_alive_since);
      return name + " lost liveliness " + std::to_string(ms.count()) + " ms ago (in trial " +
             std::to_string(peer.trial) + "): it died or stalled";
    }
  }
  return std::nullopt;
}

std::optional<PeerTable::Clock::time_point> PeerTable::next_deadline() const {
  std::optional<Clock::time_point> deadline;
  if (coordinator_finished()) return deadline;
  for (const auto& [name, peer] : peers_) {
    if (peer.alive || peer.state == quell_STATUS_FINISHED) continue;
    const auto when = peer.not_alive_since + grace_;
    if (!deadline || when < *deadline) deadline = when;
  }
  return deadline;
}

const PeerTable::Peer* PeerTable::find(const std::string& component) const {
  const auto it = peers_.find(component);
  return it == peers_.end() ? nullptr : &it->second;
}

std::vector<std::string> PeerTable::in_state(quell_StatusState state, uint32_t trial) const {
  std::vector<std::string> names;
  for (const auto& [name, peer] : peers_) {
    if (peer.reported && peer.state == state && peer.trial == trial) names.push_back(name);
  }
  return names;
}

}  // namespace quell::lockstep
