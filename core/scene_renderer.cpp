#include "core/scene_renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <emmintrin.h>
#include <tbb/blocked_range2d.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <x86intrin.h>

#include "core/corner_camera.h"
#include "core/four_doubles.h"
#include "core/surface_shading.h"
#include "core/worker_threads.h"

namespace sphereflake {
namespace {

// 48 x 48 corners: a first batch of 2,304 eye rays. 32 x 32 was faster than 16 x 16 (level
// 7, 1024^2: flake-wide 0.50 -> 0.454 s, embree-spheres 0.758 -> 0.726 s); against 32, tiles
// of 40, 48 and 64 make flake-wide's level-5 render about 1% faster and Embree's not
// (docs/experiments.md, 2026-12-22, session 24), and 48 keeps 484 tiles for a 1024^2 picture.
constexpr int kTileSize = 48;
/// Eye rays are laid out 4 x 4 corners at a time, so that a group of 16 rays (one packet
/// with AVX-512) holds neighbouring corners, and so do their reflections. Measured against
/// row order (BM_Render, balls, levels 5 and 7): every backend 1-8% faster, the project's
/// layouts the most (docs/experiments.md). The order of a corner's own sums is unchanged.
constexpr int kBlock = 4;
static_assert(kBlock == 4, "a block's row is one CornerCamera::corner_rays() call");
/// A tile's corners: the most rays of any of its generations.
constexpr std::size_t kTileCorners = std::size_t{kTileSize} * kTileSize;
static_assert(kTileCorners <= 65536, "sort_by_sphere() keeps a hit's index in 16 bits");
static_assert(kTileCorners % 16 == 0, "light_generation() reads a batch's bytes 16 at a time");

/// Time-stamp-counter ticks of a tile's phases (PhaseSeconds), read around each batch: 11 ns a
/// read where steady_clock took 29 ns; the reads cost about 0.5% of a level-5 balls render
/// (docs/experiments.md, 2026-12-22, session 23).
struct PhaseTicks {
    std::uint64_t eye = 0, reflected = 0, shadow[2] = {}, tiles = 0;

    PhaseTicks& operator+=(const PhaseTicks& o) {
        eye += o.eye, reflected += o.reflected, tiles += o.tiles;
        shadow[0] += o.shadow[0], shadow[1] += o.shadow[1];
        return *this;
    }
};

/// A ray still on its way, and what its answer is worth to the corner it started from.
struct PathRay {
    std::size_t corner;  ///< index into the corner grid
    /// The product of the ks of the mirrors it came off: one number, as ks is (a colour
    /// scaled by it has the bits of one scaled by a vector of it).
    double weight;
};

/// Four lights' positions, a coordinate to a value and a light to a lane: the shading loop
/// works out four lights' square roots and divisions at once.
struct LightQuad {
    FourDoubles x, y, z;
};
/// The most lights a scene may have: a generation's per-light outputs are kept on the stack
/// while it is shaded (CornerTracer::shade_generation()). The balls scene has three.
constexpr std::size_t kMaxLights = 8;

/// Traces the corners of one tile, generation by generation: each generation's rays in one
/// batch, then the shadow rays of all its hits in one batch, then the reflections of its
/// sphere hits as the next generation. Every corner's colour is summed in a fixed order (its
/// generations in turn, the lights in order), so it does not depend on the batches.
struct CornerTracer {
    CornerTracer(const Backend& b, const Scene& s, const CornerCamera& c, int corner_columns,
                 glm::dvec3* corner_colours)
        : backend(&b), scene(&s), camera(&c), columns(corner_columns), colours(corner_colours) {
        if (s.lights.size() > kMaxLights)
            throw std::logic_error("scene " + std::string(s.name) + " has more than " +
                                   std::to_string(kMaxLights) + " lights");
        // Every array holds a whole tile's rays: a generation never has more than the last.
        constexpr std::size_t most = kTileCorners;
        rays.resize(most), next_rays.resize(most), paths.resize(most), next_paths.resize(most);
        hits.resize(most), blocked.resize(most), order.resize(most);
        to_light.resize(s.lights.size());
        for (auto& kinds : to_light)
            for (ToLight& t : kinds)
                t.rays.resize(most), t.floor_blocks.resize(most), t.light.resize(most);
    }

    const Backend* backend;
    const Scene* scene;
    const CornerCamera* camera;
    int columns;          ///< corners per row: width + 1
    glm::dvec3* colours;  ///< the corner grid
    RayCounts counts;
    PhaseTicks ticks;

    /// A generation's rays (the first n of `rays`), and what reaches the next one.
    std::vector<Ray> rays, next_rays;
    std::vector<PathRay> paths, next_paths;
    std::vector<Hit> hits;
    std::vector<std::uint8_t> blocked;
    /// A later generation's hits in the order of their spheres (sort_by_sphere()).
    std::vector<std::uint16_t> order;
    /// A generation's shadow rays toward one light, traced as one batch per light: rays from
    /// neighbouring points to one light share their paths (packet walks can take them),
    /// where a hit's three rays do not.
    struct ToLight {
        /// Written at `count` whether or not the ray is kept, so that the light loop has no
        /// branch on which lights a point faces: those branches went either way and each
        /// misprediction threw away a square root and a division in flight
        /// (docs/experiments.md).
        std::size_t count = 0;
        std::vector<Ray> rays;
        /// 1 where the floor stands between the point and the light. The floor is the
        /// renderer's to trace: such a ray still goes to the backend (SPD counts every shadow
        /// ray) but adds nothing. Tested where the ray is made: tested after the backend's
        /// answer, each ray was read back from memory (docs/experiments.md, 2026-12-22).
        std::vector<std::uint8_t> floor_blocks;
        /// What each ray adds to its corner when not blocked, worked out only then: the
        /// highlight's pow is the renderer's costliest call, and a blocked ray needs none of
        /// it. The surface is the batch's (spheres' or floor's). 32 bytes, where a vector
        /// weight and a surface pointer made 48 (no slower, within the noise of a faster:
        /// docs/experiments.md, 2026-12-22).
        struct Term {
            double weight, n_dot_l, r_dot_l;
            std::size_t corner;
        };
        std::vector<Term> light;
    };
    /// Per light, the rays leaving spheres ([0]) and those leaving the floor ([1]) as two
    /// batches: a group of one kind holds rays that share more of their paths (most floor
    /// groups miss the flake as a whole) than a group that mixes the two. A corner has one
    /// hit per generation, so it is in one of the two and its lights still add in order.
    std::vector<std::array<ToLight, 2>> to_light;
    SecondaryRays* capture = nullptr;  ///< where this tile's secondary rays go, if kept

    void trace(int row0, int row1, int col0, int col1) {
        const std::uint64_t tile_start = __rdtsc();
        std::size_t n = 0;
        for (int bi = row0; bi < row1; bi += kBlock)
            for (int bj = col0; bj < col1; bj += kBlock)
                for (int i = bi; i < std::min(row1, bi + kBlock); ++i) {
                    const int count = std::min(col1, bj + kBlock) - bj;
                    camera->corner_rays(i, bj, count, &rays[n]);
                    for (int j = bj; j < bj + count; ++j, ++n) {
                        const std::size_t corner = static_cast<std::size_t>(i) * columns + j;
                        colours[corner] = glm::dvec3(0.0);
                        paths[n] = {corner, 1.0};
                    }
                }
        const ShadowRule rule = backend->shadow_rule();
        for (int depth = 1; n > 0; ++depth) {
            const auto d = static_cast<std::size_t>(depth);
            counts.traced[d] += n;
            const std::uint64_t batch_start = __rdtsc();
            backend->intersect({rays.data(), n}, {hits.data(), n});
            (depth == 1 ? ticks.eye : ticks.reflected) += __rdtsc() - batch_start;
            const std::size_t reflected = shade(n, depth, rule);
            if (capture)
                capture->reflected.insert(capture->reflected.end(), next_rays.begin(),
                                          next_rays.begin() + std::ptrdiff_t(reflected));
            light_generation(d);
            std::swap(rays, next_rays), std::swap(paths, next_paths);
            n = reflected;
        }
        ticks.tiles += __rdtsc() - tile_start;
    }

  private:
    /// shade_generation() with its light loop unrolled for the balls scene's three lights:
    /// measured in one process, every backend's level-5 render 6% faster (docs/experiments.md;
    /// the VM shows no hardware counters to say which stall it removes). Any other number of
    /// lights takes the general loop (tests/balls_scene_test.cpp checks they agree).
    std::size_t shade(std::size_t n, int depth, ShadowRule rule) {
        return scene->lights.size() == 3 ? shade_generation<3>(n, depth, rule)
                                         : shade_generation<0>(n, depth, rule);
    }

    /// The ambient term of each of the generation's n hits, its shadow rays and, off a
    /// mirror, its reflection (into next_rays; their number is returned). What the loop
    /// reads of the scene and where it writes are copied into locals first: through the
    /// members, any store of a ray (doubles and a 64-bit id) might have changed them, so
    /// each was loaded again after each.
    /// kLights: the scene's number of lights, or 0 to read it from the scene.
    template <std::size_t kLights>
    std::size_t shade_generation(std::size_t n, int depth, ShadowRule rule) {
        struct Out {
            Ray* rays;
            std::uint8_t* floor_blocks;
            ToLight::Term* light;
            std::size_t count;
        };
        const std::size_t n_lights = kLights ? kLights : scene->lights.size();
        const std::size_t n_quads = (n_lights + 3) / 4;
        constexpr std::size_t kQuads = kLights ? (kLights + 3) / 4 : kMaxLights / 4;
        Out out[kMaxLights][2];
        LightQuad quads[kQuads];
        for (std::size_t q = 0; q < n_quads; ++q)
            for (std::size_t lane = 0; lane < 4; ++lane) {
                // Lanes past the last light repeat it; their values go unused.
                const glm::dvec3& a = scene->lights[std::min(4 * q + lane, n_lights - 1)];
                quads[q].x[lane] = a.x, quads[q].y[lane] = a.y, quads[q].z[lane] = a.z;
            }
        for (std::size_t li = 0; li < n_lights; ++li) {
            for (std::size_t kind = 0; kind < 2; ++kind) {
                ToLight& t = to_light[li][kind];
                out[li][kind] = {t.rays.data(), t.floor_blocks.data(), t.light.data(), 0};
            }
        }
        const bool has_floor = scene->floor != nullptr;
        const Floor floor = has_floor ? *scene->floor : Floor{};
        const Surface surface[2] = {scene->sphere_surface, floor.surface};  // by "on the floor"
        const double intensity = scene->light_intensity;
        const glm::dvec3 background = scene->background;
        const bool deeper = depth < scene->max_depth;
        const Ray* const in = rays.data();
        const Hit* const hit_of = hits.data();
        const PathRay* const path_of = paths.data();
        Ray* const next = next_rays.data();
        PathRay* const next_path = next_paths.data();
        glm::dvec3* const colour = colours;
        std::size_t n_next = 0;
        std::uint64_t shaded = 0;
        const std::uint16_t* const sorted = depth > 1 ? sort_by_sphere(n) : nullptr;
        // A hit at distance t along `ray`, on the floor or on a sphere: compiled once for each,
        // so that the choice is a branch (which goes the same way for runs of hits: a later
        // generation's floor hits come last, sort_by_sphere()) and a sphere's point does not
        // wait for the floor's division (the renderer 2% faster: docs/experiments.md). Called
        // once for each: with two calls for the sphere GCC made it a function, 4% slower, and
        // the C++11 spelling of always_inline at a lambda is not the function's.
        const auto shade_hit = [&](auto floor_tag, const Ray& ray, const Hit& hit,
                                   const PathRay& path, double t)
            __attribute__((always_inline)) {
            constexpr bool on_floor = decltype(floor_tag)::value;
            const Surface& s = surface[on_floor];
            const glm::dvec3 nrm = on_floor ? glm::dvec3(0, 0, 1) : hit.normal;
            const glm::dvec3 p = ray.origin + ray.direction * t;
            const glm::dvec3 r = reflect(ray.direction, nrm);
            colour[path.corner] += path.weight * (s.colour * (s.kd * intensity));
            // Shadow and reflection rays leave a sphere as the backend's rule says, the
            // floor from its point.
            const Ray from = on_floor ? Ray{p, nrm, 0.0, kInfinity, kNoSphere}
                                      : leaving_ray(p, nrm, hit.sphere, rule);
            // Every light's square root and division first, four lights to one operation,
            // then the stores: the loop's time sat behind the square roots, one light at a
            // time (the renderer 9% faster: docs/experiments.md, 2026-12-22, session 24).
            FourDoubles distance[kQuads], lx[kQuads], ly[kQuads], lz[kQuads], n_dot_l[kQuads],
                r_dot_l[kQuads];
            for (std::size_t q = 0; q < n_quads; ++q) {
                const LightQuad& four = quads[q];
                lx[q] = four.x - p.x, ly[q] = four.y - p.y, lz[q] = four.z - p.z;
                normalize_lanes(lx[q], ly[q], lz[q], distance[q]);
                n_dot_l[q] = nrm.x * lx[q] + nrm.y * ly[q] + nrm.z * lz[q];
                r_dot_l[q] = r.x * lx[q] + r.y * ly[q] + r.z * lz[q];
            }
            for (std::size_t li = 0; li < n_lights; ++li) {
                const std::size_t q = li / 4, lane = li % 4;
                Out& o = out[li][on_floor];
                const Ray shadow{from.origin,
                                 {lx[q][lane], ly[q][lane], lz[q][lane]},
                                 from.tnear,
                                 distance[q][lane],
                                 from.ignore_sphere};
                o.rays[o.count] = shadow;
                o.floor_blocks[o.count] = has_floor && floor_t(shadow, floor) < kInfinity;
                o.light[o.count] = {path.weight, n_dot_l[q][lane], r_dot_l[q][lane],
                                    path.corner};
                o.count += n_dot_l[q][lane] > 0;
            }
            // A branch that goes one way for every hit of a surface in a generation (the
            // floor's and the spheres' are two copies of this code).
            if (!(s.ks > 0 && deeper)) return;
            next[n_next] = Ray{from.origin, r, from.tnear, from.tfar, from.ignore_sphere};
            next_path[n_next++] = {path.corner, path.weight * s.ks};
        };
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t k = sorted ? sorted[i] : i;
            const Ray& ray = in[k];
            const Hit& hit = hit_of[k];
            const PathRay& path = path_of[k];
            // The floor's test only where the floor could come before the sphere's hit, or
            // there is no hit.
            bool on_floor = false;
            double t_floor = kInfinity;
            if (!hit.hit() || (has_floor && !above_floor(ray, hit.t, floor))) {
                t_floor = has_floor ? floor_t(ray, floor) : kInfinity;
                on_floor = t_floor < hit.t;
                if (!on_floor && !hit.hit()) {
                    colour[path.corner] += path.weight * background;
                    continue;
                }
            }
            ++shaded;
            if (on_floor)
                shade_hit(std::true_type{}, ray, hit, path, t_floor);
            else
                shade_hit(std::false_type{}, ray, hit, path, hit.t);
        }
        for (std::size_t li = 0; li < n_lights; ++li)
            for (std::size_t kind = 0; kind < 2; ++kind)
                to_light[li][kind].count = out[li][kind].count;
        counts.hits[static_cast<std::size_t>(depth)] += shaded;
        return n_next;
    }

    /// The first n hits' indices in the order of the spheres they lie on (misses last).
    /// Shaded in that order, a later generation's shadow rays go to the backend sphere by
    /// sphere: rays from one sphere to one light share their paths, where the hits of
    /// reflections, in the order of the corners they came from, lie all over the flake and a
    /// group's rays part ways (docs/experiments.md). The eye rays' hits stay in corner order,
    /// which is as coherent. A corner has one hit per generation, so the order in which its
    /// colour adds up is unchanged.
    ///
    /// A radix sort of two passes on the ids' top 16 bits (of the generation's largest id; all
    /// of them where it has fewer): pre-order ids number a subtree's spheres together, so
    /// spheres that share a key are neighbours. std::sort of the full keys cost 6% of a
    /// level-5 render.
    const std::uint16_t* sort_by_sphere(std::size_t n) {
        const Hit* const hit_of = hits.data();
        SphereId largest = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (hit_of[k].hit()) largest = std::max(largest, hit_of[k].sphere);
        // The key's bits, split between the two passes: a level-5 flake's 13 take 128 and
        // 64 buckets, where two passes of 256 each cost more than their n (about 160) hits.
        const int width = std::max(1, static_cast<int>(std::bit_width(largest)));
        const int shift = width > 16 ? width - 16 : 0, bits = width - shift;
        const int low_bits = (bits + 1) / 2;
        const unsigned low_buckets = 1u << low_bits, high_buckets = 1u << (bits - low_bits);
        const unsigned low_mask = low_buckets - 1;
        const auto miss = std::uint16_t((1u << bits) - 1);  // after every sphere's
        std::uint16_t key[kTileCorners];
        std::uint32_t low[256], high[256];
        std::fill_n(low, low_buckets, 0u), std::fill_n(high, high_buckets, 0u);
        for (std::size_t k = 0; k < n; ++k) {
            key[k] = hit_of[k].hit() ? std::uint16_t(hit_of[k].sphere >> shift) : miss;
            ++low[key[k] & low_mask], ++high[key[k] >> low_bits];
        }
        std::exclusive_scan(low, low + low_buckets, low, 0u);
        std::exclusive_scan(high, high + high_buckets, high, 0u);
        std::uint16_t by_low[kTileCorners];
        for (std::size_t k = 0; k < n; ++k) by_low[low[key[k] & low_mask]++] = std::uint16_t(k);
        std::uint16_t* const sorted = order.data();
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint16_t k = by_low[i];
            sorted[high[key[k] >> low_bits]++] = k;
        }
        return sorted;
    }

    /// Each light's shadow rays of the generation (depth d) traced, light by light so that a
    /// corner's lights add in their order, and the terms of those that reach it added.
    void light_generation(std::size_t d) {
        const double intensity = scene->light_intensity;
        glm::dvec3* const colour = colours;
        for (const auto& kinds : to_light)
            for (std::size_t kind = 0; kind < 2; ++kind) {
                const ToLight& t = kinds[kind];
                if (t.count == 0) continue;  // among them the floor's, in a scene without one
                const Surface& surface =
                    kind == 0 ? scene->sphere_surface : scene->floor->surface;
                const std::span<const Ray> shadow_rays(t.rays.data(), t.count);
                counts.shadow[d] += t.count;
                if (capture)
                    capture->shadow.insert(capture->shadow.end(), shadow_rays.begin(),
                                           shadow_rays.end());
                const std::uint64_t batch_start = __rdtsc();
                backend->occluded(shadow_rays, {blocked.data(), t.count});
                ticks.shadow[kind] += __rdtsc() - batch_start;
                // The rays that got through (past the spheres and the floor), found 16 at a
                // time as the bits of a mask (a branch on each went either way), then lit in
                // their order.
                const std::uint8_t* const is_blocked = blocked.data();
                const std::uint8_t* const floor_blocks = t.floor_blocks.data();
                const ToLight::Term* const term = t.light.data();
                for (std::size_t m0 = 0; m0 < t.count; m0 += 16) {
                    // Both arrays hold a whole tile's rays, a multiple of 16: the bytes past
                    // count are read and masked off.
                    const __m128i stopped = _mm_or_si128(
                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(is_blocked + m0)),
                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(floor_blocks + m0)));
                    unsigned lit = unsigned(
                        _mm_movemask_epi8(_mm_cmpeq_epi8(stopped, _mm_setzero_si128())));
                    if (t.count - m0 < 16) lit &= (1u << (t.count - m0)) - 1;
                    for (; lit != 0; lit &= lit - 1) {
                        const ToLight::Term& l = term[m0 + unsigned(std::countr_zero(lit))];
                        colour[l.corner] +=
                            l.weight * light_term(surface, intensity, l.n_dot_l, l.r_dot_l);
                    }
                }
            }
    }

    /// A ray leaving sphere `sphere` at p: the 2005 rule starts it 1e-12 out along the
    /// normal and lets it meet the sphere; the other ignores the sphere.
    static Ray leaving_ray(const glm::dvec3& p, const glm::dvec3& n, SphereId sphere,
                           ShadowRule rule) {
        if (rule == ShadowRule::kOffset2005) return Ray{p + n * 1e-12, n};
        return Ray{p, n, 0.0, kInfinity, sphere};
    }
};

/// The phases' ticks in seconds, at the rate the counter kept over the whole render.
PhaseSeconds phase_seconds(const PhaseTicks& t, std::uint64_t render_ticks, double seconds) {
    if (render_ticks == 0 || seconds <= 0) return {};
    const double per_tick = seconds / static_cast<double>(render_ticks);
    const auto in_seconds = [&](std::uint64_t ticks) { return double(ticks) * per_tick; };
    PhaseSeconds p;
    p.eye = in_seconds(t.eye), p.reflected = in_seconds(t.reflected);
    p.shadow_from_spheres = in_seconds(t.shadow[0]);
    p.shadow_from_floor = in_seconds(t.shadow[1]);
    const std::uint64_t batches = t.eye + t.reflected + t.shadow[0] + t.shadow[1];
    p.renderer = in_seconds(t.tiles > batches ? t.tiles - batches : 0);
    return p;
}

RenderResult render_corners(const Backend& backend, const Scene& scene, const View& view,
                            const RenderProgress& progress,
                            std::vector<SecondaryRays>* tiles = nullptr) {
    RenderResult result{Image(view.width, view.height, 3), {}};
    const CornerCamera camera(scene.view, view.width, view.height);
    const int rows = view.height + 1, columns = view.width + 1;
    std::vector<glm::dvec3> colours(static_cast<std::size_t>(rows) * columns);
    tbb::enumerable_thread_specific<CornerTracer> tracers(
        CornerTracer(backend, scene, camera, columns, colours.data()));

    start_worker_threads([&] { tracers.local(); });
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t start_ticks = __rdtsc();
    const int tile_rows = (rows + kTileSize - 1) / kTileSize,
              tile_columns = (columns + kTileSize - 1) / kTileSize;
    if (tiles) tiles->resize(static_cast<std::size_t>(tile_rows) * tile_columns);
    // Progress in pixels, as the 2005 renderer reports it: the share of corners traced.
    const std::uint64_t pixels = static_cast<std::uint64_t>(view.width) * view.height,
                        corners = static_cast<std::uint64_t>(rows) * columns;
    std::atomic<std::uint64_t> corners_done{0};
    // Each pixel the mean of its four corners, in a fixed order: rows [i0, i1), columns
    // [j0, j1).
    const auto average = [&](int i0, int i1, int j0, int j1) {
        const auto at = [&](int r, int c) {
            return colours[static_cast<std::size_t>(r) * columns + c];
        };
        for (int i = i0; i < i1; ++i)
            for (int j = j0; j < j1; ++j) {
                const glm::dvec3 c =
                    (((at(i, j) + at(i, j + 1)) + at(i + 1, j)) + at(i + 1, j + 1)) * 0.25;
                double* px =
                    &result.image.mean[(static_cast<std::size_t>(i) * view.width + j) * 3];
                px[0] = c.x, px[1] = c.y, px[2] = c.z;
            }
    };
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, tile_rows, 0, tile_columns),
        [&](const tbb::blocked_range2d<int>& range) {
            CornerTracer& tracer = tracers.local();
            for (int ti = range.rows().begin(); ti < range.rows().end(); ++ti)
                for (int tj = range.cols().begin(); tj < range.cols().end(); ++tj) {
                    tracer.capture =
                        tiles ? &(*tiles)[static_cast<std::size_t>(ti) * tile_columns + tj]
                              : nullptr;
                    const int r0 = ti * kTileSize, c0 = tj * kTileSize;
                    const int r1 = std::min(rows, r0 + kTileSize),
                              c1 = std::min(columns, c0 + kTileSize);
                    tracer.trace(r0, r1, c0, c1);
                    // The pixels whose four corners are all this tile's, while they are in
                    // the cache (a pass after the tiles took 1.2% of a level-5 render).
                    average(r0, r1 - 1, c0, c1 - 1);
                    const std::uint64_t done = corners_done +=
                        static_cast<std::uint64_t>((r1 - r0) * (c1 - c0));
                    if (progress) progress(done * pixels / corners, pixels);
                }
        });
    // The pixels on the tiles' last corner rows and columns, whose corners lie in two or four
    // tiles: a pass over those rows and those columns of the others.
    tbb::parallel_for(0, view.height, [&](int i) {
        if ((i + 1) % kTileSize == 0) return average(i, i + 1, 0, view.width);
        for (int j = kTileSize - 1; j < view.width; j += kTileSize) average(i, i + 1, j, j + 1);
    });
    RenderStats& stats = result.stats;
    stats.render_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::uint64_t render_ticks = __rdtsc() - start_ticks;
    PhaseTicks ticks;
    for (const CornerTracer& t : tracers) stats.counts += t.counts, ticks += t.ticks;
    stats.phases = phase_seconds(ticks, render_ticks, stats.render_seconds);
    stats.primary_rays = stats.counts.eye();
    stats.reflected_rays = stats.counts.reflected();
    stats.shadow_rays = stats.counts.shadow_total();
    return result;
}

/// A backend that answers as `inner` does and counts, with `inner`'s counting walk, the work
/// of every batch it is asked: a render through it counts exactly the rays it traces.
class CountingBackend : public Backend {
  public:
    explicit CountingBackend(const Backend& inner) : inner_(inner) {}

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override {
        inner_.intersect(rays, hits);
        totals_.local() += *inner_.count_traversal(rays, false);
    }
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override {
        inner_.occluded(rays, blocked);
        totals_.local() += *inner_.count_traversal(rays, true);
    }
    ShadowRule shadow_rule() const override { return inner_.shadow_rule(); }
    TraversalCounts total() const {
        TraversalCounts sum;
        totals_.combine_each([&](const TraversalCounts& c) { sum += c; });
        return sum;
    }

  protected:
    BuildStats build_structure(const FlakeLayout&) override { return {}; }  // never built

  private:
    const Backend& inner_;
    mutable tbb::combinable<TraversalCounts> totals_;
};

}  // namespace

std::optional<TraversalCounts> count_scene(const Backend& backend, const Scene& scene,
                                           const View& view) {
    if (!backend.count_traversal({}, false)) return std::nullopt;
    const CountingBackend counting(backend);
    render_scene(counting, scene, view);
    return counting.total();
}

SecondaryRays capture_secondary_rays(const Backend& backend, const Scene& scene,
                                     const View& view) {
    std::vector<SecondaryRays> tiles;
    render_corners(backend, scene, view, {}, &tiles);
    SecondaryRays all;
    for (const SecondaryRays& t : tiles) {
        all.reflected.insert(all.reflected.end(), t.reflected.begin(), t.reflected.end());
        all.shadow.insert(all.shadow.end(), t.shadow.begin(), t.shadow.end());
    }
    return all;
}

RenderResult render_scene(const Backend& backend, const Scene& scene, const View& view,
                          const RenderProgress& progress) {
    if (!scene.corner_rays) return render(backend, view, progress);
    return render_corners(backend, scene, view, progress);
}

}  // namespace sphereflake
