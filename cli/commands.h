#pragma once
// The subcommands. Each returns an exit code or throws UsageError / RuntimeFailure.

#include <string>
#include <vector>

#include "cli/options.h"
#include "core/image_compare.h"

namespace sphereflake::cli {

struct CompareOptions {
    RenderOptions render;
    std::string backends;            ///< comma-separated keys (no options)
    std::vector<std::string> specs;  ///< --backend KEY[:options], repeatable
    std::string out_dir = "compare";
    Tolerance tolerance;
    bool tolerance_given = false;  ///< --fail or --fail-percent: overrides the registry
    std::string json_path;
    bool quiet = false;
    std::string heatmap;  ///< --heatmap KIND: a cost picture per backend, one shared scale
    std::string heatmap_scale = "linear";  ///< --heatmap-scale linear|log
};

struct DiffOptions {
    std::string a, b;
    Tolerance tolerance;
    std::string difference;          ///< -o: the difference picture, format by extension
    bool only_if_different = false;  ///< --od: write it only when the images differ
};

struct ExportOptions {
    std::string scene = "2005";
    int level = 0;  ///< 0: the scene's default
    std::string output;
    bool quiet = false;
};

int run_render(RenderOptions& options);
int run_export(ExportOptions& options);
int run_compare(CompareOptions& options);
int run_diff(DiffOptions& options);
int run_backends();
int run_info(const std::string& scene, int level);

}  // namespace sphereflake::cli
