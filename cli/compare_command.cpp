// sphereflake compare: the same view through several backends, compared pixel by pixel with
// the first, each against its own tolerance.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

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
#include "core/image_io.h"
#include "core/renderer.h"
#include "core/scene_renderer.h"

namespace sphereflake::cli {
namespace {

namespace fs = std::filesystem;

/// A spec as a file name: "embree-user:quality=high" -> "embree-user_quality_high".
std::string file_stem(const std::string& spec) {
    std::string stem = spec;
    for (char& c : stem)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
    return stem;
}

void check_spec(const std::string& flag, const std::string& spec, int level) {
    if (const std::string error = check_backend_spec(spec); !error.empty())
        throw UsageError(flag + ": " + error);
    if (const std::string error = level_refusal(spec, level); !error.empty())
        throw UsageError(flag + ": " + error);
}

/// --backends keys (a comma list, so no options: their own commas would split them), then
/// every --backend spec, in order; without either, every backend that fits.
std::vector<std::string> chosen_backends(const CompareOptions& o) {
    std::vector<std::string> specs;
    const auto add = [&](const std::string& flag, const std::string& spec) {
        check_spec(flag, spec, o.render.level);
        for (const std::string& s : specs)
            if (s == spec) throw UsageError(flag + ": '" + spec + "' is named twice");
        specs.push_back(spec);
    };
    if (!o.backends.empty()) {
        std::istringstream list(o.backends);
        for (std::string key; std::getline(list, key, ',');) {
            if (key.find(':') != std::string::npos)
                throw UsageError("--backends: '" + key +
                                 "' has options; give a backend with options as --backend "
                                 "KEY:OPTIONS (repeatable)");
            add("--backends", key);
        }
    }
    for (const std::string& spec : o.specs) add("--backend", spec);
    if (!specs.empty()) return specs;
    for (const BackendInfo& info : backend_registry())
        if (o.render.level <= info.max_level &&
            fits_in_memory(info, o.render.level, o.render.view, *find_scene(o.render.scene)))
            specs.push_back(info.key);
    return specs;
}

/// One backend's part of the run: its tolerance against the reference and its files.
struct Row {
    std::string backend;
    std::string isa;  ///< the instruction set its walk ran
    Tolerance tolerance;
    std::string tolerance_source;  ///< "options" or "registry"
    std::string picture, difference_png, difference_exr;
    std::string heatmap_png, heatmap_exr;  ///< empty: no cost picture for this backend
    CostMap heatmap;
    BuildStats build;
    RenderStats render;
    ImageDifference difference;
    Verdict verdict = Verdict::kPass;
};

/// True when `spec`'s pictures are the default backend's, bit for bit: it is the default, or
/// is held to the same oracle (flake-wide, skiparray, embree-user, the bvh layouts).
bool pictures_are_the_defaults(const std::string& spec) {
    const std::string& oracle = find_backend(spec)->oracle;
    return spec == kDefaultBackend ||
           (!oracle.empty() && oracle == find_backend(kDefaultBackend)->oracle);
}

/// The registry's measured tolerance where the reference draws the default backend's
/// pictures and --fail/--fail-percent were not given; otherwise the options'.
void choose_tolerance(const CompareOptions& o, const std::string& reference, Row& row) {
    row.tolerance = o.tolerance;
    row.tolerance_source = "options";
    const auto& measured = tolerance_vs_default(*find_backend(row.backend), o.render.scene);
    if (o.tolerance_given || !pictures_are_the_defaults(reference) || !measured) return;
    row.tolerance.fail = measured->fail;
    row.tolerance.fail_percent = measured->fail_percent;
    row.tolerance_source = "registry";
}

std::string tolerance_text(const Tolerance& t) {
    return format_number(t.fail) + "/" + format_number(t.fail_percent) + "%";
}

void print_tolerance_line(const CompareOptions& o, const std::vector<Row>& rows) {
    std::string line = "tolerance against " + rows.front().backend + ": a pixel fails above " +
                       format_number(o.tolerance.fail) + ", at most " +
                       format_number(o.tolerance.fail_percent) + "% of pixels may fail (" +
                       (o.tolerance_given ? "--fail, --fail-percent" : "default") + ")";
    std::string registry;
    for (const Row& r : rows)
        if (r.tolerance_source == "registry")
            registry +=
                (registry.empty() ? "" : ", ") + r.backend + " " + tolerance_text(r.tolerance);
    if (!registry.empty()) line += "; measured, from the registry: " + registry;
    std::printf("%s\n", line.c_str());
}

/// The first column as wide as the longest spec, so that long option lists stay aligned.
int backend_column_width(const std::vector<Row>& rows) {
    int width = 7;
    for (const Row& r : rows) width = std::max(width, static_cast<int>(r.backend.size()));
    return width;
}

void print_header(int width) {
    std::printf("%-*s %8s %8s %8s %8s %6s %10s %8s %8s %6s %12s %s\n", width, "backend",
                "build s", "render s", "Mrays/s", "MiB", "B/sph", "differing", "% over T",
                "max diff", "PSNR", "tolerance", "result");
}

/// One row as soon as its backend is compared, flushed, so that a pipe sees the table
/// grow (a level-9 run takes seconds per backend).
void print_row(int width, const Row& r) {
    std::printf("%-*s %8.3f %8.3f %8.2f %8.1f %6.1f %10llu %8.4f %8.4f %6s %12s %s\n", width,
                r.backend.c_str(), r.build.build_seconds, r.render.render_seconds,
                r.render.mrays_per_second(), double(r.build.memory_bytes) / (1 << 20),
                double(r.build.memory_bytes) / double(r.build.sphere_count),
                static_cast<unsigned long long>(r.difference.differing),
                r.difference.failing_percent(), r.difference.max_difference,
                format_psnr(r.difference.psnr).c_str(), tolerance_text(r.tolerance).c_str(),
                verdict_name(r.verdict));
    std::fflush(stdout);
}

nlohmann::ordered_json table_json(const CompareOptions& o, int threads,
                                  const std::vector<Row>& rows) {
    nlohmann::ordered_json out = json_identity(kCompareSchema);
    out.update(nlohmann::ordered_json{{"threads", threads},
                                      {"scene", o.render.scene},
                                      {"level", o.render.level},
                                      {"width", o.render.view.width},
                                      {"height", o.render.view.height},
                                      {"spp", o.render.view.spp},
                                      {"fail", o.tolerance.fail},
                                      {"fail_percent", o.tolerance.fail_percent},
                                      {"reference", rows.front().backend},
                                      {"backends", nlohmann::json::array()}});
    const bool corner_rays = find_scene(o.render.scene)->corner_rays;
    for (const Row& r : rows) {
        nlohmann::ordered_json entry = {{"backend", r.backend},
                                        {"isa", r.isa},
                                        {"build_seconds", r.build.build_seconds},
                                        {"render_seconds", r.render.render_seconds},
                                        {"mrays_per_second", r.render.mrays_per_second()}};
        add_rays_and_phases(entry, r.render, corner_rays);
        entry.update(nlohmann::ordered_json{
            {"memory_bytes", r.build.memory_bytes},
            {"bytes_per_sphere", double(r.build.memory_bytes) / double(r.build.sphere_count)},
            {"differing_pixels", r.difference.differing},
            {"failing_percent", r.difference.failing_percent()},
            {"max_difference", r.difference.max_difference},
            {"mean_error", r.difference.mean_error},
            {"rms_error", r.difference.rms_error},
            {"non_finite_pixels", r.difference.non_finite},
            {"psnr", std::isfinite(r.difference.psnr) ? nlohmann::json(r.difference.psnr)
                                                      : nlohmann::json(nullptr)},
            {"tolerance",
             {{"fail", r.tolerance.fail},
              {"fail_percent", r.tolerance.fail_percent},
              {"source", r.tolerance_source}}},
            {"result", verdict_name(r.verdict)},
            {"within", r.verdict != Verdict::kFail},
        });
        out["backends"].push_back(std::move(entry));
    }
    return out;
}

void prepare_out_dir(const std::string& dir) {
    std::error_code error;
    fs::create_directories(dir, error);
    if (error || !fs::is_directory(dir))
        throw UsageError("--out-dir: cannot create directory '" + dir + "'" +
                         (error ? ": " + error.message() : ""));
}

/// --heatmap: which kind, refused up front when unknown.
std::optional<CostKind> heatmap_kind(const CompareOptions& o) {
    if (o.heatmap.empty()) return std::nullopt;
    const auto kind = parse_cost_kind(o.heatmap);
    if (!kind) throw UsageError("--heatmap: '" + o.heatmap + "' is not one of " + kCostKinds);
    return kind;
}

/// Renders one row's backend (and its cost picture, with --heatmap); the structure is
/// freed before the next backend is built.
Image render_row(const CompareOptions& o, Row& row, TerminalProgress& progress,
                 const std::string& position) {
    const std::string name = position + " " + row.backend;
    progress.stage(name + ": building level " + std::to_string(o.render.level));
    std::unique_ptr<Backend> backend = create_backend(row.backend);
    const Scene& scene = *find_scene(o.render.scene);
    backend->build(o.render.level, scene.placement);
    progress.label(name);
    RenderResult result =
        progress.active()
            ? render_scene(*backend, scene, o.render.view,
                           [&](auto done, auto total) { progress.rendered(done, total); })
            : render_scene(*backend, scene, o.render.view);
    row.build = backend->stats();
    row.render = result.stats;
    row.isa = json_isa(row.backend, backend->isa());
    if (!row.heatmap_png.empty()) {
        progress.stage(name + ": tracing the cost of every pixel");
        row.heatmap = cost_map(*backend, o.render.view, *parse_cost_kind(o.heatmap));
    }
    return std::move(result.image);
}

/// The cost pictures of every row that has one, on the scale of the costliest, so that two
/// layouts can be looked at side by side; and all of them side by side in one picture.
CostScale write_heatmaps(const CompareOptions& o, OutputFiles& files,
                         const std::vector<Row>& rows, const std::string& mosaic_png) {
    CostScale scale{0, *parse_cost_scale(o.heatmap_scale)};
    std::vector<CostPanel> panels;
    for (const Row& r : rows)
        if (!r.heatmap_png.empty()) {
            scale.top = std::max(scale.top, r.heatmap.scale_top());
            panels.push_back({&r.heatmap, r.backend});
        }
    for (std::size_t i = 0, p = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        if (r.heatmap_png.empty()) continue;
        const CostPanel& panel = panels[p++];
        files.write(
            r.heatmap_png, [&](const std::string& t) { write_cost_png(panel, scale, t); },
            [&](const std::string& t) {
                verify_image_file(t, r.heatmap.width, cost_png_height(r.heatmap));
            });
        files.write(
            r.heatmap_exr, [&](const std::string& t) { write_cost_exr(r.heatmap, t); },
            [&](const std::string& t) {
                verify_image_file(t, r.heatmap.width, r.heatmap.height);
            });
    }
    if (!panels.empty())
        files.write(
            mosaic_png, [&](const std::string& t) { write_cost_mosaic(panels, scale, t); },
            [&](const std::string& t) {
                verify_image_file(t, cost_mosaic_width(panels),
                                  cost_png_height(*panels.front().map));
            });
    return scale;
}

/// One line per backend without a cost picture of the kind asked for.
void print_heatmap_gaps(const CompareOptions& o, const std::vector<Row>& rows) {
    for (const Row& r : rows)
        if (r.heatmap_png.empty())
            std::printf(
                "no %s picture for %s: it does not count it (cycles works for every "
                "backend, spheres for embree-user too)\n",
                o.heatmap.c_str(), r.backend.c_str());
}

}  // namespace

int run_compare(CompareOptions& o) {
    // Not finish_render_options(): render's --backend (flake-wide by default) is not one of
    // compare's, and must not refuse a level that only others take (12: flake-procedural).
    const Scene& scene = apply_scene(o.render);
    if (scene.corner_rays && !o.heatmap.empty())
        throw UsageError(
            "--heatmap: the balls scene's walk is not counted per pixel yet; use "
            "the 2005 scene");
    const std::vector<std::string> specs = chosen_backends(o);
    if (specs.empty()) {
        int deepest = 0;
        for (const BackendInfo& info : backend_registry())
            deepest = std::max(deepest, info.max_level);
        throw UsageError("--level: no backend takes level " + std::to_string(o.render.level) +
                         " at this size on this machine (the deepest any takes is " +
                         std::to_string(deepest) + ")");
    }

    // Every file the run may write is checked, and its temporary created, before anything
    // is built; all are renamed into place only after the last backend was compared.
    OutputFiles files;
    if (!o.json_path.empty()) files.add("--json", o.json_path);
    prepare_out_dir(o.out_dir);
    const std::string mosaic_png =
        (fs::path(o.out_dir) / ("heat-" + o.heatmap + ".png")).string();
    std::vector<Row> rows;
    for (const std::string& spec : specs) {
        Row row;
        row.backend = spec;
        choose_tolerance(o, specs.front(), row);
        const fs::path stem = fs::path(o.out_dir) / file_stem(spec);
        row.picture = stem.string() + ".png";
        files.add("--out-dir", row.picture);
        if (!rows.empty()) {  // the reference is compared with itself: no difference
            row.difference_png = stem.string() + "-diff.png";
            row.difference_exr = stem.string() + "-diff.exr";
            files.add("--out-dir", row.difference_png);
            files.add("--out-dir", row.difference_exr);
        }
        // Cost pictures where the backend has the kind (cycles: all; work: the layouts
        // that count their walk); the others are named in the summary.
        if (const auto kind = heatmap_kind(o);
            kind && backend_has_cost(*create_backend(spec), *kind)) {
            row.heatmap_png = stem.string() + "-heat-" + o.heatmap + ".png";
            row.heatmap_exr = stem.string() + "-heat-" + o.heatmap + ".exr";
            files.add("--heatmap", row.heatmap_png);
            files.add("--heatmap", row.heatmap_exr);
        }
        rows.push_back(row);
    }
    if (std::any_of(rows.begin(), rows.end(),
                    [](const Row& r) { return !r.heatmap_png.empty(); }))
        files.add("--heatmap", mosaic_png);
    for (const std::string& spec : specs)
        check_memory(*find_backend(spec), o.render.level, o.render.view,
                     *find_scene(o.render.scene));

    const int threads = thread_count(o.render.threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    TerminalProgress progress;
    Image reference;
    bool all_within = true;
    const int width = backend_column_width(rows);
    if (!o.quiet) {
        print_tolerance_line(o, rows);
        print_header(width);
        std::fflush(stdout);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
        Row& row = rows[i];
        const Image image =
            render_row(o, row, progress,
                       "[" + std::to_string(i + 1) + "/" + std::to_string(rows.size()) + "]");
        write_image(files, image, row.picture);
        if (i == 0) reference = image;
        row.difference = compare_images(reference, image, row.tolerance);
        row.verdict = row.difference.verdict(row.tolerance);
        if (row.difference.differing > 0)
            write_difference_pictures(files, reference, image, row.difference_png,
                                      row.difference_exr);
        all_within = all_within && row.verdict != Verdict::kFail;
        if (!o.quiet) {
            progress.clear();
            print_row(width, row);
        }
    }
    const CostScale scale = write_heatmaps(o, files, rows, mosaic_png);
    progress.clear();
    if (!o.json_path.empty())
        files.write_text(o.json_path, table_json(o, threads, rows).dump(2) + "\n");
    files.commit();
    if (!o.quiet && !o.heatmap.empty()) {
        print_heatmap_gaps(o, rows);
        const auto drawn = std::find_if(rows.begin(), rows.end(),
                                        [](const Row& r) { return !r.heatmap_png.empty(); });
        if (drawn != rows.end())
            std::printf("cost pictures on one scale (%s); side by side in %s\n",
                        scale.describe(drawn->heatmap).c_str(), mosaic_png.c_str());
    }
    return all_within ? kExitOk : kExitDifferent;
}

}  // namespace sphereflake::cli
