#pragma once
// The group loop of the 9-ary layouts, written once: rays are converted a group (one
// packet's worth) at a time, each group walked as a packet (nine_packet.h) or ray by ray
// from the group's shared first visits (nine_group_start.h, nine_single.h) as the scene's
// rule says (ray_coherence.h), and the answers reported per group in FoundLanes. A layout
// names its family source and its packet hit rule (packet_sinks.h); nothing else differs.
// Per-ISA code.

#include <algorithm>
#include <span>

#include "backends/common/group_queries.h"
#include "backends/common/nine_group_start.h"
#include "backends/common/nine_packet.h"
#include "backends/common/nine_single.h"
#include "backends/common/ray_coherence.h"
#include "backends/common/walk_options.h"
#include "core/flake_bounds.h"

namespace sphereflake::SPHEREFLAKE_ISA_NS {

/// The walk of one scene for GroupQueries. `Source` is made from the scene (Source{&s} or
/// Source(s)); `PacketHits` is LaneHits<W> or ScalarHits<W, Id>.
/// Single rays stepped in turn (interleave.h). Measured (docs/experiments.md): one in flight
/// is 1.2-1.6x slower on random rays, two and eight are within the noise of four.
inline constexpr int kRaysInFlight = 4;

template <typename Scene, typename Source, typename PacketHits>
struct NineWalk {
    static constexpr int W = kWidth;
    using Id = typename Source::Id;
    const Scene& s;

    template <bool AnyHit, bool Count, typename Result>
    void groups(std::span<const Ray> rays, Result&& result, TraversalCounts* counts) const {
        // No rays, nothing to read: backend_has_cost() asks an unbuilt backend (level 0, no
        // depths) whether it counts, with an empty batch.
        if (rays.empty()) return;
        const float near_sq = packet_near_sq<AnyHit>(s.depths[std::size_t(s.level - 1)].radius);
        const Source root(s);
        for (std::size_t k0 = 0; k0 < rays.size(); k0 += W) {
            const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - k0));
            UInts<W> ignore32;  // the stored layouts' narrowed ids
            const RayLanes<W> lanes = load_rays<W>(rays.data() + k0, n, ignore32);
            const FloatRayLanes<W> frays =
                to_float_rays<W>(lanes, ignore32, n, kFlakeSceneBall);
            // Each ray's ignored sphere in the layout's ids: every bit of it where they are
            // 64 bits wide, else the narrowed id (cut to 32 bits instead, an id beyond them
            // would have ignored the stored sphere with its low bits).
            Id ignore[W];
            for (int l = 0; l < n; ++l) {
                if constexpr (sizeof(Id) < sizeof(SphereId))
                    ignore[l] = static_cast<Id>(ignore32[l]);
                else
                    ignore[l] = static_cast<Id>(rays[k0 + l].ignore_sphere);
            }
            FoundLanes<W, Id> found;
            const auto depth_of = [&](int d) -> const auto& {
                return s.depths[std::size_t(d)];
            };
            if (misses_flake(root, frays)) {
                result(k0, lanes, frays, found);
                continue;
            }
            if (const GroupWalk how = group_walk<AnyHit, W>(s.rule, frays, near_sq);
                how != GroupWalk::kSingle) {
                Source source(s);
                PacketHits hits = make_hits(frays, ignore);
                // Only closest-hit packets split (coherence()): any-hit ones get no such code.
                if (how == GroupWalk::kPacketSplits)
                    walk_packet<AnyHit, Count, !AnyHit>(source, frays, hits, counts);
                else
                    walk_packet<AnyHit, Count, false>(source, frays, hits, counts);
                hits.template write<!AnyHit && !Count>(found, n, depth_of);
            } else {
                GroupStart<W, Source> start;
                start.source = Source(s);
                start_group<AnyHit, Count>(start, frays, ignore, counts);
                FloatRay single[W];
                for (int l = 0; l < n; ++l) single[l] = frays.ray(l);
                const auto done = [&](int l, const WalkFound<Id>& f) {
                    found.t[l] = f.t;
                    found.id[l] = f.id;
                    if constexpr (!AnyHit && !Count)
                        if (f.id != f.kNone) found.set_sphere(l, f.centre, depth_of(f.depth));
                };
                walk_interleaved<AnyHit, Count, kRaysInFlight, Source>(single, ignore, n, start,
                                                                       counts, done);
            }
            result(k0, lanes, frays, found);
        }
    }

  private:
    /// True when no ray of the group comes within the root's sphere or meets its bound, as
    /// the walks' first tests decide it (so a group that misses the flake, as the sky's and
    /// most of the floor's rays do, is answered before any walk is chosen or set up).
    static bool misses_flake(const Source& source, const FloatRayLanes<W>& r) {
        const unsigned traced = r.traceable;  // lanes from n on are never traceable
        const glm::vec3 c = source.root_center();
        const LaneProjection<W> p = project_lanes<W>(
            r.ox, r.oy, r.oz, r.dx, r.dy, r.dz, splat<W>(c.x), splat<W>(c.y), splat<W>(c.z));
        const auto& root = source.depth(0);
        const unsigned near_sphere =
            cmp_bits<Cmp::kGe, W>(splat<W>(root.radius_sq) - p.miss_sq, splat<W>(0.0f));
        if (traced & near_sphere) return false;
        if (source.level() == 1) return true;
        const LaneSpan<W> span = ball_span_lanes<W>(p, splat<W>(root.bound_sq));
        return !(traced & mask_bits<W>((span.entry < r.tfar) & (span.exit > r.tnear)));
    }

    static PacketHits make_hits(const FloatRayLanes<W>& frays, const Id* ignore) {
        if constexpr (std::is_constructible_v<PacketHits, const FloatRayLanes<W>&>)
            return PacketHits(frays);
        else
            return PacketHits(ignore);
    }
};

}  // namespace sphereflake::SPHEREFLAKE_ISA_NS
