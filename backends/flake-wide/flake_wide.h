#pragma once
// flake-wide: the flake's own 9-ary hierarchy, wide. The 9 children of each inner node are
// stored together as structure-of-arrays floats (108 bytes a family, 12 a sphere, the root
// not stored) and a ray meets all 9 spheres and all 9 child bounds in one pass of SIMD lanes,
// visiting hit children nearest first. Walks for SSE2, AVX2 and AVX-512 are all built in; the
// widest the CPU runs is used unless "isa=" forces one.

#include <string>

#include "backends/common/isa.h"
#include "backends/flake-wide/wide_scene.h"
#include "core/backend.h"
#include "core/large_array.h"

namespace sphereflake {

class FlakeWide final : public Backend {
  public:
    /// `options`: "isa=sse2|avx2|avx512" and "walk=auto|single|packet", comma separated.
    explicit FlakeWide(const std::string& options = "");
    static std::uint64_t estimate_bytes(int level);

    void intersect(std::span<const Ray> rays, std::span<Hit> hits) const override;
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const override;
    std::optional<TraversalCounts> count_traversal(std::span<const Ray> rays,
                                                   bool any_hit) const override;
    std::string isa() const override { return std::string(isa_name(isa_)); }

  private:
    BuildStats build_structure(int level) override;

    Isa isa_;
    wide::WideKernels kernels_;
    LargeArray<wide::Family> families_;
    wide::WideScene scene_;
};

}  // namespace sphereflake
