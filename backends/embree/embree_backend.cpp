#include "backends/embree/embree_backend.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <vector>

#include "backends/embree/embree_api.h"
#include "core/backend_options.h"
#include "core/flake.h"
#include "core/flake_bounds.h"
#include "core/float_ray.h"

namespace sphereflake {

EmbreeOptions parse_embree_options(const std::string& text) {
    using Q = EmbreeOptions::Quality;
    using P = EmbreeOptions::Path;
    // Each option word and what it sets.
    static const std::map<std::string, void (*)(EmbreeOptions&)> kOptions = {
        {"quality=low", [](EmbreeOptions& o) { o.quality = Q::kLow; }},
        {"quality=medium", [](EmbreeOptions& o) { o.quality = Q::kMedium; }},
        {"quality=high", [](EmbreeOptions& o) { o.quality = Q::kHigh; }},
        {"path=1", [](EmbreeOptions& o) { o.path = P::kSingle; }},
        {"path=4", [](EmbreeOptions& o) { o.path = P::kPacket4; }},
        {"path=8", [](EmbreeOptions& o) { o.path = P::kPacket8; }},
        {"path=16", [](EmbreeOptions& o) { o.path = P::kPacket16; }},
        {"path=stream", [](EmbreeOptions& o) { o.path = P::kStream; }},
        {"compact", [](EmbreeOptions& o) { o.compact = true; }},
        {"robust", [](EmbreeOptions& o) { o.robust = true; }},
    };
    constexpr const char* kAllowed =
        "allowed: quality=low|medium|high, path=1|4|8|16|stream, compact, robust";
    EmbreeOptions options;
    for (const BackendOption& part : split_backend_options("embree", text, kAllowed)) {
        const auto found = kOptions.find(part.word);
        if (found == kOptions.end())
            throw std::invalid_argument("unknown Embree option '" + part.word + "'; " +
                                        kAllowed);
        found->second(options);
    }
    return options;
}

template <EmbreeGeometry G>
EmbreeBackend<G>::EmbreeBackend(EmbreeOptions options) : options_(options) {}

template <EmbreeGeometry G>
EmbreeBackend<G>::~EmbreeBackend() = default;

// Embree's own structure is not known before it is built. Measured at level 9 (48.4 M
// spheres): user geometry peaks at 6.03 GiB of process memory (134 B/sphere, our 16-byte
// sphere buffer and the build's temporaries included) and keeps 98.8 B/sphere; built-in
// spheres peak at 2.32 GiB (50 B/sphere) while Embree's memory monitor reports 60.4
// B/sphere. The estimate is the larger of the two, rounded up, plus Embree's fixed
// overhead (about 1 KiB for a one-sphere scene).
template <EmbreeGeometry G>
std::uint64_t EmbreeBackend<G>::estimate_bytes(int level) {
    const std::uint64_t per_sphere = G == EmbreeGeometry::kUser ? 136 : 64;
    return flake_sphere_count(level) * per_sphere + 64 * 1024;
}

template <EmbreeGeometry G>
BuildStats EmbreeBackend<G>::build_structure(const FlakeLayout& layout) {
    const std::uint64_t count = layout.sphere_count();
    scene_.reset();
    spheres_.assign(count, glm::vec4(0.0f));
    generate_flake(layout, [&](const FlakeNode& n) {
        spheres_[n.index] = glm::vec4(glm::vec3(n.center), static_cast<float>(n.radius));
    });
    scene_ = std::make_unique<EmbreeScene>(G, options_, spheres_);
    return {0, count * sizeof(glm::vec4) + scene_->memory_bytes(), count, count};
}

namespace {

/// The rays of a batch that can hit anything, as float rays, and where each came from.
/// Embree never sees a NaN or infinite ray (its assertions abort on them), nor an empty
/// segment: a far ray whose segment ends before the flake's ball has, once rebased, a
/// negative tfar, and Embree's packet paths mark such lanes "occluded".
struct FloatBatch {
    std::vector<FloatRay> rays;
    std::vector<std::size_t> source;

    explicit FloatBatch(std::span<const Ray> batch) {
        rays.reserve(batch.size());
        source.reserve(batch.size());
        for (std::size_t k = 0; k < batch.size(); ++k) {
            const FloatRay fray = to_float_ray(batch[k], kFlakeSceneBall);
            if (!fray.traceable || !(fray.tfar > std::max(fray.tnear, 0.0f))) continue;
            rays.push_back(fray);
            source.push_back(k);
        }
    }
};

}  // namespace

template <EmbreeGeometry G>
void EmbreeBackend<G>::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    std::fill(hits.begin(), hits.end(), Hit{});
    const FloatBatch batch(rays);
    std::vector<EmbreeAnswer> answers(batch.rays.size());
    scene_->intersect(batch.rays, answers);
    for (std::size_t m = 0; m < answers.size(); ++m) {
        if (answers[m].sphere == kNoStoredSphere) continue;
        const std::size_t k = batch.source[m];
        const glm::vec4& s = spheres_[answers[m].sphere];
        hits[k] = to_double_hit(rays[k], batch.rays[m], answers[m].t, glm::vec3(s), s.w,
                                answers[m].sphere);
    }
}

template <EmbreeGeometry G>
void EmbreeBackend<G>::occluded(std::span<const Ray> rays,
                                std::span<std::uint8_t> blocked) const {
    std::fill(blocked.begin(), blocked.end(), 0);
    const FloatBatch batch(rays);
    std::vector<std::uint8_t> answers(batch.rays.size());
    scene_->occluded(batch.rays, answers);
    for (std::size_t m = 0; m < answers.size(); ++m) blocked[batch.source[m]] = answers[m];
}

template <EmbreeGeometry G>
std::optional<TraversalCounts> EmbreeBackend<G>::count_traversal(std::span<const Ray> rays,
                                                                 bool any_hit) const {
    if (G != EmbreeGeometry::kUser) return std::nullopt;
    TraversalCounts counts;
    counts.rays = rays.size();
    counts.walk_counted = false;
    if (rays.empty()) return counts;
    const FloatBatch batch(rays);
    if (any_hit) {
        std::vector<std::uint8_t> answers(batch.rays.size());
        scene_->occluded(batch.rays, answers, &counts.sphere_tests);
    } else {
        std::vector<EmbreeAnswer> answers(batch.rays.size());
        scene_->intersect(batch.rays, answers, &counts.sphere_tests);
    }
    return counts;
}

template class EmbreeBackend<EmbreeGeometry::kUser>;
template class EmbreeBackend<EmbreeGeometry::kSpheres>;

}  // namespace sphereflake
