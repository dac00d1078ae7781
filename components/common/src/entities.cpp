#include "quell/dds/entities.hpp"

#include <charconv>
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
  const std::string text(static_cast<const char*>(data), size);
  dds_free(data);
  constexpr std::string_view kPrefix = "quell:";
  if (!text.starts_with(kPrefix)) return id;
  std::string_view rest(text);
  rest.remove_prefix(kPrefix.size());
  while (!rest.empty()) {
    const auto end = rest.find(';');
    const std::string_view field = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    const auto eq = field.find('=');
    if (eq == std::string_view::npos) continue;
    const auto key = field.substr(0, eq);
    const auto value = field.substr(eq + 1);
    if (key == "component") {
      id.component = std::string(value);
    } else if (key == "robot") {
      uint32_t robot = 0;
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), robot);
      if (ec == std::errc() && ptr == value.data() + value.size()) id.robot = robot;
    }
  }
  return id;
}

std::vector<Identity> matched_identities(dds_entity_t entity, bool entity_is_reader) {
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n =
        entity_is_reader ? dds_get_matched_publications(entity, handles.data(), handles.size())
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
    dds_builtintopic_endpoint_t* endpoint =
        entity_is_reader ? dds_get_matched_publication_data(entity, handle)
                         : dds_get_matched_subscription_data(entity, handle);
    if (endpoint == nullptr) continue;  // unmatched meanwhile
    result.push_back(identity_of(endpoint->qos));
    dds_builtintopic_free_endpoint(endpoint);
  }
  return result;
}

}  // namespace quell::dds
