#include "backends/bvh/bvh_options.h"

#include "core/decimal.h"

namespace sphereflake::bvh {

bool BvhBuildOptions::take(const BackendOption& option) {
    // Numbers are read as every number of the command line is (core/decimal.h).
    if (option.name == "leaf") {
        const auto leaf = parse_decimal_whole(option.value);
        if (!leaf || *leaf < 1 || *leaf > 16) return false;
        build.max_leaf_size = static_cast<unsigned>(*leaf);
        return true;
    }
    if (option.name == "cost") {
        const auto cost = parse_decimal_real(option.value);
        if (!cost || *cost < 0.1 || *cost > 100) return false;
        build.traversal_cost = static_cast<float>(*cost);
        return true;
    }
    return false;
}

}  // namespace sphereflake::bvh
