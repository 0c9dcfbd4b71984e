#pragma once
// One stderr line rewritten in place while a command works, shown only on a terminal:
// which backend is building or rendering, and how far the render got.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace sphereflake::cli {

class TerminalProgress {
  public:
    TerminalProgress();  ///< active when stderr is a terminal
    ~TerminalProgress() { clear(); }

    /// "embree-user: building level 9".
    void stage(const std::string& text);
    /// Sets what rendered() prints before its percentage, printing nothing yet.
    void label(const std::string& text);
    /// "<label>: rendering 45.3%", at most ten times a second; safe from any thread.
    void rendered(std::uint64_t done, std::uint64_t total);
    /// Removes the line.
    void clear();
    bool active() const { return active_; }

  private:
    void show(const std::string& line);
    bool active_;
    std::mutex mutex_;
    std::string stage_;
    std::size_t shown_ = 0;  ///< length of the line on screen
    std::chrono::steady_clock::time_point last_{};
};

}  // namespace sphereflake::cli
