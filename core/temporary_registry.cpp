#include "core/temporary_registry.h"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace sphereflake {
namespace {

// A signal handler may only call async-signal-safe functions (unlink, _exit) and read
// memory that is complete: each slot's path is written before its flag is set, and the
// flags are lock-free atomics.
constexpr int kSlots = 256;  // compare writes at most three files per backend, plus JSON
char g_paths[kSlots][PATH_MAX];
std::atomic<bool> g_used[kSlots];
std::mutex g_table_mutex;  // between threads that register; never taken by the handler
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void remove_and_exit(int signal_number) {
    for (int i = 0; i < kSlots; ++i)
        if (g_used[i].load()) ::unlink(g_paths[i]);
    ::_exit(128 + signal_number);
}

}  // namespace

void remove_temporaries_on_signals() {
    for (int signal_number : {SIGINT, SIGTERM}) {
        struct sigaction previous {};
        ::sigaction(signal_number, nullptr, &previous);
        if (previous.sa_handler == SIG_IGN) continue;
        struct sigaction action {};
        action.sa_handler = remove_and_exit;
        sigemptyset(&action.sa_mask);
        ::sigaction(signal_number, &action, nullptr);
    }
}

int register_temporary(const std::string& path) {
    if (path.size() >= PATH_MAX)
        throw std::runtime_error("temporary path longer than PATH_MAX: '" + path + "'");
    std::lock_guard lock(g_table_mutex);
    for (int i = 0; i < kSlots; ++i) {
        if (g_used[i].load()) continue;
        std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
        g_used[i].store(true);
        return i;
    }
    throw std::runtime_error("more than " + std::to_string(kSlots) + " files in one run");
}

void forget_temporary(int slot) {
    if (slot >= 0 && slot < kSlots) g_used[slot].store(false);
}

}  // namespace sphereflake
