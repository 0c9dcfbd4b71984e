// The wide flake's walks for one ISA: compiled once per variant (isa_variants.cmake) with
// SPHEREFLAKE_ISA_NS and SPHEREFLAKE_KERNELS naming it.

#include <algorithm>
#include <cstring>

#include "backends/common/group_queries.h"
#include "backends/common/ray_coherence.h"
#include "backends/flake-wide/wide_group_start.h"
#include "backends/flake-wide/wide_packet.h"
#include "core/flake_bounds.h"

namespace sphereflake::wide {
namespace SPHEREFLAKE_ISA_NS {
namespace {

constexpr int W = kWidth;

/// The walk of one scene: groups() converts `rays` group by group (one packet's worth),
/// walks each group as a packet or ray by ray as the scene's rule says, and calls
/// result(k0, ray lanes, float ray lanes, found) once per group.
struct Walk {
    const WideScene& s;

    template <bool AnyHit, bool Count, typename Result>
    void groups(std::span<const Ray> rays, Result&& result, TraversalCounts* counts) const {
        for (std::size_t k0 = 0; k0 < rays.size(); k0 += W) {
            const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - k0));
            UInts<W> ignore;
            const RayLanes<W> lanes = load_rays<W>(rays.data() + k0, n, ignore);
            const FloatRayLanes<W> frays = to_float_rays<W>(lanes, ignore, n, kFlakeSceneBall);
            const bool packet = walks_as_packet<W>(s.rule, frays);
            FoundLanes<W> found;
            if (packet) {
                const PacketFound<W> f = walk_packet<AnyHit, Count>(s, frays, counts);
                std::memcpy(found.t, &f.t, sizeof found.t);
                std::memcpy(found.id, &f.id, sizeof found.id);
                if constexpr (!AnyHit && !Count) {
                    std::memcpy(found.cx, &f.cx, sizeof found.cx);
                    std::memcpy(found.cy, &f.cy, sizeof found.cy);
                    std::memcpy(found.cz, &f.cz, sizeof found.cz);
                    for (int l = 0; l < n; ++l) {
                        if (f.id[l] == kNoStoredSphere) continue;
                        const WideDepth& depth = s.depths[f.depth[l]];
                        found.radius[l] = depth.radius;
                        found.inverse_radius[l] = depth.inverse_radius;
                    }
                }
            } else {
                const GroupStart<W> start = start_group<AnyHit, Count>(s, frays, counts);
                FloatRay single[W];
                for (int l = 0; l < n; ++l) single[l] = frays.ray(l);
                const auto done = [&](int l, const Found& f) {
                    found.t[l] = f.t;
                    found.id[l] = f.id;
                    if constexpr (!AnyHit && !Count) {
                        if (f.id == kNoStoredSphere) return;
                        found.set_sphere(l, found_center(s, f),
                                         s.depths[static_cast<std::size_t>(f.depth)]);
                    }
                };
                with_in_flight(s.in_flight, [&](auto flight) {
                    walk_interleaved<AnyHit, Count, decltype(flight)::value>(
                        s, single, n, start, counts, done);
                });
            }
            result(k0, lanes, frays, found);
        }
    }
};

using Queries = GroupQueries<WideScene, Walk>;

}  // namespace

void build_families(const FlakeLayout& layout, Family* families);  // wide_build.cpp
}  // namespace SPHEREFLAKE_ISA_NS

WideKernels SPHEREFLAKE_KERNELS() {
    return SPHEREFLAKE_ISA_NS::Queries::kernels(&SPHEREFLAKE_ISA_NS::build_families);
}

}  // namespace sphereflake::wide
