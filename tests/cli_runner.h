#pragma once
// Runs the sphereflake binary as a user would, capturing what it prints.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace sphereflake::test {

struct CliRun {
    int exit_code;
    std::string out, err;
};

std::string read_text(const std::filesystem::path& path);

/// Runs sphereflake in `dir` with `args`, no standard input, both streams captured.
CliRun run_cli(const std::filesystem::path& dir, const std::vector<std::string>& args);

/// Runs sphereflake in `dir` in a child process that first calls `in_child` (to set a
/// resource limit, say); as run_cli() otherwise. Exit code -1 when it died of a signal.
CliRun run_cli_in_child(const std::filesystem::path& dir, const std::vector<std::string>& args,
                        const std::function<void()>& in_child);

/// Like run_cli_in_child() with the file size limit RLIMIT_FSIZE at `bytes` and SIGXFSZ at
/// its default (which ends a process at the write past the limit): the program must turn
/// it into a write error, EFBIG, the way a full disk fails with ENOSPC.
CliRun run_cli_with_file_limit(const std::filesystem::path& dir,
                               const std::vector<std::string>& args, std::size_t bytes);

/// Runs sphereflake in `dir` with its standard output on `stdout_path` (/dev/full, say);
/// `out` stays empty.
CliRun run_cli_with_stdout(const std::filesystem::path& dir,
                           const std::vector<std::string>& args,
                           const std::string& stdout_path);

/// Runs sphereflake as run_cli_in_child() does and sends it `signal_number` after `delay`
/// (or not at all, when it has ended by then). The exit code is 128 + N where a signal N
/// ended it, by its default action or by the program's own handler.
CliRun run_cli_and_signal(const std::filesystem::path& dir,
                          const std::vector<std::string>& args, std::chrono::microseconds delay,
                          int signal_number);

/// Starts sphereflake in `dir` without waiting (output to /dev/null); returns its pid.
pid_t start_cli(const std::filesystem::path& dir, const std::vector<std::string>& args);

/// Waits for `pid`; its exit code, or 128 + the signal that ended it.
int wait_cli(pid_t pid);

/// Files under `dir` (recursively) whose name holds ".tmp": temporaries left behind.
std::vector<std::string> temporaries_in(const std::filesystem::path& dir);

/// Lines in `text` (its newline count).
std::size_t line_count(const std::string& text);

}  // namespace sphereflake::test
