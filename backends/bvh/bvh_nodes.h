#pragma once
// The node structs of the generic SAH BVH (bvh2, bvh4, bvh8) and the sphere records of its
// leaves. Boxes are float, rounded outwards, so that a box holds its spheres after every
// rounding of the float walk (see conservative_box in bvh_build.cpp). Plain data: the host
// code builds it, the walks compiled once per ISA (bvh_walk.h) only read it.

#include <cmath>
#include <cstdint>

#include <glm/vec3.hpp>

namespace sphereflake::bvh {

/// A sphere of a leaf, stored in leaf order: 16 bytes. The radius is one per flake depth,
/// so the depth rides in the id's top four bits and the radius comes from a table.
struct alignas(16) LeafSphere {
    glm::vec3 center;      // 12: float centre, as every float backend rounds it
    std::uint32_t packed;  //  4: sphere id (bits 0-27) | depth (bits 28-31)

    static constexpr int kDepthShift = 28;
    std::uint32_t id() const { return packed & ((1u << kDepthShift) - 1); }
    std::uint32_t depth() const { return packed >> kDepthShift; }
};
static_assert(sizeof(LeafSphere) == 16);

/// The deepest flake level the leaf records and child references can name (level 9: 48 M
/// spheres; level 10 would need 29-bit ids).
inline constexpr int kMaxBvhLevel = 9;

/// The builder's depth limit, which sizes the walks' stacks.
inline constexpr unsigned kMaxBvhDepth = 64;

/// bvh2: one box per node, two children stored side by side (one 64-byte line), so a
/// visit tests both children's boxes from one fetch. 32 bytes.
struct alignas(32) Bvh2Node {
    glm::vec3 lower;      // 12
    std::uint32_t first;  //  4: inner: index of the first child (the second follows);
                          //     leaf: first LeafSphere
    glm::vec3 upper;      // 12
    std::uint32_t count;  //  4: 0 for an inner node, else the leaf's spheres
};
static_assert(sizeof(Bvh2Node) == 32);

/// The two children of an inner node, on one 64-byte line.
struct alignas(64) Bvh2Pair {
    Bvh2Node child[2];  // 64
};
static_assert(sizeof(Bvh2Pair) == 64);

/// A child of a wide node: an inner node's index, or a leaf's first sphere and count.
struct ChildRef {
    static constexpr std::uint32_t kLeaf = 1u << 31;
    static constexpr int kCountShift = 27;  // count - 1 in bits 27-30: leaves of 1..16
    static constexpr std::uint32_t kFirstMask = (1u << kCountShift) - 1;

    static std::uint32_t leaf(std::uint32_t first, std::uint32_t count) {
        return kLeaf | (count - 1) << kCountShift | first;
    }
    static bool is_leaf(std::uint32_t ref) { return ref & kLeaf; }
    static std::uint32_t first(std::uint32_t ref) { return ref & kFirstMask; }
    static std::uint32_t count(std::uint32_t ref) { return ((ref >> kCountShift) & 15) + 1; }
};

/// bvh4/bvh8: the boxes of N children as SoA floats, tested against one ray in N lanes.
/// Rows are lower x, upper x, lower y, upper y, lower z, upper z, so the walk picks the
/// near and far plane of an axis by the sign of the ray's direction (row 2a + sign).
/// An unused lane has lower = +inf, upper = -inf: its near plane is +inf for every ray.
/// N = 8: 224 bytes, N = 4: 112 bytes.
template <int N>
struct alignas(N * sizeof(float)) WideNode {
    float bounds[6][N];         // 24 N: SoA child boxes
    std::uint32_t children[N];  //  4 N: ChildRef of each lane (0 in unused lanes)
};
static_assert(sizeof(WideNode<4>) == 112);
static_assert(sizeof(WideNode<8>) == 224);

/// What a walk reads of a built bvh2: views into the backend's arrays.
struct Bvh2Tree {
    const Bvh2Node* root;       ///< the whole tree's box
    const Bvh2Pair* pairs;      ///< children pairs, depth first
    const LeafSphere* spheres;  ///< in leaf order
    const float* radius;        ///< sphere radius per flake depth
};

/// What a walk reads of a built bvh4/bvh8; the root is nodes[0].
template <int N>
struct WideTree {
    const WideNode<N>* nodes;
    const LeafSphere* spheres;
    const float* radius;
};

}  // namespace sphereflake::bvh
