#pragma once
// Run-time choice of instruction set, as Embree makes it: the default build holds every
// project walk compiled for SSE2, AVX2 and AVX-512 (backends/common/isa_variants.cmake), and
// a backend picks the widest the CPU has unless its spec forces one ("isa=avx2"). The bits do
// not depend on the choice: contraction is off in every variant and the lane code keeps the
// scalar test's operation order.

#include <string>
#include <string_view>

namespace sphereflake {

enum class Isa { kSse2, kAvx2, kAvx512 };

/// "sse2", "avx2" or "avx512".
std::string_view isa_name(Isa isa);

/// True when this CPU can run the variant (AVX-512 needs F, BW, DQ and VL).
bool cpu_supports(Isa isa);

/// The widest variant this CPU runs.
Isa best_isa();

/// Every variant this CPU runs, narrowest first (for tests that cover them all).
std::string supported_isa_names();

/// The ISA an "isa=NAME" option names; throws std::invalid_argument naming the allowed
/// values for an unknown name, and for one this CPU lacks.
Isa parse_isa(std::string_view name);

/// The entry point of `isa`'s variant among a layout's three (isa_variants.cmake's
/// SPHEREFLAKE_KERNELS of each), called.
template <typename Kernels>
Kernels pick_variant(Isa isa, Kernels (*sse2)(), Kernels (*avx2)(), Kernels (*avx512)()) {
    switch (isa) {
        case Isa::kAvx512:
            return avx512();
        case Isa::kAvx2:
            return avx2();
        case Isa::kSse2:
            break;
    }
    return sse2();
}

}  // namespace sphereflake
