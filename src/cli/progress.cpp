#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace posec::cli {

ProgressBar::ProgressBar(bool quiet) {
  const char* term = std::getenv("TERM");
  enabled_ = !quiet && ::isatty(STDERR_FILENO) == 1 && !(term != nullptr && std::strcmp(term, "dumb") == 0);
  const char* no_color = std::getenv("NO_COLOR");
  color_ = enabled_ && (no_color == nullptr || *no_color == '\0');
}

ProgressBar::~ProgressBar() { clear(); }

void ProgressBar::update(std::size_t done, std::size_t total, const std::string& label) {
  if (!enabled_ || total == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(static_cast<double>(done) / static_cast<double>(total) * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar += std::string(static_cast<std::size_t>(kWidth - filled), '-');
  std::string name = label.size() > 40 ? "…" + label.substr(label.size() - 39) : label;
  std::fprintf(stderr, "\r\033[K%s[%s]%s %zu/%zu %s", color_ ? "\033[32m" : "", bar.c_str(), color_ ? "\033[0m" : "",
               done, total, name.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace posec::cli
