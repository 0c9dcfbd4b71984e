#include "backends/bvh/bvh_wide.h"

#include <cstring>
#include <stdexcept>
#include <string>

namespace sphereflake::bvh {
namespace {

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
// third of the memory of 1 (docs/experiments.md).
template <int N>
BvhBuildSettings WideBvh<N>::default_settings() {
    return BvhBuildSettings{
        .branching = N, .max_leaf_size = 8, .max_depth = kMaxBvhDepth, .traversal_cost = 4.0f};
}

// The build's peak (as for bvh2, with a smaller tree). Measured with /usr/bin/time -v at
// level 9: bvh8 3.58 GB peak RSS, 71 B/sphere above the process' 150 MB base; level 8:
// bvh4 64, bvh8 68. What stays is 27-30 B/sphere.
template <int N>
std::uint64_t WideBvh<N>::estimate_bytes(int level) {
    return flake_sphere_count(level) * 88 + 64 * 1024;
}

template <int N>
BuildStats WideBvh<N>::build_structure(const FlakeLayout& layout) {
    BuiltFlake flake = build_flake_bvh(layout, this->build_settings());
    const BuildNode& root = flake.tree->root();
    TreeShape shape;
    measure(root, 0, shape);
    if (shape.depth >= kMaxBvhDepth)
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
    this->scene_ = WideTree<N>{nodes_.data(), this->spheres_.data(), this->radius_.data()};
    const std::uint64_t bytes = nodes_.size() * sizeof(WideNode<N>) + this->sphere_bytes();
    return {0, bytes, nodes_.size(), this->spheres_.size()};
}

template class WideBvh<4>;
template class WideBvh<8>;

}  // namespace sphereflake::bvh
