#pragma once
// The ray sets every backend is timed on, built once per level outside the timed loops.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/backend.h"

namespace sphereflake::bench {

/// What a trace benchmark shoots: the 2005 view's primary and shadow rays, seeded random
/// rays, and the balls scene's reflection rays (every depth) and shadow rays toward its
/// three lights, captured from a render.
enum class RayKind { kPrimary, kShadow, kRandom, kReflect, kLights };

/// Whether `kind` is traced on the balls scene's flake (SPD's placement).
inline bool on_balls(RayKind kind) {
    return kind == RayKind::kReflect || kind == RayKind::kLights;
}
/// Whether `kind` asks any-hit queries.
inline bool any_hit(RayKind kind) {
    return kind == RayKind::kShadow || kind == RayKind::kLights;
}

const char* to_string(RayKind kind);

/// The default view's primary rays (size^2, 4 spp), pixel by pixel.
std::vector<Ray> primary_rays(int size);

/// The shadow rays of the lit primary hits of `reference` (start at p, ignore the sphere).
std::vector<Ray> shadow_rays(const Backend& reference, const std::vector<Ray>& primary);

/// `count` seeded incoherent rays from a ball of radius 3 through the flake's ball.
std::vector<Ray> random_rays(std::size_t count, std::uint64_t seed);

/// What a backend answered on a ray set, summed: compared before anything is timed.
struct HitChecksum {
    std::uint64_t hits = 0;
    double sum_t = 0;
    std::uint64_t sum_ids = 0;
    std::vector<SphereId> spheres;  ///< per ray, for agreement counts

    /// Share of rays on which both name the same sphere (or both miss).
    double agreement(const HitChecksum& other) const;
    bool operator==(const HitChecksum& o) const {
        return hits == o.hits && sum_t == o.sum_t && sum_ids == o.sum_ids;
    }
};

/// The backend's traversal counts over `rays`, in parallel batches; nullopt where it
/// cannot count.
std::optional<TraversalCounts> count_work(const Backend& backend, const std::vector<Ray>& rays,
                                          bool any_hit);

/// Traces `rays` with `backend` on `threads` threads (closest hits, or any hit for shadow
/// rays), in batches of 1,024 as the renderer does. Returns the checksum when asked.
HitChecksum trace(const Backend& backend, const std::vector<Ray>& rays, bool any_hit,
                  int threads, bool checksum);

}  // namespace sphereflake::bench
