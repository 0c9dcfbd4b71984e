#pragma once
// skiparray: the 2005 stackless skip-array walk in float, over 16-byte nodes, with tight
// per-depth bounds and the shared robust sphere test, walked by packets of rays (4 lanes with
// SSE2, 8 with AVX2 and AVX-512). Walks for every ISA are built in (skip_walk.cpp); the
// widest the CPU runs is used unless "isa=" forces one.

#include <string>

#include "backends/common/isa.h"
#include "backends/skiparray/skip_scene.h"
#include "core/backend.h"
#include "core/large_array.h"

namespace sphereflake {

class SkipArray final : public Backend {
  public:
    /// `options`: "isa=sse2|avx2|avx512" or nothing.
    explicit SkipArray(const std::string& options = "");
    static std::uint64_t estimate_bytes(int level);

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override;
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override;
    std::string isa() const override { return std::string(isa_name(isa_)); }

  private:
    BuildStats build_structure(int level) override;

    Isa isa_;
    skip::SkipKernels kernels_;
    LargeArray<SkipNode> nodes_;
    skip::SkipScene scene_;
};

}  // namespace sphereflake
