#pragma once
// The wide flake layout's data, shared by the backend (which builds it) and the walks
// compiled once per ISA (which only read it). Plain data, so every variant sees one layout.

#include <array>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "backends/common/layout_kernels.h"
#include "backends/common/walk_options.h"

#include "core/backend.h"
#include "core/flake.h"

namespace sphereflake::wide {

/// The 9 children of one inner node, structure of arrays: 108 bytes, 12 a sphere. Families
/// are stored breadth first: the family of the inner node with breadth-first index k is
/// families[k], its child j has breadth-first index 9k + 1 + j, so its own family (if it has
/// one) is families[9k + 1 + j] and nothing else about the tree needs storing.
struct Family {
    float x[9], y[9], z[9];
};
static_assert(sizeof(Family) == 108);

/// What every sphere of one depth shares.
struct WideDepth {
    float radius;           ///< sphere radius, rounded to nearest
    float radius_sq;        ///< radius * radius, as the sphere test computes it
    float bound_sq;         ///< squared padded subtree bound; 0 for leaves
    std::uint32_t id_step;  ///< subtree size: pre-order ids of siblings differ by this
    double inverse_radius;  ///< 1.0 / double(radius), as to_double_hit() computes it
    /// How near a ray must pass a node's centre to meet anything of its subtree: the padded
    /// bound's radius, or the sphere's for leaves (the packet walk's beam test).
    float reach;
};
static_assert(sizeof(WideDepth) == 32);

struct WideScene {
    const Family* families = nullptr;
    std::uint64_t family_count = 0;
    int level = 0;
    glm::vec3 root_center{0.0f};
    std::array<WideDepth, kMaxFlakeLevel> depths{};
    WalkRule rule = WalkRule::kAuto;
};

/// The walks of one ISA variant; `build` writes every family of the flake
/// (family_count(level) of them).
using WideKernels = LayoutKernels<WideScene, Family>;
SPHEREFLAKE_LAYOUT_VARIANTS(WideKernels, wide_kernels);

}  // namespace sphereflake::wide
