// Random argument lists against the real binary, as careless scripts write them: leading
// zeros, empty values, options given twice, and now and then a stop signal at a random
// moment. The invariants: exit code 0-3 (no crash, no hang; 128 + N only for the signal N
// that was sent), at most two stderr lines on bad input, no existing file changed unless the
// run succeeded, no temporary file left.
//
// Seeded: SPHEREFLAKE_FUZZ_SEED=N reruns one sequence, SPHEREFLAKE_FUZZ_RUNS=N sets its
// length; a failure prints the seed, the run and its arguments.

#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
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

using Pool = std::vector<std::string>;

// Values a script might pass, good and bad. Levels and sizes stay small so that every run
// takes a fraction of a second.
// Leading zeros are decimal ("016" is 16, "02" is 2); signs, spaces, hex and exponents are
// refused.
const Pool kLevels = {"1", "2", "3", "02", "0", "12", "x", "", "-1", "2.5", "010", "+2", "2 "};
const Pool kSizes = {"8",   "16", "24", "16x8",  "016",  "0",
                     "big", "",   "8x", "65537", "0x10", "1e1"};
const Pool kSpp = {"1", "4", "16", "016", "04", "2", "x", "", "-0", "014"};
const Pool kThreads = {"1", "2", "0", "01", "-1", "many", "", "010", "0x2", " 1"};
const Pool kBackends = {"skiparray",
                        "skiparray-2005",
                        "embree-user",
                        "embree-spheres",
                        "bruteforce",
                        "nope",
                        "embree-user:quality=high",
                        "embree-user:bogus",
                        "skiparray:x",
                        "",
                        "skiparray:isa=sse2,isa=sse2",
                        "skiparray:isa=sse2,",
                        "embree-user:,compact",
                        "embree-user:compact,compact"};
const Pool kBackendLists = {"skiparray,skiparray-2005",
                            "skiparray,nope",
                            "embree-user:quality=high,compact",
                            "skiparray,skiparray",
                            "",
                            "bruteforce,skiparray"};
const Pool kImages = {"out.png",
                      "keep.png",
                      "out.exr",
                      "out.tif",
                      "out.ppm",
                      "out.pgm",
                      "fifo",
                      "link.png",
                      "sub",
                      "sub/",
                      "ro.png",
                      "null.png",
                      "nodir/x.png",
                      "",
                      "keep.json",
                      "out.bmp",
                      "sub/o.png",
                      std::string(251, 'l') + ".png",
                      std::string(300, 'l') + ".png"};
const Pool kJson = {"s.json",       "keep.json", "keep.png",     "fifo",
                    "null.png",     "ro.json",   "nodir/s.json", "",
                    "/proc/s.json", "link.json", "sub"};
const Pool kInputs = {"keep.png", "other.png",   "",          "fifo",      "/dev/zero",
                      "sub",      "missing.png", "trunc.png", "keep.json", "grey16.png",
                      "rgb.png",  "null.png"};
const Pool kTolerances = {"0",   "0.1", "1",    "nan",  "-1", "2",   "x",
                          "inf", "",    "1e-3", "00.1", "-0", "0x1", " 0.1"};
const Pool kPercents = {"0", "1", "100", "nan", "-5", "101", "x", "", "050", "1e1"};
const Pool kDirs = {"cmp", "sub", "keep.png", "fifo", "nodir/deeper", "", "ro.png"};

/// The fixture's files; every one must be unchanged after a run that did not exit 0.
const std::vector<std::string> kPrecious = {"keep.png",  "keep.json", "ro.png",     "ro.json",
                                            "other.png", "trunc.png", "grey16.png", "rgb.png"};

class CliFuzz : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::make_temp_dir();
        Image image(16, 16);
        for (std::size_t i = 0; i < image.mean.size(); ++i) image.mean[i] = double(i) / 256;
        write_image(image, (dir_ / "keep.png").string());
        image.mean[7] = 0.9;
        write_image(image, (dir_ / "other.png").string());
        write_image(image, (dir_ / "rgb.ppm").string());
        fs::rename(dir_ / "rgb.ppm", dir_ / "rgb.png");  // PPM bytes under a PNG name
        write_image(image, (dir_ / "grey16.tif").string());
        fs::rename(dir_ / "grey16.tif", dir_ / "grey16.png");
        const std::string png = test::read_text(dir_ / "keep.png");
        std::ofstream(dir_ / "trunc.png", std::ios::binary) << png.substr(0, png.size() / 2);
        std::ofstream(dir_ / "keep.json") << "{\"precious\": true}\n";
        for (const char* ro : {"ro.png", "ro.json"}) {
            std::ofstream(dir_ / ro) << "read-only";
            fs::permissions(dir_ / ro, fs::perms::owner_read);
        }
        ::mkfifo((dir_ / "fifo").c_str(), 0644);
        ::mknod((dir_ / "null.png").c_str(), S_IFCHR | 0666, makedev(1, 3));  // root only
        fs::create_symlink("keep.png", dir_ / "link.png");
        fs::create_symlink("keep.json", dir_ / "link.json");
        fs::create_directory(dir_ / "sub");
        for (const std::string& name : kPrecious) saved_[name] = test::read_text(dir_ / name);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path dir_;
    std::map<std::string, std::string> saved_;
};

struct Generator {
    std::mt19937_64 random;
    /// Any value of `pool`; three times in four one of its first `good` (valid) values, so
    /// that runs get past the checks often enough to write files.
    const std::string& pick(const Pool& pool, std::size_t good = 0) {
        const std::size_t end = good && chance(0.75) ? good : pool.size();
        return pool[std::uniform_int_distribution<std::size_t>(0, end - 1)(random)];
    }
    bool chance(double p) { return std::bernoulli_distribution(p)(random); }
    int pick_signal() {
        const int signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
        return signals[std::uniform_int_distribution<int>(0, 3)(random)];
    }

    std::vector<std::string> arguments() {
        std::vector<std::string> args;
        const auto option = [&](const std::string& flag, const Pool& values, std::size_t good) {
            args.push_back(flag);
            if (!chance(0.03)) args.push_back(pick(values, good));  // now and then a flag alone
        };
        const int kind = std::uniform_int_distribution<int>(0, 19)(random);
        if (kind < 10) {
            args = {"render", "--level", pick(kLevels, 3), "--size", pick(kSizes, 4)};
            for (int n = std::uniform_int_distribution<int>(0, 5)(random); n > 0; --n) {
                switch (std::uniform_int_distribution<int>(0, 6)(random)) {
                    case 0:
                        option("--spp", kSpp, 3);
                        break;
                    case 1:
                        option("--threads", kThreads, 3);
                        break;
                    case 2:
                        option("--backend", kBackends, 5);
                        break;
                    case 3:
                    case 4:
                        option("-o", kImages, 6);
                        break;
                    case 5:
                        option("--stats", kJson, 2);
                        break;
                    default:
                        args.push_back("--quiet");
                }
            }
        } else if (kind < 15) {
            args = {"diff"};
            for (int n = std::uniform_int_distribution<int>(0, 2)(random); n > 0; --n)
                args.push_back(pick(kInputs, 2));
            for (int n = std::uniform_int_distribution<int>(0, 4)(random); n > 0; --n) {
                switch (std::uniform_int_distribution<int>(0, 6)(random)) {
                    case 0:
                        option("--fail", kTolerances, 3);
                        break;
                    case 1:
                        option("--fail-percent", kPercents, 3);
                        break;
                    case 2:
                        option("--warn", kTolerances, 3);
                        break;
                    case 3:
                        option("--warn-percent", kPercents, 3);
                        break;
                    case 4:
                        option("--hard-fail", kTolerances, 3);
                        break;
                    case 5:
                        option("-o", kImages, 6);
                        break;
                    default:
                        args.push_back("--od");
                }
            }
        } else if (kind < 18) {
            // Always a small level and size: compare's defaults render every backend at 1024^2.
            args = {"compare", "--level", pick({"1", "2", "3", "0"}), "--size",
                    pick({"8", "16"})};
            for (int n = std::uniform_int_distribution<int>(0, 4)(random); n > 0; --n) {
                switch (std::uniform_int_distribution<int>(0, 6)(random)) {
                    case 0:
                        option("--backends", kBackendLists, 1);
                        break;
                    case 1:
                        option("--backend", kBackends, 4);
                        break;
                    case 2:
                        option("--out-dir", kDirs, 2);
                        break;
                    case 3:
                        option("--json", kJson, 2);
                        break;
                    case 4:
                        option("--fail", kTolerances, 3);
                        break;
                    case 5:
                        option("--fail-percent", kPercents, 3);
                        break;
                    default:
                        args.push_back("--quiet");
                }
            }
            // Without a list, every backend runs, the slow oracles too: name two most times.
            if (chance(0.8))
                args.insert(args.end(), {"--backends", "skiparray,skiparray-2005"});
        } else {
            args = {pick({"info", "backends", "paint", "", "--version", "render"}),
                    pick({"--level", "9", "", "--help", "-o"})};
        }
        if (chance(0.05)) args.push_back(pick({"--frobnicate", "-", "--", "extra"}));
        // Now and then an option given twice, as a script that appends to a base command.
        if (chance(0.05) && args.size() >= 3 && args[args.size() - 2].rfind("--", 0) == 0)
            args.insert(args.end(), {args[args.size() - 2], args.back()});
        return args;
    }
};

TEST_F(CliFuzz, RandomArgumentListsKeepTheInvariants) {
    const char* seed_text = std::getenv("SPHEREFLAKE_FUZZ_SEED");
    const char* runs_text = std::getenv("SPHEREFLAKE_FUZZ_RUNS");
    const std::uint64_t seed = seed_text ? std::strtoull(seed_text, nullptr, 10) : 20261214;
    const int runs = runs_text ? std::atoi(runs_text) : 200;
    Generator generate{std::mt19937_64(seed)};
    int exit_counts[4] = {};
    int stopped = 0;
    for (int run = 0; run < runs; ++run) {
        const std::vector<std::string> args = generate.arguments();
        std::string what =
            "seed " + std::to_string(seed) + ", run " + std::to_string(run) + ":";
        for (const std::string& a : args)
            what += " '" + (a.size() > 40 ? a.substr(0, 12) + "..." : a) + "'";

        // One run in ten is told to stop at a random moment of its life.
        int signal_number = 0;
        test::CliRun result;
        if (generate.chance(0.1)) {
            signal_number = generate.pick_signal();
            const std::chrono::microseconds delay(
                std::uniform_int_distribution<int>(0, 800000)(generate.random));
            what += " (" + std::string(strsignal(signal_number)) + " after " +
                    std::to_string(delay.count()) + " us)";
            result = test::run_cli_and_signal(dir_, args, delay, signal_number);
        } else {
            result = test::run_cli_in_child(dir_, args, [] {
                ::alarm(60);  // a hang (reading a FIFO, say) ends as SIGALRM, not stuck
            });
        }
        if (signal_number && result.exit_code == 128 + signal_number) {
            ++stopped;
        } else {
            ASSERT_TRUE(result.exit_code >= 0 && result.exit_code <= 3)
                << what << "\nexit " << result.exit_code << "\n"
                << result.err;
            ++exit_counts[result.exit_code];
        }
        if (result.exit_code == 2) {
            EXPECT_LE(test::line_count(result.err), 2u) << what << "\n" << result.err;
        }
        for (const auto& [name, bytes] : saved_) {
            const std::string now = test::read_text(dir_ / name);
            if (result.exit_code != 0) {
                EXPECT_EQ(now, bytes) << what << ": " << name << " changed";
            }
            if (now != bytes) {  // a successful run replaced it: put it back for the next one
                fs::permissions(dir_ / name, fs::perms::owner_all);
                fs::remove(dir_ / name);
                std::ofstream(dir_ / name, std::ios::binary) << bytes;
                if (name.rfind("ro.", 0) == 0)
                    fs::permissions(dir_ / name, fs::perms::owner_read);
            }
        }
        EXPECT_TRUE(fs::is_fifo(dir_ / "fifo")) << what;
        EXPECT_TRUE(fs::is_symlink(dir_ / "link.png")) << what;
        const std::vector<std::string> left = test::temporaries_in(dir_);
        EXPECT_TRUE(left.empty()) << what << ": left " << left.front();
        if (HasFailure()) break;  // one failing run is enough to read
    }
    std::printf(
        "fuzz seed %llu, %d runs: exit 0 x%d, 1 x%d, 2 x%d, 3 x%d, stopped by a signal "
        "x%d\n",
        static_cast<unsigned long long>(seed), runs, exit_counts[0], exit_counts[1],
        exit_counts[2], exit_counts[3], stopped);
}

}  // namespace
}  // namespace sphereflake
