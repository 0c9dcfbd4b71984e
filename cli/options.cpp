#include "cli/options.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "backends/registry.h"
#include "cli/exit_codes.h"
#include "core/flake.h"

namespace sphereflake::cli {
namespace {

/// The whole string as a decimal integer, or nothing: no sign games, spaces or trailers.
std::optional<long long> whole_number(const std::string& text) {
    long long value = 0;
    const char* end = text.data() + text.size();
    const auto [stop, error] = std::from_chars(text.data(), end, value);
    if (text.empty() || error != std::errc() || stop != end) return std::nullopt;
    return value;
}

/// A CLI11 check that accepts whole numbers in [low, high]; its message says what is allowed.
CLI::Validator whole_number_in(long long low, long long high, const std::string& extra = "") {
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            const auto value = whole_number(text);
            if (value && *value >= low && *value <= high) return "";
            return "must be a whole number from " + std::to_string(low) + " to " +
                   std::to_string(high) + extra + ", got '" + text + "'";
        },
        "");
}

/// A CLI11 check for a finite decimal number in [low, high]: NaN, infinities and negative
/// values are refused (CLI11's Range lets NaN through, since every comparison with it is
/// false).
CLI::Validator finite_number_in(double low, double high) {
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            char* end = nullptr;
            const double value = text.empty() ? NAN : std::strtod(text.c_str(), &end);
            if (end == text.c_str() + text.size() && std::isfinite(value) && value >= low &&
                value <= high)
                return "";
            char range[64];
            std::snprintf(range, sizeof range, "%g to %g", low, high);
            return "must be a number from " + std::string(range) + ", got '" + text + "'";
        },
        "");
}

}  // namespace

void add_level_option(CLI::App& command, int& level) {
    command.add_option("--level", level, "Flake levels: (9^N - 1) / 8 spheres")
        ->check(whole_number_in(1, kMaxCountableLevel))
        ->capture_default_str();
}

void add_view_options(CLI::App& command, RenderOptions& o) {
    add_level_option(command, o.level);
    command.add_option("--size", o.size, "Image size: W (square) or WxH, at most 65536")
        ->capture_default_str();
    command.add_option("--spp", o.view.spp, "Samples per pixel: 1, 4 (the 2005 grid) or 16")
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
                const auto value = whole_number(text);
                if (value && spp_is_supported(static_cast<int>(*value))) return "";
                return "must be 1, 4 or 16, got '" + text + "'";
            },
            ""))
        ->capture_default_str();
    command
        .add_option("--threads", o.threads,
                    "Worker threads; 0 means all cores (more than the cores run as all cores)")
        ->check(whole_number_in(0, 4096, " (0 = all cores)"))
        ->capture_default_str();
}

void add_render_options(CLI::App& command, RenderOptions& o) {
    add_view_options(command, o);
    command
        .add_option("--backend", o.backend,
                    "Backend key, optionally with options: embree-user:quality=high,compact")
        ->check(CLI::Validator(
            [](std::string& spec) -> std::string { return check_backend_spec(spec); }, ""))
        ->capture_default_str();
    command.add_option("-o,--output", o.output,
                       "Image file: .png .pgm .ppm .tif .exr (default flake.png; with "
                       "--heatmap a .png, default heatmap-KIND.png)");
    command.add_option("--stats", o.stats_path, "Also write the summary as JSON to this file");
    command.add_flag("--quiet", o.quiet, "Print nothing after the render");
    command.add_flag("--count", o.count,
                     "Also count the walk's work per ray (nodes, bound and sphere tests) in a "
                     "separate, untimed pass: summary and --stats");
    command.add_option("--heatmap", o.heatmap,
                       std::string("Write a cost picture instead of the image: ") + kCostKinds +
                           " per pixel, false colour with its scale (-o FILE.png) and raw "
                           "values beside it (FILE.exr)");
}

void parse_size(const std::string& text, View& view) {
    const auto x = text.find('x');
    const std::string w = text.substr(0, x),
                      h = x == std::string::npos ? w : text.substr(x + 1);
    const auto width = whole_number(w), height = whole_number(h);
    const auto in_range = [](const std::optional<long long>& v) {
        return v && *v >= 1 && *v <= kMaxImageSide;
    };
    if (!in_range(width) || !in_range(height))
        throw UsageError("--size: must be W or WxH with whole numbers from 1 to " +
                         std::to_string(kMaxImageSide) + ", got '" + text + "'");
    view.width = static_cast<int>(*width);
    view.height = static_cast<int>(*height);
}

void add_tolerance_options(CLI::App& command, Tolerance& t) {
    command
        .add_option("--fail", t.fail,
                    "A pixel fails when a channel differs by more than this fraction of "
                    "full scale")
        ->check(finite_number_in(0.0, 1.0))
        ->capture_default_str();
    command
        .add_option("--fail-percent", t.fail_percent,
                    "Share of failing pixels allowed, in percent")
        ->check(finite_number_in(0.0, 100.0))
        ->capture_default_str();
    command
        .add_option("--warn", t.warn,
                    "A pixel warns when a channel differs by more than this (idiff's tier)")
        ->check(finite_number_in(0.0, 1.0))
        ->capture_default_str();
    command
        .add_option("--warn-percent", t.warn_percent,
                    "Share of warning pixels allowed before WARNING, in percent")
        ->check(finite_number_in(0.0, 100.0))
        ->capture_default_str();
    command
        .add_option("--hard-fail", t.hard_fail,
                    "Fail when any channel of any pixel differs by more than this")
        ->check(finite_number_in(0.0, 1e30));
}

void finish_view_options(RenderOptions& o) {
    parse_size(o.size, o.view);
}

void finish_render_options(RenderOptions& o) {
    finish_view_options(o);
    const BackendInfo* backend = find_backend(o.backend);
    if (const std::string error = level_error(*backend, o.backend, o.level); !error.empty())
        throw UsageError("--level: " + error);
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
    // The walk's work exists only where the backend counts it (not in Embree).
    const bool needs_counts =
        o.count || (o.heatmap_kind && *o.heatmap_kind != CostKind::kCycles);
    if (needs_counts && !create_backend(o.backend)->count_traversal({}, false))
        throw UsageError(std::string(o.count ? "--count" : "--heatmap " + o.heatmap) +
                         ": backend '" + o.backend +
                         "' does not count its walk; the project's layouts do (" +
                         counting_backend_keys() + "); --heatmap cycles works for all");
}

bool ends_with_png(const std::string& path) {
    return path.size() > 4 && (path.compare(path.size() - 4, 4, ".png") == 0 ||
                               path.compare(path.size() - 4, 4, ".PNG") == 0);
}

std::string counting_backend_keys() {
    std::string keys;
    for (const BackendInfo& info : backend_registry())
        if (info.create("")->count_traversal({}, false))
            keys += (keys.empty() ? "" : ", ") + info.key;
    return keys;
}

}  // namespace sphereflake::cli
