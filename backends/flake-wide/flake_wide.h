#pragma once
// flake-wide: the flake's own 9-ary hierarchy, wide. The 9 children of each inner node are
// stored together as structure-of-arrays floats (108 bytes a family, 12 a sphere, the root
// not stored) and a ray meets all 9 spheres and all 9 child bounds in one pass of SIMD lanes,
// visiting hit children nearest first. Walks for SSE2, AVX2 and AVX-512 are all built in; the
// widest the CPU runs is used unless "isa=" forces one.

#include <string_view>

#include "backends/common/layout_backend.h"
#include "backends/flake-wide/wide_scene.h"
#include "core/large_array.h"

namespace sphereflake {

class FlakeWide final : public LayoutBackend<wide::WideKernels> {
  public:
    /// `options`: "isa=sse2|avx2|avx512", and "walk=auto|single|packet",
    /// comma separated.
    FlakeWide(std::string_view key, std::string_view options)
        : LayoutBackend(key, options, wide::wide_kernels) {}
    static std::uint64_t estimate_bytes(int level);

  private:
    BuildStats build_structure(const FlakeLayout& layout) override;

    LargeArray<wide::Family> families_;
};

}  // namespace sphereflake
