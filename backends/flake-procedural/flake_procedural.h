#pragma once
// flake-procedural: the flake with no spheres stored at all. The walk goes down the 9-ary
// hierarchy nearest first and places each family it visits from its parent's double centre
// and axis with the generator's own arithmetic (core/flake_ring.h), then meets the 9
// centres, rounded to float, with the same lane-wise sphere and bound tests as the stored
// layouts, so its pictures are bit-identical to theirs. With nothing to store, it renders
// levels no memory holds (12: 35 billion spheres), with 64-bit sphere ids, down to
// kMaxProceduralLevel, where float centres stop separating neighbouring spheres. Walks for
// SSE2, AVX2 and AVX-512 are all built in; the widest the CPU runs is used unless "isa="
// forces one.

#include <string>

#include "backends/common/isa.h"
#include "backends/flake-procedural/procedural_scene.h"
#include "core/backend.h"

namespace sphereflake {

class FlakeProcedural final : public Backend {
  public:
    /// `options`: "isa=sse2|avx2|avx512", "walk=auto|single|packet" and "flight=1|2|4|8",
    /// comma separated.
    explicit FlakeProcedural(const std::string& options = "");
    /// The scene's tables: the same few hundred bytes at every level.
    static std::uint64_t estimate_bytes(int level);

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override;
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override;
    std::string isa() const override { return std::string(isa_name(isa_)); }

  private:
    BuildStats build_structure(int level) override;

    Isa isa_;
    procedural::ProceduralKernels kernels_;
    procedural::ProceduralScene scene_;
};

}  // namespace sphereflake
