#include "quell/dds/qos.hpp"

#include "quell/identity_tag.hpp"

#include <new>
#include <utility>

namespace quell::dds {

namespace {
dds_duration_t to_dds(std::chrono::nanoseconds d) { return static_cast<dds_duration_t>(d.count()); }
}  // namespace

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw std::bad_alloc();
}
Qos::Qos(const Qos& other) : Qos() { dds_copy_qos(qos_, other.qos_); }
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) dds_copy_qos(qos_, other.qos_);
  return *this;
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  std::swap(qos_, other.qos_);
  return *this;
}
Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos& Qos::identity(const std::string& component, uint32_t robot) {
  const std::string text =
      identity_tag_text(component, robot == kAnyRobot ? std::nullopt : std::optional<uint32_t>(robot));
  dds_qset_userdata(qos_, text.data(), text.size());
  dds_qset_entity_name(qos_, component.c_str());
  return *this;
}

Qos& Qos::partitions(const std::vector<std::string>& names) {
  std::vector<const char*> pointers;
  pointers.reserve(names.size());
  for (const auto& n : names) pointers.push_back(n.c_str());
  dds_qset_partition(qos_, static_cast<uint32_t>(pointers.size()), pointers.data());
  return *this;
}

namespace qos {

std::string robot_partition(uint32_t robot) { return "quell.robot." + std::to_string(robot); }
std::string batched_partition(uint32_t robot) { return robot_partition(robot) + ".batched"; }

Qos lockstep_writer(uint32_t robot, std::chrono::milliseconds lease, Partition partition) {
  Qos q = lockstep_stream(lease);
  if (partition == Partition::kRobot) {
    q.partitions({"", robot_partition(robot)});
  } else {
    q.partitions({batched_partition(robot)});
  }
  return q;
}

Qos lockstep_reader(uint32_t robot, Partition partition) {
  Qos q = for_reader(lockstep_stream());
  // No sample limit: see the header. A trial's tick count bounds what can pile up.
  dds_qset_resource_limits(q.get(), DDS_LENGTH_UNLIMITED, kLockstepMaxInstances, DDS_LENGTH_UNLIMITED);
  q.partitions({partition == Partition::kRobot ? robot_partition(robot) : batched_partition(robot)});
  return q;
}

Qos lockstep_stream(std::chrono::milliseconds lease) {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, to_dds(kMaxBlockingTime));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q.get(), kLockstepMaxSamplesPerInstance * kLockstepMaxInstances, kLockstepMaxInstances,
                           kLockstepMaxSamplesPerInstance);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, to_dds(lease));
  // In tick order per writer, whatever the instance.
  dds_qset_destination_order(q.get(), DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  return q;
}

Qos latched_state(std::chrono::milliseconds lease) {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, to_dds(kMaxBlockingTime));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, to_dds(lease));
  return q;
}

Qos event(int32_t depth) {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, to_dds(kMaxBlockingTime));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

Qos for_reader(Qos profile) {
  dds_qset_liveliness(profile.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  return profile;
}

}  // namespace qos
}  // namespace quell::dds
