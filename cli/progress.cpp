#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace sphereflake::cli {

TerminalProgress::TerminalProgress() : active_(::isatty(STDERR_FILENO) == 1) {}

void TerminalProgress::show(const std::string& line) {
    std::fprintf(stderr, "\r%-*s", static_cast<int>(std::max(shown_, line.size())),
                 line.c_str());
    std::fflush(stderr);
    shown_ = line.size();
}

void TerminalProgress::stage(const std::string& text) {
    if (!active_) return;
    std::lock_guard lock(mutex_);
    stage_ = text;
    show(text);
}

void TerminalProgress::label(const std::string& text) {
    std::lock_guard lock(mutex_);
    stage_ = text;
}

void TerminalProgress::rendered(std::uint64_t done, std::uint64_t total) {
    if (!active_) return;
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    char percent[32];
    std::snprintf(percent, sizeof percent, "rendering %5.1f%%",
                  100.0 * double(done) / double(total ? total : 1));
    show(stage_.empty() ? percent : stage_ + ": " + percent);
}

void TerminalProgress::clear() {
    if (!active_) return;
    std::lock_guard lock(mutex_);
    if (shown_ == 0) return;
    std::fprintf(stderr, "\r%*s\r", static_cast<int>(shown_), "");
    std::fflush(stderr);
    shown_ = 0;
}

}  // namespace sphereflake::cli
