#include "cli/progress.h"

#include <cstdio>
#include <string>

namespace fsdiff::cli {

namespace {
std::string format_duration(double seconds) {
    if (!(seconds >= 0.0) || seconds > 359999.0)
        return "--:--";
    const int s = static_cast<int>(seconds + 0.5);
    char buf[32];
    if (s >= 3600)
        std::snprintf(buf, sizeof buf, "%d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
    else
        std::snprintf(buf, sizeof buf, "%02d:%02d", s / 60, s % 60);
    return buf;
}
}  // namespace

ProgressBar::ProgressBar() : start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

void ProgressBar::update(std::uint64_t done, std::uint64_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && drawn_ && now - last_draw_ < std::chrono::milliseconds(100))
        return;
    last_draw_ = now;
    drawn_ = true;
    const double fraction =
        total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : -1.0;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '=');
    if (filled < kWidth)
        bar += '>' + std::string(static_cast<std::size_t>(kWidth - filled - 1), ' ');
    std::fprintf(stderr, "\r[%s] %3d%%  %.2f Msamples/s  elapsed %s  ETA %s ", bar.c_str(),
                 static_cast<int>(fraction * 100.0), rate * 1e-6, format_duration(elapsed).c_str(),
                 format_duration(eta).c_str());
    std::fflush(stderr);
}

void ProgressBar::finish() {
    if (drawn_)
        std::fputc('\n', stderr);
}

}  // namespace fsdiff::cli
