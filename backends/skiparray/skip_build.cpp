// The skip array's build for one ISA: the generator's families placed in double lanes
// (backends/common/family_generator.h), each child written to its pre-order slot.

#include "backends/common/family_generator.h"
#include "backends/skiparray/skip_scene.h"

namespace sphereflake::skip::SPHEREFLAKE_ISA_NS {

using namespace ::sphereflake::SPHEREFLAKE_ISA_NS;

/// Writes all of a `layout` flake's nodes: node i is the sphere with pre-order id i.
void build_nodes(const FlakeLayout& layout, SkipNode* nodes) {
    nodes[0] = SkipNode{glm::vec3(0.0f), 0};  // the root, at the origin
    generate_families(layout, [&](const FamilyPlace& at, const PlacedFamily& placed) {
        const int depth = at.parent_depth + 1;
        const std::uint64_t step = layout.depth(depth).subtree_size;
        SkipNode* child = nodes + at.parent_index + 1;
        for (int j = 0; j < 9; ++j, child += step)
            *child = SkipNode{
                glm::vec3(static_cast<float>(placed.cx[j]), static_cast<float>(placed.cy[j]),
                          static_cast<float>(placed.cz[j])),
                static_cast<std::uint32_t>(depth)};
    });
}

}  // namespace sphereflake::skip::SPHEREFLAKE_ISA_NS
