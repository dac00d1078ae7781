// "a,b,c" <-> {a, b, c}, empty names dropped: the component lists of Status texts and of the
// launch file's dds.external. Header-only: the Fast DDS peer of tests/interop reads it too.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace quell {

inline std::string join_names(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) {
    if (!text.empty()) text += ",";
    text += name;
  }
  return text;
}

inline std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::string::size_type start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find(',', start), text.size());
    if (end > start) names.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return names;
}

}  // namespace quell
