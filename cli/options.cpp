#include "cli/options.h"

#include <cmath>
#include <cstdint>
#include <optional>

#include "backends/registry.h"
#include "cli/exit_codes.h"
#include "cli/format.h"
#include "core/cost_image.h"
#include "core/decimal.h"
#include "core/flake.h"
#include "core/image_io.h"

namespace sphereflake::cli {
namespace {

std::string quoted(const std::string& text) {
    return "'" + text + "'";
}

/// Adds `name`, a whole number in [low, high] that `allowed` also accepts, read once by
/// parse_decimal_whole() and stored in `target`. Its refusal says what is allowed.
template <typename Int>
CLI::Option* add_whole_option(CLI::App& command, const std::string& name, Int& target,
                              long long low, long long high, const std::string& help,
                              const std::string& what_is_allowed,
                              bool (*allowed)(long long) = nullptr) {
    const auto read = [&target, name, low, high, what_is_allowed,
                       allowed](const std::string& text) {
        const auto value = parse_decimal_whole(text);
        const bool fits = value && *value >= static_cast<std::uint64_t>(low) &&
                          *value <= static_cast<std::uint64_t>(high);
        if (!fits || (allowed && !allowed(static_cast<long long>(*value))))
            throw CLI::ValidationError(name,
                                       "must be " + what_is_allowed + ", got " + quoted(text));
        target = static_cast<Int>(*value);
    };
    return command.add_option_function<std::string>(name, read, help)
        ->type_name("INT")
        ->default_str(std::to_string(target));
}

std::string whole_range(long long low, long long high) {
    return "a whole decimal number from " + std::to_string(low) + " to " + std::to_string(high);
}

/// Adds `name`, a finite decimal real in [low, high], read once by parse_decimal_real().
CLI::Option* add_real_option(CLI::App& command, const std::string& name, double& target,
                             double low, double high, const std::string& help) {
    const auto read = [&target, name, low, high](const std::string& text) {
        const auto value = parse_decimal_real(text);
        if (!value || *value < low || *value > high)
            throw CLI::ValidationError(name, "must be a decimal number from " +
                                                 format_number(low) + " to " +
                                                 format_number(high) + ", got " + quoted(text));
        target = *value;
    };
    CLI::Option* option =
        command.add_option_function<std::string>(name, read, help)->type_name("FLOAT");
    if (std::isfinite(target)) option->default_str(format_number(target));  // not --hard-fail's
    return option;
}

}  // namespace

const CLI::Validator& non_empty() {
    static const CLI::Validator check(
        [](const std::string& text) -> std::string {
            return text.empty() ? "must not be empty" : "";
        },
        "");
    return check;
}

void add_level_option(CLI::App& command, int& level, const std::string& default_text) {
    add_whole_option(command, "--level", level, 1, kMaxCountableLevel,
                     "Flake levels: (9^N - 1) / 8 spheres", whole_range(1, kMaxCountableLevel))
        ->default_str(default_text);
}

void add_scene_option(CLI::App& command, std::string& scene) {
    command
        .add_option("--scene", scene,
                    "The scene: 2005 (the 2005 program's picture: level 6, 1024x1024, 4 spp, "
                    "one directional light) or balls (SPD's sphereflake: level 5, 512x512, "
                    "rays through the pixel corners, reflections to depth 5, 3 lights, a "
                    "floor)")
        ->check(CLI::Validator(
            [](const std::string& name) -> std::string {
                if (find_scene(name)) return "";
                return "must be one of " + std::string(scene_names()) + ", got '" + name + "'";
            },
            ""))
        ->capture_default_str();
}

const Scene& apply_scene(RenderOptions& o) {
    const Scene& scene = *find_scene(o.scene);
    if (o.level == 0) o.level = scene.default_level;
    if (o.view.width == 0) o.view.width = o.view.height = scene.default_size;
    if (scene.corner_rays && o.view.spp != 0)
        throw UsageError("--spp: the " + o.scene +
                         " scene traces rays through the pixel corners (SPD's rule) and "
                         "takes no --spp; the 2005 scene takes 1, 4 or 16");
    if (o.view.spp == 0) o.view.spp = scene.default_spp;
    return scene;
}

void add_view_options(CLI::App& command, RenderOptions& o) {
    add_scene_option(command, o.scene);
    add_level_option(command, o.level, "6 for 2005, 5 for balls");
    command
        .add_option_function<std::string>(
            "--size", [&o](const std::string& text) { parse_size(text, o.view); },
            "Image size: W (square) or WxH, at most 65536")
        ->type_name("W[xH]")
        ->default_str("1024 for 2005, 512 for balls");
    add_whole_option(command, "--spp", o.view.spp, 1, 16,
                     "Samples per pixel: 1, 4 (the 2005 grid) or 16; the 2005 scene only",
                     "1, 4 or 16",
                     [](long long spp) { return spp_is_supported(static_cast<int>(spp)); })
        ->default_str("4");
    add_whole_option(command, "--threads", o.threads, 0, 4096,
                     "Worker threads; 0 means all cores (more than the cores run as all cores)",
                     whole_range(0, 4096) + " (0 = all cores)");
}

void add_render_options(CLI::App& command, RenderOptions& o) {
    add_view_options(command, o);
    command
        .add_option("--backend", o.backend,
                    "Backend key, optionally with options: embree-user:quality=high,compact")
        ->check(CLI::Validator(
            [](std::string& spec) -> std::string { return check_backend_spec(spec); }, ""))
        ->capture_default_str();
    command
        .add_option("-o,--output", o.output,
                    "Image file: .png .pgm .ppm .tif .exr (default flake.png; with "
                    "--heatmap a .png, default heatmap-KIND.png)")
        ->check(non_empty());
    command.add_option("--stats", o.stats_path, "Also write the summary as JSON to this file")
        ->check(non_empty());
    command.add_flag("--quiet", o.quiet, "Print nothing after the render");
    command.add_flag("--count", o.count,
                     "Also count the walk's work per ray (nodes, bound and sphere tests) in a "
                     "separate, untimed pass: summary and --stats");
    CLI::Option* heatmap =
        command
            .add_option("--heatmap", o.heatmap,
                        std::string("Write a cost picture instead of the image: ") +
                            kCostKinds +
                            " per pixel, false colour with its scale (-o FILE.png) and raw "
                            "values beside it (FILE.exr)")
            ->check(non_empty());
    add_heatmap_scale_option(command, heatmap, o.heatmap_scale);
}

void add_heatmap_scale_option(CLI::App& command, CLI::Option* heatmap, std::string& scale) {
    command
        .add_option("--heatmap-scale", scale,
                    "The cost picture's colour scale: linear, or log (of 1 + value), which "
                    "keeps small costs visible beside large ones")
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
                return parse_cost_scale(text) ? ""
                                              : "'" + text + "' is not one of " + kCostScales;
            },
            "linear|log"))
        ->needs(heatmap)
        ->capture_default_str();
}

void parse_size(const std::string& text, View& view) {
    const auto x = text.find('x');
    const std::string w = text.substr(0, x),
                      h = x == std::string::npos ? w : text.substr(x + 1);
    const auto width = parse_decimal_whole(w), height = parse_decimal_whole(h);
    const auto in_range = [](const std::optional<std::uint64_t>& v) {
        return v && *v >= 1 && *v <= kMaxImageSide;
    };
    if (!in_range(width) || !in_range(height))
        throw CLI::ValidationError("--size",
                                   "must be W or WxH with whole decimal numbers from 1 to " +
                                       std::to_string(kMaxImageSide) + ", got " + quoted(text));
    view.width = static_cast<int>(*width);
    view.height = static_cast<int>(*height);
}

void add_tolerance_options(CLI::App& command, Tolerance& t) {
    add_real_option(command, "--fail", t.fail, 0.0, 1.0,
                    "A pixel fails when a channel differs by more than this fraction of "
                    "full scale");
    add_real_option(command, "--fail-percent", t.fail_percent, 0.0, 100.0,
                    "Share of failing pixels allowed, in percent");
    add_real_option(command, "--warn", t.warn, 0.0, 1.0,
                    "A pixel warns when a channel differs by more than this (idiff's tier)");
    add_real_option(command, "--warn-percent", t.warn_percent, 0.0, 100.0,
                    "Share of warning pixels allowed before WARNING, in percent");
    add_real_option(command, "--hard-fail", t.hard_fail, 0.0, 1e30,
                    "Fail when any channel of any pixel differs by more than this");
}

void finish_render_options(RenderOptions& o) {
    const Scene& scene = apply_scene(o);
    if (const std::string error = level_refusal(o.backend, o.level); !error.empty())
        throw UsageError("--level: " + error);
    if (scene.corner_rays && !o.heatmap.empty())
        throw UsageError(
            "--heatmap: the balls scene has no cost picture yet; use the 2005 "
            "scene (--count counts the balls scene's walk)");
    if (!o.heatmap.empty()) {
        o.heatmap_kind = parse_cost_kind(o.heatmap);
        if (!o.heatmap_kind)
            throw UsageError("--heatmap: '" + o.heatmap + "' is not one of " + kCostKinds);
        if (o.output.empty()) o.output = "heatmap-" + o.heatmap + ".png";
        if (!ends_with_png(o.output))
            throw UsageError(
                "--heatmap: -o must name a .png file (the raw values go beside "
                "it as .exr), got '" +
                o.output + "'");
    }
    if (o.output.empty()) o.output = "flake.png";
    if (scene.corner_rays && lowercase_extension(o.output) == ".pgm")
        throw UsageError("-o: a .pgm file is grey and the " + o.scene +
                         " scene's picture is in colour; use .png, .ppm, .tif or .exr");
    // The walk's work exists only where the backend counts it: the project's layouts all of
    // it, embree-user its sphere tests, embree-spheres nothing.
    const auto backend = create_backend(o.backend);
    if (o.count && !backend_has_cost(*backend, CostKind::kSpheres))
        throw UsageError("--count: backend '" + o.backend +
                         "' counts nothing (Embree's own walk and sphere test); these do: " +
                         counting_backend_keys(CostKind::kSpheres));
    if (o.heatmap_kind && !backend_has_cost(*backend, *o.heatmap_kind))
        throw UsageError(
            "--heatmap " + o.heatmap + ": backend '" + o.backend +
            "' does not count it; these do: " + counting_backend_keys(*o.heatmap_kind) +
            "; --heatmap cycles works for all");
}

bool ends_with_png(const std::string& path) {
    return path.size() > 4 && (path.compare(path.size() - 4, 4, ".png") == 0 ||
                               path.compare(path.size() - 4, 4, ".PNG") == 0);
}

std::string counting_backend_keys(CostKind kind) {
    std::string keys;
    for (const BackendInfo& info : backend_registry())
        if (backend_has_cost(*info.create(""), kind))
            keys += (keys.empty() ? "" : ", ") + info.key;
    return keys;
}

}  // namespace sphereflake::cli
