// QoS profiles named by purpose (docs/architecture.md "Topics"), and an owning dds_qos_t.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace quell::dds {

// Owns a dds_qos_t; copyable so that a profile can be tweaked per entity.
class Qos {
 public:
  Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  ~Qos();

  [[nodiscard]] dds_qos_t* get() const noexcept { return qos_; }

  // Tags an entity with the component and robot it serves (user data
  // "quell:component=NAME;robot=N"), so that a peer that fails can be named by everyone who
  // sees it fail, and a stream can tell its own robot's readers from other robots'.
  Qos& identity(const std::string& component, uint32_t robot = kAnyRobot);
  // DDS partitions of the entity ("" is the default partition).
  Qos& partitions(const std::vector<std::string>& names);

  static constexpr uint32_t kAnyRobot = ~0u;

 private:
  dds_qos_t* qos_;
};

// Liveliness lease of the lockstep and Status writers: a killed or stopped process loses
// liveliness this long after its last sign of life.
inline constexpr std::chrono::milliseconds kDefaultLivelinessLease{400};

namespace qos {

// Tick-by-tick streams (JointCommand, JointTorque, PlantState, Acceleration): reliable,
// keep-all, a writer bounded to 256 unacknowledged samples per robot (back-pressure instead of
// loss), volatile, automatic liveliness with a short lease so that a dead writer is noticed.
Qos lockstep_stream(std::chrono::milliseconds lease = kDefaultLivelinessLease);

// Robots that share a domain must not hold each other back. A reliable keep-all writer waits
// for every matched reader's acknowledgement, whichever robot the reader serves (the robot key
// does not change what matches), so one robot's slow reader (in discovery, starting, starved
// of a core) would block another robot's lockstep. Each robot's lockstep streams therefore
// have a DDS partition of their own: a writer publishes in robot_partition(R) and in the
// default partition (so that a tool with default QoS still watches every robot), a reader
// subscribes to robot_partition(R) only, and never matches another robot's writer.
//
// A lockstep reader's history has no sample limit, and back-pressure is the writers' alone
// (256 unacknowledged samples, then a block of at most kMaxBlockingTime): a full keep-all
// reader would make Cyclone's receive thread wait, the thread that also takes this process's
// writers' acknowledgements (a deadlock; docs/architecture.md "Topics"). A reader holds at most
// one trial's samples: no component runs past a trial's last tick.
std::string robot_partition(uint32_t robot);  // "quell.robot.R"
//
// PlantState also goes out as a batched copy (the plant writes each sample twice), in
// batched_partition(R) alone: the samples, a batch of ticks per datagram, for the readers that
// take them a batch at a time anyway (the accelerometer, a shaper without TVIST). The primary
// stream stays as it was, every tick sent at once, for the servo and for any tool; neither the
// copy's partition nor the default one holds both, so no reader sees a sample twice.
enum class Partition { kRobot, kRobotBatched };
std::string batched_partition(uint32_t robot);  // "quell.robot.R.batched"
Qos lockstep_writer(uint32_t robot, std::chrono::milliseconds lease = kDefaultLivelinessLease,
                    Partition partition = Partition::kRobot);
Qos lockstep_reader(uint32_t robot, Partition partition = Partition::kRobot);

// The current value of something (Trial, Status): reliable, transient-local, keep-last 1 per
// instance; a late joiner gets it. Liveliness as above: Status is every component's heartbeat.
Qos latched_state(std::chrono::milliseconds lease = kDefaultLivelinessLease);

// A record of things that happened (TrialResult): reliable, transient-local, keep-last
// `depth`, so that a tool that joins late still sees the recent history.
Qos event(int32_t depth);

// Resource limits of lockstep streams: how far a writer may run ahead of a slow reader
// before it blocks (samples per instance), and for how long it may block.
inline constexpr int32_t kLockstepMaxSamplesPerInstance = 256;
inline constexpr int32_t kLockstepMaxInstances = 64;  // robots on one domain
inline constexpr std::chrono::seconds kMaxBlockingTime{2};

// The reader side of a profile: the same, but requesting no liveliness lease, so that a writer
// of any lease (a tool's default is infinite) matches; the writer's own lease still tells the
// reader when it has died.
Qos for_reader(Qos profile);

}  // namespace qos
}  // namespace quell::dds
