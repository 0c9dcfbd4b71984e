#pragma once
// flake-wide as a family source (backends/common/family_source.h): a family's centres are
// read from its stored slot, and a child's family is found by its breadth-first index.
// Per-ISA code.

#include <cstdint>

#include <glm/vec3.hpp>

#include "backends/common/simd_lanes.h"
#include "backends/flake-wide/wide_scene.h"

namespace sphereflake::wide::SPHEREFLAKE_ISA_NS {

using namespace sphereflake::SPHEREFLAKE_ISA_NS;

/// Register c of a stored family's 9 centres, as the lane visits take them (lanes past
/// child 8 are zeros; nothing past the family is read).
template <int W>
inline void stored_centres(const Family& fam, int c, Floats<W>& x, Floats<W>& y, Floats<W>& z) {
    const int lanes = std::min(W, 9 - c * W);
    x = load_first<W>(fam.x + c * W, lanes), y = load_first<W>(fam.y + c * W, lanes),
    z = load_first<W>(fam.z + c * W, lanes);
}

struct StoredFamilies {
    using Id = std::uint32_t;
    /// A node: its family's breadth-first index (the node's own, as families[k] holds the
    /// children of the inner node with breadth-first index k) and its pre-order id.
    struct Node {
        std::uint32_t family, id;
    };
    static constexpr int kMaxLevel = kMaxFlakeLevel;

    /// The children of one node, as stored.
    struct Children {
        const Family& fam;
        std::uint32_t index;
        Id first_id;
        std::uint32_t id_step;

        void centres(int c, Floats<kWidth>& x, Floats<kWidth>& y, Floats<kWidth>& z) const {
            stored_centres<kWidth>(fam, c, x, y, z);
        }
        glm::vec3 centre(int j) const { return {fam.x[j], fam.y[j], fam.z[j]}; }
        Node child(int j) const {
            const auto k = static_cast<std::uint32_t>(j);
            return {9 * index + 1 + k, first_id + k * id_step};
        }
    };

    const WideScene* s = nullptr;

    StoredFamilies() = default;  ///< for walkers, which adopt() a group's
    explicit StoredFamilies(const WideScene& scene) : s(&scene) {}

    int level() const { return s->level; }
    const WideDepth& depth(int d) const { return s->depths[static_cast<std::size_t>(d)]; }
    glm::vec3 root_center() const { return s->root_center; }
    Node root() const { return {0, 0}; }
    Children open(const Node& n, int depth) const {
        return {s->families[n.family], n.family, n.id + 1,
                s->depths[static_cast<std::size_t>(depth) + 1].id_step};
    }
    /// Every cache line of n's family: 108 bytes at a stride of 108 span three lines more
    /// often than two, and the walk reads all of them (x, y and z).
    void prefetch(const Node& n) const {
        const char* first = reinterpret_cast<const char*>(&s->families[n.family]);
        __builtin_prefetch(first);
        __builtin_prefetch(first + 64);
        __builtin_prefetch(first + sizeof(Family) - 1);
    }
    /// A walk carries on from the group's source: nothing to take but the scene.
    void adopt(const StoredFamilies& group) { s = group.s; }
};

}  // namespace sphereflake::wide::SPHEREFLAKE_ISA_NS
