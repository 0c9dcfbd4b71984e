// Renderer properties: determinism across thread counts, and no shadow acne.

#include <algorithm>
#include <mutex>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "backends/registry.h"
#include "core/renderer.h"
#include "core/shading.h"
#include "core/worker_threads.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

// A render's threads are running (and have made their buffers) before its clock starts: the
// callback runs on as many distinct threads as the limit allows, and on one under a limit of
// one. Up to three tries, as a thread the VM does not schedule within the 20 ms deadline
// misses its turn (each try passed on the first on this machine).
TEST(WorkerThreads, EveryThreadTheLimitAllowsRunsTheCallback) {
    for (const int limit : {1, 2}) {
        tbb::global_control cap(tbb::global_control::max_allowed_parallelism,
                                static_cast<std::size_t>(limit));
        const auto expected =
            static_cast<std::size_t>(std::min(limit, tbb::this_task_arena::max_concurrency()));
        std::size_t distinct = 0;
        for (int attempt = 0; attempt < 3 && distinct != expected; ++attempt) {
            std::mutex m;
            std::set<std::thread::id> ids;
            start_worker_threads([&] {
                const std::lock_guard lock(m);
                ids.insert(std::this_thread::get_id());
            });
            distinct = ids.size();
        }
        EXPECT_EQ(distinct, expected) << "limit " << limit;
    }
}

class EveryBackend : public testing::TestWithParam<std::string> {};

TEST_P(EveryBackend, OneAndTwoThreadsGiveIdenticalImages) {
    const auto backend = test::build_backend(GetParam(), 4);
    const View view{96, 80, 4};
    Image one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render(*backend, view).image;
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = render(*backend, view).image;
    }
    ASSERT_EQ(one.mean.size(), two.mean.size());
    for (std::size_t i = 0; i < one.mean.size(); ++i)
        ASSERT_EQ(one.mean[i], two.mean[i]) << "pixel " << i;
}

// One sphere cannot shadow itself: every sample whose normal faces the light is lit, so
// every pixel is its samples' diffuse mean, never a darker one.
TEST_P(EveryBackend, LevelOneHasNoShadowedPixelFacingTheLight) {
    const auto backend = test::build_backend(GetParam(), 1);
    const View view{128, 128, 1};
    const Camera camera(view);
    const Image image = render(*backend, view).image;
    std::size_t lit = 0;
    for (int i = 0; i < view.height; ++i)
        for (int j = 0; j < view.width; ++j) {
            const Ray ray = camera.primary_ray(i, j, 0);
            Hit hit;
            backend->intersect(std::span(&ray, 1), std::span(&hit, 1));
            if (!hit.hit() || diffuse(hit) <= 0) continue;
            ++lit;
            ASSERT_EQ(image.mean[std::size_t(i) * view.width + j], diffuse(hit))
                << GetParam() << " pixel row " << i << " column " << j << " is shadowed";
        }
    EXPECT_GT(lit, 1000u);
}

TEST_P(EveryBackend, ReportsWhatItAllocatedWithinItsEstimate) {
    // memory_bytes is measured from the backend's own arrays (Embree's from its memory
    // monitor), not copied from estimate_bytes; the memory guard relies on the estimate
    // being an upper bound at every level it takes.
    const BackendInfo& info = *find_backend(GetParam());
    for (int level : {2, 4, std::min(5, info.max_level)}) {
        const auto backend = test::build_backend(GetParam(), level);
        const BuildStats& stats = backend->stats();
        EXPECT_GT(stats.memory_bytes, 0u) << GetParam() << " level " << level;
        EXPECT_LE(stats.memory_bytes, info.estimate_bytes(level))
            << GetParam() << " level " << level;
    }
}

TEST_P(EveryBackend, CountsRaysAndBuildStats) {
    const auto backend = test::build_backend(GetParam(), 3);
    EXPECT_EQ(backend->stats().sphere_count, 91u);
    EXPECT_GT(backend->stats().memory_bytes, 0u);
    // The memory guard relies on the estimate being an upper bound.
    EXPECT_LE(backend->stats().memory_bytes, find_backend(GetParam())->estimate_bytes(3));
    const RenderResult result = render(*backend, View{64, 48, 16});
    EXPECT_EQ(result.stats.primary_rays, 64u * 48u * 16u);
    EXPECT_GT(result.stats.shadow_rays, 0u);
    EXPECT_LT(result.stats.shadow_rays, result.stats.primary_rays);
    // SPD's table of the same render: one generation, whose counts are the totals above.
    const RayCounts& counts = result.stats.counts;
    EXPECT_EQ(counts.eye(), result.stats.primary_rays);
    EXPECT_EQ(counts.shadow_total(), result.stats.shadow_rays);
    EXPECT_EQ(counts.reflected(), 0u);
    EXPECT_GE(counts.eye_hits(), counts.shadow_total());  // a lit hit has one shadow ray
    EXPECT_LT(counts.eye_hits(), counts.eye());           // some rays see the background
}

std::vector<std::string> all_keys() {
    std::vector<std::string> keys;
    for (const BackendInfo& info : backend_registry()) keys.push_back(info.key);
    return keys;
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryBackend, testing::ValuesIn(all_keys()),
                         [](const auto& info) {
                             std::string name = info.param;
                             for (char& c : name)
                                 if (c == '-') c = '_';
                             return name;
                         });

TEST(Render, BruteForceRefusesLevelsAboveFive) {
    EXPECT_THROW(test::build_backend("bruteforce", 6), std::invalid_argument);
}

TEST(Render, NonSquareImagesKeepTheFlakeCentred) {
    // A wide image: the flake is centred, so the picture is symmetric in where it has hits.
    const Image image = test::render_with("skiparray", 3, View{160, 90, 1});
    std::size_t left = 0, right = 0;
    for (int i = 0; i < 90; ++i)
        for (int j = 0; j < 160; ++j)
            (j < 80 ? left : right) += image.mean[std::size_t(i) * 160 + j] > 0;
    EXPECT_GT(left, 500u);
    EXPECT_GT(right, 500u);
    EXPECT_EQ(image.mean[0], 0.0);  // corners are background
}

}  // namespace
}  // namespace sphereflake
