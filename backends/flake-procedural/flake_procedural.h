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

#include <string_view>

#include "backends/common/layout_backend.h"
#include "backends/flake-procedural/procedural_scene.h"

namespace sphereflake {

class FlakeProcedural final : public LayoutBackend<procedural::ProceduralKernels> {
  public:
    /// `options`: "isa=sse2|avx2|avx512", and "walk=auto|single|packet",
    /// comma separated.
    FlakeProcedural(std::string_view key, std::string_view options)
        : LayoutBackend(key, options, procedural::procedural_kernels) {}
    /// The scene's tables: the same 1,664 bytes at every level (no sphere).
    static std::uint64_t estimate_bytes(int level);

  private:
    BuildStats build_structure(const FlakeLayout& layout) override;
};

}  // namespace sphereflake
