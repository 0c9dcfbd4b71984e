#include "backends/embree/embree_backend.h"

#include <sstream>
#include <stdexcept>

#include "backends/embree/embree_api.h"
#include "core/flake.h"
#include "core/flake_bounds.h"
#include "core/float_ray.h"

namespace sphereflake {

EmbreeOptions parse_embree_options(const std::string& text) {
    EmbreeOptions options;
    std::istringstream parts(text);
    for (std::string part; std::getline(parts, part, ',');) {
        if (part == "quality=low")
            options.quality = EmbreeOptions::Quality::kLow;
        else if (part == "quality=medium")
            options.quality = EmbreeOptions::Quality::kMedium;
        else if (part == "quality=high")
            options.quality = EmbreeOptions::Quality::kHigh;
        else if (part == "compact")
            options.compact = true;
        else if (part == "robust")
            options.robust = true;
        else
            throw std::invalid_argument("unknown Embree option '" + part +
                                        "'; allowed: quality=low|medium|high, compact, robust");
    }
    return options;
}

template <EmbreeGeometry G>
EmbreeBackend<G>::EmbreeBackend(EmbreeOptions options) : options_(options) {}

template <EmbreeGeometry G>
EmbreeBackend<G>::~EmbreeBackend() = default;

// Embree's own structure is not known before it is built; these are the peaks measured on
// this scene (level 9: user geometry about 6.2 GB, built-in spheres about 2.3 GB) divided
// by the sphere count, our 16-byte sphere buffer included, plus Embree's fixed overhead
// (about 1 KiB for a one-sphere scene).
template <EmbreeGeometry G>
std::uint64_t EmbreeBackend<G>::estimate_bytes(int level) {
    const std::uint64_t per_sphere = G == EmbreeGeometry::kUser ? 128 : 48;
    return flake_sphere_count(level) * per_sphere + 64 * 1024;
}

template <EmbreeGeometry G>
BuildStats EmbreeBackend<G>::build_structure(int level) {
    const FlakeLayout layout(level);
    const std::uint64_t count = layout.sphere_count();
    scene_.reset();
    spheres_.assign(count, glm::vec4(0.0f));
    generate_flake(layout, [&](const FlakeNode& n) {
        spheres_[n.index] = glm::vec4(glm::vec3(n.center), static_cast<float>(n.radius));
    });
    scene_ = std::make_unique<EmbreeScene>(G, options_, spheres_);
    return {0, count * sizeof(glm::vec4) + scene_->memory_bytes(), count, count};
}

template <EmbreeGeometry G>
void EmbreeBackend<G>::intersect(std::span<const Ray> rays, std::span<Hit> hits) const {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        hits[k] = Hit{};
        const FloatRay fray = to_float_ray(rays[k], kFlakeSceneBall);
        if (!fray.traceable) continue;  // Embree's assertions abort on NaN and inf
        const EmbreeAnswer a = scene_->intersect(fray);
        if (a.sphere == kNoSphere) continue;
        const glm::vec4& s = spheres_[a.sphere];
        hits[k] = to_double_hit(rays[k], fray, a.t, glm::vec3(s), s.w, a.sphere);
    }
}

template <EmbreeGeometry G>
void EmbreeBackend<G>::occluded(std::span<const Ray> rays,
                                std::span<std::uint8_t> blocked) const {
    for (std::size_t k = 0; k < rays.size(); ++k) {
        const FloatRay fray = to_float_ray(rays[k], kFlakeSceneBall);
        blocked[k] = fray.traceable && scene_->occluded(fray);
    }
}

template class EmbreeBackend<EmbreeGeometry::kUser>;
template class EmbreeBackend<EmbreeGeometry::kSpheres>;

}  // namespace sphereflake
