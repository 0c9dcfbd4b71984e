// The benchmark binary runs, names every backend, and reports its counters. No timings are
// asserted: they belong to the benchmark itself.

#include <sys/wait.h>

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "backends/common/isa.h"
#include "backends/registry.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

/// Runs sphereflake_bench with `args`, its JSON into `dir`/bench.json and its log into
/// `dir`/log; returns the JSON, or fails the test with the log.
nlohmann::json run_bench(const std::string& args, const std::filesystem::path& dir) {
    const std::string command = std::string(SPHEREFLAKE_BENCH) + " " + args +
                                " --benchmark_out=" + (dir / "bench.json").string() +
                                " --benchmark_out_format=json > " + (dir / "log").string();
    EXPECT_EQ(std::system(command.c_str()), 0) << test::read_text(dir / "log");
    return nlohmann::json::parse(test::read_text(dir / "bench.json"));
}

TEST(BenchSmoke, EveryBackendAppearsWithItsCounters) {
    const std::filesystem::path dir = test::make_temp_dir();
    const auto report =
        run_bench("--benchmark_filter=level:3 --benchmark_min_time=0.01 --image=32", dir);
    for (const BackendInfo& info : backend_registry()) {
        if (info.key.rfind("bruteforce", 0) == 0) continue;
        const std::string build = "BM_Build/" + info.key + "/level:3";
        const std::string trace = "BM_Trace/" + info.key + "/level:3/rays:";
        int builds = 0, traces = 0;
        int medians = 0;
        for (const auto& b : report["benchmarks"]) {
            const std::string name = b["name"];
            if (b["run_type"] == "aggregate") {
                // Repetitions come with their median and spread for the report.
                medians += b["aggregate_name"] == "median" && name.rfind(trace, 0) == 0;
                continue;
            }
            if (name.rfind(build + "/", 0) == 0) {
                ++builds;
                EXPECT_TRUE(b.contains("bytes_per_sphere")) << name;
            }
            if (name.rfind(trace, 0) == 0) {
                ++traces;
                EXPECT_FALSE(b.contains("error_occurred") && b["error_occurred"].get<bool>())
                    << name;
                EXPECT_GT(b["rays_per_second"].get<double>(), 0) << name;
                EXPECT_TRUE(b.contains("bytes_per_sphere")) << name;
                // The skip arrays count their work; Embree does not say.
                if (info.key.rfind("skiparray", 0) == 0) {
                    EXPECT_GT(b["nodes_per_ray"].get<double>(), 0) << name;
                    EXPECT_TRUE(b.contains("sphere_tests_per_ray")) << name;
                }
            }
        }
        EXPECT_EQ(builds, 5) << info.key;      // one per repetition
        EXPECT_GE(traces, 3 * 5) << info.key;  // primary, shadow, random (x workers) x 5
        EXPECT_EQ(medians * 5, traces) << info.key;
    }
    // The run says what it was: its commit, build, Embree, CPU and the ray sets it timed.
    const auto& context = report["context"];
    for (const char* key :
         {"sphereflake_commit", "sphereflake_build_type", "sphereflake_compiler",
          "embree_version", "workers_all", "cpu_model"})
        EXPECT_FALSE(context.value(key, "").empty()) << key;
    EXPECT_NE(context.value("cpu_model", ""), "unknown");  // Linux has /proc/cpuinfo
#if defined(__x86_64__)
    // x86's /proc/cpuinfo has a family, and a model number means nothing without it.
    EXPECT_NE(context.value("cpu_model", "").find(", family "), std::string::npos);
#endif
    EXPECT_EQ(context["image_side"], "32");
    EXPECT_EQ(context["rays_primary"], "4096");
    EXPECT_EQ(context["rays_random"], "1024");
    std::filesystem::remove_all(dir);
}

// --variants adds every variant the registry lists for a layout, one option at a time (the
// widest ISA is the key's own row), without running them here.
TEST(BenchSmoke, VariantsCoverEveryLayoutsIsaAndWalk) {
    const std::filesystem::path dir = test::make_temp_dir();
    const std::string command =
        std::string(SPHEREFLAKE_BENCH) +
        " --variants --benchmark_list_tests --benchmark_filter=level:3 > " +
        (dir / "list").string();
    ASSERT_EQ(std::system(command.c_str()), 0);
    const std::string list = test::read_text(dir / "list");
    const std::string widest = "isa=" + std::string(isa_name(best_isa()));
    int layouts = 0;
    for (const BackendInfo& info : backend_registry()) {
        layouts += !info.variant_options.empty();
        for (const auto& axis : info.variant_options)
            for (const std::string& option : axis) {
                const std::string trace = "BM_Trace/" + info.key + ":" + option + "/level:3/";
                EXPECT_EQ(list.find(trace) == std::string::npos, option == widest) << trace;
            }
    }
    EXPECT_GE(layouts, 6);  // flake-wide, flake-procedural, skiparray, bvh2, bvh4, bvh8, ...
    std::filesystem::remove_all(dir);
}

// The balls scene's ray sets, captured from its render, reach every backend and are checked
// against skiparray's answers before they are timed (a disagreement would be an error row).
TEST(BenchSmoke, BallsSceneRaySetsRunOnEveryBackend) {
    const std::filesystem::path dir = test::make_temp_dir();
    const auto report = run_bench(
        "--scene=balls --image=32 --benchmark_filter='level:6/rays:(reflect|lights)/workers:1'",
        dir);
    std::size_t rows = 0;
    for (const auto& b : report["benchmarks"]) {
        if (b["run_type"] == "aggregate") continue;
        ++rows;
        const std::string name = b["name"];
        EXPECT_FALSE(b.contains("error_occurred") && b["error_occurred"].get<bool>()) << name;
        EXPECT_GT(b["rays"].get<double>(), 0) << name;
    }
    std::size_t backends = 0;
    for (const BackendInfo& info : backend_registry())
        backends += info.key.rfind("bruteforce", 0) != 0;
    EXPECT_EQ(rows, backends * 2 * 5);  // reflect and lights, 5 repetitions each
    std::filesystem::remove_all(dir);
}

// --benchmark_repetitions and --benchmark_min_time replace the suite's own defaults (5
// repetitions of at least 0.1 s), which would otherwise override them.
TEST(BenchSmoke, TimingFlagsReplaceTheSuitesDefaults) {
    const std::filesystem::path dir = test::make_temp_dir();
    const auto report = run_bench(
        "--image=32 --benchmark_filter='BM_Trace/skiparray/level:3/rays:random/workers:1/' "
        "--benchmark_repetitions=2 --benchmark_min_time=0.01",
        dir);
    int runs = 0;
    for (const auto& b : report["benchmarks"]) {
        const std::string name = b["name"];
        EXPECT_EQ(name.find("repeats:"), std::string::npos) << name;
        EXPECT_EQ(name.find("min_time:"), std::string::npos) << name;
        EXPECT_EQ(b["repetitions"], 2) << name;
        runs += b["run_type"] == "iteration";
    }
    EXPECT_EQ(runs, 2);
    std::filesystem::remove_all(dir);
}

TEST(BenchSmoke, AFilterThatMatchesNothingIsAnError) {
    const std::filesystem::path dir = test::make_temp_dir();
    const std::string command = std::string(SPHEREFLAKE_BENCH) +
                                " --benchmark_filter=no_such_row > /dev/null 2> " +
                                (dir / "err").string();
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    EXPECT_NE(test::read_text(dir / "err").find("'no_such_row' matches no benchmark"),
              std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST(BenchSmoke, ImageSideIsParsedStrictly) {
    for (const char* bad : {"64abc", "", "-64", "7", "8193", "1e3"}) {
        const std::string command = std::string(SPHEREFLAKE_BENCH) + " --image=" + bad +
                                    " --benchmark_list_tests > /dev/null 2>&1";
        const int status = std::system(command.c_str());
        ASSERT_TRUE(WIFEXITED(status)) << bad;
        EXPECT_EQ(WEXITSTATUS(status), 2) << "--image=" << bad;
    }
}

}  // namespace
}  // namespace sphereflake
