#include "core/cost_map.h"

#include <x86intrin.h>

#include <algorithm>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "core/shading.h"

namespace sphereflake {

std::optional<CostKind> parse_cost_kind(std::string_view text) {
    if (text == "cycles") return CostKind::kCycles;
    if (text == "nodes") return CostKind::kNodes;
    if (text == "tests") return CostKind::kTests;
    return std::nullopt;
}

const char* to_string(CostKind kind) {
    switch (kind) {
        case CostKind::kCycles:
            return "cycles";
        case CostKind::kNodes:
            return "nodes";
        case CostKind::kTests:
            return "tests";
    }
    return "?";
}

float CostMap::max() const {
    return value.empty() ? 0.0f : *std::max_element(value.begin(), value.end());
}

std::string CostMap::unit() const {
    return kind == CostKind::kCycles ? "TSC cycles per pixel"
                                     : std::string(to_string(kind)) + " per pixel";
}

bool backend_has_cost(const Backend& backend, CostKind kind) {
    return kind == CostKind::kCycles || backend.count_traversal({}, false).has_value();
}

namespace {

/// One pixel: its primary rays, the shadow rays of its lit hits, and what they cost.
struct PixelTracer {
    const Backend& backend;
    const Camera& camera;
    CostKind kind;
    std::vector<Ray> primary, shadow;
    std::vector<Hit> hits;
    std::vector<std::uint8_t> blocked;

    static double work(const TraversalCounts& c, CostKind kind) {
        return kind == CostKind::kNodes ? double(c.nodes) : double(c.sphere_tests);
    }

    float cost(int row, int column, int spp) {
        primary.clear();
        for (int s = 0; s < spp; ++s) primary.push_back(camera.primary_ray(row, column, s));
        hits.resize(primary.size());
        const std::uint64_t start = __rdtsc();
        backend.intersect(primary, hits);
        shadow.clear();
        for (std::size_t k = 0; k < primary.size(); ++k)
            if (hits[k].hit() && diffuse(hits[k]) > 0.0)
                shadow.push_back(shadow_ray(primary[k], hits[k], backend.shadow_rule()));
        blocked.resize(shadow.size());
        backend.occluded(shadow, blocked);
        const std::uint64_t cycles = __rdtsc() - start;
        if (kind == CostKind::kCycles) return float(cycles);
        // The work, from the backend's counting walk over the same rays (untimed).
        return float(work(*backend.count_traversal(primary, false), kind) +
                     work(*backend.count_traversal(shadow, true), kind));
    }
};

}  // namespace

CostMap cost_map(const Backend& backend, const View& view, CostKind kind) {
    if (!backend_has_cost(backend, kind))
        throw std::invalid_argument(std::string("this backend does not count its walk, so it "
                                                "has no '") +
                                    to_string(kind) + "' picture; 'cycles' works for all");
    CostMap map{view.width, view.height, kind,
                std::vector<float>(std::size_t(view.width) * std::size_t(view.height))};
    const Camera camera(view);
    tbb::parallel_for(0, view.height, [&](int row) {
        PixelTracer tracer{backend, camera, kind, {}, {}, {}, {}};
        for (int column = 0; column < view.width; ++column)
            map.value[std::size_t(row) * std::size_t(view.width) + std::size_t(column)] =
                tracer.cost(row, column, view.spp);
    });
    return map;
}

}  // namespace sphereflake
