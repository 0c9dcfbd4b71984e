#pragma once
// The temporary files of a run, in a fixed table a signal handler can read: SIGINT and
// SIGTERM remove them, then end the process with 128 + the signal (130, 143).

#include <string>

namespace sphereflake {

/// Installs the SIGINT and SIGTERM handlers (not where the signal was ignored at start, as
/// under nohup). Call once, early in main.
void remove_temporaries_on_signals();

/// Records `path` (absolute or relative to the unchanged working directory) so that a signal
/// removes it; returns its slot. Throws std::runtime_error when the table is full or the
/// path longer than PATH_MAX.
int register_temporary(const std::string& path);

/// Forgets a slot (after the file was renamed into place or removed).
void forget_temporary(int slot);

}  // namespace sphereflake
