// The wide flake's walks for one ISA: compiled once per variant (isa_variants.cmake) with
// SPHEREFLAKE_ISA_NS and SPHEREFLAKE_KERNELS naming it.

#include <algorithm>

#include "backends/flake-wide/wide_coherence.h"
#include "backends/flake-wide/wide_packet.h"
#include "core/flake_bounds.h"

namespace sphereflake::wide {
namespace SPHEREFLAKE_ISA_NS {
namespace {

constexpr int W = kWidth;

Hit to_hit(const Ray& ray, const FloatRay& fray, float t, const glm::vec3& center, float radius,
           std::uint32_t id) {
    if (id == kNoSphere) return Hit{};
    return to_double_hit(ray, fray, t, center, radius, id);
}

/// Converts `rays` group by group (one packet's worth), walks each group as a packet or ray
/// by ray as the scene's rule says, and calls result(k, float ray, t, id, centre, radius).
template <bool AnyHit, bool Count, typename Result>
void trace_groups(const WideScene& s, std::span<const Ray> rays, Result&& result,
                  TraversalCounts* counts) {
    for (std::size_t k0 = 0; k0 < rays.size(); k0 += W) {
        const int n = static_cast<int>(std::min<std::size_t>(W, rays.size() - k0));
        FloatRay frays[W];
        for (int l = 0; l < n; ++l) frays[l] = to_float_ray(rays[k0 + l], kFlakeSceneBall);
        const bool packet = s.rule == WalkRule::kPacket ||
                            (s.rule == WalkRule::kAuto && n > 1 && coherent(frays, n));
        if (packet) {
            const PacketFound<W> f = walk_packet<AnyHit, Count>(s, frays, n, counts);
            for (int l = 0; l < n; ++l) {
                if (f.id[l] == kNoSphere) {
                    result(k0 + l, frays[l], 0.0f, kNoSphere, glm::vec3(0.0f), 0.0f);
                    continue;
                }
                result(k0 + l, frays[l], f.t[l], f.id[l], packet_center<W>(s, f, l),
                       s.depths[f.depth[l]].radius);
            }
        } else {
            const auto done = [&](int l, const Found& f) {
                result(k0 + l, frays[l], f.t, f.id, found_center(s, f),
                       s.depths[static_cast<std::size_t>(f.depth)].radius);
            };
            switch (s.in_flight) {
                case 1:
                    walk_interleaved<AnyHit, Count, 1>(s, frays, n, counts, done);
                    break;
                case 2:
                    walk_interleaved<AnyHit, Count, 2>(s, frays, n, counts, done);
                    break;
                case 8:
                    walk_interleaved<AnyHit, Count, 8>(s, frays, n, counts, done);
                    break;
                default:
                    walk_interleaved<AnyHit, Count, 4>(s, frays, n, counts, done);
                    break;
            }
        }
    }
}

void intersect(const WideScene& s, std::span<const Ray> rays, std::span<Hit> hits) {
    trace_groups<false, false>(
        s, rays,
        [&](std::size_t k, const FloatRay& fray, float t, std::uint32_t id, const glm::vec3& c,
            float radius) { hits[k] = to_hit(rays[k], fray, t, c, radius, id); },
        nullptr);
}

void occluded(const WideScene& s, std::span<const Ray> rays, std::span<std::uint8_t> blocked) {
    trace_groups<true, false>(
        s, rays,
        [&](std::size_t k, const FloatRay&, float, std::uint32_t id, const glm::vec3&, float) {
            blocked[k] = id != kNoSphere;
        },
        nullptr);
}

void count(const WideScene& s, std::span<const Ray> rays, bool any_hit, TraversalCounts& c) {
    c.rays += rays.size();
    const auto ignore = [](std::size_t, const FloatRay&, float, std::uint32_t, const glm::vec3&,
                           float) {};
    if (any_hit)
        trace_groups<true, true>(s, rays, ignore, &c);
    else
        trace_groups<false, true>(s, rays, ignore, &c);
}

}  // namespace
}  // namespace SPHEREFLAKE_ISA_NS

WideKernels SPHEREFLAKE_KERNELS() {
    return {&SPHEREFLAKE_ISA_NS::intersect, &SPHEREFLAKE_ISA_NS::occluded,
            &SPHEREFLAKE_ISA_NS::count};
}

}  // namespace sphereflake::wide
