// sphereflake render: build one backend, render the default view, write the picture.

#include <chrono>
#include <cstdio>

#include <tbb/global_control.h>
#include <nlohmann/json.hpp>

#include "backends/registry.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "cli/json_identity.h"
#include "cli/progress.h"
#include "cli/render_job.h"
#include "cli/render_json.h"
#include "core/atomic_file.h"
#include "core/cost_image.h"
#include "core/cost_map.h"
#include "core/image_codec.h"
#include "core/image_io.h"
#include "core/memory.h"
#include "core/renderer.h"
#include "core/scene_renderer.h"

namespace sphereflake::cli {
namespace {

/// What --stats says of every render: the run, the scene and the structure.
nlohmann::ordered_json run_json(const RenderOptions& o, int threads, const BuildStats& build,
                                const std::string& isa) {
    nlohmann::ordered_json run = json_identity(kRenderStatsSchema);
    run.update(nlohmann::ordered_json{
        {"backend", o.backend},
        {"isa", json_isa(o.backend, isa)},
        {"scene", o.scene},
        {"level", o.level},
        {"spheres", build.sphere_count},
        {"width", o.view.width},
        {"height", o.view.height},
        {"spp", o.view.spp},
        {"threads", threads},
        {"build_seconds", build.build_seconds},
    });
    return run;
}

/// run_json() with the structure's memory and the process's peak, then `output`.
void add_memory_and_output(nlohmann::ordered_json& stats, const RenderOptions& o,
                           const BuildStats& build) {
    stats["memory_bytes"] = build.memory_bytes;
    stats["bytes_per_sphere"] = double(build.memory_bytes) / double(build.sphere_count);
    stats["nodes"] = build.node_count;
    stats["peak_rss_bytes"] = peak_resident_bytes();
    // The same peak before the image module was loaded: the program and its scene alone.
    stats["peak_rss_before_images_bytes"] = peak_resident_bytes_before_images();
    stats["output"] = o.output;
}

nlohmann::ordered_json stats_json(const RenderOptions& o, int threads, const BuildStats& build,
                                  const RenderStats& render, const std::string& isa) {
    nlohmann::ordered_json stats = run_json(o, threads, build, isa);
    stats["render_seconds"] = render.render_seconds;
    stats["primary_rays"] = render.primary_rays;
    stats["shadow_rays"] = render.shadow_rays;
    stats["rays"] = render.rays();
    add_rays_and_phases(stats, render, find_scene(o.scene)->corner_rays);
    stats["mrays_per_second"] = render.mrays_per_second();
    add_memory_and_output(stats, o, build);
    return stats;
}

/// SPD's published counts for its balls scene at SF 4, 512 x 512 (SPD-BALLS.md), beside
/// this render's when it is that render.
void print_spd_comparison(const RenderOptions& o, const RayCounts& c) {
    if (o.scene != "balls" || o.level != 5 || o.view.width != 512 || o.view.height != 512)
        return;
    struct Row {
        const char* kind;
        std::uint64_t ours, spd;
    };
    const Row rows[] = {{"eye hits", c.eye_hits(), 263169},
                        {"reflected", c.reflected(), 175095},
                        {"shadow", c.shadow_total(), 954368}};
    std::printf("  vs SPD      ");
    for (const Row& r : rows)
        std::printf("%s %s (SPD %s, %+.2f%%)%s", r.kind, format_count(r.ours).c_str(),
                    format_count(r.spd).c_str(), 100.0 * (double(r.ours) / double(r.spd) - 1),
                    &r == &rows[2] ? "\n" : "; ");
}

/// The picture's write: seconds, and how many of them loaded the image module.
struct WriteTime {
    double seconds = 0, module_load_seconds = 0;
};

void print_summary(const RenderOptions& o, int threads, const BuildStats& build,
                   const RenderStats& render, const std::string& isa, const WriteTime& write) {
    const bool corners = find_scene(o.scene)->corner_rays;
    std::printf(
        "sphereflake render: scene %s, level %d, %dx%d, %s, backend %s%s%s, %d thread%s\n",
        o.scene.c_str(), o.level, o.view.width, o.view.height,
        corners ? "pixel corners" : (std::to_string(o.view.spp) + " spp").c_str(),
        o.backend.c_str(), isa.empty() ? "" : " isa ", isa.c_str(), threads,
        threads == 1 ? "" : "s");
    std::printf("  spheres     %s\n", format_count(build.sphere_count).c_str());
    std::printf("  memory      %s (%.1f bytes/sphere)\n",
                format_bytes(build.memory_bytes).c_str(),
                double(build.memory_bytes) / double(build.sphere_count));
    std::printf("  build       %.3f s\n", build.build_seconds);
    std::printf("  render      %.3f s\n", render.render_seconds);
    if (corners) {
        const RayCounts& c = render.counts;
        std::printf("  rays        %s (%s eye, %s of them hit; %s reflected; %s shadow)\n",
                    format_count(render.rays()).c_str(), format_count(c.eye()).c_str(),
                    format_count(c.eye_hits()).c_str(), format_count(c.reflected()).c_str(),
                    format_count(c.shadow_total()).c_str());
        print_spd_comparison(o, c);
        const PhaseSeconds& p = render.phases;
        std::printf(
            "  time        backend: eye %.3f s, reflected %.3f s, shadow %.3f s (from spheres) "
            "+ %.3f s (from the floor); renderer %.3f s (thread-seconds)\n",
            p.eye, p.reflected, p.shadow_from_spheres, p.shadow_from_floor, p.renderer);
    } else {
        std::printf("  rays        %s (%s primary, %s shadow)\n",
                    format_count(render.rays()).c_str(),
                    format_count(render.primary_rays).c_str(),
                    format_count(render.shadow_rays).c_str());
    }
    std::printf("  throughput  %.2f Mrays/s\n", render.mrays_per_second());
    std::printf("  wrote       %s in %.3f s", o.output.c_str(), write.seconds);
    if (write.module_load_seconds > 0)
        std::printf(" (%.3f s of it loading the image module)", write.module_load_seconds);
    std::printf("\n");
}

/// Where the raw values of a cost picture go: FILE.png -> FILE.exr.
std::string raw_values_path(const std::string& png) {
    return png.substr(0, png.size() - 4) + ".exr";
}

/// The counters as JSON; where the walk is Embree's (embree-user), what it does not count is
/// null rather than a zero that would read as "no work".
nlohmann::ordered_json counts_json(const TraversalCounts& c) {
    const double rays = c.rays ? double(c.rays) : 1.0;
    const auto walk = [&](std::uint64_t v) -> nlohmann::ordered_json {
        return c.walk_counted ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
    };
    const auto walk_per_ray = [&](std::uint64_t v) -> nlohmann::ordered_json {
        return c.walk_counted ? nlohmann::ordered_json(double(v) / rays)
                              : nlohmann::ordered_json();
    };
    nlohmann::ordered_json out = {
        {"rays", c.rays},
        {"nodes", walk(c.nodes)},
        {"bound_tests", walk(c.bound_tests)},
        {"sphere_tests", c.sphere_tests},
        {"nodes_per_ray", walk_per_ray(c.nodes)},
        {"bound_tests_per_ray", walk_per_ray(c.bound_tests)},
        {"sphere_tests_per_ray", double(c.sphere_tests) / rays},
    };
    if (c.packets) {
        out["packets"] = c.packets;
        out["nodes_per_packet"] = double(c.packet_nodes) / double(c.packets);
    }
    return out;
}

void print_counts(const TraversalCounts& c) {
    const double rays = c.rays ? double(c.rays) : 1.0;
    if (!c.walk_counted) {
        std::printf(
            "  work        %.2f sphere tests per ray (Embree's walk: nodes and bound "
            "tests not counted)\n",
            double(c.sphere_tests) / rays);
        return;
    }
    std::printf("  work        %.2f nodes, %.2f bound tests, %.2f sphere tests per ray",
                double(c.nodes) / rays, double(c.bound_tests) / rays,
                double(c.sphere_tests) / rays);
    if (c.packets) std::printf("; %.2f nodes per packet", double(c.packet_nodes) / c.packets);
    std::printf("\n");
}

/// --heatmap: the cost picture and its raw values instead of the image.
int run_heatmap(const RenderOptions& o, OutputFiles& files, const Backend& backend,
                TerminalProgress& progress, int threads) {
    const std::string exr = raw_values_path(o.output);
    progress.stage(o.backend + ": tracing the cost of every pixel");
    const CostMap map = cost_map(backend, o.view, *o.heatmap_kind);
    progress.stage(o.backend + ": writing " + o.output);
    const CostScale scale{map.scale_top(), *parse_cost_scale(o.heatmap_scale)};
    const CostPanel panel{&map, o.backend + ", level " + std::to_string(o.level)};
    files.write(
        o.output, [&](const std::string& t) { write_cost_png(panel, scale, t); },
        [&](const std::string& t) { verify_image_file(t, map.width, cost_png_height(map)); });
    files.write(
        exr, [&](const std::string& t) { write_cost_exr(map, t); },
        [&](const std::string& t) { verify_image_file(t, map.width, map.height); });
    const double mean = map.mean();
    if (!o.stats_path.empty()) {
        // The run and the structure as for a render; the cost picture instead of the timed
        // render's seconds and rays (the cost pass is not timed as a render).
        nlohmann::ordered_json stats = run_json(o, threads, backend.stats(), backend.isa());
        stats["heatmap"] = o.heatmap;
        stats["unit"] = map.unit();
        stats["scale"] = {{"top", scale.top}, {"log", scale.log}};
        stats["max"] = map.max();
        stats["mean"] = mean;
        add_memory_and_output(stats, o, backend.stats());
        stats["raw_values"] = exr;
        files.write_text(o.stats_path, stats.dump(2) + "\n");
    }
    files.commit();
    progress.clear();
    if (!o.quiet)
        std::printf(
            "sphereflake render --heatmap %s: level %d, %dx%d, %d spp, backend %s\n"
            "  %s: max %.6g, mean %.6g\n  scale       %s\n  wrote       %s, %s\n",
            o.heatmap.c_str(), o.level, o.view.width, o.view.height, o.view.spp,
            o.backend.c_str(), map.unit().c_str(), double(map.max()), mean,
            scale.describe(map).c_str(), o.output.c_str(), exr.c_str());
    return kExitOk;
}

}  // namespace

int run_render(RenderOptions& o) {
    finish_render_options(o);
    // Every output is checked, and its temporary created, before anything is built.
    OutputFiles files;
    try {
        check_image_path(o.output);
    } catch (const ImageFileError& e) {
        throw UsageError(std::string("-o: ") + e.what());
    }
    files.add("-o", o.output);
    if (o.heatmap_kind) files.add("--heatmap", raw_values_path(o.output));
    if (!o.stats_path.empty()) files.add("--stats", o.stats_path);
    check_memory(*find_backend(o.backend), o.level, o.view, *find_scene(o.scene));

    const int threads = thread_count(o.threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));

    TerminalProgress progress;
    progress.stage(o.backend + ": building level " + std::to_string(o.level));
    std::unique_ptr<Backend> backend = create_backend(o.backend);
    const Scene& scene = *find_scene(o.scene);
    backend->build(o.level, scene.placement);
    if (o.heatmap_kind) return run_heatmap(o, files, *backend, progress, threads);
    progress.label(o.backend);
    const RenderResult result =
        progress.active()
            ? render_scene(*backend, scene, o.view,
                           [&](auto done, auto total) { progress.rendered(done, total); })
            : render_scene(*backend, scene, o.view);
    std::optional<TraversalCounts> counts;
    if (o.count) {
        progress.stage(o.backend + ": counting the walk's work (untimed)");
        counts = scene.corner_rays ? count_scene(*backend, scene, o.view)
                                   : count_view(*backend, o.view);
    }
    progress.stage(o.backend + ": writing " + o.output);

    // Both files are written and checked before either replaces anything.
    const bool module_was_loaded = image_codec_loaded();
    const auto write_start = std::chrono::steady_clock::now();
    write_image(files, result.image, o.output);
    const WriteTime write{
        std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count(),
        module_was_loaded ? 0.0 : image_codec_load_seconds()};
    if (!o.stats_path.empty()) {
        auto stats = stats_json(o, threads, backend->stats(), result.stats, backend->isa());
        stats["write_seconds"] = write.seconds;
        stats["image_module_load_seconds"] = write.module_load_seconds;
        if (counts) stats["counts"] = counts_json(*counts);
        files.write_text(o.stats_path, stats.dump(2) + "\n");
    }
    files.commit();
    progress.clear();
    if (!o.quiet) {
        print_summary(o, threads, backend->stats(), result.stats, backend->isa(), write);
        if (counts) print_counts(*counts);
    }
    return kExitOk;
}

}  // namespace sphereflake::cli
