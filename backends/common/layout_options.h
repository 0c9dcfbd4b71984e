#pragma once
// The options of the SIMD layouts ("flake-wide:isa=avx2,walk=packet",
// "bvh8:leaf=4,cost=2,isa=sse2"), parsed in one place: isa= for every layout, walk= for
// the layouts whose walks take it, and a layout's own options (the bvh
// builder's leaf= and cost=) handed to it. Words are split by core/backend_options.h, so
// empty words and repeated names are refused the same way everywhere.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "backends/common/isa.h"
#include "backends/common/walk_options.h"
#include "core/backend_options.h"

namespace sphereflake {

/// What a spec chose of the options every layout shares.
struct LayoutOptions {
    Isa isa = best_isa();
    WalkRule rule = WalkRule::kAuto;
};

/// Which options a layout takes besides isa=.
struct LayoutOptionSet {
    bool walks = false;    ///< walk=auto|single|packet
    std::string_view own;  ///< the layout's own options for messages ("leaf=1..16, ...")
    /// Takes one of the layout's own options and returns true, or false for a name or value
    /// it does not take; empty where the layout has none.
    std::function<bool(const BackendOption&)> take_own;
};

/// "allowed: isa=sse2|avx2|avx512[, walk=...][, own]": what `set` takes.
std::string allowed_layout_options(const LayoutOptionSet& set);

/// Parses `options` of the layout `key`; throws std::invalid_argument naming the key, the
/// word and what is allowed (parse_isa()'s message for an ISA this CPU lacks).
LayoutOptions parse_layout_options(std::string_view key, std::string_view options,
                                   const LayoutOptionSet& set);

/// "isa=avx512 (this CPU: sse2, avx2, avx512)[, walk=auto|single|packet]": the shared
/// options as the registry's descriptions list them.
std::string layout_options_summary(bool walks);

/// The options that force each compiled variant this CPU runs, one list per axis: every
/// ISA it runs, and walk=single and walk=packet where the layout `walks` (for the tests and
/// the bench, through BackendInfo::variant_options).
std::vector<std::vector<std::string>> layout_variant_options(bool walks);

}  // namespace sphereflake
