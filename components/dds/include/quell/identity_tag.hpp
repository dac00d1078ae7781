// Quell's identity tag, "quell:component=NAME;robot=N", and its comma-separated lists of
// component names, as plain text: no DDS here, so that programs on another DDS
// implementation (tests/interop, Fast DDS) read and write them with the same code.
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quell/names.hpp"

namespace quell {

struct IdentityTag {
  std::string component;          // empty: no Quell tag
  std::optional<uint32_t> robot;  // absent: serves every robot (or no tag)
};

inline std::string identity_tag_text(const std::string& component, std::optional<uint32_t> robot) {
  std::string text = "quell:component=" + component;
  if (robot) text += ";robot=" + std::to_string(*robot);
  return text;
}

// Unknown fields are skipped; text without the "quell:" prefix gives an empty tag.
inline IdentityTag parse_identity_tag(std::string_view text) {
  IdentityTag id;
  constexpr std::string_view kPrefix = "quell:";
  if (!text.starts_with(kPrefix)) return id;
  text.remove_prefix(kPrefix.size());
  while (!text.empty()) {
    const auto end = text.find(';');
    const std::string_view field = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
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

}  // namespace quell
