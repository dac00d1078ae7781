#include "quell/app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace quell::app {

namespace {
constexpr int kWidth = 28;
}

ProgressBar& ProgressBar::terminal() {
  static ProgressBar bar(stderr, [] {
    const char* term = std::getenv("TERM");
    return isatty(STDERR_FILENO) == 1 && (term == nullptr || std::strcmp(term, "dumb") != 0);
  }());
  return bar;
}

std::string ProgressBar::render(const std::string& label, uint32_t done, uint32_t total, int width) {
  const double fraction = total == 0 ? 1.0 : std::min(1.0, static_cast<double>(done) / total);
  const int marks = static_cast<int>(fraction * width);
  std::string text = label + " [" + std::string(static_cast<std::size_t>(marks), '#') +
                     std::string(static_cast<std::size_t>(width - marks), '.') + "] ";
  char tail[48];
  std::snprintf(tail, sizeof tail, "%3d%%  %u/%u ticks", static_cast<int>(fraction * 100), done, total);
  return text + tail;
}

void ProgressBar::show(const std::string& label, uint32_t done, uint32_t total) {
  if (!enabled_) return;
  const int percent = total == 0 ? 100 : static_cast<int>(100.0 * done / total);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  std::fprintf(out_, "\r%s\033[K", render(label, done, total, kWidth).c_str());
  std::fflush(out_);
  shown_ = true;
}

void ProgressBar::clear() {
  last_percent_ = -1;
  if (!enabled_ || !shown_) return;
  std::fputs("\r\033[K", out_);
  std::fflush(out_);
  shown_ = false;
}

}  // namespace quell::app
