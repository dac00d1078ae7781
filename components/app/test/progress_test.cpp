#include "quell/app/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace quell::app {
namespace {

TEST(ProgressBar, RendersTheShareOfTicksDone) {
  EXPECT_EQ(ProgressBar::render("run   3 list", 0, 100, 10), "run   3 list [..........]   0%  0/100 ticks");
  EXPECT_EQ(ProgressBar::render("run   3 list", 50, 100, 10), "run   3 list [#####.....]  50%  50/100 ticks");
  EXPECT_EQ(ProgressBar::render("run   3 list", 100, 100, 10), "run   3 list [##########] 100%  100/100 ticks");
  EXPECT_EQ(ProgressBar::render("x", 7, 0, 4), "x [####] 100%  7/0 ticks") << "no ticks: done";
}

TEST(ProgressBar, DrawsOnlyWhenEnabledAndErasesItself) {
  char buffer[512] = {};
  std::FILE* out = fmemopen(buffer, sizeof buffer, "w");
  ASSERT_NE(out, nullptr);
  ProgressBar off(out, false);
  off.show("run", 1, 2);
  off.clear();
  std::fflush(out);
  EXPECT_EQ(std::string(buffer), "");
  ProgressBar on(out, true);
  on.show("run", 1, 2);
  on.show("run", 1, 2);  // unchanged: not redrawn
  on.clear();
  std::fclose(out);
  const std::string text(buffer);
  EXPECT_EQ(text.find("run ["), 1u) << text;
  EXPECT_EQ(text.find("run [", 2), std::string::npos) << "drawn once: " << text;
  EXPECT_EQ(text.substr(text.size() - 4), "\r\033[K") << "erased at the end";
}

}  // namespace
}  // namespace quell::app
