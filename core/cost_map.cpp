#include "core/cost_map.h"

#include <x86intrin.h>

#include <algorithm>
#include <stdexcept>

#include <tbb/blocked_range2d.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include "core/shading.h"

namespace sphereflake {

std::optional<CostKind> parse_cost_kind(std::string_view text) {
    if (text == "cycles") return CostKind::kCycles;
    if (text == "nodes") return CostKind::kNodes;
    if (text == "tests") return CostKind::kTests;
    if (text == "spheres") return CostKind::kSpheres;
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
        case CostKind::kSpheres:
            return "spheres";
    }
    return "?";
}

float CostMap::max() const {
    return value.empty() ? 0.0f : *std::max_element(value.begin(), value.end());
}

float CostMap::scale_top() const {
    if (kind != CostKind::kCycles || value.empty()) return max();
    std::vector<float> sorted = value;
    const auto at = sorted.begin() + std::ptrdiff_t(double(sorted.size() - 1) * 0.995);
    std::nth_element(sorted.begin(), at, sorted.end());
    return *at;
}

double CostMap::mean() const {
    double sum = 0;
    for (float v : value) sum += v;
    return value.empty() ? 0.0 : sum / double(value.size());
}

std::string CostMap::unit() const {
    switch (kind) {
        case CostKind::kCycles:
            return "TSC cycles per pixel";
        case CostKind::kSpheres:
            return "sphere tests per pixel";
        default:
            return std::string(to_string(kind)) + " per pixel";
    }
}

bool backend_has_cost(const Backend& backend, CostKind kind) {
    if (kind == CostKind::kCycles) return true;
    const auto counts = backend.count_traversal({}, false);
    return counts && (kind == CostKind::kSpheres || counts->walk_counted);
}

namespace {

/// A block of pixels: their primary rays as one batch, then the shadow rays of the lit hits
/// as another, as the renderer traces a tile.
struct BlockTracer {
    const Backend& backend;
    const Camera& camera;
    int spp;
    std::vector<Ray> primary, shadow;
    std::vector<Hit> hits;
    std::vector<std::uint8_t> blocked;

    /// Traces rows [row0, row1) x columns [col0, col1); returns the TSC cycles it took.
    std::uint64_t trace(int row0, int row1, int col0, int col1) {
        primary.clear();
        for (int i = row0; i < row1; ++i)
            for (int j = col0; j < col1; ++j)
                for (int s = 0; s < spp; ++s) primary.push_back(camera.primary_ray(i, j, s));
        hits.resize(primary.size());
        const std::uint64_t start = __rdtsc();
        backend.intersect(primary, hits);
        shadow.clear();
        for (std::size_t k = 0; k < primary.size(); ++k)
            if (hits[k].hit() && diffuse(hits[k]) > 0.0)
                shadow.push_back(shadow_ray(primary[k], hits[k], backend.shadow_rule()));
        blocked.resize(shadow.size());
        backend.occluded(shadow, blocked);
        return __rdtsc() - start;
    }

    /// The counting walk over the rays the last trace() shot (untimed).
    TraversalCounts counts() const {
        TraversalCounts c = *backend.count_traversal(primary, false);
        c += *backend.count_traversal(shadow, true);
        return c;
    }
};

constexpr int kTile = 16;  // the renderer's tile side

}  // namespace

CostMap cost_map(const Backend& backend, const View& view, CostKind kind) {
    if (!backend_has_cost(backend, kind))
        throw std::invalid_argument(std::string("this backend does not count its walk, so it "
                                                "has no '") +
                                    to_string(kind) +
                                    "' picture; 'cycles' works for all, 'spheres' for "
                                    "embree-user too");
    CostMap map{view.width, view.height, kind,
                std::vector<float>(std::size_t(view.width) * std::size_t(view.height))};
    const Camera camera(view);
    tbb::parallel_for(0, view.height, [&](int row) {
        BlockTracer tracer{backend, camera, view.spp, {}, {}, {}, {}};
        for (int column = 0; column < view.width; ++column) {
            const std::uint64_t cycles = tracer.trace(row, row + 1, column, column + 1);
            double cost = double(cycles);
            if (kind != CostKind::kCycles) {
                const TraversalCounts c = tracer.counts();
                cost = kind == CostKind::kNodes   ? double(c.nodes)
                       : kind == CostKind::kTests ? double(c.bound_tests + c.sphere_tests)
                                                  : double(c.sphere_tests);
            }
            map.value[std::size_t(row) * std::size_t(view.width) + std::size_t(column)] =
                float(cost);
        }
    });
    return map;
}

std::optional<TraversalCounts> count_view(const Backend& backend, const View& view) {
    if (!backend.count_traversal({}, false)) return std::nullopt;
    const Camera camera(view);
    tbb::combinable<TraversalCounts> totals;
    tbb::parallel_for(tbb::blocked_range2d<int>(0, view.height, kTile, 0, view.width, kTile),
                      [&](const tbb::blocked_range2d<int>& tile) {
                          BlockTracer tracer{backend, camera, view.spp, {}, {}, {}, {}};
                          tracer.trace(tile.rows().begin(), tile.rows().end(),
                                       tile.cols().begin(), tile.cols().end());
                          totals.local() += tracer.counts();
                      });
    TraversalCounts total;
    totals.combine_each([&](const TraversalCounts& c) { total += c; });
    return total;
}

}  // namespace sphereflake
