#include "fastdds_peer.hpp"

#include "quell/identity_tag.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <atomic>
#include <csignal>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <type_traits>

// Under AddressSanitizer (the debug preset): deleting a DataReader, libfastrtps 2.9.1 (as
// Debian builds it, with statistics) deletes the reader's StatisticsReaderImpl (64 bytes)
// through a type of 56 bytes, inside RTPSReader::~RTPSReader. ASan reports that
// new-delete-type-mismatch and aborts; it is the library's, not ours: this one check is off
// in the programs that link this file, every other stays on.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }

namespace quell::fastdds {

namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using namespace std::chrono_literals;

// The same numbers as components/dds/include/quell/dds/qos.hpp.
constexpr int32_t kMaxSamplesPerInstance = 256;
constexpr int32_t kMaxInstances = 64;
constexpr auto kMaxBlockingTime = 2s;
// Fast DDS's reliable writers heartbeat every 3 s by default, and Cyclone acknowledges only
// on a heartbeat: at 1 kHz a 256-sample history would fill long before. 50 ms keeps at most
// ~50 samples unacknowledged, and a lost packet is repaired within the 1 s stall timeout.
constexpr auto kHeartbeatPeriod = 50ms;
// Cyclone's participant lease in deploy/cyclonedds-loopback.xml.
constexpr auto kParticipantLease = 3s;
// deploy/cyclonedds-loopback.xml's MaxAutoParticipantIndex + 1: unicast discovery reaches
// every port a Cyclone participant on loopback may have taken.
constexpr uint32_t kParticipantIndices = 64;
// How often Fast DDS announces itself (SPDP) to those ports, from the start (its first five
// announcements would otherwise be 100 ms apart). A Cyclone participant that starts later
// learns of us only from this announcement (see Peer's constructor), and a launch's
// accelerometer may write its first sample 30 ms after its participant appears: the shorter
// the period, the fewer of those samples a tool that was there first misses. At 20 ms
// (to 83 ports) it costs a tool about 4 % of a core.
constexpr auto kParticipantAnnouncement = 20ms;

Locator_t loopback(uint32_t port = 0) {
  Locator_t locator;  // UDPv4 by default
  IPLocator::setIPv4(locator, 127, 0, 0, 1);
  locator.port = port;  // 0: Fast DDS fills in the well-known ports of the domain
  return locator;
}

// The well-known unicast discovery port of a participant (DDSI-RTPS 9.6.1.1).
uint32_t metatraffic_port(uint32_t domain, uint32_t participant_id) {
  return 7400 + 250 * domain + 10 + 2 * participant_id;
}

fdds::UserDataQosPolicy user_data(const Identity& who) {
  fdds::UserDataQosPolicy policy;
  policy.setValue(identity_tag(who.component, who.robot));
  return policy;
}

template <class Qos>
void reliable(Qos& qos, fdds::DurabilityQosPolicyKind durability) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = duration(kMaxBlockingTime);
  qos.durability().kind = durability;
  // Data sharing is Fast DDS's own shared-memory path; Quell's peers are Cyclone.
  qos.data_sharing().off();
  if constexpr (std::is_same_v<Qos, fdds::DataReaderQos>) {
    // Acknowledge at once. Once a Quell writer has ~100 samples unacknowledged, Cyclone asks
    // for an acknowledgement with every packet, a few ms apart; each request restarts Fast
    // DDS's response timer (5 ms by default), so it answered only when they paused, 200 to
    // 250 samples later (seen with tshark), by when the writer's 256-sample history is full
    // and it blocks, and the lockstep with it.
    qos.reliable_reader_qos().times.heartbeatResponseDelay = duration(std::chrono::nanoseconds(0));
  }
}

}  // namespace

eprosima::fastrtps::Duration_t duration(std::chrono::nanoseconds d) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(d);
  return {static_cast<int32_t>(seconds.count()), static_cast<uint32_t>((d - seconds).count())};
}

// The tag's text is Quell's own (quell/identity_tag.hpp); Fast DDS carries it as bytes.
Identity parse_identity(const std::vector<uint8_t>& user_data) {
  const auto tag =
      parse_identity_tag(std::string_view(reinterpret_cast<const char*>(user_data.data()), user_data.size()));
  return {tag.component, tag.robot};
}

std::vector<uint8_t> identity_tag(const std::string& component, std::optional<uint32_t> robot) {
  const std::string text = identity_tag_text(component, robot);
  return {text.begin(), text.end()};
}

namespace {
// Automatic liveliness with `lease`, asserted by Fast DDS four times per lease (its period
// must be below the lease; the default, infinite, would never assert it).
void automatic_liveliness(fdds::DataWriterQos& qos, std::chrono::milliseconds lease) {
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = duration(lease);
  qos.liveliness().announcement_period = duration(lease / 4);
}
}  // namespace

fdds::DataWriterQos stream_writer_qos(const Identity& who, std::chrono::milliseconds lease) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  reliable(qos, fdds::VOLATILE_DURABILITY_QOS);
  qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples = kMaxSamplesPerInstance * kMaxInstances;
  qos.resource_limits().max_instances = kMaxInstances;
  qos.resource_limits().max_samples_per_instance = kMaxSamplesPerInstance;
  qos.resource_limits().allocated_samples = kMaxSamplesPerInstance;
  automatic_liveliness(qos, lease);
  qos.reliable_writer_qos().times.heartbeatPeriod = duration(kHeartbeatPeriod);
  qos.user_data() = user_data(who);
  return qos;
}

fdds::DataReaderQos stream_reader_qos(const Identity& who) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  reliable(qos, fdds::VOLATILE_DURABILITY_QOS);
  qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples = kMaxSamplesPerInstance * kMaxInstances;
  qos.resource_limits().max_instances = kMaxInstances;
  qos.resource_limits().max_samples_per_instance = kMaxSamplesPerInstance;
  qos.resource_limits().allocated_samples = kMaxSamplesPerInstance;
  qos.user_data() = user_data(who);  // liveliness: the default, no lease requested
  return qos;
}

fdds::DataWriterQos latched_writer_qos(const Identity& who, std::chrono::milliseconds lease) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  reliable(qos, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  // The Status writer's liveliness is this process's heartbeat for Quell's peers.
  automatic_liveliness(qos, lease);
  qos.reliable_writer_qos().times.heartbeatPeriod = duration(kHeartbeatPeriod);
  qos.user_data() = user_data(who);
  return qos;
}

fdds::DataReaderQos latched_reader_qos(const Identity& who) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  reliable(qos, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  qos.user_data() = user_data(who);
  return qos;
}

fdds::DataReaderQos event_reader_qos(const Identity& who, int32_t depth) {
  fdds::DataReaderQos qos = latched_reader_qos(who);
  qos.history().depth = depth;
  return qos;
}

fdds::DataReaderQos watcher_reader_qos(const Identity& who, int32_t depth) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  reliable(qos, fdds::VOLATILE_DURABILITY_QOS);
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  // A sample refused for lack of room is not acknowledged and holds its writer back: room
  // for every robot's instance.
  qos.resource_limits().max_samples = depth * kMaxInstances;
  qos.resource_limits().max_instances = kMaxInstances;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().allocated_samples = depth;
  qos.user_data() = user_data(who);
  return qos;
}

Peer::Peer(uint32_t domain, const std::string& name, uint32_t participant_id) {
  static_assert(kMinParticipantId >= kParticipantIndices);
  if (participant_id < kMinParticipantId || participant_id >= kMaxParticipantId) {
    throw std::invalid_argument("Fast DDS participant id " + std::to_string(participant_id) + " outside [" +
                                std::to_string(kMinParticipantId) + ", " + std::to_string(kMaxParticipantId) + ")");
  }
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  qos.user_data().setValue(identity_tag(name, std::nullopt));
  // Loopback only: one UDPv4 transport on 127.0.0.1 and nothing else.
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = kParticipantIndices;
  qos.transport().user_transports.push_back(udp);
  qos.transport().use_builtin_transports = false;
  auto& wire = qos.wire_protocol();
  // Our ports lie outside the 64 Cyclone scans, so Cyclone learns of us only from our own
  // announcements and always before we learn of it. In the other order, Fast DDS 2.9
  // heartbeats its discovery writers at once, Cyclone 0.10 drops that heartbeat (it has not
  // finished creating our proxy yet) and answers with a pre-emptive ACKNACK of count 0,
  // which Fast DDS ignores: Cyclone then learns our readers only at Fast DDS's next
  // discovery heartbeat, 1 s later, and a volatile stream's first second is lost to us.
  wire.participant_id = static_cast<int32_t>(participant_id);
  // Unicast locators given explicitly: Fast DDS then adds no multicast one (lo has none).
  wire.builtin.metatrafficUnicastLocatorList.push_back(loopback());
  wire.default_unicast_locator_list.push_back(loopback());
  wire.builtin.initialPeersList.push_back(loopback());  // Cyclone's 64 indices
  for (uint32_t id = kMinParticipantId; id < kMaxParticipantId; ++id) {
    // Other Fast DDS programs like this one (a listener watching this accelerometer).
    if (id != participant_id) wire.builtin.initialPeersList.push_back(loopback(metatraffic_port(domain, id)));
  }
  wire.builtin.discovery_config.leaseDuration = duration(kParticipantLease);
  wire.builtin.discovery_config.leaseDuration_announcementperiod = duration(kParticipantAnnouncement);
  wire.builtin.discovery_config.initial_announcements.period = duration(kParticipantAnnouncement);
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      domain, qos, this, fdds::StatusMask::publication_matched() << fdds::StatusMask::subscription_matched());
  if (participant_ == nullptr)
    throw std::runtime_error("Fast DDS: cannot create a participant on domain " + std::to_string(domain));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr)
    throw std::runtime_error("Fast DDS: cannot create a publisher or subscriber");
}

Peer::~Peer() {
  if (participant_ == nullptr) return;
  // No callbacks into a half-destroyed listener.
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Peer::topic(const std::string& topic_name, fdds::TopicDataType* type) {
  fdds::TypeSupport support(type);
  // No TYPE_INFORMATION in discovery: Cyclone 0.10.2 rejects Fast DDS's and never matches.
  support->auto_fill_type_information(false);
  support->auto_fill_type_object(false);
  if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("Fast DDS: cannot register type " + support.get_type_name());
  fdds::Topic* topic = participant_->create_topic(topic_name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("Fast DDS: cannot create topic " + topic_name);
  return topic;
}

fdds::DataWriter* Peer::writer(fdds::Topic* topic, const fdds::DataWriterQos& qos) {
  fdds::DataWriter* writer = publisher_->create_datawriter(topic, qos);
  if (writer == nullptr) throw std::runtime_error("Fast DDS: cannot create a writer of " + topic->get_name());
  return writer;
}

fdds::DataWriter* Peer::stream_writer(fdds::Topic* topic, const fdds::DataWriterQos& qos, uint32_t robot) {
  fdds::Publisher*& publisher = robot_publishers_[robot];
  if (publisher == nullptr) {
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    pq.partition().push_back("");
    // The name of quell::dds::qos::robot_partition (this program does not link Quell's DDS layer).
    pq.partition().push_back(("quell.robot." + std::to_string(robot)).c_str());
    publisher = participant_->create_publisher(pq);
    if (publisher == nullptr)
      throw std::runtime_error("Fast DDS: cannot create robot " + std::to_string(robot) + "'s publisher");
  }
  fdds::DataWriter* writer = publisher->create_datawriter(topic, qos);
  if (writer == nullptr) throw std::runtime_error("Fast DDS: cannot create a writer of " + topic->get_name());
  return writer;
}

fdds::DataReader* Peer::reader(fdds::Topic* topic, const fdds::DataReaderQos& qos) {
  fdds::DataReader* reader = subscriber_->create_datareader(topic, qos);
  if (reader == nullptr) throw std::runtime_error("Fast DDS: cannot create a reader of " + topic->get_name());
  return reader;
}

void Peer::on_publication_matched(fdds::DataWriter* writer, const fdds::PublicationMatchedStatus& info) {
  const std::lock_guard lock(mutex_);
  const auto guid = static_cast<const GUID_t&>(info.last_subscription_handle);
  if (info.current_count_change > 0) {
    matches_[writer].insert(guid);
  } else if (info.current_count_change < 0) {
    matches_[writer].erase(guid);
  }
}

void Peer::on_subscription_matched(fdds::DataReader* reader, const fdds::SubscriptionMatchedStatus& info) {
  const std::lock_guard lock(mutex_);
  const auto guid = static_cast<const GUID_t&>(info.last_publication_handle);
  if (info.current_count_change > 0) {
    matches_[reader].insert(guid);
  } else if (info.current_count_change < 0) {
    matches_[reader].erase(guid);
  }
}

void Peer::on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) {
  const std::lock_guard lock(mutex_);
  using Status = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status == Status::REMOVED_READER) {
    remote_.erase(info.info.guid());
  } else {
    remote_[info.info.guid()] = parse_identity(info.info.m_qos.m_userData.getValue());
  }
}

void Peer::on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  const std::lock_guard lock(mutex_);
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status == Status::REMOVED_WRITER) {
    remote_.erase(info.info.guid());
  } else {
    remote_[info.info.guid()] = parse_identity(info.info.m_qos.m_userData.getValue());
  }
}

std::vector<Identity> Peer::identities_of(const std::set<GUID_t>& guids) const {
  std::vector<Identity> out;
  for (const auto& guid : guids) {
    // Matching may be reported before discovery's callback: such an endpoint counts once its
    // user data is known.
    if (const auto it = remote_.find(guid); it != remote_.end()) out.push_back(it->second);
  }
  return out;
}

std::vector<Identity> Peer::matched(const fdds::DataWriter* writer) const {
  const std::lock_guard lock(mutex_);
  const auto it = matches_.find(writer);
  return it == matches_.end() ? std::vector<Identity>{} : identities_of(it->second);
}

std::vector<Identity> Peer::matched(const fdds::DataReader* reader) const {
  const std::lock_guard lock(mutex_);
  const auto it = matches_.find(reader);
  return it == matches_.end() ? std::vector<Identity>{} : identities_of(it->second);
}

namespace {
std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int signal_number) { g_stop_signal.store(signal_number); }
}  // namespace

void install_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int stop_requested() noexcept { return g_stop_signal.load(); }

}  // namespace quell::fastdds
