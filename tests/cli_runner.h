#pragma once
// Runs the sphereflake binary as a user would, capturing what it prints.

#include <filesystem>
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

/// Lines in `text` (its newline count).
std::size_t line_count(const std::string& text);

}  // namespace sphereflake::test
