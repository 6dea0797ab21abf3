// A progress bar on stderr for long jobs, drawn only when stderr is a terminal (so that logs and
// pipes stay clean).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace waverley::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();  // ends the line if anything was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(std::size_t done, std::size_t total);

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace waverley::cli
