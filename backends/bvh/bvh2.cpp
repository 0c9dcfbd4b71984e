#include "backends/bvh/bvh2.h"

#include <stdexcept>
#include <utility>

namespace sphereflake::bvh {
namespace {

/// Nodes and leaves of a built tree, checked to fit the layout.
struct TreeShape {
    std::uint64_t pairs = 0;
    unsigned depth = 0;
};

void measure(const BuildNode& node, unsigned depth, TreeShape& shape) {
    shape.depth = std::max(shape.depth, depth);
    if (node.leaf) return;
    if (node.count != 2)
        throw std::logic_error("bvh2: Embree made a node of " + std::to_string(node.count) +
                               " children");
    ++shape.pairs;
    for (const BuildNode* child : node.children()) measure(*child, depth + 1, shape);
}

/// Writes the tree depth first: a node's children pair, then the first child's subtree.
struct Flattener {
    const BuiltFlake& flake;
    std::vector<Bvh2Pair>& pairs;
    std::vector<LeafSphere>& spheres;
    std::uint32_t next_pair = 0;
    std::uint32_t next_sphere = 0;

    void emit(const BuildNode& node, const BuildBox& box, Bvh2Node& out) {
        out.lower = box.lower;
        out.upper = box.upper;
        if (node.leaf) {
            out.first = next_sphere;
            out.count = node.count;
            for (const std::uint32_t id : node.prims())
                spheres[next_sphere++] = flake.by_id[id];
            return;
        }
        const std::uint32_t pair = next_pair++;
        out.first = pair;
        out.count = 0;
        for (int i = 0; i < 2; ++i)
            emit(*node.children()[i], node.bounds()[i], pairs[pair].child[i]);
    }
};

BuildBox root_box(const BuildNode& root, const BuiltFlake& flake) {
    if (root.leaf) return leaf_box(root.prims(), flake);
    BuildBox box = empty_box();
    for (const BuildBox& b : root.bounds()) box = box_union(box, b);
    return box;
}

}  // namespace

// A box step costed at four sphere tests: at levels 6 and 8 as fast as 1 or 2 and half
// the memory (docs/experiments.md).
BvhBuildSettings Bvh2::default_settings() {
    return BvhBuildSettings{
        .branching = 2, .max_leaf_size = 4, .max_depth = kMaxBvhDepth, .traversal_cost = 4.0f};
}

// The build's peak, not what stays: the id-order spheres (16 B), Embree's build primitives
// (32 B) and its tree live together, then the tree and our nodes. Measured with
// /usr/bin/time -v at level 9: 4.13 GB peak RSS, 82 B/sphere above the process' 150 MB
// base (level 8: 79); what stays is 37 B/sphere.
std::uint64_t Bvh2::estimate_bytes(int level) {
    return flake_sphere_count(level) * 96 + 64 * 1024;
}

BuildStats Bvh2::build_structure(const FlakeLayout& layout) {
    BuiltFlake flake = build_flake_bvh(layout, build_settings());
    const BuildNode& root = flake.tree->root();
    TreeShape shape;
    measure(root, 0, shape);
    if (shape.depth >= kMaxBvhDepth) throw std::logic_error("bvh2: tree deeper than its stack");
    pairs_.assign(shape.pairs, Bvh2Pair{});
    spheres_.resize(flake.by_id.size());
    radius_ = flake.radius;
    Flattener flat{flake, pairs_, spheres_};
    flat.emit(root, root_box(root, flake), root_);
    scene_ = Bvh2Tree{&root_, pairs_.data(), spheres_.data(), radius_.data()};
    const std::uint64_t bytes = pairs_.size() * sizeof(Bvh2Pair) + sphere_bytes();
    return {0, bytes, 1 + 2 * pairs_.size(), spheres_.size()};
}

}  // namespace sphereflake::bvh
