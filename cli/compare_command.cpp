// sphereflake compare / diff: the same view through several backends, or two image files,
// compared pixel by pixel.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <tbb/global_control.h>
#include <nlohmann/json.hpp>

#include "backends/registry.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/render_job.h"
#include "core/atomic_file.h"
#include "core/image_io.h"
#include "core/renderer.h"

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

std::vector<std::string> chosen_backends(const CompareOptions& o) {
    std::vector<std::string> specs;
    if (!o.backends.empty()) {
        std::istringstream list(o.backends);
        for (std::string spec; std::getline(list, spec, ',');) {
            if (const std::string error = check_backend_spec(spec); !error.empty())
                throw UsageError("--backends: " + error);
            if (o.render.level > find_backend(spec)->max_level)
                throw UsageError("--backends: '" + spec + "' takes levels 1 to " +
                                 std::to_string(find_backend(spec)->max_level));
            specs.push_back(spec);
        }
        return specs;
    }
    for (const BackendInfo& info : backend_registry())
        if (o.render.level <= info.max_level &&
            fits_in_memory(info, o.render.level, o.render.view))
            specs.push_back(info.key);
    return specs;
}

struct Row {
    std::string backend;
    BuildStats build;
    RenderStats render;
    ImageDifference difference;
};

std::string psnr_text(double psnr) {
    if (std::isinf(psnr)) return "inf";
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", psnr);
    return text;
}

void print_table(const std::vector<Row>& rows) {
    std::printf("%-28s %8s %8s %8s %8s %6s %10s %8s %8s %6s\n", "backend", "build s",
                "render s", "Mrays/s", "MiB", "B/sph", "differing", "% over T", "max diff",
                "PSNR");
    for (const Row& r : rows)
        std::printf("%-28s %8.3f %8.3f %8.2f %8.1f %6.1f %10llu %8.4f %8.4f %6s\n",
                    r.backend.c_str(), r.build.build_seconds, r.render.render_seconds,
                    r.render.mrays_per_second(), double(r.build.memory_bytes) / (1 << 20),
                    double(r.build.memory_bytes) / double(r.build.sphere_count),
                    static_cast<unsigned long long>(r.difference.differing),
                    r.difference.failing_percent(), r.difference.max_difference,
                    psnr_text(r.difference.psnr).c_str());
}

nlohmann::ordered_json table_json(const CompareOptions& o, const std::vector<Row>& rows) {
    nlohmann::ordered_json out = {
        {"level", o.render.level},           {"width", o.render.view.width},
        {"height", o.render.view.height},    {"spp", o.render.view.spp},
        {"fail", o.tolerance.fail},          {"fail_percent", o.tolerance.fail_percent},
        {"reference", rows.front().backend}, {"backends", nlohmann::json::array()}};
    for (const Row& r : rows)
        out["backends"].push_back({
            {"backend", r.backend},
            {"build_seconds", r.build.build_seconds},
            {"render_seconds", r.render.render_seconds},
            {"mrays_per_second", r.render.mrays_per_second()},
            {"memory_bytes", r.build.memory_bytes},
            {"bytes_per_sphere", double(r.build.memory_bytes) / double(r.build.sphere_count)},
            {"differing_pixels", r.difference.differing},
            {"failing_percent", r.difference.failing_percent()},
            {"max_difference", r.difference.max_difference},
            {"psnr", std::isinf(r.difference.psnr) ? nlohmann::json(nullptr)
                                                   : nlohmann::json(r.difference.psnr)},
            {"within", r.difference.within(o.tolerance)},
        });
    return out;
}

void prepare_out_dir(const std::string& dir) {
    std::error_code error;
    fs::create_directories(dir, error);
    if (error || !fs::is_directory(dir))
        throw UsageError("--out-dir: cannot create directory '" + dir + "'");
}

}  // namespace

int run_compare(CompareOptions& o) {
    finish_render_options(o.render);
    const std::vector<std::string> specs = chosen_backends(o);
    if (specs.empty()) throw UsageError("--backends: no backend can take this level");
    prepare_out_dir(o.out_dir);
    for (const std::string& spec : specs)
        check_memory(*find_backend(spec), o.render.level, o.render.view);

    const int threads = thread_count(o.render.threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    std::vector<Row> rows;
    Image reference;
    bool all_within = true;
    for (const std::string& spec : specs) {
        Row row{spec, {}, {}, {}};
        Image image;
        {
            std::unique_ptr<Backend> backend = create_backend(spec);
            backend->build(o.render.level);
            RenderResult result = render(*backend, o.render.view);
            row.build = backend->stats();
            row.render = result.stats;
            image = std::move(result.image);
        }  // the structure is freed before the next backend is built
        const fs::path dir(o.out_dir);
        try {
            write_image(image, (dir / (file_stem(spec) + ".png")).string());
            if (rows.empty()) reference = image;  // the first backend is the reference
            row.difference = compare_images(reference, image, o.tolerance);
            if (row.difference.differing > 0)
                write_difference_pictures(reference, image,
                                          (dir / (file_stem(spec) + "-diff.png")).string(),
                                          (dir / (file_stem(spec) + "-diff.exr")).string());
        } catch (const std::exception& e) {
            throw RuntimeFailure(e.what());
        }
        all_within = all_within && row.difference.within(o.tolerance);
        rows.push_back(row);
    }
    if (!o.quiet) print_table(rows);
    if (!o.json_path.empty()) {
        try {
            replace_file_with_text(o.json_path, table_json(o, rows).dump(2) + "\n");
        } catch (const std::exception& e) {
            throw RuntimeFailure(e.what());
        }
    }
    return all_within ? kExitOk : kExitDifferent;
}

int run_diff(DiffOptions& o) {
    if (!o.difference_png.empty()) {
        try {
            check_image_path(o.difference_png);
        } catch (const ImageFileError& e) {
            throw UsageError(std::string("-o: ") + e.what());
        }
    }
    ImageDifference d;
    try {
        d = compare_files(
            o.a, o.b, o.tolerance,
            o.difference_png.empty() ? std::nullopt : std::optional(o.difference_png));
    } catch (const std::exception& e) {
        throw RuntimeFailure(e.what());
    }
    std::printf(
        "%s vs %s: %llu of %llu pixels differ, %.4f%% over %g, max difference %.4f, "
        "PSNR %s: %s\n",
        o.a.c_str(), o.b.c_str(), static_cast<unsigned long long>(d.differing),
        static_cast<unsigned long long>(d.pixels), d.failing_percent(), o.tolerance.fail,
        d.max_difference, psnr_text(d.psnr).c_str(), d.within(o.tolerance) ? "PASS" : "FAIL");
    return d.within(o.tolerance) ? kExitOk : kExitDifferent;
}

}  // namespace sphereflake::cli
