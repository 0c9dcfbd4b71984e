#include "bench/bench_rays.h"

#include <cmath>
#include <mutex>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/camera.h"
#include "core/exact_math.h"
#include "core/seeded_random.h"
#include "core/shading.h"

namespace sphereflake::bench {
namespace {

constexpr std::size_t kBatch = 1024;

}  // namespace

const char* to_string(RayKind kind) {
    switch (kind) {
        case RayKind::kPrimary:
            return "primary";
        case RayKind::kShadow:
            return "shadow";
        case RayKind::kRandom:
            return "random";
        case RayKind::kReflect:
            return "reflect";
        case RayKind::kLights:
            return "lights";
    }
    return "?";
}

std::vector<Ray> primary_rays(int size) {
    const View view{size, size, 4};
    const Camera camera(view);
    std::vector<Ray> rays;
    rays.reserve(std::size_t(view.width) * view.height * view.spp);
    for (int i = 0; i < view.height; ++i)
        for (int j = 0; j < view.width; ++j)
            for (int s = 0; s < view.spp; ++s) rays.push_back(camera.primary_ray(i, j, s));
    return rays;
}

std::vector<Ray> shadow_rays(const Backend& reference, const std::vector<Ray>& primary) {
    std::vector<Hit> hits(primary.size());
    tbb::parallel_for(std::size_t(0), primary.size(), kBatch, [&](std::size_t b) {
        const std::size_t n = std::min(kBatch, primary.size() - b);
        reference.intersect(std::span(primary).subspan(b, n), std::span(hits).subspan(b, n));
    });
    std::vector<Ray> shadows;
    for (std::size_t k = 0; k < primary.size(); ++k)
        if (hits[k].hit() && diffuse(hits[k]) > 0)
            shadows.push_back(shadow_ray(primary[k], hits[k], ShadowRule::kIgnoreOwnSphere));
    return shadows;
}

std::vector<Ray> random_rays(std::size_t count, std::uint64_t seed) {
    SeededRandom random(seed);
    std::vector<Ray> rays(count);
    for (Ray& r : rays) {
        r.origin = random.unit_vector() * 3.0;
        r.direction = normalize(random.in_ball(2.0) - r.origin);
    }
    return rays;
}

std::optional<TraversalCounts> count_work(const Backend& backend, const std::vector<Ray>& rays,
                                          bool any_hit) {
    if (!backend.count_traversal({}, any_hit)) return std::nullopt;
    std::mutex mutex;
    TraversalCounts total;
    tbb::parallel_for(std::size_t(0), rays.size(), kBatch, [&](std::size_t b) {
        const auto c = backend.count_traversal(
            std::span(rays).subspan(b, std::min(kBatch, rays.size() - b)), any_hit);
        std::lock_guard lock(mutex);
        total += *c;
    });
    return total;
}

double HitChecksum::agreement(const HitChecksum& other) const {
    std::size_t same = 0;
    for (std::size_t k = 0; k < spheres.size() && k < other.spheres.size(); ++k)
        same += spheres[k] == other.spheres[k];
    return spheres.empty() ? 1.0 : double(same) / double(spheres.size());
}

HitChecksum trace(const Backend& backend, const std::vector<Ray>& rays, bool any_hit,
                  int threads, bool checksum) {
    std::vector<Hit> hits(checksum && !any_hit ? rays.size() : 0);
    std::vector<std::uint8_t> blocked(checksum && any_hit ? rays.size() : 0);
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(std::size_t(0), rays.size(), kBatch, [&](std::size_t b) {
            const std::size_t n = std::min(kBatch, rays.size() - b);
            const auto batch = std::span(rays).subspan(b, n);
            if (any_hit) {
                std::uint8_t local[kBatch];
                backend.occluded(
                    batch, checksum ? std::span(blocked).subspan(b, n) : std::span(local, n));
            } else {
                Hit local[kBatch];
                backend.intersect(
                    batch, checksum ? std::span(hits).subspan(b, n) : std::span(local, n));
            }
        });
    });
    HitChecksum sum;
    if (!checksum) return sum;
    sum.spheres.resize(rays.size());
    for (std::size_t k = 0; k < rays.size(); ++k) {
        const bool hit = any_hit ? blocked[k] != 0 : hits[k].hit();
        sum.hits += hit;
        sum.spheres[k] = any_hit ? (hit ? 1u : kNoSphere) : hits[k].sphere;
        if (!any_hit && hit) {
            sum.sum_t += hits[k].t;
            sum.sum_ids += hits[k].sphere;
        }
    }
    return sum;
}

}  // namespace sphereflake::bench
