// The stored layouts' builders place a family of 9 children at a time in double lanes
// (backends/common/family_generator.h); what they write must be generate_flake()'s nodes,
// rounded to float, to the bit, at every ISA this machine runs.

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "backends/common/isa.h"
#include "backends/flake-wide/wide_scene.h"
#include "backends/skiparray/skip_scene.h"
#include "core/flake.h"

namespace sphereflake {
namespace {

struct Variant {
    Isa isa;
    wide::WideKernels wide;
    skip::SkipKernels skip;
};

std::vector<Variant> variants() {
    std::vector<Variant> all;
    if (cpu_supports(Isa::kSse2))
        all.push_back({Isa::kSse2, wide::wide_kernels_sse2(), skip::skip_kernels_sse2()});
    if (cpu_supports(Isa::kAvx2))
        all.push_back({Isa::kAvx2, wide::wide_kernels_avx2(), skip::skip_kernels_avx2()});
    if (cpu_supports(Isa::kAvx512))
        all.push_back({Isa::kAvx512, wide::wide_kernels_avx512(), skip::skip_kernels_avx512()});
    return all;
}

bool same_bits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Level 6: five depths of families, and subtrees big enough for the parallel split; both
// placement rules.
TEST(FamilyGenerator, StoredLayoutsGetTheGeneratorsNodesAtEveryIsa) {
    for (const Placement placement : {Placement::k2005, Placement::kSpd})
        for (int level : {1, 2, 6}) {
            const FlakeLayout layout(level, placement);
            std::vector<FlakeNode> want(layout.sphere_count());
            generate_flake(layout, [&](const FlakeNode& n) { want[n.index] = n; });
            for (const Variant& v : variants()) {
                std::vector<SkipNode> nodes(layout.sphere_count());
                v.skip.build(layout, nodes.data());
                std::vector<wide::Family> families(level > 1 ? flake_sphere_count(level - 1)
                                                             : 0);
                v.wide.build(layout, families.data());
                std::size_t wrong = 0;
                for (const FlakeNode& n : want) {
                    const glm::vec3 c(n.center);
                    const SkipNode& s = nodes[n.index];
                    wrong += !same_bits(s.center.x, c.x) || !same_bits(s.center.y, c.y) ||
                             !same_bits(s.center.z, c.z) || s.depth != std::uint32_t(n.depth);
                    if (n.depth == 0) continue;
                    const wide::Family& f = families[(n.breadth_index - 1) / 9];
                    const std::size_t j = (n.breadth_index - 1) % 9;
                    wrong += !same_bits(f.x[j], c.x) || !same_bits(f.y[j], c.y) ||
                             !same_bits(f.z[j], c.z);
                }
                EXPECT_EQ(wrong, 0u) << "level " << level << ", " << isa_name(v.isa) << ", "
                                     << to_string(placement);
            }
        }
}

}  // namespace
}  // namespace sphereflake
