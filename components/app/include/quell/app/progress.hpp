// The bar a launch shows on a terminal while a trial runs:
//   run   7 list     [##############..............]  50%  1500/3001 ticks
// drawn on stderr over one line and erased before the run's own line is printed. Off when
// stderr is no terminal (logs, pipes, CI) or TERM is dumb.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace quell::app {

class ProgressBar {
 public:
  // The bar for this process's stderr.
  static ProgressBar& terminal();

  explicit ProgressBar(std::FILE* out, bool enabled) : out_(out), enabled_(enabled) {}

  // Shows `done` of `total` ticks; redraws only when the bar would change.
  void show(const std::string& label, uint32_t done, uint32_t total);
  // Erases the bar (before a line is printed).
  void clear();

  // The bar's text for `width` marks (pure: what show() draws).
  static std::string render(const std::string& label, uint32_t done, uint32_t total, int width);

 private:
  std::FILE* out_;
  bool enabled_;
  bool shown_ = false;
  int last_percent_ = -1;
};

}  // namespace quell::app
