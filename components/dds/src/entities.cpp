#include "quell/dds/entities.hpp"

#include "quell/identity_tag.hpp"

#include <mutex>
#include <string_view>

namespace quell::dds {

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

Identity identity_of(const dds_qos_t* qos) {
  Identity id;
  void* data = nullptr;
  size_t size = 0;
  if (qos == nullptr || !dds_qget_userdata(qos, &data, &size) || data == nullptr) return id;
  const auto tag = parse_identity_tag(std::string_view(static_cast<const char*>(data), size));
  dds_free(data);
  id.component = tag.component;
  id.robot = tag.robot.value_or(Qos::kAnyRobot);
  return id;
}

std::vector<Identity> matched_identities(dds_entity_t entity, bool entity_is_reader) {
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n = entity_is_reader ? dds_get_matched_publications(entity, handles.data(), handles.size())
                                            : dds_get_matched_subscriptions(entity, handles.data(), handles.size());
    check(n, entity_is_reader ? "dds_get_matched_publications" : "dds_get_matched_subscriptions",
          "entity " + std::to_string(entity));
    if (static_cast<size_t>(n) <= handles.size()) {
      handles.resize(static_cast<size_t>(n));
      break;
    }
    handles.resize(static_cast<size_t>(n));
  }
  std::vector<Identity> result;
  result.reserve(handles.size());
  for (const auto handle : handles) {
    dds_builtintopic_endpoint_t* endpoint = entity_is_reader ? dds_get_matched_publication_data(entity, handle)
                                                             : dds_get_matched_subscription_data(entity, handle);
    if (endpoint == nullptr) continue;  // unmatched meanwhile
    result.push_back(identity_of(endpoint->qos));
    dds_builtintopic_free_endpoint(endpoint);
  }
  return result;
}

dds_entity_t create_writer(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos, Sending sending,
                           std::string_view topic_name) {
  static std::mutex creating;
  const std::lock_guard lock(creating);
  if (sending == Sending::kImmediate)
    return check(dds_create_writer(participant, topic, qos, nullptr), "dds_create_writer", topic_name);
  dds_write_set_batch(true);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_write_set_batch(false);
  return check(writer, "dds_create_writer", topic_name);
}

}  // namespace quell::dds
