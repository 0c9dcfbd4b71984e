#pragma once
// The options of the bvh keys ("bvh8:leaf=4,cost=2"): Embree's SAH builder settings, for
// the layout study's what-if runs. Defaults are the settings measured best (docs).

#include <memory>
#include <string>

#include "backends/embree/embree_bvh_builder.h"
#include "core/backend.h"

namespace sphereflake::bvh {

/// Parses "leaf=1..16" (largest leaf) and "cost=X" (a box step's cost against one sphere
/// test, 0.1..100), comma-separated, over `defaults`; throws std::invalid_argument naming
/// the bad part and what is allowed.
BvhBuildSettings parse_bvh_options(const std::string& text, BvhBuildSettings defaults);

/// A registry entry for a bvh layout `B` (constructed from its build settings).
template <typename B>
BackendInfo registry_entry(std::string key, std::string description) {
    auto create = [](const std::string& options) -> std::unique_ptr<Backend> {
        return std::make_unique<B>(parse_bvh_options(options, B::settings()));
    };
    return BackendInfo{std::move(key),     std::move(description), B::kMaxLevel,
                       &B::estimate_bytes, std::move(create),      "bruteforce"};
}

}  // namespace sphereflake::bvh
