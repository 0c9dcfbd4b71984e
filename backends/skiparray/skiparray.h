#pragma once
// skiparray: the 2005 stackless skip-array walk in float, over 16-byte nodes, with tight
// per-depth bounds and the shared robust sphere test, walked by packets of rays (4 lanes with
// SSE2, 8 with AVX2, 16 with AVX-512). Walks for every ISA are built in (skip_walk.cpp); the
// widest the CPU runs is used unless "isa=" forces one.

#include <string_view>

#include "backends/common/layout_backend.h"
#include "backends/skiparray/skip_scene.h"
#include "core/large_array.h"

namespace sphereflake {

class SkipArray final : public LayoutBackend<skip::SkipKernels> {
  public:
    /// `options`: "isa=sse2|avx2|avx512" or nothing.
    SkipArray(std::string_view key, std::string_view options)
        : LayoutBackend(key, options, skip::skip_kernels) {}
    static std::uint64_t estimate_bytes(int level);

  private:
    BuildStats build_structure(const FlakeLayout& layout) override;

    LargeArray<SkipNode> nodes_;
};

}  // namespace sphereflake
