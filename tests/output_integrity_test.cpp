// Nothing lost, nothing clobbered: every output of every command under full disks (a file
// size limit), injected writer failures, special files, links, read-only files, names
// given twice, long names and signals.

#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/image_io.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::line_count;
using test::read_text;
using test::run_cli;

class OutputIntegrity : public testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::make_temp_dir();
        // Noise, so that no compressed file of it (or of its difference) is small.
        Image image(64, 64);
        std::uint32_t state = 12345;
        for (double& m : image.mean) {
            state = state * 1664525u + 1013904223u;
            m = double(state >> 8) / double(1u << 24);
        }
        write_image(image, (dir_ / "golden.png").string());
        write_image(image, (dir_ / "same.png").string());
        // One 8-bit step up at random pixels: a noisy difference picture too.
        for (double& m : image.mean) {
            state = state * 1664525u + 1013904223u;
            if (state >> 31) m = std::min(m + 1.0 / 256, 0.999);
        }
        write_image(image, (dir_ / "new.png").string());
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// A file whose bytes the test checks afterwards.
    void precious(const std::string& name) {
        std::ofstream(dir_ / name) << "precious " << name;
    }
    void expect_precious(const std::string& name, const std::string& context) {
        EXPECT_EQ(read_text(dir_ / name), "precious " + name) << context;
    }
    void expect_no_temporaries(const std::string& context) {
        EXPECT_EQ(test::temporaries_in(dir_), std::vector<std::string>{}) << context;
    }
    fs::path dir_;
};

const std::vector<std::string> kRender = {"render", "--level", "3", "--size", "64", "--quiet"};

std::vector<std::string> with(std::vector<std::string> base,
                              const std::vector<std::string>& more) {
    base.insert(base.end(), more.begin(), more.end());
    return base;
}

// --- One write path: failures in the library's writer are caught before any rename ------

TEST_F(OutputIntegrity, InjectedWriterFailureLeavesTargetAndNoTemporary) {
    precious("keep.txt");
    const std::string target = (dir_ / "keep.txt").string();
    EXPECT_THROW(replace_file(target,
                              [](const std::string& temporary) {
                                  std::ofstream(temporary) << "half";
                                  throw std::runtime_error("injected");
                              }),
                 OutputWriteError);
    expect_precious("keep.txt", "throwing writer");
    // A writer that reports success after a short write: the check reads it back.
    EXPECT_THROW(
        replace_file(
            target, [](const std::string& temporary) { std::ofstream(temporary) << "x"; },
            [](const std::string&) { throw std::runtime_error("short"); }),
        OutputWriteError);
    // A writer that writes nothing at all, as OpenImageIO did on a full disk.
    EXPECT_THROW(replace_file(target, [](const std::string&) {}), OutputWriteError);
    expect_precious("keep.txt", "silent writers");
    expect_no_temporaries("writer failures");
}

TEST_F(OutputIntegrity, ARenameFailingHalfWayPutsBackTheFilesAlreadyReplaced) {
    precious("first.txt");
    precious("second.txt");
    {
        OutputFiles files;
        files.add("--first", (dir_ / "first.txt").string());
        files.add("--third", (dir_ / "third.txt").string());  // did not exist before
        files.add("--second", (dir_ / "second.txt").string());
        files.write_text((dir_ / "third.txt").string(), "new third");
        files.write_text((dir_ / "first.txt").string(), "new first");
        files.write_text((dir_ / "second.txt").string(), "new second");
        // Between the checks and the commit, the second target becomes a folder with a file.
        fs::remove(dir_ / "second.txt");
        fs::create_directories(dir_ / "second.txt" / "inside");
        EXPECT_THROW(files.commit(), OutputWriteError);
    }  // the temporaries are removed with `files`
    expect_precious("first.txt", "rolled back");
    EXPECT_FALSE(fs::exists(dir_ / "third.txt"));
    EXPECT_TRUE(fs::is_directory(dir_ / "second.txt"));
    expect_no_temporaries("rolled back");
}

TEST_F(OutputIntegrity, TruncatedImageFailsTheReadBack) {
    const std::string golden = (dir_ / "golden.png").string();
    const std::string bytes = read_text(golden);
    std::ofstream(dir_ / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    EXPECT_NO_THROW(verify_image_file(golden, 64, 64));
    EXPECT_THROW(verify_image_file((dir_ / "cut.png").string(), 64, 64), std::runtime_error);
    EXPECT_THROW(verify_image_file(golden, 32, 64), std::runtime_error);
}

// --- A full disk: RLIMIT_FSIZE makes every write past the limit fail with EFBIG ----------

TEST_F(OutputIntegrity, FullDiskIsExitThreeWithEveryOldFileIntact) {
    const struct {
        std::vector<std::string> args;
        std::vector<std::string> kept;
    } cases[] = {
        {with(kRender, {"-o", "keep.png"}), {"keep.png"}},
        {with(kRender, {"-o", "keep.pgm"}), {"keep.pgm"}},
        {with(kRender, {"-o", "keep.ppm"}), {"keep.ppm"}},
        {with(kRender, {"-o", "keep.exr"}), {"keep.exr"}},
        {with(kRender, {"-o", "keep.tif"}), {"keep.tif"}},
        {with(kRender, {"-o", "keep.png", "--stats", "keep.json"}), {"keep.png", "keep.json"}},
        {{"diff", "golden.png", "new.png", "-o", "keep.png"}, {"keep.png"}},
        {{"diff", "golden.png", "new.png", "-o", "keep.exr"}, {"keep.exr"}},
        {{"compare", "--level", "3", "--size", "64", "--backends", "skiparray,skiparray-2005",
          "--out-dir", "out", "--json", "keep.json", "--quiet"},
         {"keep.json", "out/skiparray.png"}},
    };
    fs::create_directory(dir_ / "out");
    for (const auto& c : cases) {
        for (const std::string& k : c.kept) precious(k);
        std::string what;
        for (const auto& a : c.args) what += a + " ";
        // 300 bytes: the 64x64 pictures (about 1.7 KiB) cannot be written.
        const CliRun run = test::run_cli_with_file_limit(dir_, c.args, 300);
        EXPECT_EQ(run.exit_code, 3) << what << run.err;
        EXPECT_EQ(line_count(run.err), 1u) << what << run.err;
        EXPECT_NE(run.err.find("cannot write"), std::string::npos) << what << run.err;
        for (const std::string& k : c.kept) expect_precious(k, what);
        expect_no_temporaries(what);
    }
}

TEST_F(OutputIntegrity, StatsFailureLeavesTheWrittenPictureUnchanged) {
    precious("keep.png");
    precious("keep.json");
    // An 8x8 picture fits in 300 bytes, the stats JSON (about 400 bytes) does not: the
    // picture was written completely, and still replaces nothing.
    const CliRun run = test::run_cli_with_file_limit(
        dir_,
        {"render", "--level", "2", "--size", "8", "-o", "keep.png", "--stats", "keep.json"},
        300);
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_NE(run.err.find("keep.json"), std::string::npos) << run.err;
    expect_precious("keep.png", "stats failed");
    expect_precious("keep.json", "stats failed");
    expect_no_temporaries("stats failed");
}

// --- Targets refused up front: exit 2, one line naming the path and what it is ----------

TEST_F(OutputIntegrity, SpecialFilesLinksAndReadOnlyFilesAreRefusedForEveryOutput) {
    precious("keep.png");
    precious("keep.json");
    ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0644), 0);
    ASSERT_EQ(::mkfifo((dir_ / "fifo.png").c_str(), 0644), 0);
    fs::create_symlink("keep.png", dir_ / "link.png");
    fs::create_symlink("keep.json", dir_ / "link.json");
    fs::create_directory(dir_ / "folder.png");
    precious("ro.png");
    precious("ro.json");
    fs::permissions(dir_ / "ro.png", fs::perms::owner_read | fs::perms::group_read);
    fs::permissions(dir_ / "ro.json", fs::perms::owner_read | fs::perms::group_read);
    // A character device of our own, so that a bug cannot replace the system's /dev/null.
    const bool have_device =
        ::mknod((dir_ / "null.png").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;

    struct Case {
        std::string flag, target, says;
    };
    std::vector<Case> targets = {
        {"", "fifo.png", "a FIFO"},
        {"", "link.png", "symbolic link"},
        {"", "folder.png", "directory"},
        {"", "ro.png", "read-only"},
    };
    if (have_device) targets.push_back({"", "null.png", "character device"});
    const std::vector<std::pair<std::string, std::vector<std::string>>> outputs = {
        {"-o", with(kRender, {"-o"})},
        {"--stats", with(kRender, {"--stats"})},
        {"-o", {"diff", "golden.png", "same.png", "-o"}},
        {"--json",
         {"compare", "--level", "2", "--size", "8", "--backends", "skiparray", "--json"}},
    };
    for (const auto& [flag, args] : outputs)
        for (const Case& t : targets) {
            std::string target = t.target;
            if (flag == "--stats" || flag == "--json") {
                if (target == "fifo.png") target = "fifo";
                if (target == "link.png") target = "link.json";
                if (target == "ro.png") target = "ro.json";
            }
            const CliRun run = run_cli(dir_, with(args, {target}));
            const std::string what = flag + " " + target;
            EXPECT_EQ(run.exit_code, 2) << what << run.err;
            EXPECT_EQ(line_count(run.err), 1u) << what << run.err;
            EXPECT_NE(run.err.find(flag + ":"), std::string::npos) << what << run.err;
            EXPECT_NE(run.err.find(target), std::string::npos) << what << run.err;
            EXPECT_NE(run.err.find(t.says), std::string::npos) << what << run.err;
        }
    EXPECT_TRUE(fs::is_fifo(dir_ / "fifo.png"));
    EXPECT_TRUE(fs::is_symlink(dir_ / "link.png"));
    if (have_device) {
        EXPECT_TRUE(fs::is_character_file(dir_ / "null.png"));
    }
    for (const char* name : {"keep.png", "keep.json", "ro.png", "ro.json"})
        expect_precious(name, name);
    EXPECT_FALSE(fs::exists(dir_ / "compare")) << "compare made its folder before refusing";
    expect_no_temporaries("special targets");
}

TEST_F(OutputIntegrity, TheSameFileNamedTwiceIsBadInput) {
    precious("same.png");
    for (const auto& args : std::vector<std::vector<std::string>>{
             with(kRender, {"-o", "same.png", "--stats", "same.png"}),
             with(kRender, {"-o", "same.png", "--stats", "./sub/../same.png"}),
             {"compare", "--level", "2", "--size", "8", "--backends", "skiparray", "--json",
              "compare/skiparray.png"},
             {"compare", "--level", "2", "--size", "8", "--backends", "skiparray,skiparray"},
             {"diff", "golden.png", "same.png", "-o", "same.png"},
             {"diff", "same.png", "golden.png", "-o", "./same.png"}}) {
        fs::create_directories(dir_ / "sub");
        const CliRun run = run_cli(dir_, args);
        EXPECT_EQ(run.exit_code, 2) << args.back() << run.err;
        EXPECT_EQ(line_count(run.err), 1u) << run.err;
        expect_precious("same.png", args.back());
    }
    expect_no_temporaries("same file twice");
}

TEST_F(OutputIntegrity, AnUnwritableSecondTargetStopsTheRunBeforeRendering) {
    precious("keep.png");
    for (const std::string& stats : {std::string("/proc/stats.json"), std::string(300, 's')}) {
        const CliRun run = run_cli(dir_, with(kRender, {"-o", "keep.png", "--stats", stats}));
        EXPECT_EQ(run.exit_code, 2) << run.err;
        EXPECT_EQ(line_count(run.err), 1u) << run.err;
        EXPECT_NE(run.err.find("--stats"), std::string::npos) << run.err;
        expect_precious("keep.png", stats);
    }
    const CliRun json = run_cli(dir_, {"compare", "--level", "2", "--size", "8", "--json",
                                       "nodir/x.json", "--out-dir", "out"});
    EXPECT_EQ(json.exit_code, 2) << json.err;
    EXPECT_NE(json.err.find("nodir"), std::string::npos) << json.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
    expect_no_temporaries("unwritable second target");
}

TEST_F(OutputIntegrity, LongNamesWorkUpToTheLimitAndAreRefusedBeyondIt) {
    const std::string longest = std::string(251, 'n') + ".png";  // 255 bytes: allowed
    const CliRun ok = run_cli(
        dir_, with(kRender, {"-o", longest, "--stats", std::string(250, 'j') + ".json"}));
    EXPECT_EQ(ok.exit_code, 0) << ok.err;
    EXPECT_TRUE(fs::exists(dir_ / longest));
    const std::string too_long = std::string(252, 'n') + ".png";  // 256 bytes
    const CliRun refused = run_cli(dir_, with(kRender, {"-o", too_long}));
    EXPECT_EQ(refused.exit_code, 2) << refused.err;
    EXPECT_NE(refused.err.find("256 bytes"), std::string::npos) << refused.err;
    EXPECT_LE(fs::path(temporary_name_for("d/" + too_long)).filename().string().size(), 64u);
    expect_no_temporaries("long names");
}

TEST_F(OutputIntegrity, SignalsRemoveTheTemporariesAndExitWith128PlusTheSignal) {
    for (const int signal_number :
         {SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGALRM, SIGUSR1, SIGUSR2, SIGXCPU, SIGVTALRM}) {
        precious("keep.png");
        precious("keep.json");
        // Long enough to be caught while rendering; the temporaries exist from the start.
        const pid_t pid =
            test::start_cli(dir_, {"render", "--level", "6", "--size", "4096", "--spp", "16",
                                   "-o", "keep.png", "--stats", "keep.json"});
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (test::temporaries_in(dir_).size() < 2 &&
               std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ASSERT_EQ(test::temporaries_in(dir_).size(), 2u);
        ::kill(pid, signal_number);
        EXPECT_EQ(test::wait_cli(pid), 128 + signal_number);
        expect_precious("keep.png", strsignal(signal_number));
        expect_precious("keep.json", strsignal(signal_number));
        expect_no_temporaries(strsignal(signal_number));
    }
}

}  // namespace
}  // namespace sphereflake
