#include "backends/bvh/bvh_wide.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "backends/bvh/bvh_lanes.h"

namespace sphereflake::bvh {
namespace {

constexpr unsigned kMaxDepth = 64;

struct TreeShape {
    std::uint64_t inner = 0;
    unsigned depth = 0;
};

void measure(const BuildNode& node, unsigned depth, TreeShape& shape) {
    shape.depth = std::max(shape.depth, depth);
    if (node.leaf) return;
    ++shape.inner;
    for (const BuildNode* child : node.children()) measure(*child, depth + 1, shape);
}

/// Writes the tree depth first, each node before its children's subtrees.
template <int N>
struct Flattener {
    const BuiltFlake& flake;
    std::vector<WideNode<N>>& nodes;
    std::vector<LeafSphere>& spheres;
    std::uint32_t next_node = 0;
    std::uint32_t next_sphere = 0;

    std::uint32_t leaf(const BuildNode& node) {
        if (node.count > 16) throw std::logic_error("wide bvh: a leaf of more than 16 spheres");
        const std::uint32_t first = next_sphere;
        for (const std::uint32_t id : node.prims()) spheres[next_sphere++] = flake.by_id[id];
        return ChildRef::leaf(first, node.count);
    }

    /// A node whose lanes hold `count` children; the rest stay empty.
    template <typename Child>
    std::uint32_t node(std::span<const BuildBox> boxes, Child&& child) {
        const std::uint32_t index = next_node++;
        for (int l = 0; l < N; ++l) {
            const bool used = l < static_cast<int>(boxes.size());
            const BuildBox b = used ? boxes[l] : empty_box();
            for (int a = 0; a < 3; ++a) {
                nodes[index].bounds[2 * a][l] = b.lower[a];
                nodes[index].bounds[2 * a + 1][l] = b.upper[a];
            }
            nodes[index].children[l] = used ? child(l) : 0;
        }
        return index;
    }

    std::uint32_t inner(const BuildNode& n) {
        if (n.count > N) throw std::logic_error("wide bvh: Embree made too wide a node");
        return node(n.bounds(), [&](int l) {
            const BuildNode& c = *n.children()[static_cast<std::size_t>(l)];
            return c.leaf ? leaf(c) : inner(c);
        });
    }
};

}  // namespace

// A box step costed at four sphere tests: the fastest of 1, 2, 4 at levels 6 and 8, and a
// third of the memory of 1 (docs/layouts.md).
template <int N>
BvhBuildSettings WideBvh<N>::settings() {
    return BvhBuildSettings{
        .branching = N, .max_leaf_size = 8, .max_depth = kMaxDepth, .traversal_cost = 4.0f};
}

// The build's peak (as for bvh2, with a smaller tree). Measured with /usr/bin/time -v at
// level 9: bvh8 3.58 GB peak RSS, 71 B/sphere above the process' 150 MB base; level 8:
// bvh4 64, bvh8 68. What stays is 27-30 B/sphere.
template <int N>
std::uint64_t WideBvh<N>::estimate_bytes(int level) {
    return flake_sphere_count(level) * 88 + 64 * 1024;
}

template <int N>
BuildStats WideBvh<N>::build_structure(int level) {
    BuiltFlake flake = build_flake_bvh(level, this->settings_);
    const BuildNode& root = flake.tree->root();
    TreeShape shape;
    measure(root, 0, shape);
    if (shape.depth >= kMaxDepth)
        throw std::logic_error("wide bvh: tree deeper than its stack");
    nodes_.assign(std::max<std::uint64_t>(shape.inner, 1), WideNode<N>{});
    this->spheres_.resize(flake.by_id.size());
    this->radius_ = flake.radius;
    Flattener<N> flat{flake, nodes_, this->spheres_};
    if (root.leaf) {
        // A flake small enough for one leaf still gets a root node, so the walk starts at one.
        const BuildBox box = leaf_box(root.prims(), flake);
        flat.node(std::span(&box, 1), [&](int) { return flat.leaf(root); });
    } else {
        flat.inner(root);
    }
    const std::uint64_t bytes = nodes_.size() * sizeof(WideNode<N>) + this->sphere_bytes();
    return {0, bytes, nodes_.size(), this->spheres_.size()};
}

template <int N>
template <bool AnyHit, bool Count>
void WideBvh<N>::walk(const FloatRay& r, Closest& c, TraversalCounts* counts) const {
    using L = Lanes<N>;
    using Floats = typename L::Floats;
    const SlabRay s = slab_ray(r);
    const Floats ox = L::splat(s.origin.x), oy = L::splat(s.origin.y),
                 oz = L::splat(s.origin.z);
    const Floats ix = L::splat(s.inv.x), iy = L::splat(s.inv.y), iz = L::splat(s.inv.z);
    const Floats tnear = L::splat(r.tnear);
    // Rows of the near and far planes per axis (bvh_nodes.h).
    const int nx = s.sign[0], ny = 2 + s.sign[1], nz = 4 + s.sign[2];
    const int fx = 1 - s.sign[0], fy = 3 - s.sign[1], fz = 5 - s.sign[2];

    std::uint32_t stack[(N - 1) * kMaxDepth + 1];
    float stack_entry[(N - 1) * kMaxDepth + 1];
    int top = 0;
    std::uint32_t ref = 0;  // the root node
    for (;;) {
        if (!ChildRef::is_leaf(ref)) {
            // All N child boxes at once; NaN-dropping max/min keep a bound a 0 * inf slab
            // would spoil.
            if constexpr (Count) ++counts->nodes;
            const WideNode<N>& node = nodes_[ref];
            Floats entry = L::max((L::load(node.bounds[nx]) - ox) * ix, tnear);
            entry = L::max((L::load(node.bounds[ny]) - oy) * iy, entry);
            entry = L::max((L::load(node.bounds[nz]) - oz) * iz, entry);
            Floats exit = L::min((L::load(node.bounds[fx]) - ox) * ix, L::splat(c.t));
            exit = L::min((L::load(node.bounds[fy]) - oy) * iy, exit);
            exit = L::min((L::load(node.bounds[fz]) - oz) * iz, exit);
            unsigned hits = L::bits_le(entry, exit);
            if (hits) {
                // Push the hit children, keeping the pushed run sorted far to near so that
                // the nearest ends on top; then take it. Any hit takes them in lane order:
                // any sphere ends the walk, and skipping the sort measured 10-20% faster
                // on shadow rays (docs/layouts.md).
                float e[N];
                L::store(e, entry);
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
        } else if (test_leaf<AnyHit, Count>(this->spheres_.data(), ChildRef::first(ref),
                                            ChildRef::count(ref), r, this->radius_, c,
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

template class WideBvh<4>;
template class WideBvh<8>;
template class BvhBackend<WideBvh<4>>;
template class BvhBackend<WideBvh<8>>;

}  // namespace sphereflake::bvh
