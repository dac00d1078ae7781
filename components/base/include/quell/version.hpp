// The version Quell is built from (the top-level CMakeLists.txt's project version) and its git
// commit (12 hex digits, "+dirty" with uncommitted changes, "unknown" outside a clone), as
// every command's --version and summary.json print them.
#pragma once

#include <string>

namespace quell {

const char* version() noexcept;
const char* commit() noexcept;
// "NAME 0.1.0 (commit 1234abcd5678)": the text of every command's --version.
inline std::string version_text(const std::string& name) {
  return name + " " + version() + " (commit " + commit() + ")";
}

}  // namespace quell
