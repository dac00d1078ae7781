// --deployment netns: three "hosts" as network namespaces on one bridge, so that a launch runs
// over a real (virtual) network instead of loopback, with nothing leaving the namespaces.
//
//   host-a (198.18.0.1)  host-b (198.18.0.2)  host-c (198.18.0.3)      <prefix>-a, -b, -c
//         quell0               quell0               quell0             veth, one end per host
//           └────────────────── br0 ─────────────────┘                 in <prefix>-br
//
// Addresses come from 198.18.0.0/15, the benchmarking range, never from one a real network
// uses. The bridge lives in a namespace of its own: nothing is added to the machine's own
// network namespace. Needs root and iproute2 (`ip`).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace quell::launcher {

class NetnsTopology {
 public:
  static constexpr int kHosts = 3;
  static constexpr const char* kInterface = "quell0";

  // Creates the namespaces, veth pairs and bridge under `prefix` (at most 10 characters).
  // Throws std::runtime_error naming the `ip` command that failed; whatever was created is
  // removed again.
  explicit NetnsTopology(std::string prefix);
  NetnsTopology(const NetnsTopology&) = delete;
  NetnsTopology& operator=(const NetnsTopology&) = delete;
  ~NetnsTopology();  // removes every namespace it created (and with them the links)

  [[nodiscard]] const std::string& host(int index) const { return hosts_.at(static_cast<std::size_t>(index)); }
  [[nodiscard]] static std::string address(int index) { return "198.18.0." + std::to_string(index + 1); }
  // `argv` run inside host `index`'s namespace (ip netns exec: the same PID, no fork).
  [[nodiscard]] std::vector<std::string> inside(int index, const std::vector<std::string>& argv) const;

  // Namespaces whose name starts with `prefix` (to check that none was left behind).
  static std::vector<std::string> existing(const std::string& prefix);

 private:
  void remove_all() noexcept;

  std::string prefix_;
  std::string bridge_;
  std::array<std::string, kHosts> hosts_;
  std::vector<std::string> created_;
};

// Why this machine cannot run --deployment netns, or empty when it can.
std::string netns_unavailable();

}  // namespace quell::launcher
