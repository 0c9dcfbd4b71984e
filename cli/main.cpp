// sphereflake: render the classic sphereflake with interchangeable backends.

#include <cstdio>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/standard_streams.h"
#include "core/atomic_file.h"
#include "core/temporary_registry.h"
#include "sphereflake_version.h"

namespace {

using namespace sphereflake::cli;

int fail(int code, const std::string& message) {
    std::cerr << "sphereflake: " << message << "\n";
    return code;
}

/// "sphereflake render --help" for the subcommand that was being read, else "sphereflake
/// --help".
std::string help_command(const CLI::App& app) {
    for (const CLI::App* command : app.get_subcommands())
        if (command->parsed()) return "sphereflake " + command->get_name() + " --help";
    return "sphereflake --help";
}

/// Runs the chosen command; each failure becomes one line and its exit code.
template <typename Command>
int run_command(const Command& command) {
    try {
        return command();
    } catch (const UsageError& e) {
        return fail(kExitUsage, e.what());
    } catch (const sphereflake::OutputTargetError& e) {
        return fail(kExitUsage, e.what());
    } catch (const RuntimeFailure& e) {
        return fail(kExitRuntime, e.what());
    } catch (const std::bad_alloc&) {
        return fail(kExitRuntime, "out of memory");
    } catch (const std::exception& e) {
        return fail(kExitRuntime, e.what());
    }
}

}  // namespace

int main(int argc, char** argv) {
    sphereflake::handle_stop_signals();
    CLI::App app("sphereflake " SPHEREFLAKE_VERSION
                 ": render the classic sphereflake with interchangeable backends",
                 "sphereflake");
    app.set_version_flag("--version", "sphereflake " SPHEREFLAKE_VERSION);
    app.require_subcommand(1);

    RenderOptions render;
    CLI::App* render_cmd = app.add_subcommand("render", "Build a backend and render the flake");
    add_render_options(*render_cmd, render);

    CompareOptions compare;
    CLI::App* compare_cmd = app.add_subcommand(
        "compare", "Render one view with several backends; compare pixels and speed");
    add_view_options(*compare_cmd, compare.render);
    compare_cmd
        ->add_option("--backends", compare.backends,
                     "Comma-separated backend keys (default: all that fit)")
        ->check(non_empty());
    compare_cmd
        ->add_option("--backend", compare.specs,
                     "A backend with options, KEY[:options]; repeatable, after --backends")
        ->check(non_empty());
    compare_cmd->add_option("--out-dir", compare.out_dir, "Folder for pictures and differences")
        ->check(non_empty())
        ->capture_default_str();
    add_tolerance_options(*compare_cmd, compare.tolerance);
    compare_cmd->add_option("--json", compare.json_path, "Also write the table as JSON")
        ->check(non_empty());
    compare_cmd->add_flag("--quiet", compare.quiet, "Print no table");
    CLI::Option* heatmap =
        compare_cmd
            ->add_option("--heatmap", compare.heatmap,
                         std::string("Also a cost picture per backend (") +
                             sphereflake::kCostKinds +
                             "), all on one colour scale, and all of them side by side "
                             "(heat-KIND.png), into --out-dir")
            ->check(non_empty());
    add_heatmap_scale_option(*compare_cmd, heatmap, compare.heatmap_scale);

    DiffOptions diff;
    CLI::App* diff_cmd =
        app.add_subcommand("diff", "Compare two image files (exit 1 when outside tolerance)");
    diff_cmd->add_option("A", diff.a, "First image (e.g. the golden one)")->required();
    diff_cmd->add_option("B", diff.b, "Second image")->required();
    add_tolerance_options(*diff_cmd, diff.tolerance);
    diff_cmd
        ->add_option("-o,--output", diff.difference,
                     "Write the difference: .exr float, .png/.tif false colour")
        ->check(non_empty());
    diff_cmd->add_flag("--od", diff.only_if_different,
                       "Write -o only when the images differ (idiff's --od)");

    CLI::App* backends_cmd = app.add_subcommand("backends", "List backend keys");

    std::string info_scene = "2005";
    int info_level = 0;
    CLI::App* info_cmd =
        app.add_subcommand("info", "Sphere count and estimated memory for each backend");
    add_scene_option(*info_cmd, info_scene);
    add_level_option(*info_cmd, info_level, "6 for 2005, 5 for balls");

    ExportOptions export_options;
    CLI::App* export_cmd =
        app.add_subcommand("export", "Write the scene as an NFF file (SPD's format)");
    add_scene_option(*export_cmd, export_options.scene);
    add_level_option(*export_cmd, export_options.level, "6 for 2005, 5 for balls");
    export_cmd->add_option("-o,--output", export_options.output, "The .nff file to write")
        ->required()
        ->check(non_empty());
    export_cmd->add_flag("--quiet", export_options.quiet, "Print nothing after the export");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return with_streams_checked(app.exit(e));
    } catch (const CLI::CallForAllHelp& e) {
        return with_streams_checked(app.exit(e));
    } catch (const CLI::CallForVersion& e) {
        return with_streams_checked(app.exit(e));
    } catch (const CLI::ParseError& e) {
        return with_streams_checked(
            fail(kExitUsage, std::string(e.what()) + " (see '" + help_command(app) + "')"));
    }

    compare.tolerance_given =
        compare_cmd->count("--fail") > 0 || compare_cmd->count("--fail-percent") > 0;
    const int code = run_command([&] {
        if (render_cmd->parsed()) return run_render(render);
        if (compare_cmd->parsed()) return run_compare(compare);
        if (diff_cmd->parsed()) return run_diff(diff);
        if (backends_cmd->parsed()) return run_backends();
        if (info_cmd->parsed()) return run_info(info_scene, info_level);
        if (export_cmd->parsed()) return run_export(export_options);
        return kExitUsage;
    });
    if (const int signal_number = sphereflake::deferred_stop_signal())
        std::cerr << "sphereflake: signal " << signal_number
                  << " arrived while the outputs were renamed into place; they are complete\n";
    return with_streams_checked(code);
}
