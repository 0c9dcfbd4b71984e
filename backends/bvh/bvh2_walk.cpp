// bvh2's walk for one ISA: compiled once per variant (isa_variants.cmake). One box at a time
// in scalar floats, so the variants differ only in what the compiler makes of them.

#include "backends/bvh/bvh_walk.h"

namespace sphereflake::bvh {
namespace SPHEREFLAKE_ISA_NS {
namespace {

/// Slab test of one box: true when the segment (tnear, tfar) meets it, with the entry
/// distance in `entry`. NaN (0 * inf, a ray in a face's plane) leaves a bound as it was.
inline bool meets_box(const Bvh2Node& n, const SlabRay& s, float tnear, float tfar,
                      float& entry) {
    const float* lower = &n.lower.x;
    const float* upper = &n.upper.x;
    float t0 = tnear, t1 = tfar;
    for (int a = 0; a < 3; ++a) {
        const float near = ((s.sign[a] ? upper : lower)[a] - s.origin[a]) * s.inv[a];
        const float far = ((s.sign[a] ? lower : upper)[a] - s.origin[a]) * s.inv[a];
        t0 = near > t0 ? near : t0;
        t1 = far < t1 ? far : t1;
    }
    entry = t0;
    return t0 <= t1;
}

struct Bvh2Walk {
    /// One ray's walk, nearest child first, with a stack; `c.t` starts at the ray's tfar.
    template <bool AnyHit, bool Count>
    static void walk(const Bvh2Tree& tree, const FloatRay& r, Closest& c,
                     TraversalCounts* counts) {
        const SlabRay s = slab_ray(r);
        float entry;
        if constexpr (Count) ++counts->bound_tests;  // the root's box
        if (!meets_box(*tree.root, s, r.tnear, c.t, entry)) return;
        const Bvh2Node* stack[kMaxBvhDepth];
        float stack_entry[kMaxBvhDepth];
        int top = 0;
        const Bvh2Node* node = tree.root;
        for (;;) {
            if (node->count == 0) {
                // Inner node: both children's boxes, the nearer visited first.
                if constexpr (Count) ++counts->nodes, counts->bound_tests += 2;  // two boxes
                const Bvh2Pair& pair = tree.pairs[node->first];
                float e0, e1;
                const bool h0 = meets_box(pair.child[0], s, r.tnear, c.t, e0);
                const bool h1 = meets_box(pair.child[1], s, r.tnear, c.t, e1);
                if (h0 && h1) {
                    const bool second_first = !AnyHit && e1 < e0;  // any hit: in order
                    stack[top] = &pair.child[second_first ? 0 : 1];
                    stack_entry[top++] = second_first ? e0 : e1;
                    node = &pair.child[second_first ? 1 : 0];
                    continue;
                }
                if (h0 || h1) {
                    node = &pair.child[h0 ? 0 : 1];
                    continue;
                }
            } else if (test_leaf<AnyHit, Count>(tree.spheres, node->first, node->count, r,
                                                tree.radius, c, counts)) {
                return;
            }
            // Next: the nearest pushed box the closest hit has not passed (ties stay: a
            // lower id may sit at the same distance).
            do {
                if (top == 0) return;
                --top;
            } while (stack_entry[top] > c.t);
            node = stack[top];
        }
    }
};

}  // namespace
}  // namespace SPHEREFLAKE_ISA_NS

BvhKernels<Bvh2Tree> SPHEREFLAKE_BVH_ENTRY(bvh2)() {
    return SPHEREFLAKE_ISA_NS::tree_kernels<Bvh2Tree, SPHEREFLAKE_ISA_NS::Bvh2Walk>();
}

}  // namespace sphereflake::bvh
