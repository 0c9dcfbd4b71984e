// sphereflake_bench: every backend built and traced on the same rays, per level.
//
//   BM_Build/<backend>/level:N                         generation + structure, one backend
//   BM_Trace/<backend>/level:N/rays:<kind>/workers:T   one pass over a ray set on T threads
//
// (`workers`, not `threads`: Google Benchmark's own /threads:N means N copies of the
// benchmark body, which this is not; its JSON says threads 1 for every row.)
// Every benchmark runs repetitions (kTraceRepetitions; builds fewer at the deepest levels,
// where one takes up to a minute) with min and max added to Google Benchmark's aggregates;
// --benchmark_repetitions and --benchmark_min_time replace those defaults when given. A
// filter that matches nothing is an error (exit 2).
// bench/report.py runs one level per process with random interleaving, so that a slow
// spell of the machine falls on every backend of the level alike.
//
// Ray sets are built once per level outside the timed loops; scenes built by BM_Build are
// kept for that level's traces. Before a backend is timed on a ray set, its answers are
// checked against skiparray's; a mismatch fails the run (exit 1) instead of timing wrong work.
// Backends that can count their work (the skip arrays) report nodes_per_ray and
// sphere_tests_per_ray from a separate counting instantiation of their walk, run untimed.
// skiparray counts a node once per ray of its packet, and a sphere test only where a ray
// passes within the radius (the lane projection rejects the rest without one).

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "backends/common/isa.h"
#include "backends/registry.h"
#include "bench/bench_context.h"
#include "bench/bench_rays.h"
#include "core/flake.h"
#include "core/scene_renderer.h"

namespace sphereflake::bench {
namespace {

constexpr const char* kReference = "skiparray";
constexpr int kFirstLevel = 3, kLastLevel = 9;
constexpr std::uint64_t kRandomSeed = 9;
// --image=N: side of the primary view (default 1024, 4 spp); random rays are N^2.
int g_image = 1024;
constexpr int kTraceRepetitions = 5;
/// Builds at levels 8 and 9 take seconds to a minute each (Embree): fewer repetitions there.
int build_repetitions(int level) {
    return level >= 9 ? 1 : level >= 8 ? 3 : 5;
}
// Backends that are not exact against skiparray must still name the same sphere on this
// share of rays: skiparray-2005 (double) and embree-spheres (Embree's intersector).
constexpr double kMinAgreement = 0.99;

bool g_failed = false;

/// What one level needs, built on first use and dropped when the next level starts.
struct LevelState {
    int level = 0;
    std::map<std::string, std::unique_ptr<Backend>> scenes;
    std::map<RayKind, std::vector<Ray>> rays;
    std::map<RayKind, HitChecksum> reference;
    std::map<std::pair<std::string, RayKind>, bool> checked;
    std::map<std::pair<std::string, RayKind>, std::optional<TraversalCounts>> counts;
};
LevelState g_state;

LevelState& state_for(int level) {
    if (g_state.level != level) {
        g_state = LevelState{};
        g_state.level = level;
    }
    return g_state;
}

/// `key`'s structure of the 2005 flake, or (`balls`) of SPD's; built on first use.
const Backend& scene(const std::string& key, int level, bool balls = false) {
    auto& scenes = state_for(level).scenes;
    auto& slot = scenes[balls ? key + "@balls" : key];
    if (!slot) {
        slot = create_backend(key);
        slot->build(level, balls ? Placement::kSpd : Placement::k2005);
    }
    return *slot;
}

/// The balls scene's secondary rays at the bench's view side, captured once per level
/// from the reference (exact against bruteforce) and untimed.
void capture_balls_rays(LevelState& s, int level) {
    SecondaryRays captured = capture_secondary_rays(scene(kReference, level, true),
                                                    scene_balls(), View{g_image, g_image, 1});
    s.rays.emplace(RayKind::kReflect, std::move(captured.reflected));
    s.rays.emplace(RayKind::kLights, std::move(captured.shadow));
}

const std::vector<Ray>& rays(RayKind kind, int level) {
    LevelState& s = state_for(level);
    auto found = s.rays.find(kind);
    if (found != s.rays.end()) return found->second;
    std::vector<Ray> set;
    switch (kind) {
        case RayKind::kPrimary:
            set = primary_rays(g_image);
            break;
        case RayKind::kShadow:
            set = shadow_rays(scene(kReference, level), rays(RayKind::kPrimary, level));
            break;
        case RayKind::kRandom:
            set = random_rays(std::size_t(g_image) * g_image, kRandomSeed);
            break;
        case RayKind::kReflect:
        case RayKind::kLights:
            capture_balls_rays(s, level);
            return s.rays.at(kind);
    }
    return s.rays.emplace(kind, std::move(set)).first->second;
}

/// Checks a backend's answers on a ray set against skiparray's, once per level; returns
/// an error message, or "" when they agree.
std::string check_answers(const std::string& key, RayKind kind, int level) {
    LevelState& s = state_for(level);
    bool& done = s.checked[{key, kind}];
    if (done) return "";
    done = true;
    const bool any = any_hit(kind), balls = on_balls(kind);
    const std::vector<Ray>& set = rays(kind, level);
    if (!s.reference.count(kind))
        s.reference[kind] = trace(scene(kReference, level, balls), set, any, 2, true);
    const HitChecksum& want = s.reference[kind];
    const HitChecksum got = trace(scene(key, level, balls), set, any, 2, true);
    const bool exact_family = find_backend(key)->oracle == find_backend(kReference)->oracle;
    if (exact_family ? got == want : got.agreement(want) >= kMinAgreement) return "";
    char message[256];
    std::snprintf(message, sizeof message,
                  "%s disagrees with %s on %s rays at level %d: %llu hits vs %llu, sum t %.17g "
                  "vs %.17g, %.4f%% same sphere",
                  key.c_str(), kReference, to_string(kind), level,
                  static_cast<unsigned long long>(got.hits),
                  static_cast<unsigned long long>(want.hits), got.sum_t, want.sum_t,
                  100 * got.agreement(want));
    return message;
}

void build_benchmark(benchmark::State& state, std::string key, int level) {
    LevelState& s = state_for(level);
    for (auto _ : state) {
        std::unique_ptr<Backend> backend = create_backend(key);
        backend->build(level);
        benchmark::DoNotOptimize(backend.get());
        state.PauseTiming();
        s.scenes[key] = std::move(backend);  // kept for the traces; the old one freed untimed
        state.ResumeTiming();
    }
    const BuildStats& stats = s.scenes[key]->stats();
    state.counters["bytes_per_sphere"] =
        double(stats.memory_bytes) / double(stats.sphere_count);
    state.counters["spheres"] = double(stats.sphere_count);
}

void trace_benchmark(benchmark::State& state, std::string key, int level, RayKind kind,
                     int threads) {
    if (const std::string error = check_answers(key, kind, level); !error.empty()) {
        std::fprintf(stderr, "sphereflake_bench: %s\n", error.c_str());
        g_failed = true;
        state.SkipWithError(error.c_str());
        return;
    }
    const Backend& backend = scene(key, level, on_balls(kind));
    const std::vector<Ray>& set = rays(kind, level);
    for (auto _ : state) trace(backend, set, any_hit(kind), threads, false);
    // Work per ray, from the counting instantiation of the walk, once per level and kind.
    auto& counts = state_for(level).counts;
    const auto slot = std::make_pair(key, kind);
    if (!counts.count(slot)) counts[slot] = count_work(backend, set, any_hit(kind));
    if (const auto& c = counts[slot]) {
        if (c->walk_counted)  // embree-user counts its sphere tests, not Embree's walk
            state.counters["nodes_per_ray"] = double(c->nodes) / double(c->rays);
        state.counters["sphere_tests_per_ray"] = double(c->sphere_tests) / double(c->rays);
        if (c->bound_tests)
            state.counters["bound_tests_per_ray"] = double(c->bound_tests) / double(c->rays);
        if (c->packets)
            state.counters["nodes_per_packet"] = double(c->packet_nodes) / double(c->packets);
    }
    const BuildStats& stats = backend.stats();
    state.counters["rays_per_second"] =
        benchmark::Counter(double(set.size()), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["rays"] = double(set.size());
    state.counters["bytes_per_sphere"] =
        double(stats.memory_bytes) / double(stats.sphere_count);
}

/// The balls scene rendered whole (its default view, 512 x 512 corners-traced) on `threads`
/// threads: eye rays, reflections, shadow rays and the floor, as `sphereflake render
/// --scene balls` does.
void render_benchmark(benchmark::State& state, std::string key, int level, int threads) {
    const Backend& backend = scene(key, level, true);
    const Scene& balls = scene_balls();
    const View view{balls.default_size, balls.default_size, 1};
    tbb::task_arena arena(threads);
    RenderStats stats;
    for (auto _ : state)
        arena.execute([&] { stats = render_scene(backend, balls, view).stats; });
    state.counters["rays"] = double(stats.rays());
    state.counters["rays_per_second"] =
        benchmark::Counter(double(stats.rays()), benchmark::Counter::kIsIterationInvariantRate);
}

/// Min and max beside Google Benchmark's mean, median, stddev and cv: the spread the report
/// shows and compares.
benchmark::internal::Benchmark* with_spread(benchmark::internal::Benchmark* b) {
    return b
        ->ComputeStatistics(
            "min",
            [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
        ->ComputeStatistics("max", [](const std::vector<double>& v) {
            return *std::max_element(v.begin(), v.end());
        });
}

/// Whether --benchmark_min_time and --benchmark_repetitions were given: the suite's own
/// defaults (below) apply only where they were not, since a benchmark's own MinTime(),
/// Iterations() and Repetitions() override the flags.
struct TimingFlags {
    bool min_time = false, repetitions = false;
};
TimingFlags g_timing;

/// A trace or render: at least 0.1 s per repetition, 5 repetitions (the spread comes from
/// the repetitions, and small levels do not take minutes), unless the flags say otherwise.
benchmark::internal::Benchmark* timed_run(benchmark::internal::Benchmark* b) {
    with_spread(b)->Unit(benchmark::kMillisecond)->UseRealTime();
    if (!g_timing.min_time) b->MinTime(0.1);
    if (!g_timing.repetitions) b->Repetitions(kTraceRepetitions);
    return b;
}

/// A build: 3 iterations (1 from level 8: a level-9 Embree build takes 30 s) and fewer
/// repetitions at the deepest levels, unless the flags say otherwise.
benchmark::internal::Benchmark* build_run(benchmark::internal::Benchmark* b, int level) {
    with_spread(b)->Unit(benchmark::kMillisecond)->UseRealTime();
    if (!g_timing.min_time) b->Iterations(level >= 8 ? 1 : 3);
    if (!g_timing.repetitions) b->Repetitions(build_repetitions(level));
    return b;
}

/// --variants: also every layout's variants the registry lists (BackendInfo::variant_options:
/// each narrower ISA this CPU runs, each walk forced), one option at a time (the rows
/// docs/performance.md compares walks and ISAs with). Off by default:
/// they more than double the suite's time.
bool g_variants = false;

/// --scene=2005|balls: only that scene's rows (2005: builds and the primary, shadow and
/// random rays; balls: the reflect and lights rays and the whole render); both by default.
std::string g_scene;
bool scene_taken(bool balls) {
    return g_scene.empty() || (g_scene == "balls") == balls;
}

/// Every registry key (and, with --variants, the variants).
std::vector<std::string> bench_specs() {
    std::vector<std::string> specs;
    for (const BackendInfo& info : backend_registry()) specs.push_back(info.key);
    if (!g_variants) return specs;
    const std::string widest = "isa=" + std::string(isa_name(best_isa()));  // the key's own
    for (const BackendInfo& info : backend_registry())
        for (const std::vector<std::string>& axis : info.variant_options)
            for (const std::string& option : axis)
                if (option != widest) specs.push_back(info.key + ":" + option);
    return specs;
}

void register_benchmarks() {
    const int all = tbb::info::default_concurrency();
    std::vector<int> thread_counts = {1};
    if (all > 1) thread_counts.push_back(all);
    for (int level = kFirstLevel; level <= kLastLevel; ++level) {
        for (const std::string& key : bench_specs()) {
            const BackendInfo& info = *find_backend(key);
            if (info.key.rfind("bruteforce", 0) == 0 || level > info.max_level ||
                !scene_taken(false))
                continue;
            const std::string tag = key + "/level:" + std::to_string(level);
            build_run(benchmark::RegisterBenchmark(("BM_Build/" + tag).c_str(), build_benchmark,
                                                   key, level),
                      level);
        }
        for (const std::string& key : bench_specs()) {
            const BackendInfo& info = *find_backend(key);
            if (info.key.rfind("bruteforce", 0) == 0 || level > info.max_level) continue;
            for (RayKind kind : {RayKind::kPrimary, RayKind::kShadow, RayKind::kRandom,
                                 RayKind::kReflect, RayKind::kLights})
                for (int threads : thread_counts) {
                    if (on_balls(kind) && level != 6 && level != 8 && level != 9) continue;
                    if (!scene_taken(on_balls(kind))) continue;
                    timed_run(benchmark::RegisterBenchmark(
                        ("BM_Trace/" + key + "/level:" + std::to_string(level) +
                         "/rays:" + to_string(kind) + "/workers:" + std::to_string(threads))
                            .c_str(),
                        trace_benchmark, key, level, kind, threads));
                }
            if ((level == 5 || level == 7 || level == 9) && scene_taken(true))
                for (int threads : thread_counts)
                    timed_run(benchmark::RegisterBenchmark(
                        ("BM_Render/" + key + "/level:" + std::to_string(level) +
                         "/scene:balls/workers:" + std::to_string(threads))
                            .c_str(),
                        render_benchmark, key, level, threads));
        }
    }
}

}  // namespace
}  // namespace sphereflake::bench

int main(int argc, char** argv) {
    namespace sb = sphereflake::bench;
    // Our one flag, taken out before Google Benchmark reads the rest.
    int kept = 1;
    bool listing = false;
    std::string filter = ".";  // Google Benchmark's default
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        if (arg.rfind("--image=", 0) == 0) {
            const auto side = sb::parse_image_side(arg.substr(8));
            if (!side) {
                std::fprintf(stderr,
                             "sphereflake_bench: --image: '%s' is not a whole number from %d "
                             "to %d\n",
                             argv[i] + 8, sb::kMinImage, sb::kMaxImage);
                return 2;
            }
            sb::g_image = *side;
            continue;
        }
        if (arg == "--variants") {
            sb::g_variants = true;
            continue;
        }
        if (arg.rfind("--scene=", 0) == 0) {
            const std::string_view scene = arg.substr(8);
            if (scene != "2005" && scene != "balls") {
                std::fprintf(stderr, "sphereflake_bench: --scene: '%s' is not 2005 or balls\n",
                             argv[i] + 8);
                return 2;
            }
            sb::g_scene = std::string(scene);
            continue;
        }
        if (arg == "--help" || arg == "-h")
            std::printf(
                "sphereflake_bench [--image=N] [--variants] [--scene=2005|balls] [Google "
                "Benchmark flags]\n"
                "  --image=N   side of the primary view, %d to %d (default 1024, 4 spp);\n"
                "              random rays are N^2. Recorded in the JSON context.\n"
                "  --variants  also every layout at each narrower ISA this CPU runs and with\n"
                "              each walk forced.\n"
                "  --scene=S   only the 2005 scene's rows (builds; primary, shadow, random\n"
                "              rays) or the balls scene's (reflect and lights rays captured\n"
                "              from its render; BM_Render/KEY/level:N/scene:balls); both by\n"
                "              default.\n\n",
                sb::kMinImage, sb::kMaxImage);
        listing |= arg.rfind("--benchmark_list_tests", 0) == 0 &&
                   arg != "--benchmark_list_tests=false";
        sb::g_timing.min_time |= arg.rfind("--benchmark_min_time", 0) == 0;
        sb::g_timing.repetitions |= arg.rfind("--benchmark_repetitions", 0) == 0;
        if (arg.rfind("--benchmark_filter=", 0) == 0) filter = std::string(arg.substr(19));
        argv[kept++] = argv[i];
    }
    argc = kept;
    sb::register_benchmarks();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    sb::add_run_context(sb::g_image, sb::bench_specs());
    if (!listing) sb::warm_up();
    const std::size_t matched = benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    if (matched == 0) {
        std::fprintf(stderr,
                     "sphereflake_bench: --benchmark_filter '%s' matches no benchmark (list "
                     "them with --benchmark_list_tests)\n",
                     filter.c_str());
        return 2;
    }
    return sphereflake::bench::g_failed ? 1 : 0;
}
