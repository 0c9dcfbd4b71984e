#pragma once
// The subcommands. Each returns an exit code or throws UsageError / RuntimeFailure.

#include "cli/options.h"

namespace sphereflake::cli {

int run_render(RenderOptions& options);
int run_backends();
int run_info(int level);

}  // namespace sphereflake::cli
