#pragma once
// The subcommands. Each returns an exit code or throws UsageError / RuntimeFailure.

#include <string>

#include "cli/options.h"
#include "core/image_compare.h"

namespace sphereflake::cli {

struct CompareOptions {
    RenderOptions render;
    std::string backends;  ///< comma-separated specs; empty: every backend that fits
    std::string out_dir = "compare";
    Tolerance tolerance;
    std::string json_path;
    bool quiet = false;
};

struct DiffOptions {
    std::string a, b;
    Tolerance tolerance;
    std::string difference_png;
};

int run_render(RenderOptions& options);
int run_compare(CompareOptions& options);
int run_diff(DiffOptions& options);
int run_backends();
int run_info(int level);

}  // namespace sphereflake::cli
