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

// A signal handler may only call async-signal-safe functions (unlink, pause, _exit) and read
// memory that is complete: each slot's path is written before its flag is set, and the
// flags are lock-free atomics.
constexpr int kSlots = 256;  // compare writes at most five files per backend, plus JSON
char g_paths[kSlots][PATH_MAX];
std::atomic<bool> g_used[kSlots];
std::mutex g_table_mutex;  // between threads that register; never taken by the handler
static_assert(std::atomic<bool>::is_always_lock_free);

/// Who owns the outputs: the run, a handler removing them, or the renames.
enum State : int { kRunning, kStopping, kRenaming };
std::atomic<int> g_state{kRunning};
std::atomic<int> g_deferred{0};
static_assert(std::atomic<int>::is_always_lock_free);

constexpr int kStopSignals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT,  SIGALRM,
                                SIGUSR1, SIGUSR2, SIGXCPU, SIGVTALRM};

extern "C" void on_stop_signal(int signal_number) {
    int state = kRunning;
    if (g_state.compare_exchange_strong(state, kStopping)) {
        for (int i = 0; i < kSlots; ++i)
            if (g_used[i].load()) ::unlink(g_paths[i]);
        ::_exit(128 + signal_number);
    }
    if (state == kRenaming) {
        g_deferred.store(signal_number);
        return;
    }
    // Another thread's handler is removing the temporaries and will end the process.
    for (;;) ::pause();
}

}  // namespace

void handle_stop_signals() {
    for (int signal_number : kStopSignals) {
        struct sigaction previous {};
        ::sigaction(signal_number, nullptr, &previous);
        if (previous.sa_handler == SIG_IGN) continue;
        struct sigaction action {};
        action.sa_handler = on_stop_signal;
        sigemptyset(&action.sa_mask);
        for (int other : kStopSignals) sigaddset(&action.sa_mask, other);
        action.sa_flags = SA_RESTART;
        ::sigaction(signal_number, &action, nullptr);
    }
    ::signal(SIGXFSZ, SIG_IGN);
    ::signal(SIGPIPE, SIG_IGN);
}

void defer_stop_signals() {
    int state = kRunning;
    if (g_state.compare_exchange_strong(state, kRenaming) || state == kRenaming) return;
    for (;;) ::pause();  // a handler owns the temporaries and is ending the process
}

int deferred_stop_signal() {
    return g_deferred.load();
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
