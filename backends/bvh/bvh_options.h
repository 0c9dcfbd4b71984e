#pragma once
// The bvh keys' own options ("bvh8:leaf=4,cost=2"): Embree's SAH builder settings, for the
// layout study's what-if runs, over the layout's defaults (the settings measured best,
// docs). isa= is parsed with every layout's options (backends/common/layout_options.h).

#include <string_view>

#include "backends/embree/embree_bvh_builder.h"
#include "core/backend_options.h"

namespace sphereflake::bvh {

struct BvhBuildOptions {
    static constexpr std::string_view kAllowed = "leaf=1..16, cost=0.1..100";
    BvhBuildSettings build;

    /// Takes "leaf=1..16" (largest leaf) or "cost=X" (a box step's cost against one sphere
    /// test, 0.1..100) into `build`; false for anything else or out of range.
    bool take(const BackendOption& option);
};

}  // namespace sphereflake::bvh
