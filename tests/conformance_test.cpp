// Every backend against its oracle on seeded random rays: the same sphere at the same
// distance for closest hits, the same answer for any-hit queries.

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include "backends/registry.h"
#include "tests/bvh_specs.h"
#include "tests/flake_wide_specs.h"
#include "tests/random_rays.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

constexpr std::size_t kRaysPerLevel = 100000;
constexpr std::uint64_t kSeed = 20051213;
constexpr test::RayOrigins kAllOrigins[] = {
    test::RayOrigins::kOutside, test::RayOrigins::kInside, test::RayOrigins::kFar,
    test::RayOrigins::kSurface, test::RayOrigins::kGrazing};

/// Runs a batch query in parallel chunks: the oracles are slow.
template <typename Query>
void in_chunks(std::size_t n, Query&& query) {
    tbb::parallel_for(std::size_t(0), n, std::size_t(256),
                      [&](std::size_t begin) { query(begin, std::min(n, begin + 256)); });
}

std::string describe(const Ray& r) {
    char text[256];
    std::snprintf(text, sizeof text, "origin (%a, %a, %a) direction (%a, %a, %a) t (%a, %a)",
                  r.origin.x, r.origin.y, r.origin.z, r.direction.x, r.direction.y,
                  r.direction.z, r.tnear, r.tfar);
    return text;
}

struct ConformanceCase {
    std::string key;
    int level;
};

void PrintTo(const ConformanceCase& c, std::ostream* os) {
    *os << c.key << ", level " << c.level;
}

class ConformanceTest : public testing::TestWithParam<ConformanceCase> {};

TEST_P(ConformanceTest, MatchesOracleOnRandomRays) {
    const auto& [key, level] = GetParam();
    const BackendInfo* info = find_backend(key);
    const auto backend = test::build_backend(key, level);
    const auto oracle = test::build_backend(info->oracle, level);

    for (const test::RayOrigins origins : kAllOrigins) {
        const std::uint64_t seed = kSeed + 1000 * level + static_cast<int>(origins);
        const std::vector<Ray> rays =
            test::random_rays(origins, kRaysPerLevel / std::size(kAllOrigins), seed, level);
        std::vector<Hit> got(rays.size()), want(rays.size());
        std::vector<std::uint8_t> got_any(rays.size()), want_any(rays.size());
        in_chunks(rays.size(), [&](std::size_t b, std::size_t e) {
            const std::span<const Ray> chunk(rays.data() + b, e - b);
            backend->intersect(chunk, std::span(got).subspan(b, e - b));
            oracle->intersect(chunk, std::span(want).subspan(b, e - b));
            backend->occluded(chunk, std::span(got_any).subspan(b, e - b));
            oracle->occluded(chunk, std::span(want_any).subspan(b, e - b));
        });
        std::size_t failures = 0, hits = 0;
        for (std::size_t i = 0; i < rays.size() && failures < 5; ++i) {
            hits += want[i].hit();
            const bool same = got[i].sphere == want[i].sphere &&
                              (!want[i].hit() || got[i].t == want[i].t) &&
                              got_any[i] == want_any[i];
            if (same) continue;
            ++failures;
            ADD_FAILURE() << key << " level " << level << ", " << test::to_string(origins)
                          << " rays, seed " << seed << ", ray " << i << ": "
                          << describe(rays[i]) << "\n  closest: got sphere " << got[i].sphere
                          << " t " << got[i].t << ", oracle " << info->oracle << " sphere "
                          << want[i].sphere << " t " << want[i].t << "\n  any hit: got "
                          << int(got_any[i]) << ", oracle " << int(want_any[i]);
        }
        // The ray sets must exercise hits, not only misses.
        if (origins != test::RayOrigins::kSurface || level > 1) {
            EXPECT_GT(hits, rays.size() / 20) << test::to_string(origins);
        }
    }
}

std::vector<ConformanceCase> conformance_cases() {
    std::vector<ConformanceCase> cases;
    for (const BackendInfo& info : backend_registry())
        if (!info.oracle.empty())
            for (int level = 1; level <= 5; ++level) cases.push_back({info.key, level});
    // Embree's other query paths hand the callbacks packets and streams: check them too.
    for (const char* spec : {"embree-user:path=1", "embree-user:path=4", "embree-user:path=16",
                             "embree-user:path=stream"})
        cases.push_back({spec, 4});
    // flake-wide's walks at every ISA this machine runs (the default spec covers the widest).
    for (const std::string& spec : test::flake_wide_specs())
        for (int level = 1; level <= 5; ++level) cases.push_back({spec, level});
    // flake-procedural's walks at every ISA this machine runs (the registry entry covers
    // levels 1-5 with the widest; level 4 has three depths of placed families, and keeps the
    // oracle's time down). walk=packet sees incoherent rays only here.
    for (const std::string& spec : test::flake_procedural_specs()) cases.push_back({spec, 4});
    // The bvh layouts' extremes of leaf size: one sphere a leaf, and sixteen.
    for (const char* spec : {"bvh2:leaf=1", "bvh4:leaf=16,cost=8", "bvh8:leaf=16,cost=4"})
        cases.push_back({spec, 5});
    // skiparray's packet walk at every ISA this machine runs.
    for (const std::string& spec : test::skiparray_specs())
        for (int level = 1; level <= 5; ++level) cases.push_back({spec, level});
    // The bvh walks at every ISA this machine runs; level 5 for the lane-wise box tests.
    for (const std::string& spec : test::bvh_isa_specs())
        for (int level = 1; level <= (spec.rfind("bvh2", 0) == 0 ? 4 : 5); ++level)
            cases.push_back({spec, level});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Registry, ConformanceTest, testing::ValuesIn(conformance_cases()),
                         [](const auto& info) {
                             std::string name =
                                 info.param.key + "_level" + std::to_string(info.param.level);
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

// Rays with NaN or infinite parts are misses everywhere, and nothing crashes.
TEST(Conformance, NonFiniteRaysMissInEveryBackend) {
    const double nan = std::nan(""), inf = kInfinity;
    const glm::dvec3 eye(0, 0, -4.5), ahead(0, 0, 1);
    const std::vector<Ray> rays = {
        {glm::dvec3(nan, 0, -4.5), ahead},
        {glm::dvec3(0, inf, -4.5), ahead},
        {eye, glm::dvec3(0, nan, 1)},
        {eye, glm::dvec3(inf, 0, 0)},
        {eye, ahead, 0.0, nan},
        {eye, ahead, nan, kInfinity},
        {eye, glm::dvec3(0.0)},
    };
    for (const BackendInfo& info : backend_registry()) {
        const auto backend = test::build_backend(info.key, 3);
        std::vector<Hit> hits(rays.size());
        std::vector<std::uint8_t> blocked(rays.size(), 7);
        backend->intersect(rays, hits);
        backend->occluded(rays, blocked);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            EXPECT_FALSE(hits[i].hit()) << info.key << " ray " << i;
            EXPECT_EQ(blocked[i], 0) << info.key << " ray " << i;
        }
        // The same backend still answers an ordinary ray afterwards.
        const Ray good{eye, ahead};
        Hit hit;
        backend->intersect(std::span(&good, 1), std::span(&hit, 1));
        EXPECT_TRUE(hit.hit()) << info.key;
    }
}

}  // namespace
}  // namespace sphereflake
