#pragma once
// The options of the bvh keys ("bvh8:leaf=4,cost=2,isa=avx2"): Embree's SAH builder
// settings, for the layout study's what-if runs, and the ISA of the walk. Defaults are the
// settings measured best (docs) and the widest ISA the CPU runs.

#include <memory>
#include <string>

#include "backends/common/isa.h"
#include "backends/embree/embree_bvh_builder.h"
#include "core/backend.h"

namespace sphereflake::bvh {

/// What a bvh spec chose: the builder's settings and the walk's ISA.
struct BvhOptions {
    BvhBuildSettings build;
    Isa isa = best_isa();
};

/// Parses "leaf=1..16" (largest leaf), "cost=X" (a box step's cost against one sphere test,
/// 0.1..100) and "isa=sse2|avx2|avx512", comma-separated, over `defaults`; throws
/// std::invalid_argument naming the bad part and what is allowed (an ISA this CPU lacks
/// included).
BvhOptions parse_bvh_options(const std::string& text, BvhBuildSettings defaults);

/// A registry entry for a bvh layout `B` (constructed from its options); the description
/// gains the ISA in use and those this CPU runs, as `sphereflake backends` lists them.
template <typename B>
BackendInfo registry_entry(std::string key, std::string description) {
    description += "; isa=" + std::string(isa_name(best_isa())) +
                   " (this CPU: " + supported_isa_names() + ")";
    auto create = [](const std::string& options) -> std::unique_ptr<Backend> {
        return std::make_unique<B>(parse_bvh_options(options, B::settings()));
    };
    return BackendInfo{std::move(key),     std::move(description), B::kMaxLevel,
                       &B::estimate_bytes, std::move(create),      "bruteforce"};
}

}  // namespace sphereflake::bvh
