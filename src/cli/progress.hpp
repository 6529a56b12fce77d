// A progress bar on standard error, drawn only when it is a terminal and --quiet is not given, so
// that nothing of it reaches a pipe or a log file.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace posec::cli {

class ProgressBar {
 public:
  explicit ProgressBar(bool quiet);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  [[nodiscard]] bool enabled() const { return enabled_; }
  // Redraws at most ten times a second (always for the last step).
  void update(std::size_t done, std::size_t total, const std::string& label);
  // Clears the bar, so that a message can be printed on a clean line.
  void clear();

 private:
  bool enabled_ = false;
  bool color_ = false;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace posec::cli
