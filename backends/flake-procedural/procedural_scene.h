#pragma once
// The procedural flake's data, shared by the backend (which fills it) and the walks compiled
// once per ISA (which only read it). No sphere is stored: a walk places each family it
// visits from its parent's double centre and axis with the generator's own arithmetic
// (core/flake_ring.h), so these 1,664 bytes (static_assert below) are the whole scene.

#include <array>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "backends/common/layout_kernels.h"
#include "backends/common/walk_options.h"

#include "core/backend.h"
#include "core/flake.h"
#include "core/placement_tables.h"

namespace sphereflake::procedural {

/// What every sphere of one depth shares (row d: the spheres at depth d).
struct ProceduralDepth {
    double distance;   ///< how far from its parent's centre a sphere of this depth sits, as
                       ///< the generator has it (FlakeDepth::distance)
    float radius;      ///< sphere radius, rounded to nearest (as the stored layouts have it)
    float radius_sq;   ///< radius * radius, as the sphere test computes it
    float bound_sq;    ///< squared padded subtree bound (core/flake_bounds.h); 0 for leaves
    SphereId id_step;  ///< subtree size: pre-order ids of siblings differ by this
    double inverse_radius;  ///< 1.0 / double(radius), as to_double_hit() computes it
    float reach;            ///< the bound's radius, or the sphere's for leaves (packet_beam.h)
};
static_assert(sizeof(ProceduralDepth) == 48);

struct ProceduralScene {
    int level = 0;
    glm::dvec3 root_axis{0.0};  ///< FlakeLayout::root_axis(); the root's centre is the origin
    std::array<ProceduralDepth, kMaxProceduralLevel> depths{};
    detail::PlacementTables placement;  ///< the generator's rule and tables, for lane loads
    WalkRule rule = WalkRule::kAuto;
};
static_assert(sizeof(ProceduralScene) == 1664);

/// The walks of one ISA variant (no build: the tables are filled on the host side).
using ProceduralKernels = LayoutKernels<ProceduralScene>;
SPHEREFLAKE_LAYOUT_VARIANTS(ProceduralKernels, procedural_kernels);

}  // namespace sphereflake::procedural
