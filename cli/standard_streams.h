#pragma once
// What the program prints is part of its result: a gate's verdict lost on a full disk or a
// closed pipe must not look like success.

namespace sphereflake::cli {

/// Flushes standard output and standard error and returns `code`, or kExitRuntime when
/// either could not be written (with one line on standard error saying so, where it still
/// works, and the code it replaces).
int with_streams_checked(int code);

}  // namespace sphereflake::cli
