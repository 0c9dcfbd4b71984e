#pragma once
// The temporary files of a run, in a fixed table a signal handler can read, and what a
// signal that asks the process to stop does to them.
//
// A stop signal (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGALRM, SIGUSR1, SIGUSR2, SIGXCPU,
// SIGVTALRM) removes every registered temporary and ends the process with 128 + the signal
// (130, 143, 129, 131, ...): no old file was touched. From the moment the outputs start to be
// renamed into place, a stop signal is deferred instead: the renames complete (or are all
// undone on an error) and the run ends with its own exit code, so that an exit of 128 + N
// always means "every old file is as it was". SIGXFSZ (a write past `ulimit -f`) is
// ignored, so that such a write fails with EFBIG and is reported like a full disk; SIGPIPE
// likewise, so that a closed standard output is a write error the exit code reports.

#include <string>

namespace sphereflake {

/// Installs the handlers (a stop signal ignored at start, as under nohup, stays ignored) and
/// ignores SIGXFSZ and SIGPIPE. Call once, early in main.
void handle_stop_signals();

/// Called before the first output is renamed into place: stop signals are deferred from now
/// on. Does not return when a stop signal is already removing the temporaries (the process
/// is about to end with 128 + N, and nothing may be renamed).
void defer_stop_signals();

/// The stop signal that arrived while deferred, or 0.
int deferred_stop_signal();

/// Records `path` (absolute or relative to the unchanged working directory) so that a signal
/// removes it; returns its slot. Throws std::runtime_error when the table is full or the
/// path longer than PATH_MAX.
int register_temporary(const std::string& path);

/// Forgets a slot (after the file was renamed into place or removed).
void forget_temporary(int slot);

}  // namespace sphereflake
