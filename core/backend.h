#pragma once
// The interface every backend implements, and what the registry knows about each one.
// One virtual call per batch of rays; the per-ray loop inside a backend is not virtual.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/placement.h"
#include "core/ray.h"

namespace sphereflake {

class FlakeLayout;

/// How the renderer starts a shadow ray from a hit point.
enum class ShadowRule {
    /// 2005: start at p + n * 1e-12 and accept any hit, the own sphere included. Exact for
    /// the double 2005 arithmetic, acne-prone anywhere else.
    kOffset2005,
    /// Start at p and ignore the sphere the ray leaves: exact for a convex sphere, which a
    /// ray leaving it on the lit side cannot meet again.
    kIgnoreOwnSphere,
};

/// What a backend reports about the structure it built.
struct BuildStats {
    double build_seconds = 0;        ///< wall time of build(), generation included
    std::uint64_t memory_bytes = 0;  ///< bytes of the structure the backend keeps
    std::uint64_t node_count = 0;    ///< nodes (or primitives) in that structure
    std::uint64_t sphere_count = 0;
};

/// Work a traversal did. Counted by a separate instantiation of a backend's walk, so the
/// timed walk counts nothing.
struct TraversalCounts {
    std::uint64_t rays = 0;
    std::uint64_t nodes = 0;         ///< node visits, each ray of a packet counted
    std::uint64_t sphere_tests = 0;  ///< ray-sphere tests of leaf and inner spheres
    std::uint64_t bound_tests = 0;   ///< ray-bound tests (lanes of a wide test each count)
    std::uint64_t packets = 0;       ///< packets walked (0 for one-ray walks)
    std::uint64_t packet_nodes = 0;  ///< node visits counted once per packet
    /// False where the walk is not the project's (embree-user: Embree walks, our callbacks
    /// test the spheres): only `rays` and `sphere_tests` are counted, the rest is unknown.
    bool walk_counted = true;

    TraversalCounts& operator+=(const TraversalCounts& o) {
        rays += o.rays, nodes += o.nodes, sphere_tests += o.sphere_tests;
        bound_tests += o.bound_tests, packets += o.packets, packet_nodes += o.packet_nodes;
        walk_counted = walk_counted && o.walk_counted;
        return *this;
    }
};

class Backend {
  public:
    virtual ~Backend() = default;

    /// Generates the flake of `level` levels, placed by `placement`, into this backend's own
    /// structure.
    void build(int level, Placement placement = Placement::k2005);
    const BuildStats& stats() const { return stats_; }

    /// Closest hit of each ray; a miss leaves `sphere == kNoSphere`.
    virtual void intersect(std::span<const Ray> rays, std::span<Hit> hits) const = 0;
    /// 1 where anything at all lies on the ray's segment, else 0.
    virtual void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const = 0;

    virtual ShadowRule shadow_rule() const { return ShadowRule::kIgnoreOwnSphere; }

    /// The instruction set the project's walk runs with ("sse2", "avx2", "avx512"), or ""
    /// where the backend does not choose one (Embree picks its own kernels).
    virtual std::string isa() const { return ""; }

    /// The work closest-hit (or any-hit) queries on `rays` take; nullopt where the backend
    /// cannot count it (embree-spheres: Embree's walk and sphere test say nothing).
    virtual std::optional<TraversalCounts> count_traversal(std::span<const Ray> /*rays*/,
                                                           bool /*any_hit*/) const {
        return std::nullopt;
    }

  protected:
    /// Builds the structure of `layout`'s flake and returns its memory and node count.
    virtual BuildStats build_structure(const FlakeLayout& layout) = 0;

  private:
    BuildStats stats_;
};

/// How far a backend's pictures may differ from the default backend's in `compare`, with
/// idiff's meaning of the thresholds (see Tolerance in core/image_compare.h).
struct CompareTolerance {
    double fail = 0;          ///< a pixel fails above this difference, fraction of full scale
    double fail_percent = 0;  ///< share of failing pixels allowed, in percent
};

/// A registry entry: one lowercase key per backend. A backend spec is the key, optionally
/// followed by ":" and options, e.g. "embree-user:quality=high,compact".
struct BackendInfo {
    std::string key;
    std::string description;
    int max_level;  ///< the deepest level the backend accepts at all (memory is checked apart)
    std::function<std::uint64_t(int level)> estimate_bytes;  ///< memory build() will take
    /// A new, unbuilt backend; `options` is what followed "key:" (throws
    /// std::invalid_argument, naming what is allowed, for options it does not take).
    std::function<std::unique_ptr<Backend>(const std::string& options)> create;
    /// The oracle whose answers this backend must match exactly (same sphere, same
    /// distance), or empty where there is none (the oracles themselves).
    std::string oracle;
    /// compare's tolerance against the default backend for a backend that differs from it
    /// by design, measured (the registry says where); nullopt: it must be identical.
    std::optional<CompareTolerance> tolerance_vs_default = std::nullopt;
    /// The same on the balls scene, where reflections carry a differing hit further; nullopt:
    /// tolerance_vs_default there too.
    std::optional<CompareTolerance> balls_tolerance_vs_default = std::nullopt;
    /// Why max_level is where it is, when it is not memory, completing "level N is deeper
    /// than ..." (flake-procedural: "flake-procedural's float centres can separate"); empty:
    /// the plain "takes levels 1 to N".
    std::string max_level_reason = "";
    /// The options that force each variant compiled in (backends/common/layout_options.h),
    /// one list per axis: {{"isa=sse2", "isa=avx2", "isa=avx512"}, {"walk=single",
    /// "walk=packet"}} for a layout with walks on a CPU that runs all three ISAs. Empty for a
    /// backend with one variant. The tests cover every combination (variant_specs(),
    /// backends/registry.h), sphereflake_bench --variants each option.
    std::vector<std::vector<std::string>> variant_options = {};
};

/// compare's tolerance for `info` on the scene named `scene` (the balls one where it is
/// given, else the 2005 one).
inline const std::optional<CompareTolerance>& tolerance_vs_default(const BackendInfo& info,
                                                                   std::string_view scene) {
    if (scene == "balls" && info.balls_tolerance_vs_default)
        return info.balls_tolerance_vs_default;
    return info.tolerance_vs_default;
}

/// The one-line complaint about `level` for the backend `spec` (an entry's key, maybe with
/// options), or "" when the backend takes the level.
std::string level_error(const BackendInfo& info, std::string_view spec, int level);

}  // namespace sphereflake
