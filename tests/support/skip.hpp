// A test that cannot run where it is started says why with QUELL_SKIP(reason): skipped, and
// listed at the end of tests/run. Under CI (CI=true) a skip is a failure: CI runs as root in a
// private network namespace, where every test can run, so a skip there means a claim went
// untested.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <string_view>

namespace quell::test {
inline bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string_view(ci) == "true";
}
}  // namespace quell::test

#define QUELL_SKIP(reason)                                                                         \
  do {                                                                                             \
    const std::string quell_skip_reason_ = (reason);                                               \
    if (::quell::test::under_ci()) GTEST_FAIL() << "a skip under CI=true: " << quell_skip_reason_; \
    GTEST_SKIP() << quell_skip_reason_;                                                            \
  } while (false)
