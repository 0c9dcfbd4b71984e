#include "backends/bvh/bvh_options.h"

#include <stdexcept>

#include "core/backend_options.h"
#include "core/decimal.h"

namespace sphereflake::bvh {
namespace {

constexpr const char* kAllowed = "allowed: leaf=1..16, cost=0.1..100, isa=sse2|avx2|avx512";

}  // namespace

BvhOptions parse_bvh_options(const std::string& text, BvhBuildSettings defaults) {
    BvhOptions options{defaults};
    BvhBuildSettings& settings = options.build;
    for (const BackendOption& part : split_backend_options("bvh", text, kAllowed)) {
        if (part.name == "isa" && part.has_value) {
            options.isa = parse_isa(part.value);
            continue;
        }
        // Numbers are read as every number of the command line is (core/decimal.h).
        const auto leaf = parse_decimal_whole(part.value);
        const auto cost = parse_decimal_real(part.value);
        if (part.name == "leaf" && leaf && *leaf >= 1 && *leaf <= 16) {
            settings.max_leaf_size = static_cast<unsigned>(*leaf);
        } else if (part.name == "cost" && cost && *cost >= 0.1 && *cost <= 100) {
            settings.traversal_cost = static_cast<float>(*cost);
        } else {
            throw std::invalid_argument("unknown or out-of-range bvh option '" + part.word +
                                        "'; " + kAllowed);
        }
    }
    return options;
}

}  // namespace sphereflake::bvh
