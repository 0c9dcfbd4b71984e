#pragma once
// What every SIMD layout's backend shares (flake-wide, flake-procedural, skiparray, bvh2/4/8):
// its options parsed (layout_options.h), the kernel table of the ISA chosen among the
// variants isa_variants.cmake compiles (pick_variant), and the batch queries handed to that
// table with the scene the layout built. A layout adds only its build_structure(), which
// fills scene_, and its estimate_bytes(). Per batch of rays: Backend's one virtual call, then
// one call through the table into the walk, nothing per ray.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "backends/common/isa.h"
#include "backends/common/layout_kernels.h"
#include "backends/common/layout_options.h"
#include "core/backend.h"

namespace sphereflake {

/// A layout with no options of its own.
struct NoOwnOptions {
    static constexpr std::string_view kAllowed{};
};

/// `Kernels`: the layout's LayoutKernels. `Own`: its own options, where it has some: a value
/// with kAllowed (for messages) and bool take(const BackendOption&) (bvh_options.h).
template <typename Kernels, typename Own = NoOwnOptions>
class LayoutBackend : public Backend {
  public:
    using Scene = typename Kernels::Scene;
    /// A layout takes walk= when its scene has the field its walk reads of it.
    static constexpr bool kWalks = requires(Scene s) { s.rule = WalkRule::kAuto; };

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const final {
        kernels_.intersect(scene_, rays, hits);
    }
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const final {
        kernels_.occluded(scene_, rays, blocked);
    }
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const final {
        TraversalCounts counts;
        kernels_.count(scene_, rays, any_hit, counts);
        return counts;
    }
    std::string isa() const final { return std::string(isa_name(isa_)); }

    /// For the registry (layout_entry in registry.cpp).
    static std::string options_summary() { return layout_options_summary(kWalks); }
    static std::vector<std::vector<std::string>> variant_options() {
        return layout_variant_options(kWalks);
    }

  protected:
    /// Parses `options` of the layout `key` (throws std::invalid_argument naming what is
    /// allowed) and takes `variants`' table for the ISA chosen; `own` holds the defaults of
    /// the layout's own options.
    LayoutBackend(std::string_view key, std::string_view options,
                  const KernelVariants<Kernels>& variants, Own own = {})
        : own_(std::move(own)) {
        LayoutOptionSet set{.walks = kWalks, .own = Own::kAllowed, .take_own = {}};
        if constexpr (!std::is_same_v<Own, NoOwnOptions>)
            set.take_own = [this](const BackendOption& option) { return own_.take(option); };
        const LayoutOptions parsed = parse_layout_options(key, options, set);
        isa_ = parsed.isa;
        if constexpr (kWalks) scene_.rule = parsed.rule;
        kernels_ = pick_variant(isa_, variants.sse2, variants.avx2, variants.avx512);
    }

    Kernels kernels_{};  ///< the chosen ISA's; build_structure() may call kernels_.build
    Scene scene_{};      ///< what the walks read, filled by build_structure()
    Own own_;

  private:
    Isa isa_ = Isa::kSse2;
};

}  // namespace sphereflake
