#include "backends/registry.h"

#include <vector>

#include <stdexcept>
#include <utility>

#include "backends/bruteforce/bruteforce.h"
#include "backends/bvh/bvh2.h"
#include "backends/bvh/bvh_wide.h"
#include "backends/embree/embree_backend.h"
#include "backends/flake-procedural/flake_procedural.h"
#include "backends/flake-wide/flake_wide.h"
#include "backends/skiparray-2005/skiparray_2005.h"
#include "backends/skiparray/skiparray.h"

namespace sphereflake {
namespace {

/// An entry for a backend that takes no options.
template <typename B>
BackendInfo entry(std::string key, std::string description, int max_level,
                  std::string oracle = "") {
    auto create = [key](const std::string& options) -> std::unique_ptr<Backend> {
        if (!options.empty())
            throw std::invalid_argument("backend '" + key + "' takes no options, got '" +
                                        options + "'");
        return std::make_unique<B>();
    };
    return BackendInfo{std::move(key),     std::move(description), max_level,
                       &B::estimate_bytes, std::move(create),      std::move(oracle)};
}

/// An entry for an Embree backend: its options are Embree's build settings.
template <typename B>
BackendInfo embree_entry(std::string key, std::string description, std::string oracle) {
    auto create = [](const std::string& options) -> std::unique_ptr<Backend> {
        return std::make_unique<B>(parse_embree_options(options));
    };
    return BackendInfo{std::move(key),     std::move(description), kMaxFlakeLevel,
                       &B::estimate_bytes, std::move(create),      std::move(oracle)};
}

/// An entry for a SIMD layout `B` (a LayoutBackend, backends/common/layout_backend.h): it is
/// made from the key and its options, and the description gains the options every such
/// layout takes (the ISA in use and those this CPU runs), as `sphereflake backends` lists
/// them.
template <typename B>
BackendInfo layout_entry(std::string key, std::string description, int max_level,
                         std::string oracle = "bruteforce") {
    auto create = [key](const std::string& options) -> std::unique_ptr<Backend> {
        return std::make_unique<B>(key, options);
    };
    BackendInfo info{std::move(key),    description + "; " + B::options_summary(),
                     max_level,         &B::estimate_bytes,
                     std::move(create), std::move(oracle)};
    info.variant_options = B::variant_options();
    return info;
}

/// `info` with compare's tolerance against the default backend on the balls scene.
BackendInfo with_balls_tolerance(BackendInfo info, CompareTolerance tolerance) {
    info.balls_tolerance_vs_default = tolerance;
    return info;
}

/// `info` with compare's tolerance against the default backend.
BackendInfo with_tolerance(BackendInfo info, CompareTolerance tolerance) {
    info.tolerance_vs_default = tolerance;
    return info;
}

/// `info` with the reason its levels stop at max_level.
BackendInfo with_level_reason(BackendInfo info, std::string reason) {
    info.max_level_reason = std::move(reason);
    return info;
}

std::pair<std::string_view, std::string> split_spec(std::string_view spec) {
    const auto colon = spec.find(':');
    if (colon == std::string_view::npos) return {spec, ""};
    return {spec.substr(0, colon), std::string(spec.substr(colon + 1))};
}

}  // namespace

std::span<const BackendInfo> backend_registry() {
    static const std::vector<BackendInfo> registry = {
        layout_entry<FlakeWide>("flake-wide",
                                "the flake's 9-ary tree, 9 children a family in SIMD lanes "
                                "(12 bytes/sphere), nearest first (default)",
                                kMaxFlakeLevel),
        with_level_reason(
            layout_entry<FlakeProcedural>(
                "flake-procedural",
                "no spheres stored: the 9-ary tree walked nearest first, each family placed "
                "during the walk with the generator's double arithmetic (bit-identical to "
                "skiparray; levels 1-" +
                    std::to_string(kMaxProceduralLevel) + ", 64-bit ids)",
                kMaxProceduralLevel),
            "flake-procedural's float centres can separate"),
        layout_entry<SkipArray>("skiparray",
                                "stackless skip-array walk in float: 16-byte nodes, tight "
                                "per-depth bounds, robust sphere test",
                                kMaxFlakeLevel),
        // Differs from the default backend (bit-identical to skiparray) by design: double
        // arithmetic, the 2005 shadow rule. Pixels over 16/255 (the float budget of
        // reproducibility.md), measured with `compare --backends skiparray,skiparray-2005`
        // then `diff --fail 0.0627`, 4 spp: at 1024^2 levels 1-4 0%, 5 0.0002%, 6 0.049%,
        // 7 0.79%, 8 1.61%, 9 1.98%; at 512^2 level 9 2.00%, at 256^2 2.06%. Allowed: 2.5%.
        // On the balls scene (reflections carry a differing hit on), measured the same way
        // at 512^2: levels 4 0.072%, 5 0.127%, 6 0.277%, 7 1.41%, 8 2.66%, 9 3.60%; at
        // 1024^2 level 9 3.55%. Allowed there: 5%.
        with_balls_tolerance(
            with_tolerance(entry<SkipArray2005>("skiparray-2005",
                                                "the 2005 program's 72-byte double skip "
                                                "array, bit-exact with its pictures",
                                                kMaxFlakeLevel, "bruteforce-2005"),
                           {0.0627, 2.5}),
            {0.0627, 5.0}),
        embree_entry<EmbreeUser>("embree-user",
                                 "Embree user geometry calling the shared robust sphere test "
                                 "(bit-identical to skiparray)",
                                 "bruteforce"),
        // Embree's own intersector now and then picks another sphere. Pixels over 16/255,
        // measured as for skiparray-2005 at 1024^2, 4 spp: levels 1-3, 5, 6 0%; 4 and 7
        // 0.0001% (1 pixel), 8 0.0001%, 9 0.0003% (3 pixels; 5 differ at all, by at most
        // 0.106). Allowed: 0.01% (104 pixels at 1024^2, none at 64^2). On the balls scene
        // at 512^2: levels 5 and 9 0%, 7 0.0015% (4 pixels): within it too.
        with_tolerance(embree_entry<EmbreeSpheres>("embree-spheres",
                                                   "Embree's built-in spheres and its own "
                                                   "intersector (what a user would pick "
                                                   "instead)",
                                                   ""),
                       {0.0627, 0.01}),
        layout_entry<bvh::Bvh2>(
            "bvh2",
            "generic binary SAH BVH built by Embree's builder, 32-byte "
            "nodes, walked nearest child first (the flake-agnostic control)",
            bvh::kMaxBvhLevel),
        layout_entry<bvh::Bvh4>("bvh4",
                                "generic 4-wide SAH BVH built by Embree's builder, SoA boxes "
                                "tested in 4 lanes",
                                bvh::kMaxBvhLevel),
        layout_entry<bvh::Bvh8>("bvh8",
                                "generic 8-wide SAH BVH built by Embree's builder, SoA boxes "
                                "tested in 8 lanes",
                                bvh::kMaxBvhLevel),
        entry<BruteForceFloat>("bruteforce",
                               "every sphere for every ray, robust float test (oracle; "
                               "levels 1-5)",
                               kBruteForceMaxLevel),
        // The 2005 arithmetic, as skiparray-2005's: on the balls scene it differs from the
        // float layouts as that does (levels 4 and 5: 0.072% and 0.127% of pixels over
        // 16/255 at 512^2, the same pixels as skiparray-2005's).
        with_balls_tolerance(entry<BruteForce2005>("bruteforce-2005",
                                                   "every sphere for every ray, 2005 double "
                                                   "test (oracle; levels 1-5)",
                                                   kBruteForceMaxLevel),
                             {0.0627, 5.0}),
    };
    return registry;
}

const BackendInfo* find_backend(std::string_view spec) {
    const std::string_view key = split_spec(spec).first;
    for (const BackendInfo& info : backend_registry())
        if (info.key == key) return &info;
    return nullptr;
}

std::unique_ptr<Backend> create_backend(std::string_view spec) {
    const BackendInfo* info = find_backend(spec);
    if (!info)
        throw std::invalid_argument("unknown backend '" + std::string(split_spec(spec).first) +
                                    "'; known: " + backend_keys());
    return info->create(split_spec(spec).second);
}

std::string level_refusal(std::string_view spec, int level) {
    std::string error = level_error(*find_backend(spec), spec, level);
    if (error.empty()) return error;
    std::string takers;
    for (const BackendInfo& info : backend_registry())
        if (level <= info.max_level) takers += (takers.empty() ? "" : ", ") + info.key;
    return error + (takers.empty()
                        ? "; no backend takes level " + std::to_string(level)
                        : "; level " + std::to_string(level) + " is taken by: " + takers);
}

std::string check_backend_spec(std::string_view spec) {
    try {
        create_backend(spec);  // unbuilt backends allocate nothing
        return "";
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
}

std::vector<std::string> variant_specs(const BackendInfo& info) {
    if (info.variant_options.empty()) return {};
    std::vector<std::string> specs = {""};
    for (const std::vector<std::string>& axis : info.variant_options) {
        std::vector<std::string> longer;
        for (const std::string& spec : specs)
            for (const std::string& option : axis)
                longer.push_back(spec.empty() ? option : spec + "," + option);
        specs = std::move(longer);
    }
    for (std::string& spec : specs) spec = info.key + ":" + spec;
    return specs;
}

std::string backend_keys() {
    std::string keys;
    for (const BackendInfo& info : backend_registry()) {
        if (!keys.empty()) keys += ", ";
        keys += info.key;
    }
    return keys;
}

}  // namespace sphereflake
