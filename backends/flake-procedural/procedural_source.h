#pragma once
// flake-procedural as a family source (backends/common/family_source.h): a family's centres
// are placed when its node is opened, in double from the parent's centre and axis with the
// generator's arithmetic, then rounded to float as the stored layouts round them. Per-ISA
// code.
//
// Why a placed family per depth is enough: a depth-first walk opens a node of depth d only
// when no node of depth d + 1 opened before is still pending (every pending entry of depth
// d + 1 lies above it on the stack and was popped first), so families[d + 1], which only
// those entries read, is free to hold the new node's children.

#include <glm/vec3.hpp>

#include "backends/flake-procedural/procedural_place.h"

namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS {

struct PlacedFamilies {
    using Id = SphereId;
    /// A node: its lane in the family placed at its depth.
    struct Node {
        std::int32_t lane;
    };
    static constexpr int kMaxLevel = kMaxProceduralLevel;

    /// The children of one node, placed.
    struct Children {
        FloatFamily f;
        Id first_id;

        void centres(int c, Floats<kWidth>& x, Floats<kWidth>& y, Floats<kWidth>& z) const {
            x = f.x[c], y = f.y[c], z = f.z[c];
        }
        glm::vec3 centre(int j) const {
            constexpr int W = kWidth;
            return {f.x[j / W][j % W], f.y[j / W][j % W], f.z[j / W][j % W]};
        }
        Node child(int j) const { return {j}; }
    };

    const ProceduralScene* s = nullptr;
    /// families[d]: the children placed at depth d; families[0] holds the root alone.
    PlacedFamily families[kMaxProceduralLevel];

    PlacedFamilies() = default;  ///< for walkers, which adopt() a group's
    explicit PlacedFamilies(const ProceduralScene& scene) : s(&scene) {
        PlacedFamily& root = families[0];
        root.cx[0] = root.cy[0] = root.cz[0] = 0.0;
        root.ax[0] = s->root_axis.x, root.ay[0] = s->root_axis.y, root.az[0] = s->root_axis.z;
        root.first_id = 0;
    }

    int level() const { return s->level; }
    const ProceduralDepth& depth(int d) const { return s->depths[static_cast<std::size_t>(d)]; }
    glm::vec3 root_center() const { return glm::vec3(0.0f); }
    Node root() const { return {0}; }
    Children open(const Node& n, int depth) {
        Children children;
        children.first_id =
            place_child_family(*s, families, depth, n.lane, children.f).first_id;
        return children;
    }
    void prefetch(const Node&) const {}
    /// A walk carries on from the group's source: the root and the root's family it placed.
    void adopt(const PlacedFamilies& group) {
        s = group.s;
        families[0] = group.families[0];
        families[1] = group.families[1];
    }
};

}  // namespace sphereflake::procedural::SPHEREFLAKE_ISA_NS
