#pragma once
// The skip array's data, shared by the backend (which builds it) and its packet walks,
// compiled once per ISA (which only read it). Plain data, so every variant sees one layout.

#include <array>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "backends/common/layout_kernels.h"
#include "core/backend.h"
#include "core/flake.h"

namespace sphereflake {

/// One node: 16 bytes. Every node of one depth shares radius, bound and skip (the flake is
/// a complete tree with one radius per depth), so those live in a per-depth table.
struct alignas(16) SkipNode {
    glm::vec3 center;     // 12: centre of the sphere and of its subtree's bound
    std::uint32_t depth;  //  4: row of the per-depth table (radius, bound, skip)
};
static_assert(sizeof(SkipNode) == 16);

/// What every node of one depth shares.
struct SkipDepth {
    float radius;        ///< sphere radius, rounded to nearest
    float radius_sq;     ///< radius * radius, as the sphere test computes it
    float bound_sq;      ///< squared bound radius, padded to stay conservative; 0 for leaves
    std::uint32_t skip;  ///< slots to the next subtree: the exact subtree size
};
static_assert(sizeof(SkipDepth) == 16);

namespace skip {

struct SkipScene {
    const SkipNode* nodes = nullptr;
    std::uint64_t count = 0;
    std::array<SkipDepth, kMaxFlakeLevel> depths{};
};

/// The walks of one ISA variant; `build` writes every node of the flake
/// (flake_sphere_count(level) of them).
using SkipKernels = LayoutKernels<SkipScene, SkipNode>;
SPHEREFLAKE_LAYOUT_VARIANTS(SkipKernels, skip_kernels);

}  // namespace skip
}  // namespace sphereflake
