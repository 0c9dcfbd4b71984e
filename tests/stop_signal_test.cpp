// Every way a process can be told to stop, at a random moment of a run: SIGINT, SIGTERM,
// SIGHUP, SIGQUIT, and SIGXFSZ through a file size limit (`ulimit -f`), the program run as
// a child with every signal at its default disposition. The invariants: the run either
// completes (exit 0, every output new and complete) or changes nothing (exit 128 + N for a
// signal, 3 for the size limit, every old file as it was), and no temporary survives.
//
// Seeded: SPHEREFLAKE_SIGNAL_SEED=N reruns one sequence, SPHEREFLAKE_SIGNAL_RUNS=N sets the
// runs per signal (the resolution of issue 17 measured 100); a failure prints seed and run.

#include <signal.h>
#include <string.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/image_io.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// One command and the files it replaces: each must end either as it was or complete.
struct Job {
    std::vector<std::string> args;
    std::vector<std::string> pictures;  ///< images of `side` x `side`
    std::vector<std::string> texts;     ///< JSON files
    int side = 0;
};

const Job kRender{{"render", "--level", "4", "--size", "96", "-o", "keep.png", "--stats",
                   "keep.json", "--quiet"},
                  {"keep.png"},
                  {"keep.json"},
                  96};
const Job kCompare{
    {"compare", "--level", "3", "--size", "64", "--backends", "skiparray,skiparray-2005",
     "--out-dir", "out", "--json", "keep.json", "--quiet"},
    {"out/skiparray.png", "out/skiparray-2005.png"},
    {"keep.json"},
    64};

int env_or(const char* name, int fallback) {
    const char* text = std::getenv(name);
    return text ? std::atoi(text) : fallback;
}

class StopSignals : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::make_temp_dir();
        fs::create_directory(dir_ / "out");
    }
    void TearDown() override { fs::remove_all(dir_); }

    void plant(const Job& job) {
        for (const auto& names : {job.pictures, job.texts})
            for (const std::string& name : names) std::ofstream(dir_ / name) << "old " << name;
    }
    bool all_old(const Job& job) {
        for (const auto& names : {job.pictures, job.texts})
            for (const std::string& name : names)
                if (test::read_text(dir_ / name) != "old " + name) return false;
        return true;
    }
    bool all_new(const Job& job) {
        for (const std::string& name : job.pictures) {
            try {
                verify_image_file((dir_ / name).string(), job.side, job.side);
            } catch (const std::exception&) {
                return false;
            }
        }
        for (const std::string& name : job.texts) {
            const std::string text = test::read_text(dir_ / name);
            if (text.empty() || text.front() != '{' || text.back() != '\n') return false;
        }
        return true;
    }
    /// How long `job` takes undisturbed, so that the delays cover its whole life.
    Clock::duration duration_of(const Job& job) {
        plant(job);
        const auto start = Clock::now();
        const test::CliRun run = test::run_cli_in_child(dir_, job.args, [] {});
        EXPECT_EQ(run.exit_code, 0) << run.err;
        return Clock::now() - start;
    }
    /// The largest file `job` writes, after a complete run.
    std::size_t largest_output(const Job& job) {
        duration_of(job);
        std::size_t largest = 0;
        for (const auto& names : {job.pictures, job.texts})
            for (const std::string& name : names)
                largest = std::max<std::size_t>(largest, fs::file_size(dir_ / name));
        return largest;
    }

    fs::path dir_;
};

TEST_F(StopSignals, ARandomSignalChangesAllOrNothingAndLeavesNoTemporary) {
    const std::uint64_t seed =
        static_cast<std::uint64_t>(env_or("SPHEREFLAKE_SIGNAL_SEED", 17));
    const int runs = env_or("SPHEREFLAKE_SIGNAL_RUNS", 6);
    std::mt19937_64 random(seed);
    for (const Job* job : {&kRender, &kCompare}) {
        const auto span =
            std::chrono::duration_cast<std::chrono::microseconds>(duration_of(*job) * 11 / 10);
        for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
            int stopped = 0;
            for (int run = 0; run < runs; ++run) {
                plant(*job);
                const std::chrono::microseconds delay(
                    std::uniform_int_distribution<std::int64_t>(0, span.count())(random));
                const test::CliRun result =
                    test::run_cli_and_signal(dir_, job->args, delay, signal_number);
                const std::string what = job->args.front() + ", " + strsignal(signal_number) +
                                         " after " + std::to_string(delay.count()) +
                                         " us, seed " + std::to_string(seed) + " run " +
                                         std::to_string(run) + ": exit " +
                                         std::to_string(result.exit_code) + " " + result.err;
                if (result.exit_code == 0) {
                    EXPECT_TRUE(all_new(*job)) << what;
                } else {
                    EXPECT_EQ(result.exit_code, 128 + signal_number) << what;
                    EXPECT_TRUE(all_old(*job)) << what;
                    ++stopped;
                }
                EXPECT_EQ(test::temporaries_in(dir_), std::vector<std::string>{}) << what;
                if (HasFailure()) return;
            }
            std::printf("%s, %s: %d of %d runs stopped\n", job->args.front().c_str(),
                        strsignal(signal_number), stopped, runs);
        }
    }
}

TEST_F(StopSignals, AFileSizeLimitIsAWriteErrorThatChangesNothing) {
    const std::uint64_t seed =
        static_cast<std::uint64_t>(env_or("SPHEREFLAKE_SIGNAL_SEED", 17));
    const int runs = env_or("SPHEREFLAKE_SIGNAL_RUNS", 6);
    std::mt19937_64 random(seed);
    for (const Job* job : {&kRender, &kCompare}) {
        // Limits from 256 bytes (room for the one-line message on stderr, which the limit binds
        // too) to twice the largest file the job writes: about half the runs fit.
        const std::size_t largest = largest_output(*job);
        int refused = 0;
        for (int run = 0; run < runs; ++run) {
            plant(*job);
            const std::size_t limit =
                std::uniform_int_distribution<std::size_t>(256, 2 * largest)(random);
            const test::CliRun result = test::run_cli_with_file_limit(dir_, job->args, limit);
            const std::string what = job->args.front() + ", ulimit -f " +
                                     std::to_string(limit) + " bytes: exit " +
                                     std::to_string(result.exit_code) + " " + result.err;
            if (result.exit_code == 0) {
                EXPECT_TRUE(all_new(*job)) << what;
            } else {
                EXPECT_EQ(result.exit_code, 3) << what;  // not 153, SIGXFSZ's own end
                EXPECT_EQ(test::line_count(result.err), 1u) << what;
                EXPECT_NE(result.err.find("File too large"), std::string::npos) << what;
                EXPECT_TRUE(all_old(*job)) << what;
                ++refused;
            }
            EXPECT_EQ(test::temporaries_in(dir_), std::vector<std::string>{}) << what;
            if (HasFailure()) return;
        }
        std::printf("%s under a file size limit: %d of %d runs refused\n",
                    job->args.front().c_str(), refused, runs);
    }
}

}  // namespace
}  // namespace sphereflake
