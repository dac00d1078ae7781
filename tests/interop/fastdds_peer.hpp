// Quell's DDS conventions in Eclipse Fast DDS 2.9, for programs that join a Quell deployment
// from outside (docs/architecture.md "Topics", components/dds/src/qos.cpp): a participant on loopback
// only, Quell's QoS profiles, and the identity tag "quell:component=NAME;robot=N" on every
// reader and writer, with the identities of the remote endpoints each one has matched.
//
// What it takes for Fast DDS 2.9.1 and Cyclone DDS 0.10.2 to meet:
//   - type support without type information (fastddsgen without -typeobject, and
//     auto_fill_type_information off): Cyclone rejects the TYPE_INFORMATION Fast DDS sends;
//     without it both match by type name, quell::Trial etc., and @final XCDR1 bytes agree;
//   - a UDPv4 transport whitelisted to 127.0.0.1, 127.0.0.1 as initial peer over the 64
//     participant indices Cyclone may take, builtin transports off (they advertise every
//     interface and shared memory);
//   - our participant id outside those 64 indices (see Peer's constructor);
//   - readers that acknowledge at once, writers that heartbeat every 50 ms (see reliable());
//   - no Cyclone discovery tag on the Quell side: Cyclone ignores participants that do not
//     announce its tag, and Fast DDS cannot announce one.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace quell::fastdds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;

// What a user-data tag names (components/dds/src/entities.cpp identity_of): component
// empty for an entity without Quell's tag (a tool).
struct Identity {
  std::string component;
  std::optional<uint32_t> robot;
};
Identity parse_identity(const std::vector<uint8_t>& user_data);
std::vector<uint8_t> identity_tag(const std::string& component, std::optional<uint32_t> robot);

// Quell's QoS profiles (components/dds/include/quell/dds/qos.hpp), tagged with `who`.
// Writers have automatic liveliness with `lease`: Quell's is 2/5 of the stall timeout
// (components/dds/src/node.cpp), 400 ms at the default 1 s; readers request none.
// Lockstep stream: reliable, keep-all with 256 samples per robot, volatile.
fdds::DataWriterQos stream_writer_qos(const Identity& who, std::chrono::milliseconds lease);
fdds::DataReaderQos stream_reader_qos(const Identity& who);
// Latched state (Trial, Status): reliable, transient-local, keep-last 1 per instance.
fdds::DataWriterQos latched_writer_qos(const Identity& who, std::chrono::milliseconds lease);
fdds::DataReaderQos latched_reader_qos(const Identity& who);
// Event (TrialResult): reliable, transient-local, keep-last `depth`.
fdds::DataReaderQos event_reader_qos(const Identity& who, int32_t depth);
// A watcher of a lockstep stream: reliable and volatile like it, but keep-last `depth`, so
// that it never holds the lockstep back (docs/architecture.md "Topics").
fdds::DataReaderQos watcher_reader_qos(const Identity& who, int32_t depth);

// Participant ids (ports 7400 + 250 domain + 10 + 2 id) for Fast DDS programs: in
// [kMinParticipantId, kMaxParticipantId), above the 64 indices Cyclone's participants take
// and below the next domain's ports; these programs announce themselves to each of them.
inline constexpr uint32_t kMinParticipantId = 100;
inline constexpr uint32_t kMaxParticipantId = 120;

// A Fast DDS participant on loopback with Quell's conventions. Not copyable; deleting it
// deletes every entity it made.
class Peer : private fdds::DomainParticipantListener {
 public:
  // `participant_id` in [kMinParticipantId, kMaxParticipantId), unique on the host.
  Peer(uint32_t domain, const std::string& name, uint32_t participant_id);
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;
  ~Peer() override;

  // Registers `type` (a fastddsgen PubSubType, owned from here on) and makes its topic.
  fdds::Topic* topic(const std::string& topic_name, fdds::TopicDataType* type);
  fdds::DataWriter* writer(fdds::Topic* topic, const fdds::DataWriterQos& qos);
  // A writer of robot `robot`'s lockstep stream: in the robot's partition, where Quell's
  // readers are, and in the default one (qos.hpp, robot_partition).
  fdds::DataWriter* stream_writer(fdds::Topic* topic, const fdds::DataWriterQos& qos, uint32_t robot);
  fdds::DataReader* reader(fdds::Topic* topic, const fdds::DataReaderQos& qos);

  // Identities of the remote readers `writer` has matched, or the remote writers `reader`
  // has. Fast DDS may count a match that Cyclone refused: the handshake only trusts these
  // after Quell's side has said it is ready.
  [[nodiscard]] std::vector<Identity> matched(const fdds::DataWriter* writer) const;
  [[nodiscard]] std::vector<Identity> matched(const fdds::DataReader* reader) const;

 private:
  void on_publication_matched(fdds::DataWriter* writer, const fdds::PublicationMatchedStatus& info) override;
  void on_subscription_matched(fdds::DataReader* reader, const fdds::SubscriptionMatchedStatus& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  std::vector<Identity> identities_of(const std::set<GUID_t>& guids) const;

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<uint32_t, fdds::Publisher*> robot_publishers_;  // partition is a publisher's QoS in Fast DDS
  mutable std::mutex mutex_;                               // the maps below: written on Fast DDS's threads
  std::map<GUID_t, Identity> remote_;                      // every remote endpoint discovered
  std::map<const void*, std::set<GUID_t>> matches_;        // per local entity, the remote ones it matched
};

// SIGINT/SIGTERM set a flag the programs' loops poll (every wait here is short and bounded).
void install_stop_signals();
[[nodiscard]] int stop_requested() noexcept;

// Fast DDS durations from std::chrono.
eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds d);

}  // namespace quell::fastdds
