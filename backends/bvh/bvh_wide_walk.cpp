// bvh4's and bvh8's walks for one ISA: compiled once per variant (isa_variants.cmake). A
// node's N child boxes are tested in pieces of P = min(N, the variant's register width)
// lanes: bvh8 is one 8-lane register with AVX2 and AVX-512, two SSE quads with SSE2 (GCC
// lowers a vector wider than the target's registers lane by lane through the stack,
// measured at half bvh4's speed). The lanes round exactly as scalar code, so every variant
// keeps the same boxes and the same answers.

#include "backends/bvh/bvh_walk.h"

namespace sphereflake::bvh {
namespace SPHEREFLAKE_ISA_NS {
namespace {

template <int N>
struct WideWalk {
    static constexpr int P = N < kWidth ? N : kWidth;
    static_assert(N % P == 0);

    template <bool AnyHit, bool Count>
    static void walk(const WideTree<N>& tree, const FloatRay& r, Closest& c,
                     TraversalCounts* counts) {
        using F = Floats<P>;
        const SlabRay s = slab_ray(r);
        const F ox = splat<P>(s.origin.x), oy = splat<P>(s.origin.y), oz = splat<P>(s.origin.z);
        const F ix = splat<P>(s.inv.x), iy = splat<P>(s.inv.y), iz = splat<P>(s.inv.z);
        const F tnear = splat<P>(r.tnear);
        // Rows of the near and far planes per axis (bvh_nodes.h).
        const int nx = s.sign[0], ny = 2 + s.sign[1], nz = 4 + s.sign[2];
        const int fx = 1 - s.sign[0], fy = 3 - s.sign[1], fz = 5 - s.sign[2];

        std::uint32_t stack[(N - 1) * kMaxBvhDepth + 1];
        float stack_entry[(N - 1) * kMaxBvhDepth + 1];
        int top = 0;
        std::uint32_t ref = 0;  // the root node
        for (;;) {
            if (!ChildRef::is_leaf(ref)) {
                // All N child boxes, P lanes at a time; NaN-dropping max/min keep a bound a
                // 0 * inf slab would spoil.
                if constexpr (Count) ++counts->nodes, counts->bound_tests += N;  // N boxes
                const WideNode<N>& node = tree.nodes[ref];
                const F closest = splat<P>(c.t);
                float e[N];
                unsigned hits = 0;
                for (int o = 0; o < N; o += P) {
                    F entry = max_lanes<P>((load<P>(node.bounds[nx] + o) - ox) * ix, tnear);
                    entry = max_lanes<P>((load<P>(node.bounds[ny] + o) - oy) * iy, entry);
                    entry = max_lanes<P>((load<P>(node.bounds[nz] + o) - oz) * iz, entry);
                    F exit = min_lanes<P>((load<P>(node.bounds[fx] + o) - ox) * ix, closest);
                    exit = min_lanes<P>((load<P>(node.bounds[fy] + o) - oy) * iy, exit);
                    exit = min_lanes<P>((load<P>(node.bounds[fz] + o) - oz) * iz, exit);
                    hits |= cmp_bits<Cmp::kLe, P>(entry, exit) << o;
                    store<P>(e + o, entry);
                }
                if (hits) {
                    // Push the hit children, keeping the pushed run sorted far to near so
                    // that the nearest ends on top; then take it. Any hit takes them in lane
                    // order: any sphere ends the walk, and skipping the sort measured 10-20%
                    // faster on shadow rays (docs/experiments.md).
                    const int base = top;
                    while (hits) {
                        const int l = __builtin_ctz(hits);
                        hits &= hits - 1;
                        int k = top++;
                        for (; !AnyHit && k > base && stack_entry[k - 1] < e[l]; --k) {
                            stack[k] = stack[k - 1];
                            stack_entry[k] = stack_entry[k - 1];
                        }
                        stack[k] = node.children[l];
                        stack_entry[k] = e[l];
                    }
                    ref = stack[--top];
                    continue;
                }
            } else if (test_leaf<AnyHit, Count>(tree.spheres, ChildRef::first(ref),
                                                ChildRef::count(ref), r, tree.radius, c,
                                                counts)) {
                return;
            }
            // Next: the nearest pushed box the closest hit has not passed (ties stay).
            do {
                if (top == 0) return;
                --top;
            } while (stack_entry[top] > c.t);
            ref = stack[top];
        }
    }
};

}  // namespace
}  // namespace SPHEREFLAKE_ISA_NS

BvhKernels<WideTree<4>> SPHEREFLAKE_BVH_ENTRY(bvh4)() {
    return SPHEREFLAKE_ISA_NS::tree_kernels<WideTree<4>, SPHEREFLAKE_ISA_NS::WideWalk<4>>();
}

BvhKernels<WideTree<8>> SPHEREFLAKE_BVH_ENTRY(bvh8)() {
    return SPHEREFLAKE_ISA_NS::tree_kernels<WideTree<8>, SPHEREFLAKE_ISA_NS::WideWalk<8>>();
}

}  // namespace sphereflake::bvh
