// Every backend against its oracle on seeded random rays: the same sphere at the same
// distance for closest hits, the same answer for any-hit queries; every variant of a layout
// (each ISA, each walk) as the registry lists them.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include "backends/registry.h"
#include "tests/random_rays.h"
#include "tests/test_support.h"

namespace sphereflake {
namespace {

constexpr std::size_t kRaysPerLevel = 100000;
constexpr std::uint64_t kSeed = 20051213;
constexpr test::RayOrigins kAllOrigins[] = {
    test::RayOrigins::kOutside, test::RayOrigins::kInside,  test::RayOrigins::kFar,
    test::RayOrigins::kSurface, test::RayOrigins::kGrazing, test::RayOrigins::kScattered};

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

/// The backends checked against one oracle pass: an entry's key and every variant of it
/// (backends/registry.h variant_specs()), and any builder settings checked at that level.
struct ConformanceCase {
    std::string key;
    int level;
    std::vector<std::string> specs;
    Placement placement = Placement::k2005;
};

void PrintTo(const ConformanceCase& c, std::ostream* os) {
    *os << c.key << ", level " << c.level << ", " << to_string(c.placement) << ", "
        << c.specs.size() << " specs";
}

class ConformanceTest : public testing::TestWithParam<ConformanceCase> {};

TEST_P(ConformanceTest, MatchesOracleOnRandomRays) {
    const auto& [key, level, specs, placement] = GetParam();
    const BackendInfo* info = find_backend(key);
    const auto oracle = test::build_backend(info->oracle, level, placement);
    std::vector<std::unique_ptr<Backend>> backends;
    for (const std::string& spec : specs)
        backends.push_back(test::build_backend(spec, level, placement));

    for (const test::RayOrigins origins : kAllOrigins) {
        const std::uint64_t seed = kSeed + 1000 * level + static_cast<int>(origins);
        const std::vector<Ray> rays = test::random_rays(
            origins, kRaysPerLevel / std::size(kAllOrigins), seed, level, placement);
        // The oracle is what takes the time: its answers once for every spec.
        std::vector<Hit> want(rays.size());
        std::vector<std::uint8_t> want_any(rays.size());
        in_chunks(rays.size(), [&](std::size_t b, std::size_t e) {
            const std::span<const Ray> chunk(rays.data() + b, e - b);
            oracle->intersect(chunk, std::span(want).subspan(b, e - b));
            oracle->occluded(chunk, std::span(want_any).subspan(b, e - b));
        });
        std::size_t hits = 0;
        for (const Hit& h : want) hits += h.hit();
        // The ray sets must exercise hits, not only misses.
        const bool leave_the_root =
            origins == test::RayOrigins::kSurface || origins == test::RayOrigins::kScattered;
        if (!leave_the_root || level > 1) {
            EXPECT_GT(hits, rays.size() / 20) << test::to_string(origins);
        }
        for (std::size_t s = 0; s < specs.size(); ++s) {
            const Backend& backend = *backends[s];
            std::vector<Hit> got(rays.size());
            std::vector<std::uint8_t> got_any(rays.size());
            in_chunks(rays.size(), [&](std::size_t b, std::size_t e) {
                const std::span<const Ray> chunk(rays.data() + b, e - b);
                backend.intersect(chunk, std::span(got).subspan(b, e - b));
                backend.occluded(chunk, std::span(got_any).subspan(b, e - b));
            });
            std::size_t failures = 0;
            for (std::size_t i = 0; i < rays.size() && failures < 5; ++i) {
                const bool same = got[i].sphere == want[i].sphere &&
                                  (!want[i].hit() || got[i].t == want[i].t) &&
                                  got_any[i] == want_any[i];
                if (same) continue;
                ++failures;
                ADD_FAILURE() << specs[s] << " level " << level << " " << to_string(placement)
                              << ", " << test::to_string(origins) << " rays, seed " << seed
                              << ", ray " << i << ": " << describe(rays[i])
                              << "\n  closest: got sphere " << got[i].sphere << " t "
                              << got[i].t << ", oracle " << info->oracle << " sphere "
                              << want[i].sphere << " t " << want[i].t << "\n  any hit: got "
                              << int(got_any[i]) << ", oracle " << int(want_any[i]);
            }
        }
    }
}

/// Specs beyond the ISA and walk variants, checked with their key at one level.
struct ExtraSpec {
    const char* key;
    int level;
    const char* spec;
};
constexpr int kSpdLevels[] = {1, 3, 5};
constexpr ExtraSpec kExtraSpecs[] = {
    // Embree's other query paths hand the callbacks packets and streams.
    {"embree-user", 4, "embree-user:path=1"},
    {"embree-user", 4, "embree-user:path=4"},
    {"embree-user", 4, "embree-user:path=16"},
    {"embree-user", 4, "embree-user:path=stream"},
    // The bvh layouts' extremes of leaf size: one sphere a leaf, and sixteen.
    {"bvh2", 5, "bvh2:leaf=1"},
    {"bvh4", 5, "bvh4:leaf=16,cost=8"},
    {"bvh8", 5, "bvh8:leaf=16,cost=4"},
};

// Every backend with an oracle at levels 1-5 of the 2005 flake, with every variant the
// registry lists for it (each ISA this machine runs, each walk; the key alone covers the
// widest ISA and walk=auto); and the same variants on SPD's flake at levels 1, 3 and 5.
std::vector<ConformanceCase> conformance_cases() {
    std::vector<ConformanceCase> cases;
    for (const BackendInfo& info : backend_registry()) {
        if (info.oracle.empty()) continue;
        for (int level = 1; level <= 5; ++level) {
            ConformanceCase c{info.key, level, {info.key}};
            for (const std::string& spec : variant_specs(info)) c.specs.push_back(spec);
            for (const ExtraSpec& extra : kExtraSpecs)
                if (extra.key == info.key && extra.level == level)
                    c.specs.push_back(extra.spec);
            cases.push_back(std::move(c));
        }
        for (int level : kSpdLevels) {
            ConformanceCase c{info.key, level, {info.key}, Placement::kSpd};
            for (const std::string& spec : variant_specs(info)) c.specs.push_back(spec);
            cases.push_back(std::move(c));
        }
    }
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Registry, ConformanceTest, testing::ValuesIn(conformance_cases()),
                         [](const auto& info) {
                             std::string name =
                                 info.param.key + "_level" + std::to_string(info.param.level) +
                                 (info.param.placement == Placement::kSpd ? "_spd" : "");
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

// Each case holds its key's variants, and every extra spec lands in a case (a key with an
// oracle, a level that is checked), so that none is dropped unnoticed.
TEST(Conformance, EveryVariantAndExtraSpecIsChecked) {
    std::size_t pairs = 0;
    for (const ConformanceCase& c : conformance_cases()) pairs += c.specs.size();
    std::size_t variants = 0;
    for (const BackendInfo& info : backend_registry())
        if (!info.oracle.empty())
            variants += (5 + std::size(kSpdLevels)) * (1 + variant_specs(info).size());
    EXPECT_EQ(pairs, variants + std::size(kExtraSpecs));
}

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
    std::vector<std::string> specs;
    for (const BackendInfo& info : backend_registry()) {
        specs.push_back(info.key);
        for (const std::string& spec : variant_specs(info)) specs.push_back(spec);
    }
    for (const std::string& spec : specs) {
        const auto backend = test::build_backend(spec, 3);
        std::vector<Hit> hits(rays.size());
        std::vector<std::uint8_t> blocked(rays.size(), 7);
        backend->intersect(rays, hits);
        backend->occluded(rays, blocked);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            EXPECT_FALSE(hits[i].hit()) << spec << " ray " << i;
            EXPECT_EQ(blocked[i], 0) << spec << " ray " << i;
        }
        // The same backend still answers an ordinary ray afterwards.
        const Ray good{eye, ahead};
        Hit hit;
        backend->intersect(std::span(&good, 1), std::span(&hit, 1));
        EXPECT_TRUE(hit.hit()) << spec;
    }
}

}  // namespace
}  // namespace sphereflake
