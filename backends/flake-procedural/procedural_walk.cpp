// The procedural flake's walks for one ISA: compiled once per variant (isa_variants.cmake)
// with SPHEREFLAKE_ISA_NS and SPHEREFLAKE_KERNELS naming it.

#include <algorithm>

#include "backends/common/group_queries.h"
#include "backends/common/ray_coherence.h"
#include "backends/common/ray_lanes.h"
#include "backends/flake-procedural/procedural_packet.h"
#include "core/flake_bounds.h"

namespace sphereflake::procedural {
namespace SPHEREFLAKE_ISA_NS {
namespace {

constexpr int W = kWidth;

/// The walk of one scene: groups() converts `rays` group by group (one packet's worth, in
/// lanes), walks each group as a packet or ray by ray as the scene's rule says, and calls
/// result(k0, ray lanes, float ray lanes, found) once per group.
struct Walk {
    const ProceduralScene& s;

    template <bool AnyHit, bool Count, typename Result>
    void groups(std::span<const Ray> rays, Result&& result, TraversalCounts* counts) const {
        for (std::size_t k0 = 0; k0 < rays.size(); k0 += W) {
            const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - k0));
            UInts<W> ignore32;  // the stored layouts' narrowed ids: this walk reads all 64 bits
            const RayLanes<W> lanes = load_rays<W>(rays.data() + k0, n, ignore32);
            const FloatRayLanes<W> frays =
                to_float_rays<W>(lanes, ignore32, n, kFlakeSceneBall);
            SphereId ignore[W];
            for (int l = 0; l < n; ++l) ignore[l] = rays[k0 + l].ignore_sphere;
            FoundLanes<W, SphereId> found;
            const bool packet = walks_as_packet<W>(s.rule, frays);
            if (packet) {
                const PacketFound<W> f = walk_packet<AnyHit, Count>(s, frays, ignore, counts);
                for (int l = 0; l < n; ++l) {
                    found.t[l] = f.t[l];
                    found.id[l] = f.id[l];
                    if constexpr (!AnyHit && !Count) {
                        if (f.id[l] == kNoSphere) continue;
                        found.set_sphere(l, f.center[l],
                                         s.depths[static_cast<std::size_t>(f.depth[l])]);
                    }
                }
                result(k0, lanes, frays, found);
                continue;
            }
            FloatRay single[W];
            for (int l = 0; l < n; ++l) single[l] = frays.ray(l);
            const auto done = [&](int l, const Found& f) {
                found.t[l] = f.t;
                found.id[l] = f.id;
                if constexpr (!AnyHit && !Count) {
                    if (f.id == kNoSphere) return;
                    found.set_sphere(l, f.center, s.depths[static_cast<std::size_t>(f.depth)]);
                }
            };
            with_in_flight(s.in_flight, [&](auto flight) {
                walk_interleaved<AnyHit, Count, decltype(flight)::value>(s, single, ignore, n,
                                                                         counts, done);
            });
            result(k0, lanes, frays, found);
        }
    }
};

using Queries = GroupQueries<ProceduralScene, Walk>;

}  // namespace
}  // namespace SPHEREFLAKE_ISA_NS

ProceduralKernels SPHEREFLAKE_KERNELS() {
    return SPHEREFLAKE_ISA_NS::Queries::kernels();
}

}  // namespace sphereflake::procedural
