#include "backends/bvh/bvh_options.h"

#include <sstream>
#include <stdexcept>

namespace sphereflake::bvh {
namespace {

constexpr const char* kAllowed = "allowed: leaf=1..16, cost=0.1..100, isa=sse2|avx2|avx512";

/// The number after "name=" in `part`, or nullopt when `part` is not about `name`.
bool value_of(const std::string& part, const std::string& name, double& value) {
    if (part.rfind(name + "=", 0) != 0) return false;
    const std::string text = part.substr(name.size() + 1);
    std::size_t used = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (text.empty() || used != text.size())
        throw std::invalid_argument("bvh option '" + part + "' is not a number; " + kAllowed);
    return true;
}

}  // namespace

BvhOptions parse_bvh_options(const std::string& text, BvhBuildSettings defaults) {
    BvhOptions options{defaults};
    BvhBuildSettings& settings = options.build;
    std::istringstream parts(text);
    for (std::string part; std::getline(parts, part, ',');) {
        double v = 0;
        if (part.rfind("isa=", 0) == 0) {
            options.isa = parse_isa(part.substr(4));
        } else if (value_of(part, "leaf", v) && v >= 1 && v <= 16 && v == static_cast<int>(v)) {
            settings.max_leaf_size = static_cast<unsigned>(v);
        } else if (value_of(part, "cost", v) && v >= 0.1 && v <= 100) {
            settings.traversal_cost = static_cast<float>(v);
        } else {
            throw std::invalid_argument("unknown or out-of-range bvh option '" + part + "'; " +
                                        kAllowed);
        }
    }
    return options;
}

}  // namespace sphereflake::bvh
