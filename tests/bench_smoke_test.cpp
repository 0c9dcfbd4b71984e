// The benchmark binary runs, names every backend, and reports its counters. No timings are
// asserted: they belong to the benchmark itself.

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "backends/registry.h"
#include "tests/cli_runner.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

TEST(BenchSmoke, EveryBackendAppearsWithItsCounters) {
    const std::filesystem::path dir = test::make_temp_dir();
    const std::string command = std::string(SPHEREFLAKE_BENCH) +
                                " --benchmark_filter=level:3 --benchmark_min_time=0.01"
                                " --image=32 --benchmark_out=" +
                                (dir / "bench.json").string() +
                                " --benchmark_out_format=json > " + (dir / "log").string();
    ASSERT_EQ(std::system(command.c_str()), 0) << test::read_text(dir / "log");
    const auto report = nlohmann::json::parse(test::read_text(dir / "bench.json"));
    for (const BackendInfo& info : backend_registry()) {
        if (info.key.rfind("bruteforce", 0) == 0) continue;
        const std::string build = "BM_Build/" + info.key + "/level:3";
        const std::string trace = "BM_Trace/" + info.key + "/level:3/rays:";
        int builds = 0, traces = 0;
        for (const auto& b : report["benchmarks"]) {
            const std::string name = b["name"];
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
        EXPECT_EQ(builds, 1) << info.key;
        EXPECT_GE(traces, 3) << info.key;  // primary, shadow, random (x thread counts)
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sphereflake
