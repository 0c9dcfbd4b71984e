#pragma once
// A packet's rays taken together as a beam, to skip for the whole packet the children of a
// family that no ray of it can come near: one test per child instead of one per child and
// ray. Conservative, so that the walks stay bit-identical to the single-ray walk: a skipped
// child is one every ray's own test would have missed. Measured in docs/experiments.md (level-6
// render 0.0755 -> 0.069 s with flake-wide). Shared by flake-wide's and flake-procedural's
// packet walks. Per-ISA code.

#include "backends/common/family_visit.h"
#include "backends/common/ray_lanes.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// The packet as one beam: a reference ray (a traced lane's) and how far any other traced
/// ray's origin and direction lie from it. If a point c is farther than reach + spread(c)
/// from the reference ray's line, with spread(c) = origin_gap + (|c - o| + origin_gap) *
/// direction_gap, no ray of the packet passes within reach of c: along any ray i, at the
/// parameter t of its closest approach (|t| <= |c - o_i|), |(o_i + t d_i) - (o + t d)| <=
/// |o_i - o| + |t| |d_i - d|. So a family's children beyond it can be skipped for the whole
/// packet, tested a register of centres at a time, where every ray would have tested each.
struct PacketBeam {
    float ox, oy, oz, dx, dy, dz;
    float origin_gap, direction_gap;  ///< maxima over the traced rays, rounded up
};

template <int W>
inline PacketBeam packet_beam(const FloatRayLanes<W>& r, Ints<W> traced) {
    const int l = __builtin_ctz(r.traceable);
    PacketBeam beam{r.ox[l], r.oy[l], r.oz[l], r.dx[l], r.dy[l], r.dz[l], 0.0f, 0.0f};
    const auto gap = [&](Floats<W> x, Floats<W> y, Floats<W> z, float x0, float y0, float z0) {
        const Floats<W> ax = x - splat<W>(x0), ay = y - splat<W>(y0), az = z - splat<W>(z0);
        const Floats<W> g = sqrt_lanes<W>(ax * ax + ay * ay + az * az);
        return largest_lane<W>(traced ? g : splat<W>(0.0f));  // every gap is 0 or more
    };
    // Rounded up by far more than the few ulps of the float arithmetic above.
    constexpr float kSlack = 1.001f;
    beam.origin_gap = gap(r.ox, r.oy, r.oz, beam.ox, beam.oy, beam.oz) * kSlack;
    beam.direction_gap = gap(r.dx, r.dy, r.dz, beam.dx, beam.dy, beam.dz) * kSlack;
    return beam;
}

/// Bit l: some ray of the beam may pass within `reach` of the centre in lane l. The margin
/// (1e-4 of the distances involved, plus 1e-5) covers the float rounding of this test and
/// of the rays' own tests (a few ulps of those distances, about 1e-6 of them) many times;
/// tests/conformance_test.cpp's grazing bundles catch a margin 1e-5 too tight.
template <int W>
inline unsigned beam_meets_lanes(const PacketBeam& beam, Floats<W> cx, Floats<W> cy,
                                 Floats<W> cz, float reach) {
    const Floats<W> fx = cx - splat<W>(beam.ox), fy = cy - splat<W>(beam.oy),
                    fz = cz - splat<W>(beam.oz);
    const Floats<W> b =
        fx * splat<W>(beam.dx) + fy * splat<W>(beam.dy) + fz * splat<W>(beam.dz);
    const Floats<W> lx = fx - b * splat<W>(beam.dx), ly = fy - b * splat<W>(beam.dy),
                    lz = fz - b * splat<W>(beam.dz);
    const Floats<W> miss_sq = lx * lx + ly * ly + lz * lz;
    const Floats<W> far =
        sqrt_lanes<W>(fx * fx + fy * fy + fz * fz) + splat<W>(beam.origin_gap);
    const Floats<W> allowed = splat<W>(reach + beam.origin_gap + 1e-5f) +
                              far * splat<W>(beam.direction_gap + 1e-4f) +
                              splat<W>(1e-4f * reach);
    return cmp_bits<Cmp::kLe, W>(miss_sq, allowed * allowed);
}

/// Bit j: some ray of the beam may pass within `reach` of child j of a family whose centres
/// `centres(c, x, y, z)` gives a register at a time (as visit_family() takes them).
template <int W, typename Centres>
inline unsigned beam_meets_family(const PacketBeam& beam, Centres&& centres, float reach) {
    unsigned bits = 0;
    for (int c = 0; c < kFamilyChunks<W>; ++c) {
        Floats<W> x, y, z;
        centres(c, x, y, z);
        bits |= beam_meets_lanes<W>(beam, x, y, z, reach) << (c * W);
    }
    return bits & ((1u << 9) - 1);  // lanes past child 8 hold no child
}

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
