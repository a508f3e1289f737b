// A one-line progress bar on stderr: percentage, samples per second, ETA.
#pragma once

#include <chrono>
#include <cstdint>

namespace fsdiff::cli {

class ProgressBar {
  public:
    ProgressBar();
    /// done/total pixel samples. Redraws at most every 100 ms, and always at done == total.
    void update(std::uint64_t done, std::uint64_t total);
    /// Ends the line.
    void finish();

  private:
    std::chrono::steady_clock::time_point start_, last_draw_;
    bool drawn_ = false;
};

}  // namespace fsdiff::cli
